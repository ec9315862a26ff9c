#include "fcs/mcap/recover.hpp"

#include <map>
#include <vector>

#include "fcs/mcap/reader.hpp"

namespace fcs::mcap {

RecoverResult recover(const std::filesystem::path& in, const std::filesystem::path& out, const WriterOptions& options) {
  const File file = loadFile(in);
  // Read everything first: the output is written only from a readable input.
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  struct Stored {
    std::uint16_t channel_id;
    std::uint32_t sequence;
    std::uint64_t log_time_ns, publish_time_ns;
    std::size_t at, size;
  };
  std::vector<Stored> messages;
  std::vector<std::uint8_t> data;
  Visitor v;
  v.on_schema = [&](const Schema& s) { schemas.push_back(s); };
  v.on_channel = [&](const Channel& c) { channels.push_back(c); };
  v.on_message = [&](const Message& m) {
    messages.push_back({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, data.size(), m.size});
    data.insert(data.end(), m.data, m.data + m.size);
  };
  const StreamEnd end = readStream(file, v, true);
  if (end.stop_offset < 2 * sizeof kMagic && !end.complete && schemas.empty() && channels.empty())
    throw FormatError(file.name, end.stop_offset, end.problem);

  Writer w(out, options);
  std::map<std::uint16_t, std::uint16_t> schema_id, channel_id;  // in -> out
  for (const Schema& s : schemas) schema_id[s.id] = w.addSchema(s.name, s.encoding, s.data);
  for (const Channel& c : channels)
    channel_id[c.id] = w.addChannel(c.schema_id == 0 ? 0 : schema_id.at(c.schema_id), c.topic, c.message_encoding, c.metadata);
  for (const Stored& m : messages)
    w.write(channel_id.at(m.channel_id), m.sequence, m.log_time_ns, m.publish_time_ns, data.data() + m.at, m.size);
  w.close();

  RecoverResult r;
  r.messages = messages.size();
  r.chunks = end.chunks;
  r.was_complete = end.complete;
  r.stop_offset = end.stop_offset;
  r.problem = end.problem;
  return r;
}

}  // namespace fcs::mcap

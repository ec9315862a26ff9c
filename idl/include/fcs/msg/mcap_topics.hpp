#pragma once
// The samples of an fcs MCAP recording (fcs_record --format mcap, fcs_sim run --mcap),
// decoded from their CDR payloads by the fastddsgen types (cdr.hpp). Header-only: for the
// programs that link fcs::idl_types and fcs::mcap (neither has Fast DDS in it).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "fcs/mcap/reader.hpp"
#include "fcs/msg/cdr.hpp"
#include "fcs/msg/fields.hpp"

namespace fcs::msg {

/// A recording read whole through its index; throws mcap::FormatError (file, offset, what)
/// for a cut or corrupt file, std::runtime_error for one that cannot be read.
class McapTopics {
 public:
  explicit McapTopics(const std::filesystem::path& path) : file_(mcap::loadFile(path)) {
    mcap::Visitor v;
    v.on_message = [this](const mcap::Message& m) {
      Stored& s = stored_[m.channel_id].emplace_back();
      s.offset = m.chunk_offset;
      s.bytes.assign(m.data, m.data + m.size);
    };
    summary_ = mcap::readIndexed(file_, v);
  }
  const std::string& name() const { return file_.name; }

  /// Every message of `topic`, in file order, as type Msg; none when the topic is absent.
  /// Throws FormatError when the channel's encodings or schema are not the type's, or a
  /// payload does not decode.
  template <class Msg>
  std::vector<Msg> read(const std::string& topic) const {
    const std::string type = TypeInfo<Msg>::kName;
    std::vector<Msg> out;
    for (const auto& [id, channel] : summary_.channels) {
      if (channel.topic != topic) continue;
      const auto schema = summary_.schemas.find(channel.schema_id);
      const std::string schema_name = schema == summary_.schemas.end() ? "" : schema->second.name;
      if (channel.message_encoding != "cdr" || schema_name != type)
        throw mcap::FormatError(file_.name, 0, "channel " + topic + " holds '" + channel.message_encoding + "' messages of schema '" +
                                                  schema_name + "', not cdr of " + type);
      const auto it = stored_.find(id);
      if (it == stored_.end()) continue;
      for (const Stored& s : it->second)
        if (!decodeCdr(s.bytes.data(), s.bytes.size(), out.emplace_back()))
          throw mcap::FormatError(file_.name, s.offset, "a message of " + topic + " (in the chunk here) does not decode as " +
                                                           type + " (" + std::to_string(s.bytes.size()) + " bytes)");
    }
    return out;
  }

 private:
  struct Stored {
    std::uint64_t offset;
    std::vector<std::uint8_t> bytes;
  };
  mcap::File file_;
  mcap::Summary summary_;
  std::map<std::uint16_t, std::vector<Stored>> stored_;
};

/// Whether `path` is an MCAP file (by its first bytes), rather than a CSV file or directory.
inline bool isMcapFile(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  std::uint8_t magic[sizeof mcap::kMagic] = {};
  const bool is = std::fread(magic, 1, sizeof magic, f) == sizeof magic && std::memcmp(magic, mcap::kMagic, sizeof magic) == 0;
  std::fclose(f);
  return is;
}

}  // namespace fcs::msg

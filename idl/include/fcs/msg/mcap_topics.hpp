#pragma once
// The samples of an fcs MCAP recording (fcs_record --format mcap, fcs_sim run --mcap),
// decoded from their CDR payloads by the fastddsgen types. Header-only: for the programs
// that link fcs::idl and fcs::mcap (fcs::mcap itself has no DDS in it).
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "fcs/mcap/reader.hpp"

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

  /// Every message of `topic`, in file order, as PubSubType's type; none when the topic is
  /// absent. Throws FormatError when the channel's encodings or schema are not the type's,
  /// or a payload does not decode.
  template <class PubSubType, class Msg = typename PubSubType::type>
  std::vector<Msg> read(const std::string& topic) const {
    std::vector<Msg> out;
    PubSubType type;
    for (const auto& [id, channel] : summary_.channels) {
      if (channel.topic != topic) continue;
      const auto schema = summary_.schemas.find(channel.schema_id);
      const std::string schema_name = schema == summary_.schemas.end() ? "" : schema->second.name;
      if (channel.message_encoding != "cdr" || schema_name != type.getName())
        throw mcap::FormatError(file_.name, 0, "channel " + topic + " holds '" + channel.message_encoding + "' messages of schema '" +
                                                  schema_name + "', not cdr of " + type.getName());
      const auto it = stored_.find(id);
      if (it == stored_.end()) continue;
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
      for (const Stored& s : it->second) {
        Msg& m = out.emplace_back();
        bool ok = s.bytes.size() <= payload.max_size;
        if (ok) {
          std::memcpy(payload.data, s.bytes.data(), s.bytes.size());
          payload.length = static_cast<std::uint32_t>(s.bytes.size());
          ok = type.deserialize(&payload, &m);
        }
        if (!ok)
          throw mcap::FormatError(file_.name, s.offset, "a message of " + topic + " (in the chunk here) does not decode as " +
                                                           type.getName() + " (" + std::to_string(s.bytes.size()) + " bytes)");
      }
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

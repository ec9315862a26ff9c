#pragma once
// A recording in one MCAP file, or split into several by size or duration: BASE.mcap,
// or with a split BASE-000.mcap, BASE-001.mcap, ... Each part is a complete file of its
// own, with every schema and channel (so any part opens alone).
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fcs/mcap/writer.hpp"

namespace fcs::mcap {

struct SplitOptions {
  std::uint64_t max_bytes = 0;        ///< a new part once a part has this many bytes (0: no limit)
  std::uint64_t max_duration_ns = 0;  ///< ... or spans this much log time (0: no limit)
  bool enabled() const { return max_bytes > 0 || max_duration_ns > 0; }
};

class SplitWriter {
 public:
  /// `base`: the path without ".mcap". Opens the first part (throws as Writer does).
  SplitWriter(const std::filesystem::path& base, const WriterOptions& options, const SplitOptions& split);

  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata);
  /// Writes the message, into a new part first when the current one is full.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  void close();

  /// The parts so far, the current one last.
  const std::vector<std::filesystem::path>& files() const { return files_; }
  std::uint64_t messages() const { return messages_; }

 private:
  void openPart();
  struct SchemaDef {
    std::string name, encoding, data;
  };
  struct ChannelDef {
    std::uint16_t schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  std::filesystem::path base_;
  WriterOptions options_;
  SplitOptions split_;
  std::vector<SchemaDef> schemas_;
  std::vector<ChannelDef> channels_;
  std::vector<std::filesystem::path> files_;
  std::unique_ptr<Writer> writer_;
  std::uint64_t messages_ = 0;
};

}  // namespace fcs::mcap

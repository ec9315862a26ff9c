#include "fcs/mcap/split_writer.hpp"

#include <cstdio>

namespace fcs::mcap {

SplitWriter::SplitWriter(const std::filesystem::path& base, const WriterOptions& options, const SplitOptions& split)
    : base_(base), options_(options), split_(split) {
  openPart();
}

void SplitWriter::openPart() {
  std::filesystem::path path = base_;
  if (split_.enabled()) {
    char part[16];
    std::snprintf(part, sizeof part, "-%03zu", files_.size());
    path += part;
  }
  path += ".mcap";
  if (writer_) writer_->close();
  writer_ = std::make_unique<Writer>(path, options_);
  files_.push_back(path);
  // Same definitions in the same order: the same ids in every part.
  for (const SchemaDef& s : schemas_) writer_->addSchema(s.name, s.encoding, s.data);
  for (const ChannelDef& c : channels_) writer_->addChannel(c.schema_id, c.topic, c.message_encoding, c.metadata);
}

std::uint16_t SplitWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  schemas_.push_back({name, encoding, data});
  return writer_->addSchema(name, encoding, data);
}

std::uint16_t SplitWriter::addChannel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  channels_.push_back({schema_id, topic, message_encoding, metadata});
  return writer_->addChannel(schema_id, topic, message_encoding, metadata);
}

void SplitWriter::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                        std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  if (writer_->messages() > 0 &&
      ((split_.max_bytes > 0 && writer_->size() >= split_.max_bytes) ||
       (split_.max_duration_ns > 0 && log_time_ns >= writer_->firstLogTime() + split_.max_duration_ns)))
    openPart();
  writer_->write(channel_id, sequence, log_time_ns, publish_time_ns, data, size);
  ++messages_;
}

void SplitWriter::close() { writer_->close(); }

}  // namespace fcs::mcap

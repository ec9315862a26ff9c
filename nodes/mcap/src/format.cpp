#include "fcs/mcap/format.hpp"

namespace fcs::mcap {

const char* opName(std::uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::kHeader: return "Header";
    case Op::kFooter: return "Footer";
    case Op::kSchema: return "Schema";
    case Op::kChannel: return "Channel";
    case Op::kMessage: return "Message";
    case Op::kChunk: return "Chunk";
    case Op::kMessageIndex: return "MessageIndex";
    case Op::kChunkIndex: return "ChunkIndex";
    case Op::kAttachment: return "Attachment";
    case Op::kAttachmentIndex: return "AttachmentIndex";
    case Op::kStatistics: return "Statistics";
    case Op::kMetadata: return "Metadata";
    case Op::kMetadataIndex: return "MetadataIndex";
    case Op::kSummaryOffset: return "SummaryOffset";
    case Op::kDataEnd: return "DataEnd";
  }
  return "unknown";
}

const char* compressionName(Compression c) {
  switch (c) {
    case Compression::kNone: return "";
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
  }
  return "";
}

Compression parseCompression(const std::string& name) {
  if (name == "none" || name.empty()) return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  throw std::invalid_argument("unknown chunk compression '" + name + "' (allowed: zstd, lz4, none)");
}

FormatError::FormatError(const std::string& file, std::uint64_t offset, const std::string& what)
    : std::runtime_error(file + ": byte " + std::to_string(offset) + ": " + what),
      file_(file),
      offset_(offset),
      problem_(what) {}

}  // namespace fcs::mcap

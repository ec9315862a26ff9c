#pragma once
// The MCAP container format (https://mcap.dev/spec, major version 0): record opcodes,
// the magic, chunk compressions, and the error every reader here reports.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace fcs::mcap {

/// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': at the start and at the end of every file.
inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
const char* opName(std::uint8_t op);

/// A record is its opcode (1 byte), its content length (8 bytes), then the content.
inline constexpr std::size_t kRecordPrefix = 9;
/// Footer content: summary_start u64, summary_offset_start u64, summary_crc u32.
inline constexpr std::size_t kFooterContent = 20;

/// Chunk compressions, with their MCAP names "", "zstd", "lz4".
enum class Compression { kNone, kZstd, kLz4 };
const char* compressionName(Compression c);
/// "none" (or ""), "zstd", "lz4"; throws std::invalid_argument naming the allowed values.
Compression parseCompression(const std::string& name);

/// Truncated or corrupt input: "FILE: byte OFFSET: WHAT".
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& file, std::uint64_t offset, const std::string& what);
  const std::string& file() const { return file_; }
  std::uint64_t offset() const { return offset_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::uint64_t offset_;
  std::string problem_;
};

}  // namespace fcs::mcap

#pragma once
// An MCAP writer (https://mcap.dev/spec): Header, Schema and Channel records in the data
// section as they are added, messages in compressed Chunks each followed by its MessageIndex
// records; on close DataEnd, a summary (schemas, channels, Statistics, ChunkIndexes) with
// its SummaryOffsets, and the Footer. So an indexed reader opens the file at once, and a
// file cut by a crash still holds every chunk written before the cut (a chunk goes to the
// file in one piece, when it is full).
//
// Not thread-safe: the caller serialises. write() allocates nothing once the chunk
// buffers have grown to the chunk size (the first chunk).
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "fcs/mcap/format.hpp"

namespace fcs::mcap {

namespace detail {
class Codec;
}

struct WriterOptions {
  Compression compression = Compression::kZstd;
  /// A chunk is written once its records reach this many (uncompressed) bytes: what a
  /// crash can lose at most.
  std::size_t chunk_size = 256 * 1024;
  std::string profile;  ///< "" (plain DDS IDL; the "ros2" profile demands ROS schemas)
  std::string library = "fcs";
};

class Writer {
 public:
  /// Creates (truncates) the file and writes the magic and the Header; throws
  /// std::runtime_error naming the file.
  Writer(const std::filesystem::path& path, const WriterOptions& options);
  /// Closes the file as close() does (errors are lost: call close() to see them).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Ids are 1, 2, ... in the order added (0 is "no schema").
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata);
  /// One Message record; times in ns. Throws std::runtime_error on a write error or an unknown channel.
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
             std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size);
  /// Writes the open chunk, DataEnd, the summary and the Footer, and closes the file. Idempotent.
  void close();

  const std::filesystem::path& path() const { return path_; }
  /// Bytes in the file plus those of the open chunk (uncompressed): the size a split checks.
  std::uint64_t size() const { return offset_ + chunk_.size(); }
  std::uint64_t messages() const { return message_count_; }
  /// Chunks written to the file so far.
  std::uint64_t chunks() const { return chunks_.size(); }
  /// Log time of the first message (0 before it).
  std::uint64_t firstLogTime() const { return message_count_ ? start_time_ : 0; }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_time, end_time, chunk_start, chunk_length;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
    std::uint64_t message_index_length, compressed_size, uncompressed_size;
  };
  void emit(const std::uint8_t* data, std::size_t n);
  void emit(const std::vector<std::uint8_t>& bytes) { emit(bytes.data(), bytes.size()); }
  void flushChunk();
  /// The summary's groups, then its SummaryOffset records; returns where those begin.
  std::uint64_t writeSummary();

  std::filesystem::path path_;
  WriterOptions options_;
  int fd_ = -1;
  std::uint64_t offset_ = 0;     // bytes written to the file
  unsigned long data_crc_ = 0;   // zlib crc32 of the data section so far
  unsigned long summary_crc_ = 0;
  bool in_summary_ = false;

  std::vector<std::vector<std::uint8_t>> schema_records_, channel_records_;  // for the summary
  std::vector<std::uint8_t> chunk_, compressed_, scratch_;
  // Per channel id: (log time, offset in the chunk) of this chunk's messages; all messages' count.
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<std::uint64_t> channel_counts_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  std::vector<ChunkIndexEntry> chunks_;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  std::unique_ptr<detail::Codec> codec_;
};

}  // namespace fcs::mcap

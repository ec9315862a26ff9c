#pragma once
// MCAP readers over a whole file in memory (a 60 s recording is a few MB):
//  - readStream: the records in file order, a chunk's messages once the whole chunk is
//    there and its CRC checks; strict (the first problem throws FormatError) or tolerant
//    (it stops there and says where and why: a file cut by a crash);
//  - readIndexed: through the Footer and the summary (Statistics, ChunkIndexes), as an
//    indexed reader opens a file; throws FormatError for a file without a summary.
// Every FormatError names the file, the byte offset and what is wrong.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fcs/mcap/format.hpp"

namespace fcs::mcap {

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
/// A message as read: data points into the reader's buffers, valid during the callback.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint64_t chunk_offset = 0;  ///< the file offset of its Chunk (of itself, outside chunks): for errors
};

struct Visitor {
  std::function<void(const Schema&)> on_schema;
  std::function<void(const Channel&)> on_channel;
  std::function<void(const Message&)> on_message;
};

/// A file's bytes and its name (for the errors).
struct File {
  std::string name;
  std::vector<std::uint8_t> bytes;
};
/// Reads the whole file; throws std::runtime_error naming it when it cannot.
File loadFile(const std::filesystem::path& path);

struct StreamEnd {
  bool complete = false;     ///< through the Footer and the closing magic
  std::uint64_t chunks = 0;  ///< complete chunks read
  std::uint64_t messages = 0;
  /// Tolerant reading that stopped early: where (the first byte not used) and why.
  std::uint64_t stop_offset = 0;
  std::string problem;
};
StreamEnd readStream(const File& file, const Visitor& visitor, bool tolerant);

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};
struct ChunkIndex {
  std::uint64_t message_start_time = 0, message_end_time = 0, chunk_start_offset = 0, chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};
struct Summary {
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  Statistics statistics;
  bool has_statistics = false;
  std::vector<ChunkIndex> chunks;
};
/// The summary, after checking the magic at both ends, the Footer and the summary CRC.
Summary readSummary(const File& file);
/// The summary's schemas and channels, then every chunk's messages in chunk-index order,
/// each chunk checked against its index and CRC; the message count against the Statistics.
Summary readIndexed(const File& file, const Visitor& visitor);

}  // namespace fcs::mcap

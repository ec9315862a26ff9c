#include "fcs/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bytes.hpp"
#include "compression.hpp"

namespace fcs::mcap {

using namespace detail;

namespace {
// Room beyond the chunk size so that the message that fills a chunk still fits without
// the buffer growing (our samples are < 1 kB).
constexpr std::size_t kChunkSlack = 64 * 1024;
}  // namespace

Writer::Writer(const std::filesystem::path& path, const WriterOptions& options)
    : path_(path), options_(options), codec_(std::make_unique<Codec>()) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  chunk_.reserve(options_.chunk_size + kChunkSlack);
  scratch_.reserve(4096);
  emit(kMagic, sizeof kMagic);
  Bytes header;
  const std::size_t at = beginRecord(header, Op::kHeader);
  putString(header, options_.profile);
  putString(header, options_.library);
  endRecord(header, at);
  emit(header);
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception&) {
    // (close() reports it to a caller who asks)
  }
  if (fd_ >= 0) ::close(fd_);
}

void Writer::emit(const std::uint8_t* data, std::size_t n) {
  if (fd_ < 0) throw std::runtime_error(path_.string() + ": written after close");
  if (in_summary_)
    summary_crc_ = crc32(summary_crc_, data, static_cast<uInt>(n));
  else
    data_crc_ = crc32(data_crc_, data, static_cast<uInt>(n));
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(errno));
    done += static_cast<std::size_t>(w);
  }
  offset_ += n;
}

std::uint16_t Writer::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes r;
  const std::size_t at = beginRecord(r, Op::kSchema);
  putU16(r, id);
  putString(r, name);
  putString(r, encoding);
  putU32(r, static_cast<std::uint32_t>(data.size()));  // (data: u32 length, not a string)
  putRaw(r, data.data(), data.size());
  endRecord(r, at);
  emit(r);  // outside any chunk: a reader of a cut file has it before the messages
  schema_records_.push_back(std::move(r));
  return id;
}

std::uint16_t Writer::addChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  if (schema_id > schema_records_.size())
    throw std::invalid_argument("channel " + topic + ": no schema " + std::to_string(schema_id));
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  Bytes r;
  const std::size_t at = beginRecord(r, Op::kChannel);
  putU16(r, id);
  putU16(r, schema_id);
  putString(r, topic);
  putString(r, message_encoding);
  Bytes map;
  for (const auto& [k, v] : metadata) {
    putString(map, k);
    putString(map, v);
  }
  putU32(r, static_cast<std::uint32_t>(map.size()));
  putRaw(r, map.data(), map.size());
  endRecord(r, at);
  emit(r);
  channel_records_.push_back(std::move(r));
  chunk_index_.emplace_back().reserve(4096);
  channel_counts_.push_back(0);
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, const std::uint8_t* data, std::size_t size) {
  if (channel_id == 0 || channel_id > channel_records_.size())
    throw std::invalid_argument(path_.string() + ": message on unknown channel " + std::to_string(channel_id));
  const std::uint64_t offset_in_chunk = chunk_.size();
  putU8(chunk_, static_cast<std::uint8_t>(Op::kMessage));
  putU64(chunk_, 2 + 4 + 8 + 8 + size);
  putU16(chunk_, channel_id);
  putU32(chunk_, sequence);
  putU64(chunk_, log_time_ns);
  putU64(chunk_, publish_time_ns);
  putRaw(chunk_, data, size);
  chunk_index_[channel_id - 1u].emplace_back(log_time_ns, offset_in_chunk);
  channel_counts_[channel_id - 1u]++;
  if (offset_in_chunk == 0) chunk_start_time_ = chunk_end_time_ = log_time_ns;
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  if (message_count_++ == 0) start_time_ = end_time_ = log_time_ns;
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  if (chunk_.size() >= options_.chunk_size) flushChunk();
}

void Writer::flushChunk() {
  if (chunk_.empty()) return;
  const auto uncompressed_crc = static_cast<std::uint32_t>(crc32(0, chunk_.data(), static_cast<uInt>(chunk_.size())));
  codec_->compress(options_.compression, chunk_.data(), chunk_.size(), compressed_);
  const std::string compression = compressionName(options_.compression);

  ChunkIndexEntry entry{};
  entry.start_time = chunk_start_time_;
  entry.end_time = chunk_end_time_;
  entry.chunk_start = offset_;
  entry.compressed_size = compressed_.size();
  entry.uncompressed_size = chunk_.size();
  entry.message_index_offsets.reserve(chunk_index_.size());
  scratch_.clear();
  const std::size_t at = beginRecord(scratch_, Op::kChunk);
  putU64(scratch_, chunk_start_time_);
  putU64(scratch_, chunk_end_time_);
  putU64(scratch_, chunk_.size());
  putU32(scratch_, uncompressed_crc);
  putString(scratch_, compression);
  putU64(scratch_, compressed_.size());
  patchU64(scratch_, at, scratch_.size() - at - 8 + compressed_.size());
  emit(scratch_);
  emit(compressed_);
  entry.chunk_length = offset_ - entry.chunk_start;

  // One MessageIndex per channel with messages in this chunk, right after it.
  const std::uint64_t indexes_start = offset_;
  for (std::size_t c = 0; c < chunk_index_.size(); ++c) {
    auto& index = chunk_index_[c];
    if (index.empty()) continue;
    entry.message_index_offsets.emplace_back(static_cast<std::uint16_t>(c + 1), offset_);
    scratch_.clear();
    const std::size_t mi = beginRecord(scratch_, Op::kMessageIndex);
    putU16(scratch_, static_cast<std::uint16_t>(c + 1));
    putU32(scratch_, static_cast<std::uint32_t>(index.size() * 16));
    for (const auto& [log_time, offset] : index) {
      putU64(scratch_, log_time);
      putU64(scratch_, offset);
    }
    endRecord(scratch_, mi);
    emit(scratch_);
    index.clear();
  }
  entry.message_index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(entry));
  chunk_.clear();
}

std::uint64_t Writer::writeSummary() {
  const auto group = [&](Op op, const std::vector<Bytes>& records, Bytes& offsets) {
    if (records.empty()) return;
    const std::uint64_t start = offset_;
    for (const Bytes& r : records) emit(r);
    putU8(offsets, static_cast<std::uint8_t>(Op::kSummaryOffset));
    putU64(offsets, 1 + 8 + 8);
    putU8(offsets, static_cast<std::uint8_t>(op));
    putU64(offsets, start);
    putU64(offsets, offset_ - start);
  };
  Bytes offsets;
  group(Op::kSchema, schema_records_, offsets);
  group(Op::kChannel, channel_records_, offsets);

  Bytes stats;
  const std::size_t at = beginRecord(stats, Op::kStatistics);
  putU64(stats, message_count_);
  putU16(stats, static_cast<std::uint16_t>(schema_records_.size()));
  putU32(stats, static_cast<std::uint32_t>(channel_records_.size()));
  putU32(stats, 0);  // attachments
  putU32(stats, 0);  // metadata
  putU32(stats, static_cast<std::uint32_t>(chunks_.size()));
  putU64(stats, firstLogTime());
  putU64(stats, message_count_ ? end_time_ : 0);
  putU32(stats, static_cast<std::uint32_t>(channel_counts_.size() * (2 + 8)));
  for (std::size_t c = 0; c < channel_counts_.size(); ++c) {
    putU16(stats, static_cast<std::uint16_t>(c + 1));
    putU64(stats, channel_counts_[c]);
  }
  endRecord(stats, at);
  group(Op::kStatistics, {stats}, offsets);

  std::vector<Bytes> indexes;
  for (const ChunkIndexEntry& e : chunks_) {
    Bytes& r = indexes.emplace_back();
    const std::size_t ci = beginRecord(r, Op::kChunkIndex);
    putU64(r, e.start_time);
    putU64(r, e.end_time);
    putU64(r, e.chunk_start);
    putU64(r, e.chunk_length);
    putU32(r, static_cast<std::uint32_t>(e.message_index_offsets.size() * (2 + 8)));
    for (const auto& [channel, offset] : e.message_index_offsets) {
      putU16(r, channel);
      putU64(r, offset);
    }
    putU64(r, e.message_index_length);
    putString(r, compressionName(options_.compression));
    putU64(r, e.compressed_size);
    putU64(r, e.uncompressed_size);
    endRecord(r, ci);
  }
  group(Op::kChunkIndex, indexes, offsets);
  const std::uint64_t summary_offset_start = offset_;
  emit(offsets);
  return summary_offset_start;
}

void Writer::close() {
  if (fd_ < 0) return;
  flushChunk();
  Bytes data_end;
  const std::size_t at = beginRecord(data_end, Op::kDataEnd);
  putU32(data_end, static_cast<std::uint32_t>(data_crc_));  // (the CRC of what precedes DataEnd)
  endRecord(data_end, at);
  emit(data_end);

  const std::uint64_t summary_start = offset_;
  in_summary_ = true;  // the footer's CRC covers the summary, its offsets and the footer up to the CRC
  const std::uint64_t summary_offset_start = writeSummary();
  Bytes footer;
  putU8(footer, static_cast<std::uint8_t>(Op::kFooter));
  putU64(footer, kFooterContent);
  putU64(footer, summary_start);
  putU64(footer, summary_offset_start);
  emit(footer);
  Bytes crc;
  putU32(crc, static_cast<std::uint32_t>(summary_crc_));
  emit(crc);
  emit(kMagic, sizeof kMagic);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw std::runtime_error("cannot close " + path_.string() + ": " + std::strerror(errno));
}

}  // namespace fcs::mcap

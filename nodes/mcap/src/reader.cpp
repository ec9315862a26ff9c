#include "fcs/mcap/reader.hpp"

#include <zlib.h>

#include <cstring>
#include <fstream>
#include <set>

#include "bytes.hpp"
#include "compression.hpp"

namespace fcs::mcap {

using namespace detail;

namespace {

std::string hex(std::uint32_t v) {
  char text[11];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

std::uint32_t crcOf(const std::uint8_t* data, std::size_t n) {
  return static_cast<std::uint32_t>(crc32(0, data, static_cast<uInt>(n)));
}

Schema parseSchema(Cursor& c) {
  Schema s;
  s.id = c.u16();
  s.name = c.string();
  s.encoding = c.string();
  const std::uint32_t n = c.u32();
  const std::uint8_t* data = c.raw(n, "the schema data");
  s.data.assign(reinterpret_cast<const char*>(data), n);
  if (s.id == 0) c.fail("Schema: id 0 is reserved (no schema)");
  return s;
}

Channel parseChannel(Cursor& c) {
  Channel ch;
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.string();
  ch.message_encoding = c.string();
  const std::uint32_t n = c.u32();
  const std::uint64_t at = c.offset();
  while (c.offset() - at < n) {
    std::string k = c.string();
    ch.metadata[k] = c.string();
  }
  if (c.offset() - at != n) c.fail("Channel: the metadata map runs past its length");
  return ch;
}

Message parseMessage(Cursor& c) {
  Message m;
  m.channel_id = c.u16();
  m.sequence = c.u32();
  m.log_time_ns = c.u64();
  m.publish_time_ns = c.u64();
  m.size = c.remaining();
  m.data = c.raw(m.size, "the message data");
  return m;
}

struct ChunkRecord {
  std::uint64_t start_time, end_time, uncompressed_size;
  std::uint32_t uncompressed_crc;
  std::string compression;
  const std::uint8_t* data;
  std::uint64_t size;
};

ChunkRecord parseChunk(Cursor& c) {
  ChunkRecord r{};
  r.start_time = c.u64();
  r.end_time = c.u64();
  r.uncompressed_size = c.u64();
  r.uncompressed_crc = c.u32();
  r.compression = c.string();
  r.size = c.u64();
  r.data = c.raw(r.size, "the compressed records");
  return r;
}

/// The chunk's records, decompressed and checked against the chunk's size and CRC.
void decodeChunk(const File& file, std::uint64_t chunk_offset, const ChunkRecord& r, Codec& codec, Bytes& out) {
  Compression c;
  try {
    c = parseCompression(r.compression);
  } catch (const std::invalid_argument& e) {
    throw FormatError(file.name, chunk_offset, std::string("Chunk: ") + e.what());
  }
  if (r.compression == "none") throw FormatError(file.name, chunk_offset, "Chunk: unknown compression 'none' (MCAP writes \"\")");
  try {
    codec.decompress(c, r.data, r.size, r.uncompressed_size, out);
  } catch (const std::runtime_error& e) {
    throw FormatError(file.name, chunk_offset, std::string("Chunk (") + (r.compression.empty() ? "uncompressed" : r.compression) + "): " + e.what());
  }
  if (r.uncompressed_crc != 0) {
    const std::uint32_t crc = crcOf(out.data(), out.size());
    if (crc != r.uncompressed_crc)
      throw FormatError(file.name, chunk_offset, "Chunk: CRC of its records is " + hex(crc) + ", the chunk says " +
                                                     hex(r.uncompressed_crc) + " (corrupt)");
  }
}

/// Calls f(opcode, content cursor) for each record of a decoded chunk; a problem inside is
/// reported at the chunk's offset, with the offset inside the uncompressed records.
template <class F>
void forEachInChunk(const File& file, std::uint64_t chunk_offset, const Bytes& records, F&& f) {
  try {
    Cursor c(file.name, records.data(), records.size(), 0, "record in the chunk");
    while (!c.done()) {
      const std::uint8_t op = c.u8();
      const std::uint64_t len = c.u64();
      const std::uint64_t at = c.offset();
      Cursor content(file.name, c.raw(len, "the record's content"), len, at, opName(op));
      f(op, content);
    }
  } catch (const FormatError& e) {
    throw FormatError(file.name, chunk_offset, "in the Chunk, at byte " + std::to_string(e.offset()) +
                                                   " of its records: " + e.problem());
  }
}

}  // namespace

File loadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open (missing or unreadable)");
  File f;
  f.name = path.string();
  f.bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error(path.string() + ": read error");
  return f;
}

StreamEnd readStream(const File& file, const Visitor& v, bool tolerant) {
  StreamEnd end;
  const Bytes& b = file.bytes;
  std::uint64_t pos = 0;
  const auto stop = [&](std::uint64_t at, const std::string& why) {
    if (!tolerant) throw FormatError(file.name, at, why);
    end.stop_offset = at;
    end.problem = why;
    return end;
  };
  if (b.size() < sizeof kMagic || std::memcmp(b.data(), kMagic, sizeof kMagic) != 0)
    return stop(0, "not an MCAP file: no MCAP magic at the start");
  pos = sizeof kMagic;
  Codec codec;
  Bytes records;
  std::set<std::uint16_t> schemas, channels;
  bool data_end = false, first = true;
  for (;;) {
    if (pos == b.size()) return stop(pos, "the file ends after a complete record, without the Footer (cut short)");
    if (b.size() - pos < kRecordPrefix)
      return stop(pos, "a record's opcode and length are cut short (" + std::to_string(b.size() - pos) + " bytes left)");
    const std::uint8_t op = b[pos];
    Cursor prefix(file.name, b.data() + pos + 1, 8, pos + 1, "record");
    const std::uint64_t len = prefix.u64();
    if (len > b.size() - pos - kRecordPrefix)
      return stop(pos, std::string(opName(op)) + " record of " + std::to_string(len) + " bytes runs past the end of the file (" +
                           std::to_string(b.size() - pos - kRecordPrefix) + " bytes left: cut short)");
    Cursor c(file.name, b.data() + pos + kRecordPrefix, len, pos + kRecordPrefix, opName(op));
    if (first && op != static_cast<std::uint8_t>(Op::kHeader)) return stop(pos, std::string("the first record is a ") + opName(op) + ", not the Header");
    first = false;
    try {
      switch (static_cast<Op>(op)) {
        case Op::kSchema:
          if (!data_end) {
            const Schema s = parseSchema(c);
            if (schemas.insert(s.id).second && v.on_schema) v.on_schema(s);
          }
          break;
        case Op::kChannel:
          if (!data_end) {
            const Channel ch = parseChannel(c);
            if (ch.schema_id != 0 && !schemas.count(ch.schema_id))
              c.fail("Channel " + ch.topic + ": its schema " + std::to_string(ch.schema_id) + " comes nowhere before it");
            if (channels.insert(ch.id).second && v.on_channel) v.on_channel(ch);
          }
          break;
        case Op::kMessage: {
          Message m = parseMessage(c);
          m.chunk_offset = pos;
          if (!channels.count(m.channel_id)) c.fail("Message on channel " + std::to_string(m.channel_id) + ", which comes nowhere before it");
          if (v.on_message) v.on_message(m);
          ++end.messages;
          break;
        }
        case Op::kChunk: {
          const ChunkRecord r = parseChunk(c);
          decodeChunk(file, pos, r, codec, records);
          // Checked whole before any of it is handed out: a cut chunk gives nothing.
          std::vector<Message> messages;
          std::vector<Schema> new_schemas;
          std::vector<Channel> new_channels;
          std::set<std::uint16_t> chunk_schemas = schemas, chunk_channels = channels;
          forEachInChunk(file, pos, records, [&](std::uint8_t inner, Cursor& content) {
            if (inner == static_cast<std::uint8_t>(Op::kSchema)) {
              Schema s = parseSchema(content);
              if (chunk_schemas.insert(s.id).second) new_schemas.push_back(std::move(s));
            } else if (inner == static_cast<std::uint8_t>(Op::kChannel)) {
              Channel ch = parseChannel(content);
              if (chunk_channels.insert(ch.id).second) new_channels.push_back(std::move(ch));
            } else if (inner == static_cast<std::uint8_t>(Op::kMessage)) {
              Message m = parseMessage(content);
              m.chunk_offset = pos;
              if (!chunk_channels.count(m.channel_id))
                content.fail("Message on channel " + std::to_string(m.channel_id) + ", which comes nowhere before it");
              messages.push_back(m);
            } else {
              content.fail(std::string("a ") + opName(inner) + " record inside a chunk (only Schema, Channel, Message belong there)");
            }
          });
          schemas = chunk_schemas;
          channels = chunk_channels;
          for (const Schema& s : new_schemas)
            if (v.on_schema) v.on_schema(s);
          for (const Channel& ch : new_channels)
            if (v.on_channel) v.on_channel(ch);
          for (const Message& m : messages)
            if (v.on_message) v.on_message(m);
          end.messages += messages.size();
          ++end.chunks;
          break;
        }
        case Op::kDataEnd: {
          const std::uint32_t crc = c.u32();
          if (crc != 0 && crc != crcOf(b.data(), pos))
            c.fail("DataEnd: the data section's CRC is " + hex(crcOf(b.data(), pos)) + ", DataEnd says " + hex(crc) + " (corrupt)");
          data_end = true;
          break;
        }
        case Op::kFooter: {
          if (len != kFooterContent) c.fail("Footer of " + std::to_string(len) + " bytes, not " + std::to_string(kFooterContent));
          const std::uint64_t magic_at = pos + kRecordPrefix + len;
          if (b.size() - magic_at != sizeof kMagic || std::memcmp(b.data() + magic_at, kMagic, sizeof kMagic) != 0)
            throw FormatError(file.name, magic_at, "the Footer is not followed by the closing MCAP magic and the end of the file");
          end.complete = true;
          end.stop_offset = b.size();
          return end;
        }
        default:
          break;  // Header, indexes, statistics, attachments, metadata: nothing a stream reader needs
      }
    } catch (const FormatError& e) {
      return stop(e.offset(), e.problem());
    }
    pos += kRecordPrefix + len;
  }
}

Summary readSummary(const File& file) {
  const Bytes& b = file.bytes;
  const std::uint64_t tail = kRecordPrefix + kFooterContent + sizeof kMagic;
  if (b.size() < sizeof kMagic || std::memcmp(b.data(), kMagic, sizeof kMagic) != 0)
    throw FormatError(file.name, 0, "not an MCAP file: no MCAP magic at the start");
  if (b.size() < sizeof kMagic + tail || std::memcmp(b.data() + b.size() - sizeof kMagic, kMagic, sizeof kMagic) != 0)
    throw FormatError(file.name, b.size(), "no MCAP magic at the end of the file: it was not closed (cut short)");
  const std::uint64_t footer_at = b.size() - tail;
  Cursor f(file.name, b.data() + footer_at, kRecordPrefix + kFooterContent, footer_at, "Footer");
  if (f.u8() != static_cast<std::uint8_t>(Op::kFooter) || f.u64() != kFooterContent)
    f.fail("no Footer record before the closing magic");
  Summary s;
  const std::uint64_t summary_start = f.u64();
  const std::uint64_t summary_offset_start = f.u64();
  const std::uint32_t summary_crc = f.u32();
  if (summary_start == 0) throw FormatError(file.name, footer_at, "no summary section (Footer summary_start 0): not indexed");
  if (summary_start < sizeof kMagic || summary_start > footer_at || summary_offset_start > footer_at ||
      (summary_offset_start != 0 && summary_offset_start < summary_start))
    throw FormatError(file.name, footer_at, "Footer: summary offsets " + std::to_string(summary_start) + ", " +
                                                std::to_string(summary_offset_start) + " lie outside the file");
  if (summary_crc != 0) {
    const std::uint32_t crc = crcOf(b.data() + summary_start, footer_at + kRecordPrefix + 16 - summary_start);
    if (crc != summary_crc)
      throw FormatError(file.name, summary_start, "the summary's CRC is " + hex(crc) + ", the Footer says " + hex(summary_crc) + " (corrupt)");
  }
  Cursor c(file.name, b.data() + summary_start, footer_at - summary_start, summary_start, "summary");
  while (!c.done()) {
    const std::uint64_t at = c.offset();
    const std::uint8_t op = c.u8();
    const std::uint64_t len = c.u64();
    Cursor r(file.name, c.raw(len, "a summary record"), len, at + kRecordPrefix, opName(op));
    switch (static_cast<Op>(op)) {
      case Op::kSchema: {
        Schema sc = parseSchema(r);
        s.schemas[sc.id] = std::move(sc);
        break;
      }
      case Op::kChannel: {
        Channel ch = parseChannel(r);
        if (ch.schema_id != 0 && !s.schemas.count(ch.schema_id)) r.fail("Channel " + ch.topic + ": no schema " + std::to_string(ch.schema_id) + " in the summary");
        s.channels[ch.id] = std::move(ch);
        break;
      }
      case Op::kStatistics: {
        Statistics& st = s.statistics;
        st.message_count = r.u64();
        st.schema_count = r.u16();
        st.channel_count = r.u32();
        r.u32();  // attachments
        r.u32();  // metadata
        st.chunk_count = r.u32();
        st.message_start_time = r.u64();
        st.message_end_time = r.u64();
        const std::uint32_t n = r.u32();
        if (n % 10 != 0) r.fail("Statistics: channel_message_counts of " + std::to_string(n) + " bytes (not pairs of u16, u64)");
        for (std::uint32_t i = 0; i < n / 10; ++i) {
          const std::uint16_t ch = r.u16();
          st.channel_message_counts[ch] = r.u64();
        }
        s.has_statistics = true;
        break;
      }
      case Op::kChunkIndex: {
        ChunkIndex ci;
        ci.message_start_time = r.u64();
        ci.message_end_time = r.u64();
        ci.chunk_start_offset = r.u64();
        ci.chunk_length = r.u64();
        const std::uint32_t n = r.u32();
        if (n % 10 != 0) r.fail("ChunkIndex: message_index_offsets of " + std::to_string(n) + " bytes (not pairs of u16, u64)");
        for (std::uint32_t i = 0; i < n / 10; ++i) {
          const std::uint16_t ch = r.u16();
          ci.message_index_offsets[ch] = r.u64();
        }
        ci.message_index_length = r.u64();
        ci.compression = r.string();
        ci.compressed_size = r.u64();
        ci.uncompressed_size = r.u64();
        if (ci.chunk_start_offset < sizeof kMagic || ci.chunk_length > summary_start ||
            ci.chunk_start_offset > summary_start - ci.chunk_length)
          r.fail("ChunkIndex: the chunk at " + std::to_string(ci.chunk_start_offset) + " (" + std::to_string(ci.chunk_length) +
                 " bytes) lies outside the data section");
        s.chunks.push_back(std::move(ci));
        break;
      }
      default:
        break;  // SummaryOffsets (we read the whole summary), attachment and metadata indexes
    }
  }
  return s;
}

Summary readIndexed(const File& file, const Visitor& v) {
  Summary s = readSummary(file);
  for (const auto& [id, sc] : s.schemas)
    if (v.on_schema) v.on_schema(sc);
  for (const auto& [id, ch] : s.channels)
    if (v.on_channel) v.on_channel(ch);
  Codec codec;
  Bytes records;
  std::uint64_t messages = 0;
  for (const ChunkIndex& ci : s.chunks) {
    const std::uint64_t at = ci.chunk_start_offset;
    Cursor c(file.name, file.bytes.data() + at, ci.chunk_length, at, "Chunk");
    const std::uint8_t op = c.u8();
    const std::uint64_t len = c.u64();
    if (op != static_cast<std::uint8_t>(Op::kChunk) || len + kRecordPrefix != ci.chunk_length)
      throw FormatError(file.name, at, std::string("the ChunkIndex points at a ") + opName(op) + " record of " +
                                           std::to_string(len + kRecordPrefix) + " bytes, not a Chunk of " +
                                           std::to_string(ci.chunk_length));
    const ChunkRecord r = parseChunk(c);
    decodeChunk(file, at, r, codec, records);
    forEachInChunk(file, at, records, [&](std::uint8_t inner, Cursor& content) {
      if (inner != static_cast<std::uint8_t>(Op::kMessage)) return;
      Message m = parseMessage(content);
      m.chunk_offset = at;
      if (!s.channels.count(m.channel_id)) content.fail("Message on channel " + std::to_string(m.channel_id) + ", which the summary does not list");
      if (v.on_message) v.on_message(m);
      ++messages;
    });
  }
  if (s.has_statistics && s.statistics.message_count != messages)
    throw FormatError(file.name, file.bytes.size(), "the Statistics count " + std::to_string(s.statistics.message_count) +
                                                        " messages, the indexed chunks hold " + std::to_string(messages));
  return s;
}

}  // namespace fcs::mcap

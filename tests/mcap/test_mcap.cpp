// fcs::mcap against its own readers; tests/mcap/check_recording.mjs holds it against
// @mcap/core, a reader nobody here wrote.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "fcs/mcap/reader.hpp"
#include "fcs/mcap/recover.hpp"
#include "fcs/mcap/split_writer.hpp"
#include "fcs/mcap/writer.hpp"
#include "fcs/runtime/alloc_count.hpp"

namespace fs = std::filesystem;
using namespace fcs::mcap;

namespace {

WriterOptions options(Compression c, std::size_t chunk_size) {
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk_size;
  return o;
}

struct Sent {
  std::uint16_t channel;
  std::uint32_t seq;
  std::uint64_t log_ns, pub_ns;
  std::vector<std::uint8_t> data;
};

struct Read {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Sent> messages;
  Visitor visitor() {
    Visitor v;
    v.on_schema = [this](const Schema& s) { schemas.push_back(s); };
    v.on_channel = [this](const Channel& c) { channels.push_back(c); };
    v.on_message = [this](const Message& m) {
      messages.push_back({m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, {m.data, m.data + m.size}});
    };
    return v;
  }
};

class McapTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fcs_mcap_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// n messages over three channels of two schemas; sizes vary, payloads pseudo-random
  /// but compressible (like samples: mostly repeating doubles).
  std::vector<Sent> messages(std::size_t n) {
    std::mt19937 rng(7);
    std::vector<Sent> out;
    for (std::size_t i = 0; i < n; ++i) {
      Sent s{static_cast<std::uint16_t>(1 + i % 3), static_cast<std::uint32_t>(i / 3 + 1), 1'000'000'000ull + i * 5'000'000ull,
             1'000'000'000ull + i * 5'000'000ull - 1000, {}};
      s.data.resize(100 + i % 97);
      for (std::size_t b = 0; b < s.data.size(); ++b) s.data[b] = static_cast<std::uint8_t>(b % 8 == 0 ? rng() : b);
      out.push_back(std::move(s));
    }
    return out;
  }
  void define(Writer& w) {
    ASSERT_EQ(w.addSchema("fcs::msg::A", "omgidl", "module fcs { module msg { struct A { double x; }; }; };"), 1);
    ASSERT_EQ(w.addSchema("fcs::msg::B", "omgidl", "module fcs { module msg { struct B { long y; }; }; };"), 2);
    ASSERT_EQ(w.addChannel(1, "fcs/a", "cdr", {{"qos", "reliable"}, {"writer_guid", "01.02"}}), 1);
    ASSERT_EQ(w.addChannel(2, "fcs/b", "cdr", {}), 2);
    ASSERT_EQ(w.addChannel(1, "fcs/c", "cdr", {{"k", ""}}), 3);
  }
  fs::path write(const std::string& name, Compression c, const std::vector<Sent>& sent, std::size_t chunk_size = 4096) {
    const fs::path p = dir_ / name;
    Writer w(p, options(c, chunk_size));
    define(w);
    for (const Sent& s : sent) w.write(s.channel, s.seq, s.log_ns, s.pub_ns, s.data.data(), s.data.size());
    w.close();
    return p;
  }
  static void expectSame(const std::vector<Sent>& a, const std::vector<Sent>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].channel, b[i].channel) << i;
      EXPECT_EQ(a[i].seq, b[i].seq) << i;
      EXPECT_EQ(a[i].log_ns, b[i].log_ns) << i;
      EXPECT_EQ(a[i].pub_ns, b[i].pub_ns) << i;
      EXPECT_EQ(a[i].data, b[i].data) << i;
    }
  }
  static void cutTo(const fs::path& p, std::uint64_t size) { fs::resize_file(p, size); }
  static void flipByte(const fs::path& p, std::uint64_t at) {
    std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(at));
    char c = 0;
    f.read(&c, 1);
    c = static_cast<char>(c ^ 0x5a);
    f.seekp(static_cast<std::streamoff>(at));
    f.write(&c, 1);
  }
  fs::path dir_;
};

class McapCompression : public McapTest, public ::testing::WithParamInterface<Compression> {};

TEST_P(McapCompression, EveryRecordComesBackThroughBothReaders) {
  const std::vector<Sent> sent = messages(3000);
  const fs::path p = write("run.mcap", GetParam(), sent);
  const File file = loadFile(p);

  Read indexed;
  const Summary s = readIndexed(file, indexed.visitor());
  expectSame(sent, indexed.messages);
  ASSERT_EQ(indexed.schemas.size(), 2u);
  EXPECT_EQ(indexed.schemas[0].name, "fcs::msg::A");
  EXPECT_EQ(indexed.schemas[1].encoding, "omgidl");
  ASSERT_EQ(indexed.channels.size(), 3u);
  EXPECT_EQ(indexed.channels[0].topic, "fcs/a");
  EXPECT_EQ(indexed.channels[0].metadata.at("writer_guid"), "01.02");
  EXPECT_EQ(indexed.channels[2].metadata.at("k"), "");
  EXPECT_EQ(indexed.channels[1].schema_id, 2);
  EXPECT_GT(s.chunks.size(), 10u);  // 4 kB chunks of ~150 B messages
  ASSERT_TRUE(s.has_statistics);
  EXPECT_EQ(s.statistics.message_count, 3000u);
  EXPECT_EQ(s.statistics.chunk_count, s.chunks.size());
  EXPECT_EQ(s.statistics.channel_message_counts.at(2), 1000u);
  EXPECT_EQ(s.statistics.message_start_time, sent.front().log_ns);
  EXPECT_EQ(s.statistics.message_end_time, sent.back().log_ns);
  for (const ChunkIndex& c : s.chunks) {
    EXPECT_EQ(c.compression, compressionName(GetParam()));
    EXPECT_EQ(c.message_index_offsets.size(), 3u);
    if (GetParam() != Compression::kNone) {
      EXPECT_LT(c.compressed_size, c.uncompressed_size);
    }
  }

  Read stream;
  const StreamEnd end = readStream(file, stream.visitor(), false);
  EXPECT_TRUE(end.complete);
  EXPECT_EQ(end.chunks, s.chunks.size());
  expectSame(sent, stream.messages);
  EXPECT_EQ(stream.schemas.size(), 2u);  // (the summary's copies are not handed out twice)
  EXPECT_EQ(stream.channels.size(), 3u);
}

INSTANTIATE_TEST_SUITE_P(All, McapCompression, ::testing::Values(Compression::kNone, Compression::kZstd, Compression::kLz4),
                         [](const ::testing::TestParamInfo<Compression>& p) {
                           return std::string(p.param == Compression::kNone ? "none" : compressionName(p.param));
                         });

TEST_F(McapTest, AnEmptyRecordingIsStillAValidIndexedFile) {
  const fs::path p = write("empty.mcap", Compression::kZstd, {});
  Read r;
  const Summary s = readIndexed(loadFile(p), r.visitor());
  EXPECT_EQ(r.messages.size(), 0u);
  EXPECT_EQ(r.channels.size(), 3u);
  EXPECT_EQ(s.chunks.size(), 0u);
}

TEST_F(McapTest, WritingAllocatesNothingPerMessageOnceWarm) {
  const std::vector<Sent> sent = messages(20000);
  Writer w(dir_ / "alloc.mcap", options(Compression::kZstd, 16 * 1024));
  define(w);
  std::size_t i = 0;
  for (; w.chunks() < 2; ++i) w.write(sent[i].channel, sent[i].seq, sent[i].log_ns, sent[i].pub_ns, sent[i].data.data(), sent[i].data.size());
  std::uint64_t in_messages = 0, in_chunks = 0, chunks = 0;
  for (; i < sent.size(); ++i) {
    const std::uint64_t before = fcs::runtime::threadAllocations(), chunks_before = w.chunks();
    w.write(sent[i].channel, sent[i].seq, sent[i].log_ns, sent[i].pub_ns, sent[i].data.data(), sent[i].data.size());
    const std::uint64_t made = fcs::runtime::threadAllocations() - before;
    if (w.chunks() == chunks_before) {
      in_messages += made;
    } else {
      in_chunks += made;
      ++chunks;
    }
  }
  EXPECT_EQ(in_messages, 0u) << "writes that closed no chunk allocated";
  ASSERT_GT(chunks, 10u);
  // A chunk's index entry grows the summary's list: amortised, a few per chunk at most.
  EXPECT_LE(in_chunks, 3 * chunks);
}

TEST_F(McapTest, ACutFileIsNotIndexedAndSaysWhereItEnds) {
  const fs::path p = write("cut.mcap", Compression::kZstd, messages(500));
  const std::uint64_t size = fs::file_size(p);
  cutTo(p, size - 3);
  try {
    readIndexed(loadFile(p), {});
    FAIL() << "a cut file read as indexed";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.file(), p.string());
    EXPECT_EQ(e.offset(), size - 3);
    EXPECT_NE(e.problem().find("no MCAP magic at the end"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.string() + ": byte " + std::to_string(size - 3) + ": "), std::string::npos) << e.what();
  }
  try {
    readStream(loadFile(p), {}, false);
    FAIL() << "a cut file read as complete";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.offset(), size - 8);  // the Footer is whole, the magic after it is not
    EXPECT_NE(e.problem().find("not followed by the closing MCAP magic"), std::string::npos) << e.what();
  }
  cutTo(p, size / 2);
  try {
    readStream(loadFile(p), {}, false);
    FAIL() << "a file cut in half read as complete";
  } catch (const FormatError& e) {
    EXPECT_LT(e.offset(), size / 2);
    EXPECT_NE(e.problem().find("runs past the end of the file"), std::string::npos) << e.what();
  }
}

TEST_F(McapTest, ACorruptChunkOrSummaryIsNamedWithItsOffset) {
  const fs::path p = write("corrupt.mcap", Compression::kNone, messages(500));
  const Summary s = readSummary(loadFile(p));
  const ChunkIndex& third = s.chunks.at(2);
  // A byte of a message inside the third chunk (uncompressed: the CRC catches it).
  flipByte(p, third.chunk_start_offset + third.chunk_length - 10);
  try {
    readIndexed(loadFile(p), {});
    FAIL() << "a corrupt chunk read";
  } catch (const FormatError& e) {
    EXPECT_EQ(e.offset(), third.chunk_start_offset);
    EXPECT_NE(e.problem().find("CRC"), std::string::npos) << e.what();
  }
  Read r;
  const StreamEnd end = readStream(loadFile(p), r.visitor(), true);
  EXPECT_FALSE(end.complete);
  EXPECT_EQ(end.chunks, 2u);
  EXPECT_EQ(end.stop_offset, third.chunk_start_offset);
  flipByte(p, third.chunk_start_offset + third.chunk_length - 10);  // (mended)

  const fs::path z = write("corrupt_zstd.mcap", Compression::kZstd, messages(500));
  const Summary sz = readSummary(loadFile(z));
  flipByte(z, sz.chunks.at(1).chunk_start_offset + 70);  // in the compressed records
  EXPECT_THROW(readIndexed(loadFile(z), {}), FormatError);

  const std::uint64_t size = fs::file_size(p);
  flipByte(p, size - 8 - 29 - 20);  // inside the summary
  try {
    readSummary(loadFile(p));
    FAIL() << "a corrupt summary read";
  } catch (const FormatError& e) {
    EXPECT_NE(e.problem().find("summary's CRC"), std::string::npos) << e.what();
  }
}

TEST_F(McapTest, NotMcapAtAll) {
  const fs::path p = dir_ / "plain.csv";
  std::ofstream(p) << "step,t_s\n0,0\n";
  try {
    readIndexed(loadFile(p), {});
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.offset(), 0u);
    EXPECT_NE(e.problem().find("not an MCAP file"), std::string::npos);
  }
  EXPECT_THROW(loadFile(dir_ / "missing.mcap"), std::runtime_error);
}

TEST_F(McapTest, AKilledWritersFileReadsToItsLastChunkAndRecovers) {
  const std::vector<Sent> sent = messages(2000);
  const fs::path live = dir_ / "live.mcap", killed = dir_ / "killed.mcap", cut = dir_ / "cut.mcap";
  {
    Writer w(live, options(Compression::kLz4, 4096));
    define(w);
    for (const Sent& s : sent) w.write(s.channel, s.seq, s.log_ns, s.pub_ns, s.data.data(), s.data.size());
    // What a kill -9 leaves now: the file as written so far, never closed.
    fs::copy_file(live, killed);
    ASSERT_GT(w.chunks(), 5u);
  }
  Read partial;
  const StreamEnd end = readStream(loadFile(killed), partial.visitor(), true);
  EXPECT_FALSE(end.complete);
  EXPECT_EQ(end.stop_offset, fs::file_size(killed));
  EXPECT_NE(end.problem.find("without the Footer"), std::string::npos) << end.problem;
  ASSERT_GT(partial.messages.size(), 0u);
  ASSERT_LT(partial.messages.size(), sent.size());  // the open chunk was lost
  const std::vector<Sent> kept(sent.begin(), sent.begin() + static_cast<std::ptrdiff_t>(partial.messages.size()));
  expectSame(kept, partial.messages);

  const RecoverResult r = recover(killed, dir_ / "recovered.mcap", options(Compression::kZstd, 4096));
  EXPECT_FALSE(r.was_complete);
  EXPECT_EQ(r.messages, kept.size());
  Read recovered;
  readIndexed(loadFile(dir_ / "recovered.mcap"), recovered.visitor());
  expectSame(kept, recovered.messages);
  EXPECT_EQ(recovered.channels.size(), 3u);

  // Cut inside a chunk (or its message indexes): the chunks before it survive.
  fs::copy_file(killed, cut);
  const std::uint64_t cut_at = fs::file_size(killed) / 2;
  cutTo(cut, cut_at);
  Read before_cut;
  const StreamEnd cut_end = readStream(loadFile(cut), before_cut.visitor(), true);
  EXPECT_LT(cut_end.stop_offset, cut_at);
  EXPECT_NE(cut_end.problem.find("runs past the end of the file"), std::string::npos) << cut_end.problem;
  EXPECT_GT(before_cut.messages.size(), 0u);
  EXPECT_LT(before_cut.messages.size(), kept.size());
  const RecoverResult rc = recover(cut, dir_ / "recovered_cut.mcap", {});
  EXPECT_EQ(rc.messages, before_cut.messages.size());
  EXPECT_EQ(rc.stop_offset, cut_end.stop_offset);
}

TEST_F(McapTest, SplitPartsAreCompleteFilesOfTheirOwn) {
  const std::vector<Sent> sent = messages(3000);
  SplitWriter w(dir_ / "run", options(Compression::kZstd, 4096), {64 * 1024, 0});
  w.addSchema("fcs::msg::A", "omgidl", "module fcs { module msg { struct A { double x; }; }; };");
  w.addChannel(1, "fcs/a", "cdr", {});
  for (const Sent& s : sent) w.write(1, s.seq, s.log_ns, s.pub_ns, s.data.data(), s.data.size());
  w.close();
  ASSERT_GE(w.files().size(), 3u);
  EXPECT_EQ(w.files()[0].filename(), "run-000.mcap");
  std::size_t total = 0;
  for (const fs::path& part : w.files()) {
    Read r;
    readIndexed(loadFile(part), r.visitor());
    EXPECT_EQ(r.channels.size(), 1u) << part;
    EXPECT_EQ(r.schemas.size(), 1u) << part;
    for (std::size_t i = 0; i < r.messages.size(); ++i) EXPECT_EQ(r.messages[i].data, sent[total + i].data);
    total += r.messages.size();
    EXPECT_LE(fs::file_size(part), 64 * 1024 + 8 * 1024) << part;
  }
  EXPECT_EQ(total, sent.size());

  SplitWriter by_time(dir_ / "timed", options(Compression::kNone, 4096), {0, 1'000'000'000ull});  // 1 s = 200 messages
  by_time.addSchema("S", "omgidl", "struct S { double x; };");
  by_time.addChannel(1, "t", "cdr", {});
  for (const Sent& s : sent) by_time.write(1, s.seq, s.log_ns, s.pub_ns, s.data.data(), s.data.size());
  by_time.close();
  EXPECT_EQ(by_time.files().size(), 15u);
}

TEST(McapCompressionNames, BadNameSaysWhatIsAllowed) {
  EXPECT_EQ(parseCompression("zstd"), Compression::kZstd);
  EXPECT_EQ(parseCompression("none"), Compression::kNone);
  try {
    parseCompression("gzip");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: zstd, lz4, none"), std::string::npos);
  }
}

}  // namespace

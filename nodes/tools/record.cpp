// fcs_record --out DIR [--format mcap|csv]: every fcs topic to DIR/run.mcap, or to one CSV each.
// MCAP (mcap_record.cpp): one channel per topic, the samples' serialized payloads as received
// (schema: the type's self-contained IDL, encoding omgidl; messages cdr), zstd/lz4/no chunk
// compression (--compression, --chunk-size), split by --split-size MB or --split-duration S
// (DIR/run-000.mcap, run-001.mcap, ...); a kill -9 loses only the open chunk, and
// `fcs_record recover IN OUT` rewrites such a file complete and indexed (docs/mcap.md).
// CSV: every fcs topic to one CSV each, TOPIC.csv with the topic's '/' as '_'
// and no "fcs/" (fcs/plant/truth -> plant_truth.csv). The columns are the fields of the
// topic's IDL struct, named and ordered by the generated table (fcs/msg/fields.hpp:
// header.step, x[6]; docs/recording.md), then `writer`, the GUID of the DDS writer the
// sample came from (a second controller or a standby's rows name theirs). Values lossless:
// doubles as the shortest text that reads back to the same bits.
// fcs/clock (its step and time are in every sample's header) and fcs/noise/faults (an
// operator's commands, which the node-set files do not grant the recorder) are not recorded.
// Stops on SIGINT/SIGTERM, or once every topic that has a writer has --count N
// samples (each topic has its own listener, so counting one of them would cut
// others short). In lockstep it reads TRANSIENT_LOCAL, so it also gets what was
// published before it matched (up to the writers' depth).
// Restarted by fcs_launch --respawn (FCS_RESTART=N in its environment), it never overwrites
// what the recorder before it wrote: it records to DIR/restart-N/, whose gap.txt names the
// last step of every file of the part before, so a reader knows where the gap is.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fcs/runtime/field_csv.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"
#include "mcap_record.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// One CSV file written from a listener thread: a header line, then whole rows.
class Csv {
 public:
  Csv(const std::filesystem::path& path, const std::string& header, std::size_t step_column)
      : name_(path.filename().string()), step_column_(step_column), file_(std::fopen(path.c_str(), "w")) {
    if (!file_) throw std::runtime_error("cannot write " + path.string());
    std::fputs((header + '\n').c_str(), file_);
  }
  ~Csv() { std::fclose(file_); }
  Csv(const Csv&) = delete;
  Csv& operator=(const Csv&) = delete;
  /// One row, its line break included.
  void write(const std::string& row) {
    std::fwrite(row.data(), 1, row.size(), file_);
    rows_.fetch_add(1, std::memory_order_relaxed);
  }
  long long rows() const { return rows_.load(std::memory_order_relaxed); }
  const std::string& name() const { return name_; }
  std::size_t stepColumn() const { return step_column_; }

 private:
  std::string name_;
  std::size_t step_column_;  // header.step's
  std::FILE* file_;
  std::atomic<long long> rows_{0};
};

/// The file of a topic: fcs/plant/truth -> plant_truth.csv.
std::string csvName(std::string topic) {
  const std::string prefix = "fcs/";
  if (topic.rfind(prefix, 0) == 0) topic.erase(0, prefix.size());
  std::replace(topic.begin(), topic.end(), '/', '_');
  return topic + ".csv";
}

/// The recording of one topic: its reader and its file.
class TopicRecorder {
 public:
  explicit TopicRecorder(const TopicInfo& topic) : topic_(topic) {}
  virtual ~TopicRecorder() = default;
  virtual int matchedWriters() const = 0;
  virtual const Csv& csv() const = 0;
  const TopicInfo& topic() const { return topic_; }

 private:
  const TopicInfo& topic_;
};

template <class Msg, class PubSubType>
class TopicRecorderOf final : public TopicRecorder {
 public:
  TopicRecorderOf(Participant& p, const TopicInfo& topic, const std::filesystem::path& dir)
      : TopicRecorder(topic),
        csv_(dir / csvName(topic.name), csvHeader<Msg>() + ",writer", stepColumn()),
        // Every writer's samples, each row naming its writer (a second controller or a standby too).
        reader_(p, topic.name, SampleSink<Msg>{[this](const Msg& m, const WriterId& w) { record(m, w); }, {}}) {}
  int matchedWriters() const override { return reader_.matchedWriters(); }
  const Csv& csv() const override { return csv_; }

 private:
  static std::size_t stepColumn() {
    const msg::fields::Table table = msg::fieldTable<Msg>();
    const std::size_t column = table.find("header.step");
    if (column == table.size) throw std::logic_error(std::string(table.name) + " has no header: not a topic type");
    return column;
  }
  void record(const Msg& m, const WriterId& w) {  // on the listener thread
    row_.clear();
    appendCsvRow(row_, m);
    row_ += ',';
    row_ += writerText(w);
    row_ += '\n';
    csv_.write(row_);
  }
  Csv csv_;
  std::string row_;
  Reader<Msg, PubSubType> reader_;  // last: its listener may run as soon as it exists
};

std::unique_ptr<TopicRecorder> recorderOf(Participant& p, const TopicInfo& topic, const std::filesystem::path& dir) {
  std::unique_ptr<TopicRecorder> r;
  const bool known = msg::visitType(topic.type, [&](auto type) {
    using Info = decltype(type);
    r = std::make_unique<TopicRecorderOf<typename Info::Type, typename Info::PubSubType>>(p, topic, dir);
  });
  if (!known) throw std::logic_error(std::string("kTopicTable: no IDL struct ") + topic.type);
  return r;
}

/// The step (header.step, in column step_column) of the last complete row of a CSV file, or -1 (none, or no file).
long long lastStep(const std::filesystem::path& csv, std::size_t step_column) {
  std::ifstream in(csv, std::ios::binary | std::ios::ate);
  if (!in) return -1;
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 8192);  // (a row is < 1 kB)
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const std::size_t end = tail.rfind('\n');  // (a row cut by a kill has no newline: not complete)
  if (end == std::string::npos || end == 0) return -1;
  const std::size_t begin = tail.rfind('\n', end - 1);
  const std::string row = tail.substr(begin == std::string::npos ? 0 : begin + 1, end - begin - 1);
  const std::vector<std::string> cells = splitCsvLine(row);
  long long step = -1;
  if (cells.size() <= step_column || !parseValue(cells[step_column], step).empty()) return -1;  // the header: no rows
  return step;
}

/// The part a recorder writes, DIR or, restarted (FCS_RESTART=N), DIR/restart-N; 0 when it was not restarted.
int restartOf() {
  const char* restart = std::getenv("FCS_RESTART");
  return restart ? std::max(0, std::atoi(restart)) : 0;
}
std::filesystem::path partDir(const std::filesystem::path& out_dir, int restart) {
  return restart == 0 ? out_dir : out_dir / ("restart-" + std::to_string(restart));
}

/// PART/gap.txt of a restarted recorder: the last complete row of each of its files in the part before.
void writeGap(const std::filesystem::path& out_dir, int restart, const std::vector<const Csv*>& files) {
  const std::filesystem::path before = partDir(out_dir, restart - 1);
  std::ofstream gap(partDir(out_dir, restart) / "gap.txt");
  gap << "fcs_record restart " << restart << ": the recorder before this one stopped; this part continues "
      << before.string() << " after a gap.\nthe last complete row of each file there (step; -1: none), "
      << "and this part's files begin at their first row:\n";
  for (const Csv* f : files) gap << "  " << f->name() << " " << lastStep(before / f->name(), f->stepColumn()) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "recover") return tools::recoverCommand(argc - 1, argv + 1);
  std::filesystem::path out_dir;
  long long count = 0;
  std::string format = "mcap";
  std::string compression = "zstd";
  tools::McapRecordOptions mcap_options;
  double split_size_mb = 0.0, split_duration_s = 0.0;
  const auto options = [&](CLI::App& app) {
    app.add_option("--out", out_dir, "output directory")->required();
    app.add_option("--count", count, "stop once every topic has this many samples (0: until signalled)");
    app.add_option("--format", format, "DIR/run.mcap (MCAP, Foxglove opens it) or one CSV per topic")
        ->check(CLI::IsMember({"mcap", "csv"}));
    app.add_option("--compression", compression, "MCAP chunk compression: zstd, lz4, none")
        ->check(CLI::IsMember({"zstd", "lz4", "none"}));
    app.add_option("--chunk-size", mcap_options.writer.chunk_size,
                   "MCAP: uncompressed bytes per chunk (a kill -9 loses at most the open one)")
        ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
    app.add_option("--split-size", split_size_mb, "MCAP: a new file after this many MB (0: one file)")->check(CLI::NonNegativeNumber);
    app.add_option("--split-duration", split_duration_s, "MCAP: a new file after this many seconds (0: one file)")
        ->check(CLI::NonNegativeNumber);
    // Checked while parsing, before any DDS entity: a bad --out exits 2 and leaves nothing behind.
    app.callback([&] {
      mcap_options.writer.compression = mcap::parseCompression(compression);
      mcap_options.split.max_bytes = static_cast<std::uint64_t>(split_size_mb * 1e6);
      mcap_options.split.max_duration_ns = static_cast<std::uint64_t>(split_duration_s * 1e9);
      const std::filesystem::path part = partDir(out_dir, restartOf());
      for (std::filesystem::path d = part; !d.empty(); d = d.parent_path()) {
        std::error_code ec;
        if (std::filesystem::exists(d, ec) && !std::filesystem::is_directory(d, ec))
          throw CLI::ValidationError("--out", d.string() + " exists and is not a directory");
        if (d == d.parent_path()) break;
      }
      const std::filesystem::path first = tools::mcapFirstFile(part, mcap_options.split);
      if (format == "mcap" && std::filesystem::exists(first))
        throw CLI::ValidationError("--out", first.string() + " exists: a recorder never overwrites a recording (give another --out)");
    });
  };
  return runNode("fcs_record", "every fcs topic to an MCAP file or one CSV each", argc, argv, options, [&](NodeContext& ctx) {
    const int restart = restartOf();
    const std::filesystem::path record_dir = out_dir;
    out_dir = partDir(record_dir, restart);
    if (restart > 0)
      ctx.log->info("restarted (FCS_RESTART={}): recording to {} (gap.txt: where the gap is)", restart, out_dir.string());
    std::filesystem::create_directories(out_dir);
    if (format == "mcap")
      return tools::recordMcap(ctx, out_dir, restart, restart > 0 ? partDir(record_dir, restart - 1) : record_dir,
                               mcap_options, count);

    // Reports READY on fcs/health once every topic of the estimator and controller
    // side has a writer, so a time source started with --expect fcs_record waits for
    // the recording to begin. fcs/plant/truth is left out: a replay or an external
    // sensor set has no plant (the plant waits for its truth reader itself). fcs/health
    // is recorded but neither awaited nor counted (every node and tool writes it).
    struct Recorded {
      std::unique_ptr<TopicRecorder> recorder;
      bool counted, awaited;
    };
    std::vector<Recorded> topics;
    std::vector<const Csv*> files;
    for (const TopicInfo& t : kTopicTable) {
      const std::string name = t.name;
      if (name == kTopicClock || name == kTopicNoiseFaults) continue;
      const bool counted = name != kTopicHealth;
      topics.push_back({recorderOf(ctx.participant, t, out_dir), counted, counted && name != kTopicTruth});
      files.push_back(&topics.back().recorder->csv());
    }
    if (restart > 0) writeGap(record_dir, restart, files);

    bool was_ready = false;
    LoopOptions loop;
    loop.lockstep_wait_s = 0.05;
    loop.stall_watchdog = false;  // runs until stopped, or until --count
    loop.signal_ends_run = true;
    return ctx.run(
        Drive::kInput,
        [&](Event) {
          bool ready = true;
          long long most = 0, fewest_written = -1;
          for (const Recorded& t : topics) {
            if (!t.counted) continue;
            const bool has_writer = t.recorder->matchedWriters() > 0;
            if (t.awaited && !has_writer) ready = false;
            const long long rows = t.recorder->csv().rows();
            most = std::max(most, rows);
            if (has_writer || rows > 0) fewest_written = fewest_written < 0 ? rows : std::min(fewest_written, rows);
          }
          was_ready = was_ready || ready;
          ctx.counters().state = !was_ready ? msg::NODE_STARTING : most > 0 ? msg::NODE_RUNNING : msg::NODE_READY;
          ctx.counters().steps = static_cast<std::uint64_t>(most);
          return !(count > 0 && fewest_written >= count);
        },
        loop);
  });
}

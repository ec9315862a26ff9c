#include "mcap_record.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "fcs/mcap/reader.hpp"
#include "fcs/mcap/recover.hpp"
#include "fcs/msg/idl_schemas.hpp"
#include "fcs/runtime/event_log.hpp"
#include "fcs/runtime/topics.hpp"
#include "raw_sample.hpp"

namespace fcs::tools {

using namespace fcs::runtime;
namespace fs = std::filesystem;

namespace {

const char* reliabilityName(dds::ReliabilityQosPolicyKind k) {
  return k == dds::RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT";
}
const char* durabilityName(dds::DurabilityQosPolicyKind k) {
  switch (k) {
    case dds::VOLATILE_DURABILITY_QOS: return "VOLATILE";
    case dds::TRANSIENT_LOCAL_DURABILITY_QOS: return "TRANSIENT_LOCAL";
    case dds::TRANSIENT_DURABILITY_QOS: return "TRANSIENT";
    case dds::PERSISTENT_DURABILITY_QOS: return "PERSISTENT";
  }
  return "?";
}

/// The MCAP file the recorder writes, shared by the readers' listener threads.
class McapRecording {
 public:
  struct Topic {
    const char* name;
    std::string type;
    std::uint16_t channel = 0;  // 0 until its first sample
    std::atomic<long long> samples{0};
  };

  McapRecording(const fs::path& dir, const McapRecordOptions& o, std::map<std::string, std::string> qos)
      : writer_(dir / "run", o.writer, o.split), qos_(std::move(qos)) {}

  Topic& topic(const char* name, const std::string& type) {
    topics_.push_back(std::make_unique<Topic>());
    topics_.back()->name = name;
    topics_.back()->type = type;
    return *topics_.back();
  }
  const std::vector<std::unique_ptr<Topic>>& topics() const { return topics_; }

  /// Listener thread: one sample. A write error ends the recording (failed()).
  void record(Topic& t, const RawSample& s, const WriterId& w) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_.empty()) return;
    try {
      if (t.channel == 0) t.channel = addChannel(t, w);
      // Log time: when it arrived here (taken under the lock, so the file's log times never go back).
      writer_.write(t.channel, static_cast<std::uint32_t>(s.header.seq()), static_cast<std::uint64_t>(realtimeNs()),
                    s.header.stamp_ns(), s.bytes.data(), s.bytes.size());
      t.samples.fetch_add(1, std::memory_order_relaxed);
    } catch (const std::exception& e) {
      error_ = e.what();
    }
  }
  std::string failed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_.close();
  }
  const std::vector<fs::path>& files() const { return writer_.files(); }

 private:
  std::uint16_t addChannel(const Topic& t, const WriterId& w) {
    auto schema = schemas_.find(t.type);
    if (schema == schemas_.end()) {
      const msg::IdlSchema* idl = msg::idlSchemaOf(t.type);
      if (!idl) throw std::logic_error("no IDL schema for " + t.type);
      schema = schemas_.emplace(t.type, writer_.addSchema(idl->type, "omgidl", idl->text)).first;
    }
    std::map<std::string, std::string> metadata = qos_;
    metadata["writer_guid"] = writerText(w);  // the writer of the topic's first sample
    return writer_.addChannel(schema->second, t.name, "cdr", metadata);
  }

  std::mutex mutex_;
  mcap::SplitWriter writer_;
  std::map<std::string, std::string> qos_;
  std::map<std::string, std::uint16_t> schemas_;
  std::vector<std::unique_ptr<Topic>> topics_;
  std::string error_;
};

/// A raw reader of one topic into the recording.
struct TopicReader {
  virtual ~TopicReader() = default;
  virtual int matchedWriters() const = 0;
};
template <class PubSubType>
struct RawReaderOf : TopicReader {
  RawReaderOf(Participant& p, McapRecording& rec, McapRecording::Topic& t)
      : reader(p, t.name, SampleSink<RawSample>{[&rec, &t](const RawSample& s, const WriterId& w) { rec.record(t, s, w); }, {}}) {}
  int matchedWriters() const override { return reader.matchedWriters(); }
  Reader<RawSample, RawPubSubType<PubSubType>> reader;
};
template <class PubSubType>
std::unique_ptr<TopicReader> rawReader(Participant& p, McapRecording& rec, const char* topic) {
  return std::make_unique<RawReaderOf<PubSubType>>(p, rec, rec.topic(topic, PubSubType().getName()));
}

/// fcs/health, the one topic this node also writes, raw like the others: its type serves
/// the node's own health writer too (TypedWriteRawReadType; this reader is created before
/// ctx.run starts the HealthReporter, so its topic holds that type).
struct HealthRecorder : TopicReader {
  HealthRecorder(Participant& p, McapRecording& rec, McapRecording::Topic& t)
      : reader(p, t.name, SampleSink<RawSample>{[&rec, &t](const RawSample& s, const WriterId& w) { rec.record(t, s, w); }, {}}) {}
  int matchedWriters() const override { return reader.matchedWriters(); }
  Reader<RawSample, TypedWriteRawReadType<msg::NodeHealthPubSubType>> reader;
};

/// The reader QoS every channel was recorded with (channel metadata).
std::map<std::string, std::string> readerQos(Participant& p) {
  dds::DataReaderQos qos;
  if (p.subscriber()->get_datareader_qos_from_profile(p.readerProfile(), qos) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    return {{"qos_profile", p.readerProfile()}};
  const auto& h = qos.history();
  return {{"qos_profile", p.readerProfile()},
          {"reliability", reliabilityName(qos.reliability().kind)},
          {"durability", durabilityName(qos.durability().kind)},
          {"history", h.kind == dds::KEEP_ALL_HISTORY_QOS ? "KEEP_ALL" : "KEEP_LAST " + std::to_string(h.depth)}};
}

/// PART/gap.txt of a restarted recorder: the last step of each topic in the part before
/// (read as a stream: the recorder before was killed, its file cut).
void writeGap(const fs::path& part_dir, const fs::path& previous, int restart) {
  std::map<std::string, long long> last;
  std::string note;
  std::vector<fs::path> parts;
  if (fs::is_directory(previous))
    for (const auto& e : fs::directory_iterator(previous))
      if (e.path().extension() == ".mcap") parts.push_back(e.path());
  std::sort(parts.begin(), parts.end());
  for (const fs::path& f : parts) {
    std::map<std::uint16_t, std::string> topic_of;
    mcap::Visitor v;
    v.on_channel = [&](const mcap::Channel& c) { topic_of[c.id] = c.topic; };
    v.on_message = [&](const mcap::Message& m) {
      msg::Header h;
      if (decodeHeader(m.data, m.size, h)) last[topic_of[m.channel_id]] = h.step();
    };
    try {
      const mcap::StreamEnd end = mcap::readStream(mcap::loadFile(f), v, true);
      if (!end.complete) note += "  " + f.string() + ": read up to byte " + std::to_string(end.stop_offset) + " (" + end.problem + ")\n";
    } catch (const std::exception& e) {
      note += "  " + f.string() + ": " + e.what() + "\n";
    }
  }
  std::ofstream gap(part_dir / "gap.txt");
  gap << "fcs_record restart " << restart << ": the recorder before this one stopped; this part continues "
      << previous.string() << " after a gap.\nthe last step of each topic there (of its complete chunks; -1: none), "
      << "and this part's files begin at their first sample:\n";
  for (const TopicInfo& t : kTopicTable) {
    if (std::string(t.name) == kTopicClock || std::string(t.name) == kTopicNoiseFaults) continue;
    const auto it = last.find(t.name);
    gap << "  " << t.name << " " << (it == last.end() ? -1 : it->second) << "\n";
  }
  if (!note.empty()) gap << "reading the part before:\n" << note;
}

}  // namespace

fs::path mcapFirstFile(const fs::path& dir, const mcap::SplitOptions& split) {
  return dir / (split.enabled() ? "run-000.mcap" : "run.mcap");
}

int recordMcap(NodeContext& ctx, const fs::path& part_dir, int restart, const fs::path& previous_part,
               const McapRecordOptions& o, long long count) {
  Participant& p = ctx.participant;
  McapRecording rec(part_dir, o, readerQos(p));
  if (restart > 0) writeGap(part_dir, previous_part, restart);
  ctx.log->info("recording to {} (chunks of {} bytes, compression {})", rec.files().front().string(), o.writer.chunk_size,
                o.writer.compression == mcap::Compression::kNone ? "none" : mcap::compressionName(o.writer.compression));
  // The topics fcs_record's node-set entries subscribe (the clock and the fault commands aside).
  std::vector<std::unique_ptr<TopicReader>> readers;
  readers.push_back(rawReader<msg::PlantTruthPubSubType>(p, rec, kTopicTruth));
  readers.push_back(rawReader<msg::ActuatorCommandPubSubType>(p, rec, kTopicCommand));
  readers.push_back(rawReader<msg::StateEstimatePubSubType>(p, rec, kTopicEstimate));
  readers.push_back(rawReader<msg::SensorSamplePubSubType>(p, rec, kTopicSensorsClean));
  readers.push_back(rawReader<msg::SensorSamplePubSubType>(p, rec, kTopicSensorsMeasured));
  readers.push_back(rawReader<msg::AttitudeReferencePubSubType>(p, rec, kTopicReference));
  readers.push_back(rawReader<msg::ControllerStatusPubSubType>(p, rec, kTopicControllerStatus));
  readers.push_back(std::make_unique<HealthRecorder>(p, rec, rec.topic(kTopicHealth, msg::NodeHealthPubSubType().getName())));
  const std::size_t health = readers.size() - 1;

  // READY as the CSV recorder: once every topic of the estimator and controller side has a
  // writer (fcs/plant/truth, index 0, left out: a replay set has no plant); fcs/health is not
  // counted for --count (its rate is not the step rate).
  bool was_ready = false;
  // When each topic got its first writer and its first sample, logged once each from this loop
  // (not the listeners): a recorder that records nothing of a topic says so, and from when.
  const auto started = std::chrono::steady_clock::now();
  std::vector<int> seen(readers.size(), 0);  // 0 nothing, 1 a writer, 2 a sample
  LoopOptions loop;
  loop.lockstep_wait_s = 0.05;
  loop.stall_watchdog = false;
  loop.signal_ends_run = true;
  const int rc = ctx.run(
      Drive::kInput,
      [&](Event) {
        if (const std::string error = rec.failed(); !error.empty()) throw std::runtime_error(error);
        bool ready = true;
        long long most = 0, fewest = -1;
        for (std::size_t i = 0; i < readers.size(); ++i) {
          const bool has_writer = readers[i]->matchedWriters() > 0;
          const long long n = rec.topics()[i]->samples.load(std::memory_order_relaxed);
          const int now_seen = n > 0 ? 2 : has_writer ? 1 : 0;
          if (now_seen > seen[i]) {
            const double after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            ctx.log->info("{}: {} {:.3f} s after the start", rec.topics()[i]->name,
                          now_seen == 2 ? "first sample" : "first writer matched", after_s);
            seen[i] = now_seen;
          }
          if (i > 0 && i != health && !has_writer) ready = false;
          if (i == health) continue;
          most = std::max(most, n);
          if (has_writer || n > 0) fewest = fewest < 0 ? n : std::min(fewest, n);
        }
        was_ready = was_ready || ready;
        ctx.counters().state = !was_ready ? msg::NODE_STARTING : most > 0 ? msg::NODE_RUNNING : msg::NODE_READY;
        ctx.counters().steps = static_cast<std::uint64_t>(most);
        return !(count > 0 && fewest >= count);
      },
      loop);
  readers.clear();  // no sample arrives while the summary is written
  rec.close();
  if (const std::string error = rec.failed(); !error.empty()) throw std::runtime_error(error);
  for (const auto& t : rec.topics()) ctx.log->info("{}: {} samples", t->name, t->samples.load());
  for (const fs::path& f : rec.files()) ctx.log->info("wrote {}", f.string());
  return rc;
}

int recoverCommand(int argc, char** argv) {
  CLI::App app{"fcs_record recover: rewrite a cut MCAP recording (a killed recorder's) as a complete, indexed file "
               "with every message of its complete chunks"};
  std::string in, out, compression = "zstd";
  std::size_t chunk_size = mcap::WriterOptions{}.chunk_size;
  app.add_option("IN", in, "the cut recording")->required()->check(CLI::ExistingFile);
  app.add_option("OUT", out, "the recovered file (must not exist)")->required();
  app.add_option("--compression", compression, "chunk compression of OUT: zstd, lz4, none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  app.add_option("--chunk-size", chunk_size, "uncompressed bytes per chunk")->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (fs::exists(out)) {
    std::fprintf(stderr, "fcs_record recover: %s exists: recover writes a new file (remove it, or give another OUT)\n", out.c_str());
    return 2;
  }
  mcap::WriterOptions w;
  w.compression = mcap::parseCompression(compression);
  w.chunk_size = chunk_size;
  try {
    const mcap::RecoverResult r = mcap::recover(in, out, w);
    if (r.was_complete)
      std::printf("%s was complete: %llu messages rewritten to %s\n", in.c_str(), static_cast<unsigned long long>(r.messages), out.c_str());
    else
      std::printf("%s: read %llu messages in %llu complete chunks, up to byte %llu (%s); wrote %s (indexed)\n", in.c_str(),
                  static_cast<unsigned long long>(r.messages), static_cast<unsigned long long>(r.chunks),
                  static_cast<unsigned long long>(r.stop_offset), r.problem.c_str(), out.c_str());
    return 0;
  } catch (const mcap::FormatError& e) {
    std::fprintf(stderr, "fcs_record recover: %s\n", e.what());
    fs::remove(out);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs_record recover: %s\n", e.what());
    fs::remove(out);
    return 1;
  }
}

}  // namespace fcs::tools

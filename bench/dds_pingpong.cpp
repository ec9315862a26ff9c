// The floor for one node-set hop: a bare Fast DDS ping-pong between two
// processes, with the node set's sample type (fcs::msg::SensorSample) and QoS
// (config/dds/profiles.xml: fcs_local, fcs_state_writer, fcs_state_reader).
//
// The process forks before any Fast DDS call (a fork copies only the calling
// thread, so a child of a process with DDS threads could inherit a held lock).
// The child, "pong", echoes every sample of bench/ping on bench/pong as soon as
// it takes it. The parent, "ping", waits for both matches, then sends one sample
// at a time, each once the reply to the previous one has arrived, and stamps
// CLOCK_MONOTONIC at the write and at the take of the reply. One-way latency is
// RTT/2. With --period-us P the sends start on a P-microsecond grid (absolute
// deadlines), as the node set's 200 Hz samples do (P = 5000): both processes then
// sleep between samples, and the wake-up from idle is part of the floor.
//
//   fcs_dds_pingpong [--samples N] [--warmup N] [--domain D] [--reliability reliable|best_effort]
//                    [--transport shm|udp] [--receive listener|waitset] [--depth D]
//                    [--period-us P] [--profiles-file FILE] [--samples-out FILE] [--json]
//   -> "bare hop (SensorSample, reliable, shm, listener, depth 1000): p50 .. us, p90 .. us, p99 .. us,
//       p99.9 .. us, max .. us (n ..)", or one JSON object with --json.
//
// Exit codes: 0 done, 1 runtime failure (DDS, timeout, pong failed), 2 bad
// command line or profiles file, 128+signal when interrupted.
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/subscriber/ReadCondition.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fcs/config/load.hpp"
#include "fcs/runtime/convert.hpp"
#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/node.hpp"
#include "sensorsPubSubTypes.h"

namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using fcs::msg::SensorSample;
using fcs::runtime::monotonicNs;

constexpr const char* kProgram = "fcs_dds_pingpong";
constexpr const char* kPingTopic = "bench/ping";
constexpr const char* kPongTopic = "bench/pong";
constexpr std::int64_t kSecond = 1000000000;
constexpr std::int64_t kDiscoveryTimeout = 20 * kSecond;
constexpr std::int64_t kReplyTimeout = 10 * kSecond;
// The first exchange is retried at this interval: see runPing.
constexpr std::int64_t kHandshakeRetry = kSecond / 10;
// How often a wait looks at the stop flag: the signal handler only stores it
// (async-signal-safe), so nothing wakes a wait for it.
constexpr std::int64_t kStopPoll = kSecond / 10;
// header.step of the sample that ends the pong; every other sample carries step >= 0.
constexpr std::int64_t kStopStep = -1;
// Sanity bound on --depth (Fast DDS takes more): at most one sample is ever
// outstanding here, so a deeper history only costs memory.
constexpr int kMaxDepth = 100000;

struct Options {
  int samples = 5000;
  int warmup = 200;
  int domain = 0;
  std::string reliability = "reliable";
  std::string transport = "shm";
  std::string receive = "listener";
  int depth = 0;  // 0: the profiles' history depth
  int period_us = 0;  // 0: back to back
  std::string profiles_file = FCS_SOURCE_DIR "/config/dds/profiles.xml";
  std::string samples_out;
  bool json = false;
};

/// Deletes a participant with everything in it (also what a throwing constructor
/// had created before the throw), so no shared-memory segment outlives the run.
struct ParticipantDeleter {
  void operator()(dds::DomainParticipant* p) const {
    p->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(p);
  }
};

/// UDPv4 only, on 127.0.0.1 as fcs_udp_loopback in profiles.xml: no SHM transport.
/// The locators (discovery and data on 127.0.0.1) stay the profile's.
void useUdpLoopbackOnly(dds::DomainParticipantQos& qos) {
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = 32;
  qos.transport().use_builtin_transports = false;
  qos.transport().user_transports.clear();
  qos.transport().user_transports.push_back(udp);
}

/// One process's DDS side: a participant, a writer on one topic and a reader on
/// the other, with the profiles' QoS and the command line's overrides. Each
/// sample taken goes to the handler with its CLOCK_MONOTONIC take time: on the
/// listener thread (--receive listener) or inside waitUntil on the calling
/// thread (--receive waitset).
class Side : private dds::DataReaderListener {
 public:
  using Handler = std::function<void(Side&, SensorSample&, std::int64_t take_ns)>;

  Side(const Options& o, const std::string& name, const std::string& out_topic, const std::string& in_topic,
       Handler handler)
      : handler_(std::move(handler)) {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    fcs::runtime::loadProfiles(o.profiles_file);
    dds::DomainParticipantQos pqos;
    if (factory->get_participant_qos_from_profile("fcs_local", pqos) != ReturnCode_t::RETCODE_OK)
      throw fcs::config::ConfigError(o.profiles_file, "fcs_local", "no such participant profile");
    pqos.name(name);
    if (o.transport == "udp") useUdpLoopbackOnly(pqos);
    participant_.reset(factory->create_participant(static_cast<dds::DomainId_t>(o.domain), pqos));
    if (!participant_) throw std::runtime_error("cannot create a participant on domain " + std::to_string(o.domain));

    dds::TypeSupport type(new fcs::msg::SensorSamplePubSubType());
    if (type.register_type(participant_.get()) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register type " + type.get_type_name());
    dds::Topic* out = participant_->create_topic(out_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::Topic* in = participant_->create_topic(in_topic, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    dds::Publisher* publisher = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!out || !in || !publisher || !subscriber_) throw std::runtime_error("cannot create topics, publisher, subscriber");

    const auto kind = o.reliability == "reliable" ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
    dds::DataWriterQos wqos;
    if (publisher->get_datawriter_qos_from_profile("fcs_state_writer", wqos) != ReturnCode_t::RETCODE_OK)
      throw fcs::config::ConfigError(o.profiles_file, "fcs_state_writer", "no such data_writer profile");
    wqos.reliability().kind = kind;
    if (o.depth > 0) wqos.history().depth = o.depth;
    depth_ = wqos.history().depth;
    writer_ = publisher->create_datawriter(out, wqos);
    if (!writer_) throw std::runtime_error("cannot create the writer on " + out_topic);

    dds::DataReaderQos rqos;
    if (subscriber_->get_datareader_qos_from_profile("fcs_state_reader", rqos) != ReturnCode_t::RETCODE_OK)
      throw fcs::config::ConfigError(o.profiles_file, "fcs_state_reader", "no such data_reader profile");
    rqos.reliability().kind = kind;
    if (o.depth > 0) rqos.history().depth = o.depth;
    // Last: from here on samples may arrive, and the handler may use the writer.
    if (o.receive == "listener") {
      reader_ = subscriber_->create_datareader(in, rqos, this, dds::StatusMask::data_available());
    } else {
      reader_ = subscriber_->create_datareader(in, rqos, nullptr, dds::StatusMask::none());
      if (reader_) {
        condition_ = reader_->create_readcondition(dds::NOT_READ_SAMPLE_STATE, dds::ANY_VIEW_STATE,
                                                   dds::ANY_INSTANCE_STATE);
        if (!condition_) throw std::runtime_error("cannot create the read condition on " + in_topic);
        waitset_.attach_condition(*condition_);
      }
    }
    if (!reader_) throw std::runtime_error("cannot create the reader on " + in_topic);
  }

  ~Side() override {
    // The reader goes first: no callback may run into a half-deleted side.
    if (condition_) {
      waitset_.detach_condition(*condition_);
      reader_->delete_readcondition(condition_);
    }
    subscriber_->delete_datareader(reader_);
  }
  Side(const Side&) = delete;
  Side& operator=(const Side&) = delete;

  bool write(SensorSample& s) { return writer_->write(&s); }
  /// The writer has a reader and the reader has a writer.
  bool matched() const {
    dds::PublicationMatchedStatus pub;
    dds::SubscriptionMatchedStatus sub;
    writer_->get_publication_matched_status(pub);
    reader_->get_subscription_matched_status(sub);
    return pub.current_count > 0 && sub.current_count > 0;
  }
  /// Waits until every sample written so far is acknowledged (RELIABLE); false on timeout.
  bool flush(double max_wait_s) {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(max_wait_s)) == ReturnCode_t::RETCODE_OK;
  }
  int depth() const { return depth_; }

  /// Waits until done() holds (evaluated where the handler's state is safe to
  /// read); false when the CLOCK_MONOTONIC deadline passed or a stop signal came.
  bool waitUntil(const std::function<bool()>& done, std::int64_t deadline_ns) {
    const std::atomic<bool>& stop = fcs::runtime::stopFlag();
    if (!condition_) {  // listener mode
      std::unique_lock<std::mutex> lock(mutex_);
      while (!done()) {
        const std::int64_t left = deadline_ns - monotonicNs();
        if (left <= 0 || stop.load()) return false;
        cv_.wait_for(lock, std::chrono::nanoseconds(std::min(left, kStopPoll)));
      }
      return true;
    }
    dds::ConditionSeq active;
    while (!done()) {
      const std::int64_t left = deadline_ns - monotonicNs();
      if (left <= 0 || stop.load()) return false;
      waitset_.wait(active, eprosima::fastrtps::Duration_t(static_cast<double>(std::min(left, kStopPoll)) * 1e-9));
      takeAll(reader_);
    }
    return true;
  }

 private:
  // Runs as soon as create_datareader has enabled the reader, before it returns:
  // reader_ may still be null here (a pong that used it crashed on an early ping).
  void on_data_available(dds::DataReader* reader) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      takeAll(reader);
    }
    cv_.notify_all();
  }
  void takeAll(dds::DataReader* reader) {
    dds::SampleInfo info;
    while (reader->take_next_sample(&buffer_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) handler_(*this, buffer_, monotonicNs());
  }

  Handler handler_;
  std::mutex mutex_;  // listener mode: the handler's state, between the listener thread and waitUntil
  std::condition_variable cv_;
  std::unique_ptr<dds::DomainParticipant, ParticipantDeleter> participant_;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
  dds::ReadCondition* condition_ = nullptr;  // waitset mode only
  dds::WaitSet waitset_;                      // destroyed before participant_ (declared after it)
  SensorSample buffer_;
  int depth_ = 0;
};

int interrupted() { return 128 + fcs::runtime::stopSignal().load(); }

/// The child: echoes every ping until the stop sample or a signal.
int runPong(const Options& o, pid_t parent) {
  // A parent that dies without reaping us (SIGKILL) must not leave us running.
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) return 1;
  bool stopped = false;
  std::uint64_t refused = 0;
  Side side(o, "fcs_dds_pingpong_pong", kPongTopic, kPingTopic, [&](Side& self, SensorSample& s, std::int64_t) {
    if (s.header().step() == kStopStep) stopped = true;
    else if (!self.write(s)) ++refused;
  });
  if (!side.waitUntil([&] { return stopped; }, std::numeric_limits<std::int64_t>::max())) return interrupted();
  if (refused > 0) {
    std::fprintf(stderr, "%s (pong): DDS refused %llu echoes\n", kProgram, static_cast<unsigned long long>(refused));
    return 1;
  }
  return 0;
}

/// The pong process: reaped in every case; ended by PID when it does not exit by itself.
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  ~Child() {
    if (pid_ > 0) reap(0);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  /// False once the pong has exited (then it is reaped): a pong that failed to
  /// start or crashed ends the run now rather than at a timeout.
  bool running() {
    int status = 0;
    if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) pid_ = 0;
    return pid_ > 0;
  }

  /// Waits up to grace_ns for the exit, then sends SIGTERM (the pong tears its
  /// DDS entities down) and, if it is still there kTermWait later, SIGKILL.
  /// True if it exited with 0 by itself, or with 128+SIGTERM after ours.
  bool reap(std::int64_t grace_ns) {
    if (pid_ <= 0) return false;  // running() found it gone early
    int status = 0;
    bool terminated = false;
    if (!waitFor(grace_ns, status)) {
      terminated = true;
      kill(pid_, SIGTERM);
      kill(pid_, SIGCONT);  // a stopped pong handles SIGTERM only once it runs again
      if (!waitFor(kTermWait, status)) {
        std::fprintf(stderr, "%s: the pong did not stop within %lld s of SIGTERM: killed (its /dev/shm segments stay)\n",
                     kProgram, static_cast<long long>(kTermWait / kSecond));
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
      }
    }
    pid_ = 0;
    return WIFEXITED(status) && WEXITSTATUS(status) == (terminated ? 128 + SIGTERM : 0);
  }

 private:
  // A DDS teardown takes milliseconds, but seconds on a loaded machine.
  static constexpr std::int64_t kTermWait = 10 * kSecond;

  bool waitFor(std::int64_t ns, int& status) const {
    for (const std::int64_t end = monotonicNs() + ns;;) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) return true;
      if (monotonicNs() >= end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  pid_t pid_;
};

struct Result {
  std::vector<double> one_way_us;  // in sample order
  int depth = 0;
};

/// The parent: handshake, warm-up, then the measured round trips.
int runPing(const Options& o, Child& child, Result& result) {
  std::uint64_t reply_seq = 0;  // newest reply taken, and when
  std::int64_t reply_ns = 0;
  Side side(o, "fcs_dds_pingpong_ping", kPingTopic, kPongTopic, [&](Side&, SensorSample& s, std::int64_t take_ns) {
    if (s.header().seq() > reply_seq) {
      reply_seq = s.header().seq();
      reply_ns = take_ns;
    }
  });
  result.depth = side.depth();

  const auto pong_gone = [&] {
    if (child.running()) return false;
    std::fprintf(stderr, "%s: the pong process exited before the run ended\n", kProgram);
    return true;
  };
  const std::int64_t discovery_end = monotonicNs() + kDiscoveryTimeout;
  while (!side.matched()) {
    if (fcs::runtime::stopFlag().load()) return interrupted();
    if (pong_gone()) return 1;
    if (monotonicNs() >= discovery_end) {
      std::fprintf(stderr, "%s: ping and pong did not match within %lld s\n", kProgram,
                   static_cast<long long>(kDiscoveryTimeout / kSecond));
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

  SensorSample msg;
  msg.header().version(fcs::msg::SENSOR_SAMPLE_VERSION);
  std::uint64_t seq = 0;
  // One round trip; the RTT in ns, or -1 if no reply came by the timeout. A reply
  // counts only if it echoes this sample's seq: late replies to earlier
  // handshake samples are dropped.
  const auto exchange = [&](std::int64_t step, std::int64_t timeout_ns) -> std::int64_t {
    msg.header().seq(++seq);
    msg.header().step(step);
    const std::int64_t sent_ns = monotonicNs();
    if (!side.write(msg)) throw std::runtime_error("DDS refused ping sample " + std::to_string(seq));
    if (!side.waitUntil([&] { return reply_seq == seq; }, sent_ns + timeout_ns)) return -1;
    return reply_ns - sent_ns;
  };

  // Our reader matching the pong's writer does not mean the pong's writer has
  // matched our reader yet (each side learns of the other's endpoints on its
  // own), and a VOLATILE reader never gets what was written before it matched.
  // So the first exchange is retried until one echo comes back.
  while (exchange(0, kHandshakeRetry) < 0) {
    if (fcs::runtime::stopFlag().load()) return interrupted();
    if (pong_gone()) return 1;
    if (monotonicNs() >= discovery_end) {
      std::fprintf(stderr, "%s: matched, but no echo of the pong within %lld s of the start\n", kProgram,
                   static_cast<long long>(kDiscoveryTimeout / kSecond));
      return 1;
    }
  }

  result.one_way_us.reserve(static_cast<std::size_t>(o.samples));
  std::int64_t next_send_ns = monotonicNs();
  for (int i = 0; i < o.warmup + o.samples; ++i) {
    if (o.period_us > 0) {
      next_send_ns += static_cast<std::int64_t>(o.period_us) * 1000;
      const timespec at{static_cast<time_t>(next_send_ns / 1000000000LL), static_cast<long>(next_send_ns % 1000000000LL)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) != 0)
        if (fcs::runtime::stopFlag().load()) return interrupted();
    }
    const std::int64_t rtt = exchange(i, kReplyTimeout);
    if (rtt < 0) {
      if (fcs::runtime::stopFlag().load()) return interrupted();
      std::fprintf(stderr, "%s: no reply to %s sample %d within %lld s\n", kProgram, i < o.warmup ? "warm-up" : "measured",
                   i < o.warmup ? i : i - o.warmup, static_cast<long long>(kReplyTimeout / kSecond));
      return 1;
    }
    if (i >= o.warmup) result.one_way_us.push_back(static_cast<double>(rtt) * 0.5e-3);
  }

  msg.header().step(kStopStep);
  if (!side.write(msg)) throw std::runtime_error("DDS refused the stop sample");
  // Deleting a RELIABLE writer drops what is not yet acknowledged; a lost stop
  // sample (BEST_EFFORT) only means the pong gets SIGTERM after the grace time.
  side.flush(1.0);
  if (!child.reap(2 * kSecond)) {
    std::fprintf(stderr, "%s: the pong process failed\n", kProgram);
    return 1;
  }
  return 0;
}

void report(const Options& o, const Result& r) {
  std::vector<double> v = r.one_way_us;
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
  if (o.json) {
    std::printf(
        "{\"transport\":\"%s\",\"reliability\":\"%s\",\"receive\":\"%s\",\"depth\":%d,\"period_us\":%d,\"warmup\":%d,"
        "\"n\":%zu,\"p50_us\":%.1f,\"p90_us\":%.1f,\"p99_us\":%.1f,\"p999_us\":%.1f,\"max_us\":%.1f}\n",
        o.transport.c_str(), o.reliability.c_str(), o.receive.c_str(), r.depth, o.period_us, o.warmup, v.size(), at(0.5), at(0.9),
        at(0.99), at(0.999), v.back());
  } else {
    std::printf(
        "bare hop (SensorSample, %s, %s, %s, depth %d, period %d us): p50 %.1f us, p90 %.1f us, p99 %.1f us, "
        "p99.9 %.1f us, max %.1f us (n %zu)\n",
        o.reliability.c_str(), o.transport.c_str(), o.receive.c_str(), r.depth, o.period_us, at(0.5), at(0.9), at(0.99), at(0.999),
        v.back(), v.size());
  }
}

bool writeSamples(const std::string& path, const std::vector<double>& one_way_us) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  for (double us : one_way_us) std::fprintf(f, "%.3f\n", us);
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{std::string(kProgram) + ": bare Fast DDS ping-pong between two processes (the floor for one node-set hop)"};
  app.add_option("--samples", o.samples, "measured round trips")->check(CLI::Range(10, 1000000));
  app.add_option("--warmup", o.warmup, "round trips before them, discarded")->check(CLI::Range(0, 1000000));
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--reliability", o.reliability, "overrides the profiles' RELIABLE")
      ->check(CLI::IsMember({"reliable", "best_effort"}));
  app.add_option("--transport", o.transport, "shm: the fcs_local profile (SHM + UDPv4 on 127.0.0.1); udp: UDPv4 on 127.0.0.1 only")
      ->check(CLI::IsMember({"shm", "udp"}));
  app.add_option("--receive", o.receive, "both sides take samples in a DataReaderListener or on their main thread from a WaitSet")
      ->check(CLI::IsMember({"listener", "waitset"}));
  app.add_option("--depth", o.depth, "history depth of writers and readers (default: the profiles')")
      ->check(CLI::Range(1, kMaxDepth));
  app.add_option("--period-us", o.period_us, "start the sends on this grid [us] (5000: the node set's 200 Hz; 0: back to back)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--profiles-file", o.profiles_file, "Fast DDS XML profiles")->check(CLI::ExistingFile);
  app.add_option("--samples-out", o.samples_out, "write the one-way latencies [us] there, one per line");
  app.add_flag("--json", o.json, "print one JSON object instead of a text line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  fcs::runtime::installSignalHandlers();  // before the fork: both processes stop cleanly on SIGINT/SIGTERM

  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fcs_dds_pingpong: fork");
    return 1;
  }
  const char* role = pid == 0 ? "pong" : "ping";
  try {
    if (pid == 0) return runPong(o, parent);
    Child child(pid);
    Result result;
    if (const int rc = runPing(o, child, result); rc != 0) return rc;
    report(o, result);
    if (!o.samples_out.empty() && !writeSamples(o.samples_out, result.one_way_us)) {
      std::fprintf(stderr, "%s: cannot write %s\n", kProgram, o.samples_out.c_str());
      return 1;
    }
    return 0;
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "%s (%s): %s\n", kProgram, role, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s (%s): error: %s\n", kProgram, role, e.what());
    return 1;
  }
}

// fcs_exchange_floor: the floor of the node set's DDS exchange. Bare Fast DDS
// processes, one per node of the set, exchange per step exactly the samples the
// set exchanges, and do no work in between: no config, no math, no executor.
//
// What is exchanged is read from the declarations the nodes and the launcher use,
// not written down here again:
//  - the node-set file (config/nodesets/sim.yaml: its nodes started by default, what
//    each publishes and subscribes, which one is the source), parsed by the launcher's
//    own loader (nodes/launch/node_set.cpp);
//  - the topic table (fcs/runtime/topic_names.hpp kTopicTable): each topic's IDL type,
//    whose generated type (default-constructed sample, so the same serialized size) is
//    picked by its registered name;
//  - the XML profiles (config/dds/profiles.xml): fcs_local, fcs_state_writer, and the
//    reader profile of the mode (fcs_lockstep_reader / fcs_state_reader), as node.cpp.
// Besides that, every node writes fcs/health at 10 Hz from a thread of its own, and the
// source reads fcs/health, as its start gate does (start_gate.hpp).
//
// A step: the source writes its topics for step k; every other node writes its topics
// for step k as soon as it has taken step k of each of its inputs published in the set
// (topics published only from outside, e.g. fcs/noise/faults, get a reader and no
// wait). Lockstep: the source writes step k+1 once it has step k of its inputs.
// Realtime: the source writes on a 200 Hz absolute-deadline grid (SCHED_FIFO 80 with
// --sched fifo, as the node executors), whatever came back. Samples are written from
// the DDS listener thread that completes a step: the fewest wake-ups a hop can cost.
//
// The process forks one child per node (per vehicle: --vehicles N, vehicle i on
// domain --domain + i) before any Fast DDS call; each child reports its CPU time
// (CLOCK_PROCESS_CPUTIME_ID, every thread) over its stepping window and its counts;
// the parent adds each child's whole-life user+sys (wait4) and ends every child by
// PID at --timeout.
//
//   fcs_exchange_floor [--set sim] [--mode lockstep|realtime] [--steps N | --seconds S]
//                      [--vehicles N] [--domain D] [--sched fifo|other] [--timeout S] [--json]
//
// Exit codes: 0 done, 1 a node failed or timed out, 2 bad command line or set file.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fcs/config/default_dir.hpp"
#include "fcs/config/load.hpp"
#include "fcs/msg/pubsub_types.hpp"
#include "fcs/runtime/dds.hpp"
#include "fcs/runtime/executor.hpp"
#include "fcs/runtime/topic_names.hpp"
#include "node_set.hpp"

namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kProgram = "fcs_exchange_floor";
constexpr std::int64_t kSecond = 1000000000;
constexpr std::int64_t kPeriodNs = kSecond / 200;  // the set's 200 Hz (config/plant.yaml Ts_s)
constexpr std::int64_t kHealthPeriodNs = kSecond / 10;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

std::int64_t nowNs(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<std::int64_t>(t.tv_sec) * kSecond + t.tv_nsec;
}
std::int64_t monoNs() { return nowNs(CLOCK_MONOTONIC); }
std::int64_t cpuNs() { return nowNs(CLOCK_PROCESS_CPUTIME_ID); }

// ------------------------------------------------------------------ the IDL types, by registered name
/// One generated IDL type behind a type-erased face: its TypeSupport, and the header of a sample.
struct Kind {
  virtual ~Kind() = default;
  virtual dds::TypeSupport support() const = 0;
  virtual void stamp(void* sample, std::int64_t step, std::uint64_t seq) const = 0;
  virtual std::int64_t step(const void* sample) const = 0;
  virtual void setNode(void*, const std::string&) const {}
};

template <class Msg, class PubSub>
struct KindOf : Kind {
  dds::TypeSupport support() const override { return dds::TypeSupport(new PubSub()); }
  void stamp(void* sample, std::int64_t step, std::uint64_t seq) const override {
    auto& h = static_cast<Msg*>(sample)->header();
    h.stamp_ns(static_cast<std::uint64_t>(nowNs(CLOCK_REALTIME)));
    h.seq(seq);
    h.step(step);
  }
  std::int64_t step(const void* sample) const override { return static_cast<const Msg*>(sample)->header().step(); }
};

struct HealthKind : KindOf<fcs::msg::NodeHealth, fcs::msg::NodeHealthPubSubType> {
  void setNode(void* sample, const std::string& name) const override {
    static_cast<fcs::msg::NodeHealth*>(sample)->node(name);
  }
};

/// The generated type of an IDL type name (as kTopicTable writes it), matched by the
/// name the type registers under; nullptr for one this program does not link.
const Kind* kindOf(const std::string& type_name) {
  using namespace fcs::msg;
  static const std::vector<std::unique_ptr<Kind>> kinds = [] {
    std::vector<std::unique_ptr<Kind>> k;
    k.emplace_back(new KindOf<SimTick, SimTickPubSubType>);
    k.emplace_back(new KindOf<PlantTruth, PlantTruthPubSubType>);
    k.emplace_back(new KindOf<SensorSample, SensorSamplePubSubType>);
    k.emplace_back(new KindOf<StateEstimate, StateEstimatePubSubType>);
    k.emplace_back(new KindOf<AttitudeReference, AttitudeReferencePubSubType>);
    k.emplace_back(new KindOf<ActuatorCommand, ActuatorCommandPubSubType>);
    k.emplace_back(new KindOf<ControllerStatus, ControllerStatusPubSubType>);
    k.emplace_back(new HealthKind);
    k.emplace_back(new KindOf<FaultCommand, FaultCommandPubSubType>);
    return k;
  }();
  for (const auto& k : kinds)
    if (k->support().get_type_name() == type_name) return k.get();
  return nullptr;
}

std::string typeOfTopic(const std::string& topic) {
  for (const auto& t : fcs::runtime::kTopicTable)
    if (topic == t.name) return t.type;
  throw std::runtime_error("topic " + topic + " is not in the topic table (fcs/runtime/topic_names.hpp)");
}

// ------------------------------------------------------------------ the plan, from the set file
struct Use {
  std::string topic;
  int readers = 0;       ///< readers of it in the set (outputs)
  bool waited = false;   ///< inputs: published in the set, so a step waits for it
};

struct NodePlan {
  std::string name;
  bool source = false;
  std::vector<Use> outputs, inputs;  // fcs/health among them as the set has it
};

struct Options {
  std::string set = "sim";
  std::filesystem::path config_dir;
  std::filesystem::path profiles_file;
  std::string mode = "lockstep";
  std::int64_t steps = 12000;
  double seconds = 0.0;
  int vehicles = 1;
  int domain = 0;
  std::string sched = "fifo";
  double timeout_s = 0.0;
  double start_timeout_s = 60.0;
  bool json = false;
};

/// The nodes that `fcs_launch run --set NAME` starts by default (no --record, no --view)
/// and what each writes and reads.
std::vector<NodePlan> planOf(const fcs::launch::NodeSet& set) {
  std::vector<const fcs::launch::NodeDecl*> started;
  for (const auto& n : set.nodes)
    if (!n.needs_record && !n.needs_view) started.push_back(&n);
  std::map<std::string, int> readers;
  std::map<std::string, bool> published;
  for (const auto* n : started) {
    for (const auto& t : n->subscribes) readers[t]++;
    for (const auto& t : n->publishes) published[t] = true;
    if (n->source) readers[fcs::runtime::kTopicHealth]++;  // its start gate
  }
  std::vector<NodePlan> plan;
  for (const auto* n : started) {
    NodePlan p{n->name, n->source, {}, {}};
    for (const auto& t : n->publishes) p.outputs.push_back({t, readers[t], false});
    // (the source's own health reader is not counted among the readers it waits for:
    // whether a participant's reader matches its own writer is Fast DDS's business)
    if (n->fcs_options)
      p.outputs.push_back({fcs::runtime::kTopicHealth, readers[fcs::runtime::kTopicHealth] - (n->source ? 1 : 0), false});
    for (const auto& t : n->subscribes) p.inputs.push_back({t, 0, published.count(t) > 0});
    if (n->source) p.inputs.push_back({fcs::runtime::kTopicHealth, 0, false});
    plan.push_back(std::move(p));
  }
  if (std::count_if(plan.begin(), plan.end(), [](const NodePlan& p) { return p.source; }) != 1)
    throw fcs::launch::SetError(set.file, 0, "the exchange floor needs exactly one source node (source: true)");
  return plan;
}

// ------------------------------------------------------------------ one node's process
struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};
Percentiles percentiles(std::vector<std::int64_t> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]) * 1e-3;
  };
  return {at(0.5), at(0.99), at(1.0)};
}

class FloorNode {
 public:
  FloorNode(const NodePlan& plan, const Options& o, int domain) : plan_(plan), o_(o), lockstep_(o.mode == "lockstep") {
    auto* factory = dds::DomainParticipantFactory::get_instance();
    fcs::runtime::loadProfiles(o.profiles_file);
    dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile("fcs_local", qos) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("no participant profile fcs_local in " + o.profiles_file.string());
    qos.name(plan.name);
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain), qos);
    if (!participant_) throw std::runtime_error("cannot create a participant on domain " + std::to_string(domain));
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create a publisher/subscriber");
    for (const Use& u : plan.outputs) {
      Out out{u, kindFor(u.topic)};
      out.writer = publisher_->create_datawriter_with_profile(topic(u.topic), "fcs_state_writer");
      if (!out.writer) throw std::runtime_error("cannot create a writer for " + u.topic);
      out.sample = type(u.topic).create_data();
      out.kind->setNode(out.sample, plan.name);
      outs_.push_back(out);
    }
    // Readers last: a listener may fire (and write) as soon as its reader exists.
    const std::string reader_profile = lockstep_ ? "fcs_lockstep_reader" : "fcs_state_reader";
    for (const Use& u : plan.inputs) ins_.emplace_back(new In(*this, u));
    for (auto& in : ins_) {
      in->reader = subscriber_->create_datareader_with_profile(topic(in->use.topic), reader_profile, in.get());
      if (!in->reader) throw std::runtime_error("cannot create a reader for " + in->use.topic);
    }
  }

  ~FloorNode() {
    for (auto& in : ins_)
      if (in->reader) in->reader->set_listener(nullptr);
    participant_->delete_contained_entities();
    for (Out& out : outs_) type(out.use.topic).delete_data(out.sample);
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  /// The whole life of the node after its entities exist; writes its report to fd.
  int run(int fd) {
    std::thread health([this] { healthLoop(); });
    const int rc = step();
    {
      std::lock_guard<std::mutex> lock(quit_mutex_);
      quit_ = true;
    }
    cv_quit_.notify_all();
    health.join();
    publisher_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1.0));
    report(fd, rc);
    return rc;
  }

 private:
  struct Out {
    Use use;
    const Kind* kind;
    dds::DataWriter* writer = nullptr;
    void* sample = nullptr;
    std::uint64_t seq = 0;
  };
  struct In : dds::DataReaderListener {
    In(FloorNode& n, Use u) : node(n), use(std::move(u)), kind(n.kindFor(use.topic)) {
      buffer = n.type(use.topic).create_data();
    }
    ~In() override { node.type(use.topic).delete_data(buffer); }
    void on_data_available(dds::DataReader* r) override {
      dds::SampleInfo info;
      while (r->take_next_sample(buffer, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data) node.taken(*this, buffer);
    }
    FloorNode& node;
    Use use;
    const Kind* kind;
    dds::DataReader* reader = nullptr;
    void* buffer = nullptr;
    std::uint64_t count = 0;
    std::int64_t newest = -1;
  };

  const Kind* kindFor(const std::string& topic_name) const {
    const std::string t = typeOfTopic(topic_name);
    const Kind* k = kindOf(t);
    if (!k) throw std::runtime_error("type " + t + " of " + topic_name + " is not linked into " + kProgram);
    return k;
  }
  /// One TypeSupport per type (two topics of one type share it, as one registration).
  dds::TypeSupport& type(const std::string& topic_name) {
    const std::string t = typeOfTopic(topic_name);
    auto it = types_.find(t);
    if (it != types_.end()) return it->second;
    return types_.emplace(t, kindFor(topic_name)->support()).first->second;
  }
  dds::Topic* topic(const std::string& name) {
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    dds::TypeSupport& t = type(name);
    if (t.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register type " + t.get_type_name());
    dds::Topic* topic = participant_->create_topic(name, t.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!topic) throw std::runtime_error("cannot create topic " + name);
    return topics_[name] = topic;
  }

  bool isHealth(const Use& u) const { return u.topic == fcs::runtime::kTopicHealth; }

  /// Writes step k of every output but fcs/health (caller holds mutex_).
  void publish(std::int64_t k) {
    for (Out& out : outs_) {
      if (isHealth(out.use)) continue;
      out.kind->stamp(out.sample, k, ++out.seq);
      if (out.writer->write(out.sample)) written_++;
      else refused_++;
    }
    if (k == 0) {
      window_cpu0_ = cpuNs();
      window_wall0_ = monoNs();
    }
    published_steps_++;
  }

  /// The newest step that every waited input has reached (-1: one has none yet).
  std::int64_t inputsAt() const {
    std::int64_t m = std::numeric_limits<std::int64_t>::max();
    bool any = false;
    for (const auto& in : ins_)
      if (in->use.waited) {
        m = std::min(m, in->newest);
        any = true;
      }
    return any ? m : -1;
  }

  void taken(In& in, const void* sample) {
    std::lock_guard<std::mutex> lock(mutex_);
    in.count++;
    if (isHealth(in.use)) {
      const auto* h = static_cast<const fcs::msg::NodeHealth*>(sample);
      if (h->state() == fcs::msg::NODE_READY || h->state() == fcs::msg::NODE_RUNNING) ready_peers_.insert(h->node().to_string());
      cv_.notify_all();
      return;
    }
    if (!in.use.waited) return;
    in.newest = std::max(in.newest, in.kind->step(sample));
    const std::int64_t k = inputsAt();
    if (k < next_in_) return;
    next_in_ = k + 1;
    const std::int64_t last = steps() - 1;
    if (!plan_.source) publish(k);
    else if (lockstep_ && k < last) publish(k + 1);
    if (k >= last) finish();
  }

  void finish() {
    window_cpu1_ = cpuNs();
    window_wall1_ = monoNs();
    done_ = true;
    cv_.notify_all();
  }

  std::int64_t steps() const {
    return o_.seconds > 0.0 ? static_cast<std::int64_t>(o_.seconds * 1e9 / kPeriodNs) : o_.steps;
  }

  /// Matched as the set declares: each writer by its readers in the set, each waited reader by a writer.
  bool matched() const {
    for (const Out& out : outs_) {
      dds::PublicationMatchedStatus s;
      out.writer->get_publication_matched_status(s);
      if (s.current_count < out.use.readers) return false;
    }
    for (const auto& in : ins_) {
      if (!in->use.waited) continue;
      dds::SubscriptionMatchedStatus s;
      in->reader->get_subscription_matched_status(s);
      if (s.current_count < 1) return false;
    }
    return true;
  }

  /// Waits for the start, then for the run's end. 0, or 1 on a timeout or a signal.
  int step() {
    const std::int64_t start_end = monoNs() + static_cast<std::int64_t>(o_.start_timeout_s * 1e9);
    std::vector<std::string> peers;
    // (the plan is the same in every process: the names of the other nodes)
    for (const auto& n : *all_) if (n.name != plan_.name) peers.push_back(n.name);
    while (!matched() || (plan_.source && !peersReady(peers))) {
      if (g_stop.load()) return fail("stopped by a signal before the start");
      if (monoNs() > start_end) return fail("not matched within --start-timeout (" + std::string(plan_.source ? "source" : "node") + ")");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    state_.store(fcs::msg::NODE_READY);
    if (plan_.source) {
      state_.store(fcs::msg::NODE_RUNNING);
      if (lockstep_) {
        std::lock_guard<std::mutex> lock(mutex_);
        publish(0);
      } else if (const int rc = paced(); rc != 0) {
        return rc;
      }
    }
    // The end: the last step's inputs (source) or output (the others). Before step 0
    // --start-timeout applies; after it, no new step for 10 s (lockstep) or 2 s (realtime,
    // 400 periods) is a stall.
    const std::int64_t stall_ns = (lockstep_ ? 10 : 2) * kSecond;
    std::unique_lock<std::mutex> lock(mutex_);
    std::uint64_t seen = 0;
    std::int64_t moved = monoNs();
    while (!done_) {
      if (g_stop.load()) return fail("stopped by a signal");
      const std::uint64_t steps_out = published_steps_.load();
      const std::int64_t now = monoNs();
      if (steps_out != seen) {
        seen = steps_out;
        moved = now;
        state_.store(fcs::msg::NODE_RUNNING);
      }
      if (steps_out == 0 && now > start_end) return fail("no step 0 within --start-timeout");
      if (steps_out > 0 && now - moved > stall_ns)
        return fail("no new step for " + std::to_string(stall_ns / kSecond) + " s after " + std::to_string(steps_out) +
                    " steps");
      cv_.wait_for(lock, std::chrono::milliseconds(100));
    }
    return refused_ ? fail("DDS refused " + std::to_string(refused_) + " writes") : 0;
  }

  /// Realtime source: step k on deadline k of a 200 Hz grid.
  int paced() {
    if (o_.sched == "fifo") sched_ = fcs::runtime::tryRealtimeScheduling(80);
    const std::int64_t n = steps();
    lateness_.reserve(static_cast<std::size_t>(n));
    std::int64_t next = monoNs() + kPeriodNs;
    for (std::int64_t k = 0; k < n; ++k, next += kPeriodNs) {
      const timespec at{static_cast<time_t>(next / kSecond), static_cast<long>(next % kSecond)};
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) != 0)
        if (g_stop.load()) return fail("stopped by a signal");
      const std::int64_t late = monoNs() - next;
      lateness_.push_back(late);
      if (late >= kPeriodNs) misses_++;
      std::lock_guard<std::mutex> lock(mutex_);
      publish(k);
    }
    return 0;
  }

  bool peersReady(const std::vector<std::string>& peers) {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::all_of(peers.begin(), peers.end(), [&](const std::string& p) { return ready_peers_.count(p) > 0; });
  }

  void healthLoop() {
    Out* h = nullptr;
    for (Out& out : outs_)
      if (isHealth(out.use)) h = &out;
    if (!h) return;
    auto* m = static_cast<fcs::msg::NodeHealth*>(h->sample);
    std::unique_lock<std::mutex> lock(quit_mutex_);
    for (;;) {
      m->state(static_cast<fcs::msg::NodeState>(state_.load()));
      const std::uint64_t steps = published_steps_.load();
      m->steps(steps);
      h->kind->stamp(m, static_cast<std::int64_t>(steps), ++h->seq);
      if (h->writer->write(m)) health_written_++;
      if (cv_quit_.wait_for(lock, std::chrono::nanoseconds(kHealthPeriodNs), [this] { return quit_; })) return;
    }
  }

  int fail(const std::string& why) {
    std::fprintf(stderr, "%s (%s): %s\n", kProgram, plan_.name.c_str(), why.c_str());
    return 1;
  }

  void report(int fd, int rc) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string s = "{\"node\":\"" + plan_.name + "\",\"rc\":" + std::to_string(rc) + ",\"steps\":" +
                    std::to_string(published_steps_.load()) + ",\"written\":" + std::to_string(written_) +
                    ",\"health_written\":" + std::to_string(health_written_) + ",\"outputs\":{";
    bool first = true;
    for (const Out& out : outs_) {
      s += (first ? "\"" : ",\"") + out.use.topic + "\":" + std::to_string(out.seq);
      first = false;
    }
    s += "},\"taken\":{";
    first = true;
    for (const auto& in : ins_) {
      s += (first ? "\"" : ",\"") + in->use.topic + "\":" + std::to_string(in->count);
      first = false;
    }
    char buf[512];
    const double cpu = window_cpu1_ > window_cpu0_ ? static_cast<double>(window_cpu1_ - window_cpu0_) * 1e-9 : 0.0;
    const double wall = window_wall1_ > window_wall0_ ? static_cast<double>(window_wall1_ - window_wall0_) * 1e-9 : 0.0;
    std::snprintf(buf, sizeof buf, "},\"cpu_window_s\":%.6f,\"wall_window_s\":%.6f", cpu, wall);
    s += buf;
    if (plan_.source && !lockstep_) {
      const Percentiles p = percentiles(lateness_);
      std::snprintf(buf, sizeof buf,
                    ",\"lateness_us\":{\"p50\":%.1f,\"p99\":%.1f,\"max\":%.1f},\"misses\":%llu,\"sched\":\"%s\"", p.p50,
                    p.p99, p.max, static_cast<unsigned long long>(misses_), sched_);
      s += buf;
    }
    s += "}\n";
    if (write(fd, s.data(), s.size()) != static_cast<ssize_t>(s.size())) std::perror("fcs_exchange_floor: report");
  }

 public:
  const std::vector<NodePlan>* all_ = nullptr;

 private:
  const NodePlan& plan_;
  const Options& o_;
  const bool lockstep_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::TypeSupport> types_;  // by type name
  std::map<std::string, dds::Topic*> topics_;
  std::vector<Out> outs_;
  std::vector<std::unique_ptr<In>> ins_;

  std::mutex mutex_;  // the step state below, shared by the listener threads
  std::condition_variable cv_;
  std::int64_t next_in_ = 0;
  std::atomic<std::uint64_t> published_steps_{0};  // (also read by the health thread)
  std::uint64_t written_ = 0, refused_ = 0;
  std::set<std::string> ready_peers_;
  bool done_ = false;
  std::int64_t window_cpu0_ = 0, window_cpu1_ = 0, window_wall0_ = 0, window_wall1_ = 0;

  std::mutex quit_mutex_;  // the health thread's end
  std::condition_variable cv_quit_;
  bool quit_ = false;
  std::atomic<int> state_{fcs::msg::NODE_STARTING};
  std::uint64_t health_written_ = 0;
  std::vector<std::int64_t> lateness_;
  std::uint64_t misses_ = 0;
  const char* sched_ = "SCHED_OTHER as asked (--sched other)";
};

int runChild(const NodePlan& plan, const std::vector<NodePlan>& all, const Options& o, int domain, int fd) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // a parent that dies takes its nodes with it
  try {
    FloorNode node(plan, o, domain);
    node.all_ = &all;
    return node.run(fd);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s (%s): error: %s\n", kProgram, plan.name.c_str(), e.what());
    return 1;
  }
}

// ------------------------------------------------------------------ the parent
struct Child {
  std::string node;
  int vehicle = 0;
  pid_t pid = 0;
  int fd = -1;
  int status = 0;
  bool reaped = false;
  double cpu_total_s = 0;  // user + sys of its whole life, from wait4
  std::string report;
};

void reapAll(std::vector<Child>& children, std::int64_t deadline_ns) {
  bool termed = false;
  std::int64_t kill_at = 0;
  for (;;) {
    bool left = false;
    for (Child& c : children) {
      if (c.reaped) continue;
      rusage ru{};
      if (wait4(c.pid, &c.status, WNOHANG, &ru) == c.pid) {
        c.reaped = true;
        c.cpu_total_s = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                        static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
      } else {
        left = true;
      }
    }
    if (!left) return;
    const std::int64_t now = monoNs();
    if (!termed && (now > deadline_ns || g_stop.load())) {
      std::fprintf(stderr, "%s: %s: ending the nodes left by PID\n", kProgram, g_stop.load() ? "signalled" : "--timeout");
      for (Child& c : children)
        if (!c.reaped) kill(c.pid, SIGTERM);
      termed = true;
      kill_at = now + 10 * kSecond;
    }
    if (termed && now > kill_at) {
      for (Child& c : children)
        if (!c.reaped) kill(c.pid, SIGKILL);
      kill_at = now + 3600 * kSecond;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string jsonString(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.config_dir = fcs::config::defaultConfigDir();
  CLI::App app{std::string(kProgram) + ": bare Fast DDS processes exchanging per step what the node set exchanges"};
  app.add_option("--set", o.set, "node set: a name in <config>/nodesets or a file (default sim)");
  app.add_option("--config", o.config_dir, "config directory")->check(CLI::ExistingDirectory);
  app.add_option("--profiles-file", o.profiles_file, "Fast DDS XML profiles (default <config>/dds/profiles.xml)");
  app.add_option("--mode", o.mode, "lockstep: back to back; realtime: the source paced at 200 Hz")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--steps", o.steps, "steps of the run (default 12000, the 60 s paper scenario)")
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000000}));
  app.add_option("--seconds", o.seconds, "instead of --steps: this many seconds of 200 Hz steps")->check(CLI::Range(0.01, 86400.0));
  app.add_option("--vehicles", o.vehicles, "independent sets, vehicle i on domain --domain + i")->check(CLI::Range(1, 64));
  app.add_option("--domain", o.domain, "DDS domain of vehicle 0")->check(CLI::Range(0, 232));
  app.add_option("--sched", o.sched, "realtime source: fifo (SCHED_FIFO 80 + mlockall when permitted) or other")
      ->check(CLI::IsMember({"fifo", "other"}));
  app.add_option("--start-timeout", o.start_timeout_s, "fail when a node has not matched after this long [s]")
      ->check(CLI::Range(1.0, 3600.0));
  app.add_option("--timeout", o.timeout_s, "end every node by PID after this long [s] (default: start timeout + run + 60 s)")
      ->check(CLI::Range(1.0, 86400.0));
  app.add_flag("--json", o.json, "print one JSON object");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (o.domain + o.vehicles - 1 > 232) {
    std::fprintf(stderr, "%s: --domain %d with --vehicles %d: domains must lie in 0..232\n", kProgram, o.domain, o.vehicles);
    return 2;
  }
  if (o.profiles_file.empty()) o.profiles_file = o.config_dir / "dds" / "profiles.xml";
  if (o.seconds > 0.0) o.steps = static_cast<std::int64_t>(o.seconds * 1e9 / kPeriodNs);
  std::vector<NodePlan> plan;
  fcs::launch::NodeSet set;
  try {
    if (!std::filesystem::is_regular_file(o.profiles_file))
      throw fcs::config::ConfigError(o.profiles_file.string(), "", "DDS profiles file not found");
    set = fcs::launch::loadNodeSet(fcs::launch::findNodeSet(o.set, o.config_dir));
    plan = planOf(set);
    for (const NodePlan& p : plan) {
      for (const Use& u : p.outputs)
        if (!kindOf(typeOfTopic(u.topic))) throw std::runtime_error("type of " + u.topic + " not linked");
      for (const Use& u : p.inputs)
        if (!kindOf(typeOfTopic(u.topic))) throw std::runtime_error("type of " + u.topic + " not linked");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return 2;
  }
  const double run_s = o.mode == "realtime" ? static_cast<double>(o.steps) * 0.005 : static_cast<double>(o.steps) * 0.002;
  if (o.timeout_s <= 0.0) o.timeout_s = o.start_timeout_s + run_s + 60.0;

  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  // Every child forks from here, before this process makes any Fast DDS call.
  std::vector<Child> children;
  for (int v = 0; v < o.vehicles; ++v)
    for (const NodePlan& p : plan) {
      int fds[2];
      if (pipe(fds) != 0) {
        std::perror("fcs_exchange_floor: pipe");
        g_stop.store(true);
        break;
      }
      const pid_t pid = fork();
      if (pid == 0) {
        close(fds[0]);
        const int rc = runChild(p, plan, o, o.domain + v, fds[1]);
        close(fds[1]);
        std::fflush(nullptr);
        _exit(rc);
      }
      close(fds[1]);
      if (pid < 0) {
        std::perror("fcs_exchange_floor: fork");
        close(fds[0]);
        g_stop.store(true);
        break;
      }
      Child c;
      c.node = p.name;
      c.vehicle = v;
      c.pid = pid;
      c.fd = fds[0];
      children.push_back(c);
    }
  reapAll(children, monoNs() + static_cast<std::int64_t>(o.timeout_s * 1e9));

  bool ok = !g_stop.load();
  double cpu_window = 0, cpu_total = 0, wall_sum = 0, wall_max = 0;
  std::uint64_t misses = 0;
  std::string nodes_json;
  for (Child& c : children) {
    char buf[4096];
    ssize_t n;
    while ((n = read(c.fd, buf, sizeof buf)) > 0) c.report.append(buf, static_cast<std::size_t>(n));
    close(c.fd);
    const bool exited0 = WIFEXITED(c.status) && WEXITSTATUS(c.status) == 0;
    if (!exited0 || c.report.empty()) {
      std::fprintf(stderr, "%s: vehicle %d %s failed (%s)\n", kProgram, c.vehicle, c.node.c_str(),
                   c.report.empty() ? "no report" : "exit status");
      ok = false;
    }
    cpu_total += c.cpu_total_s;
    // The report's figures, read back by key (its own format, above).
    const auto number = [&](const char* key) {
      const auto at = c.report.find(std::string("\"") + key + "\":");
      return at == std::string::npos ? 0.0 : std::atof(c.report.c_str() + at + std::strlen(key) + 3);
    };
    cpu_window += number("cpu_window_s");
    const bool source = std::any_of(plan.begin(), plan.end(), [&](const NodePlan& p) { return p.name == c.node && p.source; });
    if (source) {
      wall_sum += number("wall_window_s");
      wall_max = std::max(wall_max, number("wall_window_s"));
      misses += static_cast<std::uint64_t>(number("misses"));
    }
    std::string r = c.report;
    while (!r.empty() && r.back() == '\n') r.pop_back();
    if (r.empty()) r = "{\"node\":" + jsonString(c.node) + "}";
    char extra[128];
    std::snprintf(extra, sizeof extra, ",\"vehicle\":%d,\"cpu_total_s\":%.6f}", c.vehicle, c.cpu_total_s);
    r.pop_back();
    nodes_json += (nodes_json.empty() ? "" : ",") + r + extra;
  }
  const double vehicle_steps = static_cast<double>(o.steps) * o.vehicles;
  std::string topics_json;
  std::size_t samples_per_step = 0;
  for (const NodePlan& p : plan)
    for (const Use& u : p.outputs) {
      if (u.topic == fcs::runtime::kTopicHealth) continue;
      const Kind* k = kindOf(typeOfTopic(u.topic));
      eprosima::fastdds::dds::TypeSupport ts = k->support();
      void* sample = ts.create_data();
      const std::uint32_t bytes = ts->getSerializedSizeProvider(sample)();
      ts.delete_data(sample);
      samples_per_step += static_cast<std::size_t>(u.readers);
      topics_json += std::string(topics_json.empty() ? "" : ",") + "{\"topic\":" + jsonString(u.topic) +
                     ",\"type\":" + jsonString(ts.get_type_name()) + ",\"publisher\":" + jsonString(p.name) +
                     ",\"readers\":" + std::to_string(u.readers) + ",\"serialized_bytes\":" + std::to_string(bytes) + "}";
    }
  char head[1024];
  std::snprintf(head, sizeof head,
                "{\"set\":\"%s\",\"mode\":\"%s\",\"vehicles\":%d,\"steps\":%lld,\"processes\":%zu,"
                "\"deliveries_per_step\":%zu,\"wall_s_max\":%.6f,\"wall_us_per_step\":%.3f,\"cpu_window_s\":%.6f,"
                "\"cpu_us_per_step\":%.3f,\"cpu_total_s\":%.6f,\"cpu_total_us_per_step\":%.3f,\"misses\":%llu,"
                "\"ok\":%s,",
                set.file.string().c_str(), o.mode.c_str(), o.vehicles, static_cast<long long>(o.steps), children.size(),
                samples_per_step, wall_max, wall_sum / o.vehicles / static_cast<double>(o.steps) * 1e6, cpu_window,
                cpu_window / vehicle_steps * 1e6, cpu_total, cpu_total / vehicle_steps * 1e6,
                static_cast<unsigned long long>(misses), ok ? "true" : "false");
  if (o.json) {
    std::printf("%s\"topics\":[%s],\"nodes\":[%s]}\n", head, topics_json.c_str(), nodes_json.c_str());
  } else {
    std::printf("exchange floor (%s, %s, %d vehicle(s) x %zu processes, %lld steps, %zu deliveries per step): "
                "wall %.1f us per step, CPU %.1f us per vehicle-step over the steps (%.1f us over the processes' "
                "lives), %llu deadline misses\n",
                set.file.string().c_str(), o.mode.c_str(), o.vehicles, plan.size(), static_cast<long long>(o.steps),
                samples_per_step, wall_sum / o.vehicles / static_cast<double>(o.steps) * 1e6,
                cpu_window / vehicle_steps * 1e6, cpu_total / vehicle_steps * 1e6,
                static_cast<unsigned long long>(misses));
  }
  return ok ? 0 : 1;
}

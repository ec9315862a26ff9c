// fcs_test_intruder: the attacker of tests/dds/test_security.py. For --seconds
// (or until SIGINT/SIGTERM) it writes bogus fcs/actuators/command samples (0.4 rad
// on every surface, step numbers 0, 1, 2, ... every 5 ms) and listens to
// fcs/plant/truth and fcs/health, then prints one JSON line: whether each
// endpoint could be created, the most readers/writers it was ever matched with,
// and how many samples it received. Against a secure set every count must stay 0;
// against a non-secure set the same program matches (the positive control).
//
//   fcs_test_intruder --domain N --profiles-file FILE [--secure DIR --identity NAME] [--seconds S]
//
// Without --secure it is a plain participant. With it, it loads DIR/ca_cert.pem,
// DIR/governance.smime and DIR/NAME/ (the same layout and code as the nodes:
// fcs/runtime/security.hpp), so it can present a certificate of another CA or a
// valid identity without write permission. Plain Fast DDS API otherwise, with the
// nodes' XML profiles (fcs_local, fcs_state_writer, fcs_lockstep_reader) so that
// QoS never explains a missing match.
// Exit: 0 ran (whatever matched), 1 DDS failure (no participant), 2 bad usage or files.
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

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "actuatorsPubSubTypes.h"
#include "fcs/config/load.hpp"
#include "fcs/runtime/security.hpp"
#include "healthPubSubTypes.h"
#include "plantPubSubTypes.h"

namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct Options {
  int domain = 0;
  std::string profiles_file;
  std::string secure_dir, identity;
  double seconds = 30.0;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--domain") {
      o.domain = std::atoi(value().c_str());
    } else if (a == "--profiles-file") {
      o.profiles_file = value();
    } else if (a == "--secure") {
      o.secure_dir = value();
    } else if (a == "--identity") {
      o.identity = value();
    } else if (a == "--seconds") {
      o.seconds = std::atof(value().c_str());
    } else {
      throw UsageError("unknown argument '" + a + "'");
    }
  }
  if (o.profiles_file.empty()) throw UsageError("--profiles-file is required");
  if (o.domain < 0 || o.domain > 232) throw UsageError("--domain: 0..232");
  if (!(o.seconds > 0.0)) throw UsageError("--seconds must be > 0");
  if (o.secure_dir.empty() != o.identity.empty()) throw UsageError("--secure and --identity go together");
  return o;
}

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

/// Counts the valid samples it takes.
class Counter : public dds::DataReaderListener {
 public:
  explicit Counter(dds::TypeSupport type) : type_(type), sample_(type_.create_data()) {}
  ~Counter() override { type_.delete_data(sample_); }
  Counter(const Counter&) = delete;
  Counter& operator=(const Counter&) = delete;
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(sample_, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) count.fetch_add(1);
  }
  std::atomic<long long> count{0};

 private:
  dds::TypeSupport type_;
  void* sample_;
};

/// The participant and whatever endpoints the security plugins let it create.
class Intruder {
 public:
  explicit Intruder(const Options& o)
      : command_type_(new fcs::msg::ActuatorCommandPubSubType()),
        truth_type_(new fcs::msg::PlantTruthPubSubType()),
        health_type_(new fcs::msg::NodeHealthPubSubType()),
        truth_(truth_type_),
        health_(health_type_) {
    try {
      create(o);
    } catch (...) {
      destroy();  // a constructor that throws gets no destructor call
      throw;
    }
  }
  ~Intruder() { destroy(); }
  Intruder(const Intruder&) = delete;
  Intruder& operator=(const Intruder&) = delete;

  /// Writes bogus commands every 5 ms for `seconds` (or until a signal), sampling the match counts.
  void run(double seconds);
  void report() const;

 private:
  void create(const Options& o) {
    // Files first (exit 2 naming a missing one), as the nodes do.
    std::optional<fcs::runtime::SecurityFiles> security;
    if (!o.secure_dir.empty()) security = fcs::runtime::securityFiles(o.secure_dir, o.identity);
    auto* factory = dds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(o.profiles_file) != ReturnCode_t::RETCODE_OK)
      throw fcs::config::ConfigError(o.profiles_file, "", "not a valid Fast DDS XML profiles file");
    dds::DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile("fcs_local", qos) != ReturnCode_t::RETCODE_OK)
      throw fcs::config::ConfigError(o.profiles_file, "", "no participant profile fcs_local");
    qos.name("fcs_intruder");
    if (security) fcs::runtime::enableSecurity(qos, *security);
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(o.domain), qos);
    if (!participant_) throw std::runtime_error("cannot create the participant");
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create the publisher/subscriber");
    // Each of these may be refused by Access-Permissions: then it stays null (reported, not fatal).
    if (dds::Topic* t = topic(command_type_, "fcs/actuators/command"))
      command_ = publisher_->create_datawriter_with_profile(t, "fcs_state_writer");
    if (dds::Topic* t = topic(truth_type_, "fcs/plant/truth"))
      truth_reader_ = subscriber_->create_datareader_with_profile(t, "fcs_lockstep_reader", &truth_);
    if (dds::Topic* t = topic(health_type_, "fcs/health"))
      health_reader_ = subscriber_->create_datareader_with_profile(t, "fcs_state_reader", &health_);
  }
  void destroy() {
    if (!participant_) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }
  dds::Topic* topic(dds::TypeSupport& type, const std::string& name) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) return nullptr;
    return participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  }

  dds::TypeSupport command_type_, truth_type_, health_type_;
  Counter truth_, health_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataWriter* command_ = nullptr;
  dds::DataReader* truth_reader_ = nullptr;
  dds::DataReader* health_reader_ = nullptr;
  long long written_ = 0;
  int command_matched_max_ = 0, command_matched_total_ = 0, truth_matched_max_ = 0, truth_matched_total_ = 0;
};

void Intruder::run(double seconds) {
  fcs::msg::ActuatorCommand cmd;
  cmd.delta_cmd_rad({0.4, 0.4, 0.4});
  cmd.mode(fcs::msg::MODE_NOMINAL);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (long long step = 0; !g_stop.load() && std::chrono::steady_clock::now() < end; ++step) {
    if (command_) {
      cmd.header().version(fcs::msg::ACTUATOR_COMMAND_VERSION);
      cmd.header().seq(static_cast<unsigned long long>(step + 1));
      cmd.header().step(step);
      if (command_->write(&cmd)) written_++;
      dds::PublicationMatchedStatus s;
      command_->get_publication_matched_status(s);
      command_matched_max_ = std::max(command_matched_max_, s.current_count);
      command_matched_total_ = s.total_count;
    }
    if (truth_reader_) {
      dds::SubscriptionMatchedStatus s;
      truth_reader_->get_subscription_matched_status(s);
      truth_matched_max_ = std::max(truth_matched_max_, s.current_count);
      truth_matched_total_ = s.total_count;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Intruder::report() const {
  std::printf(
      "{\"command_writer\":%s,\"truth_reader\":%s,\"health_reader\":%s,\"commands_written\":%lld,"
      "\"command_matched_max\":%d,\"command_matched_total\":%d,\"truth_matched_max\":%d,"
      "\"truth_matched_total\":%d,\"truth_samples\":%lld,\"health_samples\":%lld}\n",
      command_ ? "true" : "false", truth_reader_ ? "true" : "false", health_reader_ ? "true" : "false", written_,
      command_matched_max_, command_matched_total_, truth_matched_max_, truth_matched_total_, truth_.count.load(),
      health_.count.load());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parseArgs(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "fcs_test_intruder: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    Intruder intruder(o);
    intruder.run(o.seconds);
    intruder.report();
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "fcs_test_intruder: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs_test_intruder: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

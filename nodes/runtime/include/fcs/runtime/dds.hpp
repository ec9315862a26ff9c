#pragma once
// RAII wrappers over the Fast DDS 2.x DDS API. Constructors throw
// std::runtime_error naming the entity that could not be created; destructors
// delete what they created. QoS comes from the XML profiles (config/dds/).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeindex>

#include "fcs/core/writer_arbiter.hpp"
#include "fcs/runtime/alloc_count.hpp"

namespace fcs::runtime {

namespace dds = eprosima::fastdds::dds;

/// The --vehicle of a monitor that watches every vehicle (a partition wildcard).
inline constexpr char kEveryVehicle[] = "*";
/// The partition of a watching monitor's own writers ('/' is not allowed in a vehicle name).
inline constexpr char kMonitorPartition[] = "fcs/monitor";

struct DdsOptions {
  std::filesystem::path profiles_file;   ///< Fast DDS XML profiles
  std::string participant_profile = "fcs_local";
  int domain = 0;
  std::string name;                      ///< participant name (the node's)
  /// Reader profile used when a Reader names none: fcs_state_reader (VOLATILE, realtime)
  /// or fcs_lockstep_reader (TRANSIENT_LOCAL: a sample written before the match still arrives).
  std::string reader_profile = "fcs_state_reader";
  /// QueuedWriters publish from a thread of their own (queued_writer.hpp) ...
  bool publish_thread = false;
  /// ... with this SCHED_FIFO priority when permitted (0: SCHED_OTHER).
  int publisher_fifo_priority = 0;
  /// Ownership strength of every writer of this participant (writer_arbiter.hpp): in each
  /// sample's header, and in the participant's user data for the consumers' discovery.
  std::uint16_t strength = 2;
  /// The vehicle this participant belongs to: the DDS partition of its publisher and
  /// subscriber, so that node sets of several vehicles on one domain never match each
  /// other's endpoints (docs/fleets.md). "": the default partition (a single vehicle).
  /// kEveryVehicle (monitors only): the subscriber matches every vehicle's writers, and
  /// the publisher is in a partition of its own, which no vehicle reads.
  std::string vehicle;
  /// DDS-Security on when set: the files of identity `name` in this directory
  /// (launch_scripts/make_security.sh, security.hpp). Empty: no security.
  std::filesystem::path secure_dir;
};

/// Loads and checks an XML profiles file; throws naming the file.
void loadProfiles(const std::filesystem::path& file);

/// Checks that the loaded profiles hold the participant profile and the
/// writer/reader profiles the nodes use; throws config::ConfigError naming the
/// file and the missing profile (before any entity exists).
void checkProfiles(const std::filesystem::path& file, const std::string& participant_profile);

/// A DDS writer's GUID, from a sample's SampleInfo or a match status.
inline WriterId writerId(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  WriterId w{};
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = handle.value[i];
  return w;
}

/// Who the other participants are, from discovery: name and ownership strength by GUID prefix.
class PeerDirectory : public dds::DomainParticipantListener {
 public:
  struct Peer {
    std::string name;
    std::uint16_t strength = 0;
    std::string vehicle;  ///< its --vehicle ("" for the default partition)
  };
  void on_participant_discovery(dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  /// The participant of writer w ("" and strength 0 when not discovered).
  Peer peerOf(const WriterId& w) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::array<std::uint8_t, 12>, Peer> peers_;
};

class Participant {
 public:
  explicit Participant(const DdsOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds::DomainParticipant* get() const { return participant_; }
  dds::Publisher* publisher() const { return publisher_; }
  dds::Subscriber* subscriber() const { return subscriber_; }
  const std::string& readerProfile() const { return reader_profile_; }
  bool publishThread() const { return publish_thread_; }
  int publisherFifoPriority() const { return publisher_fifo_priority_; }
  std::uint16_t strength() const { return strength_; }
  /// The node, strength and vehicle of writer w, from discovery.
  PeerDirectory::Peer peerOf(const WriterId& w) const { return peers_->peerOf(w); }
  /// Waits (at most max_wait_s) until every matched reader has acknowledged every
  /// sample written so far; false on timeout. A node calls it before it exits:
  /// deleting a RELIABLE writer drops what is not yet delivered (a recorder lost
  /// the last sample of a node that ended right after writing it).
  bool flush(double max_wait_s);

  /// Who asks for a topic: its writers serialize typed samples, its readers take what the
  /// type's deserialize makes.
  enum class Use { kWrite, kRead };

  /// The topic of that name, created (and its type registered) on first use. One
  /// participant holds one type per topic, so a later request must fit the first: the same
  /// PubSubType, or a writer's P on a topic created with a type that writes P's samples and
  /// reads them otherwise (`using WritesAs = P;`, tools::TypedWriteRawReadType: a node that
  /// records the fcs/health it also writes). Anything else would hand a reader samples of
  /// another type: std::logic_error naming both, whatever the order of creation.
  template <class PubSubType>
  dds::Topic* topic(const std::string& name, Use use) {
    if (auto it = topics_.find(name); it != topics_.end()) {
      const TopicType& t = it->second;
      const std::type_index asked(typeid(PubSubType));
      if (asked != t.type && !(use == Use::kWrite && asked == t.writes_as))
        throw std::logic_error("topic " + name + " was created with the type " + t.type.name() + ", which cannot " +
                               (use == Use::kWrite ? "write" : "read") + " as " + asked.name() +
                               ": a topic both written and read raw needs its combined type (TypedWriteRawReadType) "
                               "from its first use");
      return t.topic;
    }
    dds::TypeSupport type(new PubSubType());
    if (type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      throw std::runtime_error("cannot register type " + type.get_type_name());
    dds::Topic* t = participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("cannot create topic " + name);
    topics_.emplace(name, TopicType{t, typeid(PubSubType), typeid(typename WritesAs<PubSubType>::type)});
    return t;
  }

 private:
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::string reader_profile_;
  bool publish_thread_;
  int publisher_fifo_priority_;
  std::uint16_t strength_;
  std::unique_ptr<PeerDirectory> peers_;  // outlives the participant (its listener)
  /// P::WritesAs when P declares it, else P.
  template <class P, class = void>
  struct WritesAs {
    using type = P;
  };
  template <class P>
  struct WritesAs<P, std::void_t<typename P::WritesAs>> {
    using type = typename P::WritesAs;
  };
  struct TopicType {
    dds::Topic* topic;
    std::type_index type;       ///< the PubSubType it was created with
    std::type_index writes_as;  ///< the PubSubType whose samples its writers take
  };
  std::map<std::string, TopicType> topics_;
};

template <class Msg, class PubSubType>
class Writer {
 public:
  Writer(Participant& p, const std::string& topic_name, const std::string& profile = "fcs_state_writer")
      : publisher_(p.publisher()), strength_(p.strength()) {
    writer_ = publisher_->create_datawriter_with_profile(p.topic<PubSubType>(topic_name, Participant::Use::kWrite), profile);
    if (!writer_) throw std::runtime_error("cannot create writer for " + topic_name + " (profile " + profile + ")");
  }
  ~Writer() { publisher_->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Stamps header.seq and header.strength and publishes. Returns false if DDS refused the sample.
  bool write(Msg& msg) {
    msg.header().seq(++seq_);
    msg.header().strength(strength_);
    const DdsSection dds_call;
    return writer_->write(&msg);
  }
  int matchedReaders() const {
    dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }

 private:
  dds::Publisher* publisher_;
  dds::DataWriter* writer_ = nullptr;
  std::uint64_t seq_ = 0;
  std::uint16_t strength_;
};

/// What a Reader hands its samples to: each sample with its writer, and (optional) each
/// writer's match (true) and unmatch (false), on the listener thread.
template <class Msg>
struct SampleSink {
  std::function<void(const Msg&, const WriterId&)> on_sample;
  std::function<void(const WriterId&, bool)> on_match;
};

/// Takes every sample as it arrives (listener thread) and hands it to on_sample.
/// An empty profile means the participant's reader profile.
template <class Msg, class PubSubType>
class Reader : public dds::DataReaderListener {
 public:
  using Callback = std::function<void(const Msg&)>;

  Reader(Participant& p, const std::string& topic_name, Callback on_sample, const std::string& profile = "")
      : Reader(p, topic_name,
               SampleSink<Msg>{[f = std::move(on_sample)](const Msg& m, const WriterId&) { f(m); }, {}}, profile) {}
  Reader(Participant& p, const std::string& topic_name, SampleSink<Msg> sink, const std::string& profile = "")
      : subscriber_(p.subscriber()), sink_(std::move(sink)) {
    const std::string& name = profile.empty() ? p.readerProfile() : profile;
    reader_ = subscriber_->create_datareader_with_profile(p.topic<PubSubType>(topic_name, Participant::Use::kRead), name, this);
    if (!reader_) throw std::runtime_error("cannot create reader for " + topic_name + " (profile " + name + ")");
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  int matchedWriters() const {
    dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }

  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&buffer_, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) sink_.on_sample(buffer_, writerId(info.publication_handle));
  }
  void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& status) override {
    if (sink_.on_match && status.current_count_change != 0)
      sink_.on_match(writerId(status.last_publication_handle), status.current_count_change > 0);
  }

 private:
  dds::Subscriber* subscriber_;
  dds::DataReader* reader_ = nullptr;
  SampleSink<Msg> sink_;
  Msg buffer_;
};

}  // namespace fcs::runtime

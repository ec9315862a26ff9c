#pragma once
// One command stream per topic (issue 18): which writer of a single-writer topic
// (command, estimate, sensors, reference, clock) a consumer follows. The same
// arbitration as DDS OWNERSHIP EXCLUSIVE, done in the consumer so that it also
// holds between equally strong writers and in lockstep:
//  - the owner is the strongest live writer; between equally strong ones the
//    incumbent keeps it (a second controller started by mistake never takes the
//    surfaces while the first flies: DDS would pick by GUID);
//  - a stronger writer takes over at once (a primary over a standby that sent first),
//    unless it lost command by falling silent: switching is non-revertive, the writer
//    that took over keeps command while it lives, and the one that came back is the
//    standby now (a primary resumed from SIGSTOP first sends ~0.9 s of hold-trim
//    commands from its backlog of stale inputs; taking it back after 0.5 s of steady
//    samples made the plant switch back and forth 5 times in 3 s: test_standby.py);
//  - realtime: a weaker writer (a declared standby) takes over once the owner has been
//    silent for standby_lease_s (1.5 periods: a killed or stopped primary) and the standby's
//    sample is of a step past the owner's next one (the owner missed a step the standby sent:
//    when an input came late to both, the owner's silence passed the lease too, and the standby's
//    sample of that step, come first, took the surfaces for the rest of the flight); a displaced
//    one (a primary resumed with stale state; CI saw it retake command when the busy
//    machine delayed the standby by 7.5 ms) and an
//    equally strong one once it has been silent for owner_lost_s (a restarted
//    node: it has a new writer GUID), or at once when the owner left (DDS unmatched);
//  - lockstep: nothing is judged by time; a weaker writer's sample is not used while
//    a stronger writer is matched, so a standby's samples are never used while the
//    primary lives, whichever sample of a step comes first.
// Samples of a writer that is not the owner are not used and are counted.
#include <array>
#include <cstdint>

namespace fcs {

using WriterId = std::array<std::uint8_t, 16>;  ///< a DDS writer GUID (prefix: the participant's)

struct ArbiterConfig {
  bool lockstep = false;
  double standby_lease_s = 0.0075;  ///< realtime: silence of the owner after which a weaker writer takes over
  double owner_lost_s = 0.5;       ///< realtime: silence after which an equally strong writer takes over
};

class WriterArbiter {
 public:
  enum class Verdict {
    kOwner,     ///< the owner's sample: use it
    kTakeOver,  ///< this writer became the owner with this sample: use it
    kForeign,   ///< another writer's: do not use it
  };
  static constexpr std::size_t kMaxWriters = 8;  ///< the oldest entry goes when a ninth writer comes

  explicit WriterArbiter(const ArbiterConfig& config) : config_(config) {}

  /// A sample of writer w (its strength and step from the sample's header) arrived at now_s
  /// (any monotonic clock; not read in lockstep).
  Verdict admit(const WriterId& w, std::uint16_t strength, std::int64_t step, double now_s);
  /// DDS discovery: w (of that strength) matched this consumer, or left it.
  void matched(const WriterId& w, std::uint16_t strength);
  void left(const WriterId& w);

  bool hasOwner() const { return owner_ >= 0; }
  const WriterId& owner() const { return writers_[static_cast<std::size_t>(owner_)].id; }
  std::uint16_t ownerStrength() const { return writers_[static_cast<std::size_t>(owner_)].strength; }
  /// Samples not used because another writer owned the topic.
  std::uint64_t foreignSamples() const { return foreign_; }
  /// Owner changes (the first owner not counted).
  std::uint64_t takeOvers() const { return take_overs_; }

 private:
  struct Entry {
    WriterId id{};
    std::uint16_t strength = 0;
    bool used = false, is_matched = false;
    bool displaced = false;   // lost command by falling silent (realtime)
    double last_s = 0.0;
    std::int64_t last_step = 0;  // of its last sample
    std::uint64_t order = 0;  // when it was first seen
  };
  int find(const WriterId& w) const;
  int entry(const WriterId& w);  // found or made
  bool strongerMatched(std::uint16_t strength) const;

  ArbiterConfig config_;
  std::array<Entry, kMaxWriters> writers_{};
  int owner_ = -1;
  std::uint64_t next_order_ = 0, foreign_ = 0, take_overs_ = 0;
};

}  // namespace fcs

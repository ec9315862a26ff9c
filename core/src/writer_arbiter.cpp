#include "fcs/core/writer_arbiter.hpp"

namespace fcs {

int WriterArbiter::find(const WriterId& w) const {
  for (std::size_t i = 0; i < writers_.size(); ++i)
    if (writers_[i].used && writers_[i].id == w) return static_cast<int>(i);
  return -1;
}

int WriterArbiter::entry(const WriterId& w) {
  if (const int i = find(w); i >= 0) return i;
  int slot = -1;
  for (std::size_t i = 0; i < writers_.size(); ++i) {
    if (!writers_[i].used) {
      slot = static_cast<int>(i);
      break;
    }
    // full: the oldest writer that is not the owner makes room
    if (static_cast<int>(i) != owner_ &&
        (slot < 0 || writers_[i].order < writers_[static_cast<std::size_t>(slot)].order))
      slot = static_cast<int>(i);
  }
  Entry& e = writers_[static_cast<std::size_t>(slot)];
  e = Entry{};
  e.id = w;
  e.used = true;
  e.order = next_order_++;
  return slot;
}

bool WriterArbiter::strongerMatched(std::uint16_t strength) const {
  for (const Entry& e : writers_)
    if (e.used && e.is_matched && e.strength > strength) return true;
  return false;
}

void WriterArbiter::matched(const WriterId& w, std::uint16_t strength) {
  Entry& e = writers_[static_cast<std::size_t>(entry(w))];
  e.is_matched = true;
  e.strength = strength;
}

void WriterArbiter::left(const WriterId& w) {
  const int i = find(w);
  if (i < 0) return;
  writers_[static_cast<std::size_t>(i)].used = false;
  if (i == owner_) owner_ = -1;  // the next sample's writer takes over
}

WriterArbiter::Verdict WriterArbiter::admit(const WriterId& w, std::uint16_t strength, std::int64_t step,
                                            double now_s) {
  const int i = entry(w);
  Entry& e = writers_[static_cast<std::size_t>(i)];
  e.strength = strength;
  const double owner_silence_s =
      owner_ >= 0 && owner_ != i ? now_s - writers_[static_cast<std::size_t>(owner_)].last_s : 0.0;
  e.last_s = now_s;
  e.last_step = step;
  if (owner_ == i) return Verdict::kOwner;
  const auto takeOver = [&](bool owner_silent) {
    if (owner_ >= 0) {
      ++take_overs_;
      writers_[static_cast<std::size_t>(owner_)].displaced = owner_silent;
    }
    owner_ = i;
    e.displaced = false;
    return Verdict::kTakeOver;
  };
  if (owner_ < 0) {
    // Lockstep: a stronger matched writer's sample of this step may still be on its way.
    if (config_.lockstep && strongerMatched(strength)) {
      ++foreign_;
      return Verdict::kForeign;
    }
    return takeOver(false);
  }
  const std::uint16_t owner_strength = writers_[static_cast<std::size_t>(owner_)].strength;
  if (strength > owner_strength && !e.displaced) return takeOver(false);
  if (!config_.lockstep) {
    // A declared standby (weaker) takes over fast, with a step the owner missed; a displaced
    // writer or an equal only once the owner is lost.
    if (strength < owner_strength && !e.displaced) {
      const std::int64_t owner_next = writers_[static_cast<std::size_t>(owner_)].last_step + 1;
      if (owner_silence_s > config_.standby_lease_s && step > owner_next) return takeOver(true);
    } else if (owner_silence_s > config_.owner_lost_s) {
      return takeOver(true);
    }
  }
  ++foreign_;
  return Verdict::kForeign;
}

}  // namespace fcs

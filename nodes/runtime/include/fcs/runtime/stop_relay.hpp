#pragma once
// Wakes the waiting executors of this process when SIGINT/SIGTERM asks it to stop.
// A signal handler may only do async-signal-safe things (taking a Wakeup's mutex
// there hung nodes on a second SIGTERM), so it writes one byte to a self-pipe;
// a thread of this process reads it and interrupts every Wakeup registered, at
// once. Without it, an executor waiting for input noticed the stop flag only when
// its wait ended (0.5 s in lockstep; longer while its deadline drifted, issue 11).
#include "fcs/runtime/wakeup.hpp"

namespace fcs::runtime {

/// Starts the relay thread (once per process; installSignalHandlers does, before
/// the handlers exist). Throws std::system_error when the pipe cannot be made.
void startStopRelay();

/// For the signal handler: async-signal-safe (one non-blocking write(2)). The stop
/// flag must be set before it is called, so a waiter that wakes sees it.
void relayStopRequest() noexcept;

/// While it lives, a stop request interrupts `wakeup` (Wakeup::interrupt).
class StopSubscription {
 public:
  explicit StopSubscription(Wakeup& wakeup);
  ~StopSubscription();
  StopSubscription(const StopSubscription&) = delete;
  StopSubscription& operator=(const StopSubscription&) = delete;

 private:
  Wakeup& wakeup_;
};

}  // namespace fcs::runtime

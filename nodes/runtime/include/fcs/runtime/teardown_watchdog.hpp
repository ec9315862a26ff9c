#pragma once

namespace fcs::runtime {

/// From this call on, the process ends with exit code rc within limit_s seconds,
/// whatever its teardown does. A node arms it when its run is over, before its DDS
/// entities and participant are deleted: Fast DDS 2.9.1 can hang there for good
/// (a reliable writer's periodic heartbeat that fires while the writer is being
/// deleted spins in StatefulWriter::add_gaps_for_holes_in_history_), and a node
/// that never exits stalls whoever waits for it. A detached thread sleeps limit_s,
/// then writes one line to stderr (the node's log) and calls _Exit(rc); a process
/// that ends in time takes the sleeping thread with it. Later calls keep the first
/// deadline and only change the exit code (the run's code, then the node's own).
void armTeardownWatchdog(double limit_s, int rc);

}  // namespace fcs::runtime

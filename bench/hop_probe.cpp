// fcs_hop_probe: one hop of the running node set, fcs/sensors/measured ->
// fcs_ekf_node -> fcs/estimate, seen from one more subscriber: for each step k,
// (arrival of estimate k) - (arrival of measurement k). That is one DDS delivery
// plus the EKF node's wake-up, step and write: the node-set counterpart of the
// bare hop of fcs_dds_pingpong. Realtime; ends after --duration.
//   fcs_hop_probe --mode realtime --domain N --duration S [--latency-dir DIR]
#include <array>
#include <atomic>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

int probe(NodeContext& ctx) {
  if (ctx.lockstep()) throw std::runtime_error("fcs_hop_probe measures realtime runs: pass --mode realtime");
  // Arrival time of measurement k, by k modulo the ring (a hop is far shorter than 256 steps).
  std::array<std::atomic<std::int64_t>, 256> measured_ns{};
  std::array<std::atomic<std::int64_t>, 256> measured_step{};
  LatencyLog hop(200 * 600);
  const auto slot = [](std::int64_t k) { return static_cast<std::size_t>(k) % 256; };
  // VOLATILE readers: live samples only.
  SensorReader measured(
      ctx.participant, kTopicSensorsMeasured,
      [&](const msg::SensorSample& m) {
        const std::int64_t k = m.header().step();
        measured_ns[slot(k)].store(monotonicNs());
        measured_step[slot(k)].store(k);
      },
      "fcs_state_reader");
  EstimateReader estimate(
      ctx.participant, kTopicEstimate,
      [&](const msg::StateEstimate& m) {
        const std::int64_t now = monotonicNs(), k = m.header().step();
        if (measured_step[slot(k)].load() == k) hop.record(now - measured_ns[slot(k)].load());
      },
      "fcs_state_reader");
  LoopOptions loop;
  loop.signal_ends_run = true;
  const int rc = ctx.run(
      Drive::kInput,
      [&](Event) {
        ctx.counters().state = msg::NODE_RUNNING;
        return true;
      },
      loop);
  ctx.log->info("node-set hop measured -> EKF -> estimate: {}", hop.summary());
  ctx.writeLatency("hop", hop);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  return runNode("fcs_hop_probe", "one node-set hop: measurement -> EKF -> estimate", argc, argv, {}, probe);
}

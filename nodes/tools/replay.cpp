// fcs_replay FILE [--rate-hz 200]: publishes recorded fcs/sensors/clean samples
// (the sensors_clean.csv that fcs_record writes, or an MCAP recording: fcs_record's run.mcap,
// fcs_sim run --mcap's file; told apart by the MCAP magic) so the estimator and the
// controller run with no plant: the sensor source swap of DESIGN.md.
//  - realtime: one row per period of a 200 Hz timer on absolute deadlines;
//  - lockstep: like the plant: for step k publish fcs/clock k and
//    fcs/sensors/clean k, wait for fcs/actuators/command of step k, then k+1.
// Each sample goes out with the recorded step, sample stamp and values (bit
// for bit), and fcs/clock carries the recorded t_s, so the node set computes
// exactly what it computed in the recorded run.
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "fcs/config/load.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/start_gate.hpp"
#include "fcs/runtime/topics.hpp"
#include "fcs/msg/mcap_topics.hpp"
#include "replay_mcap.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

// The columns of fcs_record's sensors_clean.csv, in order.
constexpr std::array<const char*, 17> kColumns{
    "step",    "sample_stamp_ns", "t_s",   "alpha_rad", "beta_rad", "p_radps", "q_radps", "r_radps", "phi_rad",
    "theta_rad", "psi_rad",       "V_mps", "h_m",       "servo_a",  "servo_e", "servo_r", "thrust_N"};

/// A file error that names file, line and column ("FILE:LINE:COL (name): why", as compilers do).
struct FileError : std::runtime_error {
  FileError(const std::string& file, std::size_t line, std::size_t col, const std::string& why)
      : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(col) + " (" +
                           (col >= 1 && col <= kColumns.size() ? kColumns[col - 1] : "?") + "): " + why) {}
};

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// One cell as a finite double / an integer; the whole cell must be the number.
double parseReal(const std::string& cell, const std::string& file, std::size_t line, std::size_t col) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  if (cell.empty() || *end != '\0') throw FileError(file, line, col, "not a number: '" + cell + "'");
  if (!std::isfinite(v)) throw FileError(file, line, col, "not a finite number: '" + cell + "'");
  return v;
}
long long parseInt(const std::string& cell, const std::string& file, std::size_t line, std::size_t col,
                   bool non_negative) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(cell.c_str(), &end, 10);
  if (cell.empty() || *end != '\0' || errno == ERANGE)
    throw FileError(file, line, col, "not an integer: '" + cell + "'");
  if (non_negative && v < 0) throw FileError(file, line, col, "negative: '" + cell + "'");
  return v;
}

/// Reads and checks the whole file: the header must be exactly fcs_record's,
/// every cell a finite number, and the steps consecutive. Throws FileError.
std::vector<msg::SensorSample> loadSensorCsv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open (missing or unreadable)");
  std::vector<msg::SensorSample> rows;
  std::string text;
  std::size_t line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::vector<std::string> cells = splitCsv(text);
    if (line == 1) {
      for (std::size_t c = 0; c < kColumns.size(); ++c)
        if (c >= cells.size() || cells[c] != kColumns[c])
          throw FileError(file, line, c + 1,
                          "bad header: expected '" + std::string(kColumns[c]) + "' (the columns of fcs_record's sensors_clean.csv)");
      if (cells.size() != kColumns.size())
        throw FileError(file, line, kColumns.size() + 1, "bad header: unexpected extra column '" + cells[kColumns.size()] + "'");
      continue;
    }
    if (text.empty()) continue;  // a trailing blank line
    if (cells.size() != kColumns.size())
      throw FileError(file, line, std::min(cells.size(), kColumns.size()) + 1,
                      "expected " + std::to_string(kColumns.size()) + " columns, found " + std::to_string(cells.size()));
    const auto real = [&](std::size_t c) { return parseReal(cells[c], file, line, c + 1); };
    msg::SensorSample m;
    m.header().step(parseInt(cells[0], file, line, 1, false));
    m.header().sample_stamp_ns(static_cast<unsigned long long>(parseInt(cells[1], file, line, 2, true)));
    if (!rows.empty() && m.header().step() != rows.back().header().step() + 1)
      throw FileError(file, line, 1, "step " + cells[0] + " does not follow step " +
                                         std::to_string(rows.back().header().step()));
    m.t_s(real(2));
    m.alpha_rad(real(3));
    m.beta_rad(real(4));
    m.p_radps(real(5));
    m.q_radps(real(6));
    m.r_radps(real(7));
    m.phi_rad(real(8));
    m.theta_rad(real(9));
    m.psi_rad(real(10));
    m.V_mps(real(11));
    m.h_m(real(12));
    m.servo_rad({real(13), real(14), real(15)});
    m.thrust_N(real(16));
    rows.push_back(m);
  }
  if (line == 0) throw FileError(file, 1, 1, "empty file: no header");
  if (rows.empty()) throw FileError(file, line + 1, 1, "no samples after the header");
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<msg::SensorSample> rows;
  std::string file;
  double rate_hz = 200.0;
  std::vector<std::string> expect{"fcs_noise_node", "fcs_ekf_node", "fcs_controller_node", "fcs_reference_node"};
  const auto options = [&](CLI::App& app) {
    // The file is read and checked while the command line is parsed, so a bad
    // file exits 2 with its line and column before any DDS entity exists.
    app.add_option("file", file, "sensors_clean.csv or run.mcap written by fcs_record")
        ->required()
        ->check(CLI::Validator(
            [&rows](std::string& path) -> std::string {
              try {
                rows = msg::isMcapFile(path) ? tools::loadSensorMcap(path) : loadSensorCsv(path);
                return {};
              } catch (const std::exception& e) {
                return e.what();
              }
            },
            "FILE"));
    app.add_option("--rate-hz", rate_hz, "realtime: rows published per second")->check(CLI::Range(1.0, 10000.0));
    app.add_option("--expect", expect, "nodes that must report READY before the first row");
  };
  return runNode("fcs_replay", "publish recorded fcs/sensors/clean samples", argc, argv, options, [&](NodeContext& ctx) {
    const bool lockstep = ctx.lockstep();
    // The downstream lockstep nodes compute step 0 first and end after the scenario's last step.
    if (lockstep && rows.front().header().step() != 0)
      throw config::ConfigError(file, "", "a lockstep replay must start at step 0; this file starts at step " +
                                              std::to_string(rows.front().header().step()));
    if (rows.back().header().step() != ctx.lastStep())
      ctx.log->warn("{} ends at step {}, the scenario at step {}: downstream lockstep nodes will not end by themselves",
                    file, rows.back().header().step(), ctx.lastStep());
    // NodeContext::run takes its period from the plant's sample period: the replay rate replaces it.
    ctx.config.plant.Ts_s = 1.0 / rate_hz;

    LatestBox<std::int64_t> command_box;  // step of the newest command
    SensorWriter clean(ctx.participant, kTopicSensorsClean);
    TickWriter clock(ctx.participant, kTopicClock);
    CommandReader command(ctx.participant, kTopicCommand,
                          ctx.storeIn<msg::ActuatorCommand>(kTopicCommand, command_box,
                                                            [](const msg::ActuatorCommand& m) { return m.header().step(); }));
    const StartGate gate(ctx, expect);

    // Ready as the plant is: every expected node READY and, in lockstep, this node's endpoints matched.
    const auto setReady = [&] {
      const bool mine = clean.matchedReaders() > 0 && clock.matchedReaders() > 0 && command.matchedWriters() > 0;
      ctx.counters().state = mine ? msg::NODE_READY : msg::NODE_STARTING;
      return gate.missing().empty() && (mine || !lockstep);
    };
    const auto publish = [&](msg::SensorSample& m) {
      const std::int64_t k = m.header().step();
      msg::SimTick tick;
      stampHeader(tick.header(), msg::SIM_TICK_VERSION, static_cast<std::int64_t>(m.header().sample_stamp_ns()), k);
      tick.t_s(m.t_s());
      clock.write(tick);
      stampHeader(m.header(), msg::SENSOR_SAMPLE_VERSION, static_cast<std::int64_t>(m.header().sample_stamp_ns()), k);
      clean.write(m);
    };

    bool started = false;
    std::size_t next = 0;  // index of the row to publish next
    ctx.waiting_for = [&] {
      return started ? "the command of step " + std::to_string(rows[next - 1].header().step()) : gate.waitingFor();
    };
    ctx.log->info("{}: {} rows, steps {}..{}", file, rows.size(), rows.front().header().step(), rows.back().header().step());
    return ctx.run(lockstep ? Drive::kInput : Drive::kTimer, [&](Event event) {
      if (!started) {
        if (!setReady()) return true;  // lockstep: --start-timeout bounds the wait
        started = true;
        ctx.counters().state = msg::NODE_RUNNING;
        ctx.log->info("node set ready: first row");
      } else if (lockstep) {
        // Step k is done when its command has arrived.
        const std::int64_t k = rows[next - 1].header().step();
        const Stamped<std::int64_t>& c = command_box.read();
        if (c.count == 0 || c.value != k) {
          if (event == Event::kDeadline) ctx.log->warn("waiting for the command of step {}", k);
          return true;
        }
        if (next == rows.size()) return false;  // the last row's command has arrived
      }
      publish(rows[next++]);
      ctx.counters().steps++;
      return lockstep || next < rows.size();
    });
  });
}

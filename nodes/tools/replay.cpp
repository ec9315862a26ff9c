// fcs_replay FILE [--rate-hz 200]: publishes recorded fcs/sensors/clean samples
// (the sensors_clean.csv that fcs_record writes, or an MCAP recording: fcs_record's run.mcap,
// fcs_sim run --mcap's file; told apart by the MCAP magic) so the estimator and the
// controller run with no plant: the sensor source swap of DESIGN.md.
//  - realtime: one row per period of a 200 Hz timer on absolute deadlines;
//  - lockstep: like the plant: for step k publish fcs/clock k and
//    fcs/sensors/clean k, wait for fcs/actuators/command of step k, then k+1.
// Each sample goes out with the recorded step, sample stamp and values (bit
// for bit), and fcs/clock carries the recorded t_s, so the node set computes
// exactly what it computed in the recorded run. The file is read by the generated
// field table (fcs/msg/fields.hpp): every field of fcs::msg::SensorSample, by the names
// fcs_record gives its columns; the header's version, stamp_ns, seq and strength are this
// publisher's own (restamped as it publishes).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include "fcs/config/load.hpp"
#include "fcs/runtime/field_csv.hpp"
#include "fcs/runtime/node.hpp"
#include "fcs/runtime/start_gate.hpp"
#include "fcs/runtime/topics.hpp"
#include "fcs/msg/mcap_topics.hpp"
#include "replay_mcap.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

using Fields = msg::fields::SensorSample;  // the columns of fcs_record's sensors_clean.csv, in order

/// A file error that names file, line and column ("FILE:LINE:COL (name): why", as compilers do).
struct FileError : std::runtime_error {
  FileError(const std::string& file, std::size_t line, std::size_t col, const std::string& why)
      : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(col) + " (" +
                           (col >= 1 && col <= Fields::kSize ? Fields::kFields[col - 1].name : "?") + "): " + why) {}
};

/// Reads and checks the whole file: the header must be fcs_record's (the fields of
/// fcs::msg::SensorSample, then optionally its writer column), every cell a number of its
/// field's type (doubles finite), and the steps consecutive. Throws FileError.
std::vector<msg::SensorSample> loadSensorCsv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open (missing or unreadable)");
  std::vector<msg::SensorSample> rows;
  std::string text;
  std::size_t line = 0, columns = Fields::kSize;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::vector<std::string> cells = splitCsvLine(text);
    if (line == 1) {
      for (std::size_t c = 0; c < Fields::kSize; ++c)
        if (c >= cells.size() || cells[c] != Fields::kFields[c].name)
          throw FileError(file, line, c + 1,
                          "bad header: expected '" + std::string(Fields::kFields[c].name) +
                              "' (the columns of fcs_record's sensors_clean.csv: the fields of fcs::msg::SensorSample)");
      if (cells.size() > Fields::kSize && cells[Fields::kSize] == "writer") columns = Fields::kSize + 1;
      if (cells.size() != columns)
        throw FileError(file, line, columns + 1, "bad header: unexpected extra column '" + cells[columns] + "'");
      continue;
    }
    if (text.empty()) continue;  // a trailing blank line
    if (cells.size() != columns)
      throw FileError(file, line, std::min(cells.size(), columns) + 1,
                      "expected " + std::to_string(columns) + " columns, found " + std::to_string(cells.size()));
    msg::SensorSample m;
    if (const CellError e = parseCsvRow(cells, m)) throw FileError(file, line, e.index + 1, e.why);
    std::size_t col = 0;
    msg::visitFields(m, [&](const msg::fields::Field&, const auto& value) {
      ++col;
      if constexpr (std::is_floating_point_v<std::decay_t<decltype(value)>>)
        if (!std::isfinite(value)) throw FileError(file, line, col, "not a finite number: '" + cells[col - 1] + "'");
    });
    if (!rows.empty() && m.header().step() != rows.back().header().step() + 1)
      throw FileError(file, line, Fields::Index::header_step + 1,
                      "step " + std::to_string(m.header().step()) + " does not follow step " +
                          std::to_string(rows.back().header().step()));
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
  std::vector<std::string> expect = runtime::defaultExpect();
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

// fcs_record --out DIR [--format mcap|csv]: every fcs topic to DIR/run.mcap, or to one CSV each.
// MCAP (mcap_record.cpp): one channel per topic, the samples' serialized payloads as received
// (schema: the type's self-contained IDL, encoding omgidl; messages cdr), zstd/lz4/no chunk
// compression (--compression, --chunk-size), split by --split-size MB or --split-duration S
// (DIR/run-000.mcap, run-001.mcap, ...); a kill -9 loses only the open chunk, and
// `fcs_record recover IN OUT` rewrites such a file complete and indexed.
// CSV: doubles at %.17g, lossless.
// actuators_command.csv also has the rest of the command's header (seq, stamp_ns, version),
// so that it holds every field of the sample (tests/dds/test_cyclone_interop.py matches
// another vendor's decoding against it by seq).
// Stops on SIGINT/SIGTERM, or once every topic that has a writer has --count N
// samples (each topic has its own listener, so counting one of them would cut
// others short). In lockstep it reads TRANSIENT_LOCAL, so it also gets what was
// published before it matched (up to the writers' depth).
// Restarted by fcs_launch --respawn (FCS_RESTART=N in its environment), it never overwrites
// what the recorder before it wrote: it records to DIR/restart-N/, whose gap.txt names the
// last step of every file of the part before, so a reader knows where the gap is.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"
#include "mcap_record.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// One CSV file written from a listener thread.
class Csv {
 public:
  Csv(const std::filesystem::path& path, const char* header)
      : name_(path.filename().string()), file_(std::fopen(path.c_str(), "w")) {
    if (!file_) throw std::runtime_error("cannot write " + path.string());
    std::fprintf(file_, "step,sample_stamp_ns,%s\n", header);
  }
  ~Csv() { std::fclose(file_); }
  template <class Header>
  void begin(const Header& h) {
    std::fprintf(file_, "%lld,%llu", static_cast<long long>(h.step()), static_cast<unsigned long long>(h.sample_stamp_ns()));
  }
  void value(double v) { std::fprintf(file_, ",%.17g", v); }
  void text(const std::string& s) { std::fprintf(file_, ",%s", s.c_str()); }
  void whole(unsigned long long v) { std::fprintf(file_, ",%llu", v); }
  template <class Array>
  void values(const Array& a) {
    for (double v : a) value(v);
  }
  void end() {
    std::fputc('\n', file_);
    rows_.fetch_add(1, std::memory_order_relaxed);
  }
  long long rows() const { return rows_.load(std::memory_order_relaxed); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::FILE* file_;
  std::atomic<long long> rows_{0};
};

/// The step (first column) of the last complete row of a CSV file, or -1 (none, or no file).
long long lastStep(const std::filesystem::path& csv) {
  std::ifstream in(csv, std::ios::binary | std::ios::ate);
  if (!in) return -1;
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 8192);  // (a row is < 1 kB)
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const std::size_t end = tail.rfind('\n');  // (a row cut by a kill has no newline: not complete)
  if (end == std::string::npos || end == 0) return -1;
  const std::size_t begin = tail.rfind('\n', end - 1);
  const std::string row = tail.substr(begin == std::string::npos ? 0 : begin + 1, end - begin - 1);
  try {
    return std::stoll(row);
  } catch (const std::exception&) {
    return -1;  // the header: no rows
  }
}

/// The part a recorder writes, DIR or, restarted (FCS_RESTART=N), DIR/restart-N; 0 when it was not restarted.
int restartOf() {
  const char* restart = std::getenv("FCS_RESTART");
  return restart ? std::max(0, std::atoi(restart)) : 0;
}
std::filesystem::path partDir(const std::filesystem::path& out_dir, int restart) {
  return restart == 0 ? out_dir : out_dir / ("restart-" + std::to_string(restart));
}

/// PART/gap.txt of a restarted recorder: the last complete row of each of its files in the part before.
void writeGap(const std::filesystem::path& out_dir, int restart, const std::vector<const Csv*>& files) {
  const std::filesystem::path before = partDir(out_dir, restart - 1);
  std::ofstream gap(partDir(out_dir, restart) / "gap.txt");
  gap << "fcs_record restart " << restart << ": the recorder before this one stopped; this part continues "
      << before.string() << " after a gap.\nthe last complete row of each file there (step; -1: none), "
      << "and this part's files begin at their first row:\n";
  for (const Csv* f : files) gap << "  " << f->name() << " " << lastStep(before / f->name()) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "recover") return tools::recoverCommand(argc - 1, argv + 1);
  std::filesystem::path out_dir;
  long long count = 0;
  std::string format = "csv";
  std::string compression = "zstd";
  tools::McapRecordOptions mcap_options;
  double split_size_mb = 0.0, split_duration_s = 0.0;
  const auto options = [&](CLI::App& app) {
    app.add_option("--out", out_dir, "output directory")->required();
    app.add_option("--count", count, "stop once every topic has this many samples (0: until signalled)");
    app.add_option("--format", format, "DIR/run.mcap (MCAP, Foxglove opens it) or one CSV per topic")
        ->check(CLI::IsMember({"mcap", "csv"}));
    app.add_option("--compression", compression, "MCAP chunk compression: zstd, lz4, none")
        ->check(CLI::IsMember({"zstd", "lz4", "none"}));
    app.add_option("--chunk-size", mcap_options.writer.chunk_size,
                   "MCAP: uncompressed bytes per chunk (a kill -9 loses at most the open one)")
        ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
    app.add_option("--split-size", split_size_mb, "MCAP: a new file after this many MB (0: one file)")->check(CLI::NonNegativeNumber);
    app.add_option("--split-duration", split_duration_s, "MCAP: a new file after this many seconds (0: one file)")
        ->check(CLI::NonNegativeNumber);
    // Checked while parsing, before any DDS entity: a bad --out exits 2 and leaves nothing behind.
    app.callback([&] {
      mcap_options.writer.compression = mcap::parseCompression(compression);
      mcap_options.split.max_bytes = static_cast<std::uint64_t>(split_size_mb * 1e6);
      mcap_options.split.max_duration_ns = static_cast<std::uint64_t>(split_duration_s * 1e9);
      const std::filesystem::path part = partDir(out_dir, restartOf());
      for (std::filesystem::path d = part; !d.empty(); d = d.parent_path()) {
        std::error_code ec;
        if (std::filesystem::exists(d, ec) && !std::filesystem::is_directory(d, ec))
          throw CLI::ValidationError("--out", d.string() + " exists and is not a directory");
        if (d == d.parent_path()) break;
      }
      const std::filesystem::path first = tools::mcapFirstFile(part, mcap_options.split);
      if (format == "mcap" && std::filesystem::exists(first))
        throw CLI::ValidationError("--out", first.string() + " exists: a recorder never overwrites a recording (give another --out)");
    });
  };
  return runNode("fcs_record", "every fcs topic to an MCAP file or one CSV each", argc, argv, options, [&](NodeContext& ctx) {
    const int restart = restartOf();
    const std::filesystem::path record_dir = out_dir;
    out_dir = partDir(record_dir, restart);
    if (restart > 0)
      ctx.log->info("restarted (FCS_RESTART={}): recording to {} (gap.txt: where the gap is)", restart, out_dir.string());
    std::filesystem::create_directories(out_dir);
    if (format == "mcap")
      return tools::recordMcap(ctx, out_dir, restart, restart > 0 ? partDir(record_dir, restart - 1) : record_dir,
                               mcap_options, count);

    Csv truth_csv(out_dir / "plant_truth.csv",
                  "t_s,pn,pe,pd,u,v,w,phi,theta,psi,p,q,r,servo_a,servo_e,servo_r,servo_rate_a,servo_rate_e,"
                  "servo_rate_r,surf_a,surf_e,surf_r,V_mps,alpha_rad,beta_rad,thrust_N,cmd_a,cmd_e,cmd_r,cmd_stamp_ns");
    Csv cmd_csv(out_dir / "actuators_command.csv", "cmd_da_rad,cmd_de_rad,cmd_dr_rad,mode,seq,stamp_ns,version,strength,writer");
    Csv est_csv(out_dir / "estimate.csv", "t_s,alpha,beta,p,q,r,P_alpha,P_beta,P_p,P_q,P_r,nu_alpha,nu_beta,nu_p,nu_q,nu_r,nis,valid,updated,outliers,stamp_ns,strength,writer");
    const char* sensor_cols = "t_s,alpha_rad,beta_rad,p_radps,q_radps,r_radps,phi_rad,theta_rad,psi_rad,V_mps,h_m,servo_a,servo_e,servo_r,thrust_N";
    Csv clean_csv(out_dir / "sensors_clean.csv", sensor_cols);
    Csv meas_csv(out_dir / "sensors_measured.csv", sensor_cols);
    Csv ref_csv(out_dir / "reference.csv", "t_s,phi_rad,alpha_rad,beta_rad");
    Csv health_csv(out_dir / "health.csv",
                   "node,state,steps,overruns,stale_inputs,rejected_samples,period_mean_s,lateness_max_s,foreign_samples");
    Csv status_csv(out_dir / "controller_status.csv",
                   "t_s,yc_phi,yc_alpha,yc_beta,ydotc_phi,ydotc_alpha,ydotc_beta,x2c_p,x2c_q,x2c_r,z1_phi,z1_alpha,"
                   "z1_beta,z2_p,z2_q,z2_r,zeta1_phi,zeta1_alpha,zeta1_beta,zeta2_p,zeta2_q,zeta2_r,saturated,mode");

    if (restart > 0)
      writeGap(record_dir, restart,
               {&truth_csv, &cmd_csv, &est_csv, &clean_csv, &meas_csv, &ref_csv, &health_csv, &status_csv});

    const auto sensorRow = [](Csv& c, const msg::SensorSample& m) {
      c.begin(m.header());
      for (double v : {m.t_s(), m.alpha_rad(), m.beta_rad(), m.p_radps(), m.q_radps(), m.r_radps(), m.phi_rad(),
                       m.theta_rad(), m.psi_rad(), m.V_mps(), m.h_m()})
        c.value(v);
      c.values(m.servo_rad());
      c.value(m.thrust_N());
      c.end();
    };
    Participant& participant = ctx.participant;
    Reader<msg::PlantTruth, msg::PlantTruthPubSubType> truth(participant, kTopicTruth, [&](const msg::PlantTruth& m) {
      truth_csv.begin(m.header());
      truth_csv.value(m.t_s());
      truth_csv.values(m.x());
      truth_csv.values(m.servo_rad());
      truth_csv.values(m.servo_rate_radps());
      truth_csv.values(m.surface_rad());
      for (double v : {m.V_mps(), m.alpha_rad(), m.beta_rad(), m.thrust_N()}) truth_csv.value(v);
      truth_csv.values(m.delta_cmd_rad());
      truth_csv.whole(m.delta_cmd_stamp_ns());
      truth_csv.end();
    });
    // Every writer's commands, each row naming its writer (a second controller or a standby too).
    CommandReader command(participant, kTopicCommand,
                          SampleSink<msg::ActuatorCommand>{[&](const msg::ActuatorCommand& m, const WriterId& w) {
                                                             cmd_csv.begin(m.header());
                                                             cmd_csv.values(m.delta_cmd_rad());
                                                             cmd_csv.value(static_cast<double>(m.mode()));
                                                             cmd_csv.whole(m.header().seq());
                                                             cmd_csv.whole(m.header().stamp_ns());
                                                             cmd_csv.whole(m.header().version());
                                                             cmd_csv.whole(m.header().strength());
                                                             cmd_csv.text(writerText(w));
                                                             cmd_csv.end();
                                                           },
                                                           {}});
    EstimateReader estimate(participant, kTopicEstimate, SampleSink<msg::StateEstimate>{[&](const msg::StateEstimate& m, const WriterId& w) {
      est_csv.begin(m.header());
      est_csv.value(m.t_s());
      est_csv.values(m.x_hat());
      est_csv.values(m.P_diag());
      est_csv.values(m.innovation());
      est_csv.value(m.nis());
      est_csv.value(m.valid() ? 1.0 : 0.0);
      est_csv.value(m.updated() ? 1.0 : 0.0);
      est_csv.value(static_cast<double>(m.outliers()));
      est_csv.whole(m.header().stamp_ns());
      est_csv.whole(m.header().strength());
      est_csv.text(writerText(w));
      est_csv.end();
    }, {}});
    SensorReader clean(participant, kTopicSensorsClean, [&](const msg::SensorSample& m) { sensorRow(clean_csv, m); });
    SensorReader measured(participant, kTopicSensorsMeasured, [&](const msg::SensorSample& m) { sensorRow(meas_csv, m); });
    ReferenceReader reference(participant, kTopicReference, [&](const msg::AttitudeReference& m) {
      ref_csv.begin(m.header());
      for (double v : {m.t_s(), m.phi_rad(), m.alpha_rad(), m.beta_rad()}) ref_csv.value(v);
      ref_csv.end();
    });
    Reader<msg::ControllerStatus, msg::ControllerStatusPubSubType> status(
        participant, kTopicControllerStatus, [&](const msg::ControllerStatus& m) {
          status_csv.begin(m.header());
          status_csv.value(m.t_s());
          for (const auto* a : {&m.y_c(), &m.ydot_c(), &m.x2c(), &m.z1(), &m.z2(), &m.zeta1(), &m.zeta2()})
            status_csv.values(*a);
          status_csv.value(m.saturated());
          status_csv.value(static_cast<double>(m.mode()));
          status_csv.end();
        });
    HealthReader health(participant, kTopicHealth, [&](const msg::NodeHealth& m) {
      health_csv.begin(m.header());
      health_csv.text(m.node().to_string());
      for (double v : {static_cast<double>(m.state()), static_cast<double>(m.steps()), static_cast<double>(m.overruns()),
                       static_cast<double>(m.stale_inputs()), static_cast<double>(m.rejected_samples()),
                       m.period_mean_s(), m.lateness_max_s(), static_cast<double>(m.foreign_samples())})
        health_csv.value(v);
      health_csv.end();
    });
    // Reports READY on fcs/health once every topic of the estimator and controller
    // side has a writer, so a time source started with --expect fcs_record waits for
    // the recording to begin. fcs/plant/truth is left out: a replay or an external
    // sensor set has no plant (the plant waits for its truth reader itself).
    struct Topic {
      const Csv& csv;
      std::function<int()> writers;
    };
    const std::vector<Topic> topics{
        {truth_csv, [&] { return truth.matchedWriters(); }},     {cmd_csv, [&] { return command.matchedWriters(); }},
        {est_csv, [&] { return estimate.matchedWriters(); }},    {clean_csv, [&] { return clean.matchedWriters(); }},
        {meas_csv, [&] { return measured.matchedWriters(); }},   {ref_csv, [&] { return reference.matchedWriters(); }},
        {status_csv, [&] { return status.matchedWriters(); }},
    };
    bool was_ready = false;
    LoopOptions loop;
    loop.lockstep_wait_s = 0.05;
    loop.stall_watchdog = false;  // runs until stopped, or until --count
    loop.signal_ends_run = true;
    return ctx.run(
        Drive::kInput,
        [&](Event) {
          bool ready = true;
          long long most = 0, fewest_written = -1;
          for (std::size_t i = 0; i < topics.size(); ++i) {
            const bool has_writer = topics[i].writers() > 0;
            if (i > 0 && !has_writer) ready = false;
            const long long rows = topics[i].csv.rows();
            most = std::max(most, rows);
            if (has_writer || rows > 0) fewest_written = fewest_written < 0 ? rows : std::min(fewest_written, rows);
          }
          was_ready = was_ready || ready;
          ctx.counters().state = !was_ready ? msg::NODE_STARTING : most > 0 ? msg::NODE_RUNNING : msg::NODE_READY;
          ctx.counters().steps = static_cast<std::uint64_t>(most);
          return !(count > 0 && fewest_written >= count);
        },
        loop);
  });
}

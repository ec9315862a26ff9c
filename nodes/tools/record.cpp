// fcs_record --out DIR: every fcs topic to one CSV each (doubles at %.17g, lossless).
// Stops on SIGINT/SIGTERM, or after --count N actuator commands.
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>

#include "fcs/runtime/node.hpp"
#include "fcs/runtime/topics.hpp"

using namespace fcs;
using namespace fcs::runtime;

namespace {

/// One CSV file written from a listener thread.
class Csv {
 public:
  Csv(const std::filesystem::path& path, const char* header) : file_(std::fopen(path.c_str(), "w")) {
    if (!file_) throw std::runtime_error("cannot write " + path.string());
    std::fprintf(file_, "step,sample_stamp_ns,%s\n", header);
  }
  ~Csv() { std::fclose(file_); }
  template <class Header>
  void begin(const Header& h) {
    std::fprintf(file_, "%lld,%llu", static_cast<long long>(h.step()), static_cast<unsigned long long>(h.sample_stamp_ns()));
  }
  void value(double v) { std::fprintf(file_, ",%.17g", v); }
  template <class Array>
  void values(const Array& a) {
    for (double v : a) value(v);
  }
  void end() { std::fputc('\n', file_); }

 private:
  std::FILE* file_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string name = "fcs_record";
  CLI::App app{"fcs_record: every fcs topic to one CSV each"};
  NodeOptions options;
  addNodeOptions(app, options);
  std::filesystem::path out_dir;
  app.add_option("--out", out_dir, "output directory")->required();
  long long count = 0;
  app.add_option("--count", count, "stop after this many actuator commands (0: until signalled)");
  if (const int rc = parseNodeCommandLine(app, argc, argv); rc >= 0) return rc;
  return guardedMain(name, [&] {
    const NodeSetup setup = loadNodeSetup(name, options);
    std::filesystem::create_directories(out_dir);
    Wakeup wakeup;
    installSignalHandlers(wakeup);
    std::atomic<long long> commands{0};

    Csv truth_csv(out_dir / "plant_truth.csv",
                  "t_s,pn,pe,pd,u,v,w,phi,theta,psi,p,q,r,servo_a,servo_e,servo_r,servo_rate_a,servo_rate_e,"
                  "servo_rate_r,surf_a,surf_e,surf_r,V_mps,alpha_rad,beta_rad,thrust_N");
    Csv cmd_csv(out_dir / "actuators_command.csv", "cmd_da_rad,cmd_de_rad,cmd_dr_rad,mode");
    Csv est_csv(out_dir / "estimate.csv", "t_s,alpha,beta,p,q,r,P_alpha,P_beta,P_p,P_q,P_r,nu_alpha,nu_beta,nu_p,nu_q,nu_r,nis,valid");
    const char* sensor_cols = "t_s,alpha_rad,beta_rad,p_radps,q_radps,r_radps,phi_rad,theta_rad,psi_rad,V_mps,h_m,servo_a,servo_e,servo_r,thrust_N";
    Csv clean_csv(out_dir / "sensors_clean.csv", sensor_cols);
    Csv meas_csv(out_dir / "sensors_measured.csv", sensor_cols);
    Csv ref_csv(out_dir / "reference.csv", "t_s,phi_rad,alpha_rad,beta_rad");
    Csv status_csv(out_dir / "controller_status.csv",
                   "t_s,yc_phi,yc_alpha,yc_beta,ydotc_phi,ydotc_alpha,ydotc_beta,x2c_p,x2c_q,x2c_r,z1_phi,z1_alpha,"
                   "z1_beta,z2_p,z2_q,z2_r,zeta1_phi,zeta1_alpha,zeta1_beta,zeta2_p,zeta2_q,zeta2_r,saturated,mode");

    const auto sensorRow = [](Csv& c, const msg::SensorSample& m) {
      c.begin(m.header());
      for (double v : {m.t_s(), m.alpha_rad(), m.beta_rad(), m.p_radps(), m.q_radps(), m.r_radps(), m.phi_rad(),
                       m.theta_rad(), m.psi_rad(), m.V_mps(), m.h_m()})
        c.value(v);
      c.values(m.servo_rad());
      c.value(m.thrust_N());
      c.end();
    };
    Participant participant(setup.dds);
    Reader<msg::PlantTruth, msg::PlantTruthPubSubType> truth(participant, kTopicTruth, [&](const msg::PlantTruth& m) {
      truth_csv.begin(m.header());
      truth_csv.value(m.t_s());
      truth_csv.values(m.x());
      truth_csv.values(m.servo_rad());
      truth_csv.values(m.servo_rate_radps());
      truth_csv.values(m.surface_rad());
      for (double v : {m.V_mps(), m.alpha_rad(), m.beta_rad(), m.thrust_N()}) truth_csv.value(v);
      truth_csv.end();
    });
    CommandReader command(participant, kTopicCommand, [&](const msg::ActuatorCommand& m) {
      cmd_csv.begin(m.header());
      cmd_csv.values(m.delta_cmd_rad());
      cmd_csv.value(static_cast<double>(m.mode()));
      cmd_csv.end();
      if (count > 0 && ++commands >= count) {
        stopFlag() = true;
        wakeup.notify();
      }
    });
    EstimateReader estimate(participant, kTopicEstimate, [&](const msg::StateEstimate& m) {
      est_csv.begin(m.header());
      est_csv.value(m.t_s());
      est_csv.values(m.x_hat());
      est_csv.values(m.P_diag());
      est_csv.values(m.innovation());
      est_csv.value(m.nis());
      est_csv.value(m.valid() ? 1.0 : 0.0);
      est_csv.end();
    });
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
    // Reports READY on fcs/health once every topic has a writer, so a lockstep
    // plant started with --expect fcs_record waits for the recording to begin.
    ExecutorStats no_executor;
    HealthReporter health(participant, name, no_executor);
    while (!stopFlag()) {
      const bool all = truth.matchedWriters() && command.matchedWriters() && estimate.matchedWriters() &&
                       clean.matchedWriters() && measured.matchedWriters() && reference.matchedWriters() &&
                       status.matchedWriters();
      health.counters().state = all ? msg::NODE_READY : msg::NODE_STARTING;
      wakeup.waitUntil(std::chrono::steady_clock::now() + std::chrono::milliseconds(50));
    }
    return 0;
  });
}

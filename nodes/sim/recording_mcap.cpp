#include "recording_mcap.hpp"

#include <map>

#include "fcs/msg/mcap_topics.hpp"
#include "fcs/runtime/topic_names.hpp"

namespace fcs::sim {

using namespace fcs::runtime;
namespace fs = std::filesystem;

namespace {

fs::path mcapFile(const fs::path& path) { return fs::is_directory(path) ? path / "run.mcap" : path; }

/// The samples of one topic by step (a later one of the same step replaces an earlier: a standby's).
template <class Msg>
std::map<std::int64_t, Msg> byStep(const msg::McapTopics& rec, const char* topic) {
  std::map<std::int64_t, Msg> out;
  for (Msg& m : rec.read<Msg>(topic)) out[m.header().step()] = std::move(m);
  return out;
}

}  // namespace

bool isMcapRecording(const fs::path& path) {
  if (fs::is_directory(path)) return !fs::exists(path / "plant_truth.csv") && msg::isMcapFile(path / "run.mcap");
  return msg::isMcapFile(path);
}

std::vector<MetricsSample> readMcapRecording(const fs::path& path) {
  try {
    const msg::McapTopics rec(mcapFile(path));
    const auto truth = byStep<msg::PlantTruth>(rec, kTopicTruth);
    const auto status = byStep<msg::ControllerStatus>(rec, kTopicControllerStatus);
    const auto ref = byStep<msg::AttitudeReference>(rec, kTopicReference);
    const auto meas = byStep<msg::SensorSample>(rec, kTopicSensorsMeasured);
    const auto est = byStep<msg::StateEstimate>(rec, kTopicEstimate);
    std::vector<MetricsSample> out;
    for (const auto& [step, t] : truth) {
      const auto s = status.find(step);
      const auto r = ref.find(step);
      const auto m = meas.find(step);
      const auto e = est.find(step);
      if (s == status.end() || r == ref.end() || m == meas.end() || e == est.end()) continue;
      const auto& x = t.x();  // pn pe pd u v w phi theta psi p q r
      MetricsSample row;
      row.t_s = t.t_s();
      row.x1_true = Vec3(x[6], t.alpha_rad(), t.beta_rad());
      row.y_r = Vec3(r->second.phi_rad(), r->second.alpha_rad(), r->second.beta_rad());
      row.y_c = Vec3(s->second.y_c()[0], s->second.y_c()[1], s->second.y_c()[2]);
      row.xF_true << t.alpha_rad(), t.beta_rad(), x[9], x[10], x[11];
      const msg::SensorSample& y = m->second;
      row.xF_meas << y.alpha_rad(), y.beta_rad(), y.p_radps(), y.q_radps(), y.r_radps();
      for (int i = 0; i < 5; ++i) row.xF_est[i] = e->second.x_hat()[static_cast<std::size_t>(i)];
      row.surface_rad = Vec3(t.surface_rad()[0], t.surface_rad()[1], t.surface_rad()[2]);
      row.servo_rate_radps = Vec3(t.servo_rate_radps()[0], t.servo_rate_radps()[1], t.servo_rate_radps()[2]);
      row.finite = row.x1_true.allFinite() && row.y_c.allFinite() && row.xF_est.allFinite() && row.surface_rad.allFinite();
      out.push_back(row);
    }
    return out;
  } catch (const mcap::FormatError& e) {
    if (e.problem().find("cut short") == std::string::npos) throw;
    throw mcap::FormatError(e.file(), e.offset(), e.problem() + " (`fcs_record recover IN OUT` rewrites what its complete chunks hold)");
  }
}

}  // namespace fcs::sim

#include "recording.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fcs/msg/field_table.hpp"

namespace fcs::sim {
namespace {

namespace fields = fcs::msg::fields;

/// One CSV of fcs_record, of the topic type whose field table is Fields: its header must be
/// that table's names in order (then fcs_record's writer column), its rows are keyed by
/// header.step. Cells are read as doubles (strings and the writer column are not read).
template <class Fields>
class Table {
 public:
  explicit Table(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line);
    for (std::size_t c = 0; c < Fields::kSize; ++c)
      if (c >= header.size() || header[c] != Fields::kFields[c].name)
        throw std::runtime_error(path.string() + ":1: column " + std::to_string(c + 1) + " should be " +
                                 Fields::kFields[c].name + " (the fields of " + Fields::kName + ", as fcs_record writes them)" +
                                 (c < header.size() ? ", found " + header[c] : ""));
    for (int line_no = 2; std::getline(in, line); ++line_no) {
      if (line.empty()) continue;
      const std::vector<std::string> cells = split(line);
      if (cells.size() != header.size())
        throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": expected " +
                                 std::to_string(header.size()) + " columns, got " + std::to_string(cells.size()));
      std::vector<double> row(Fields::kSize, std::nan(""));
      for (std::size_t c = 0; c < Fields::kSize; ++c) {
        if (Fields::kFields[c].kind == fields::Kind::kString) continue;
        const std::string& cell = cells[c];
        char* end = nullptr;
        row[c] = std::strtod(cell.c_str(), &end);
        if (cell.empty() || *end != '\0')
          throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + " (" + Fields::kFields[c].name +
                                   "): not a number: '" + cell + "'");
      }
      rows_[static_cast<std::int64_t>(row[Fields::Index::header_step])] = std::move(row);
    }
  }

  const std::vector<double>* row(std::int64_t step) const {
    const auto it = rows_.find(step);
    return it == rows_.end() ? nullptr : &it->second;
  }
  const std::map<std::int64_t, std::vector<double>>& rows() const { return rows_; }

 private:
  /// The cells of a line (the tables read here hold no quoted cell).
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    return cells;
  }
  std::map<std::int64_t, std::vector<double>> rows_;
};

}  // namespace

std::vector<MetricsSample> readRecording(const std::filesystem::path& dir) {
  using Truth = fields::PlantTruth::Index;
  using Status = fields::ControllerStatus::Index;
  using Ref = fields::AttitudeReference::Index;
  using Meas = fields::SensorSample::Index;
  using Est = fields::StateEstimate::Index;
  const Table<fields::PlantTruth> truth(dir / "plant_truth.csv");
  const Table<fields::ControllerStatus> status(dir / "controller_status.csv");
  const Table<fields::AttitudeReference> ref(dir / "reference.csv");
  const Table<fields::SensorSample> meas(dir / "sensors_measured.csv");
  const Table<fields::StateEstimate> est(dir / "estimate.csv");
  constexpr std::size_t kPhi = 6, kP = 9;  // x = [pn pe pd u v w phi theta psi p q r]
  std::vector<MetricsSample> out;
  for (const auto& [step, t] : truth.rows()) {
    const std::vector<double>* s = status.row(step);
    const std::vector<double>* r = ref.row(step);
    const std::vector<double>* m = meas.row(step);
    const std::vector<double>* e = est.row(step);
    if (!s || !r || !m || !e) continue;
    MetricsSample row;
    row.t_s = t[Truth::t_s];
    row.x1_true = Vec3(t[Truth::x + kPhi], t[Truth::alpha_rad], t[Truth::beta_rad]);
    row.y_r = Vec3((*r)[Ref::phi_rad], (*r)[Ref::alpha_rad], (*r)[Ref::beta_rad]);
    row.y_c = Vec3((*s)[Status::y_c], (*s)[Status::y_c + 1], (*s)[Status::y_c + 2]);
    row.xF_true << t[Truth::alpha_rad], t[Truth::beta_rad], t[Truth::x + kP], t[Truth::x + kP + 1], t[Truth::x + kP + 2];
    row.xF_meas << (*m)[Meas::alpha_rad], (*m)[Meas::beta_rad], (*m)[Meas::p_radps], (*m)[Meas::q_radps],
        (*m)[Meas::r_radps];
    for (int i = 0; i < 5; ++i) row.xF_est[i] = (*e)[Est::x_hat + static_cast<std::size_t>(i)];
    row.surface_rad = Vec3(t[Truth::surface_rad], t[Truth::surface_rad + 1], t[Truth::surface_rad + 2]);
    row.servo_rate_radps =
        Vec3(t[Truth::servo_rate_radps], t[Truth::servo_rate_radps + 1], t[Truth::servo_rate_radps + 2]);
    row.finite = row.x1_true.allFinite() && row.y_c.allFinite() && row.xF_est.allFinite() && row.surface_rad.allFinite();
    out.push_back(row);
  }
  return out;
}

}  // namespace fcs::sim

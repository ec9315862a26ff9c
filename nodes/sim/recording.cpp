#include "recording.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace fcs::sim {
namespace {

/// One CSV of fcs_record: a header and rows keyed by their first column (step).
class Table {
 public:
  explicit Table(const std::filesystem::path& path) : path_(path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read " + path.string());
    std::string line;
    std::getline(in, line);
    std::stringstream hs(line);
    for (std::string cell; std::getline(hs, cell, ',');) column_[cell] = column_.size();
    for (int line_no = 2; std::getline(in, line); ++line_no) {
      std::vector<double> row;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) {
        char* end = nullptr;
        row.push_back(std::strtod(cell.c_str(), &end));
        if (end == cell.c_str())
          throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": not a number: '" + cell + "'");
      }
      if (row.size() != column_.size())
        throw std::runtime_error(path.string() + ":" + std::to_string(line_no) + ": expected " +
                                 std::to_string(column_.size()) + " columns, got " + std::to_string(row.size()));
      rows_[static_cast<std::int64_t>(row[0])] = std::move(row);
    }
  }

  const std::vector<double>* row(std::int64_t step) const {
    const auto it = rows_.find(step);
    return it == rows_.end() ? nullptr : &it->second;
  }
  std::size_t col(const std::string& name) const {
    const auto it = column_.find(name);
    if (it == column_.end()) throw std::runtime_error(path_.string() + ": no column " + name);
    return it->second;
  }
  const std::map<std::int64_t, std::vector<double>>& rows() const { return rows_; }

 private:
  std::filesystem::path path_;
  std::unordered_map<std::string, std::size_t> column_;
  std::map<std::int64_t, std::vector<double>> rows_;
};

}  // namespace

std::vector<MetricsSample> readRecording(const std::filesystem::path& dir) {
  const Table truth(dir / "plant_truth.csv"), status(dir / "controller_status.csv"), ref(dir / "reference.csv"),
      meas(dir / "sensors_measured.csv"), est(dir / "estimate.csv");
  const std::size_t t_phi = truth.col("phi"), t_alpha = truth.col("alpha_rad"), t_beta = truth.col("beta_rad"),
                    t_p = truth.col("p"), t_time = truth.col("t_s"), t_surf = truth.col("surf_a"),
                    t_rate = truth.col("servo_rate_a");
  const std::size_t s_yc = status.col("yc_phi"), r_phi = ref.col("phi_rad"), m_alpha = meas.col("alpha_rad"),
                    e_alpha = est.col("alpha");
  std::vector<MetricsSample> out;
  for (const auto& [step, t] : truth.rows()) {
    const std::vector<double>* s = status.row(step);
    const std::vector<double>* r = ref.row(step);
    const std::vector<double>* m = meas.row(step);
    const std::vector<double>* e = est.row(step);
    if (!s || !r || !m || !e) continue;
    MetricsSample row;
    row.t_s = t[t_time];
    row.x1_true = Vec3(t[t_phi], t[t_alpha], t[t_beta]);
    row.y_r = Vec3((*r)[r_phi], (*r)[r_phi + 1], (*r)[r_phi + 2]);
    row.y_c = Vec3((*s)[s_yc], (*s)[s_yc + 1], (*s)[s_yc + 2]);
    row.xF_true << t[t_alpha], t[t_beta], t[t_p], t[t_p + 1], t[t_p + 2];
    for (int i = 0; i < 5; ++i) {
      row.xF_meas[i] = (*m)[m_alpha + static_cast<std::size_t>(i)];
      row.xF_est[i] = (*e)[e_alpha + static_cast<std::size_t>(i)];
    }
    row.surface_rad = Vec3(t[t_surf], t[t_surf + 1], t[t_surf + 2]);
    row.servo_rate_radps = Vec3(t[t_rate], t[t_rate + 1], t[t_rate + 2]);
    row.finite = row.x1_true.allFinite() && row.y_c.allFinite() && row.xF_est.allFinite() && row.surface_rad.allFinite();
    out.push_back(row);
  }
  return out;
}

}  // namespace fcs::sim

#include "trace_csv.hpp"

#include <charconv>
#include <stdexcept>

namespace fcs::sim {

const char* TraceCsvWriter::header() {
  return "t_s,"
         "yr_phi_rad,yr_alpha_rad,yr_beta_rad,"
         "yc_phi_rad,yc_alpha_rad,yc_beta_rad,"
         "true_phi_rad,true_theta_rad,true_psi_rad,true_alpha_rad,true_beta_rad,"
         "true_p_radps,true_q_radps,true_r_radps,true_V_mps,true_h_m,"
         "meas_alpha_rad,meas_beta_rad,meas_p_radps,meas_q_radps,meas_r_radps,"
         "meas_phi_rad,meas_theta_rad,meas_V_mps,"
         "est_alpha_rad,est_beta_rad,est_p_radps,est_q_radps,est_r_radps,"
         "cmd_da_rad,cmd_de_rad,cmd_dr_rad,"
         "surf_da_rad,surf_de_rad,surf_dr_rad,"
         "mode,rejected,est_valid,"
         "est_bias_alpha_rad,est_bias_beta_rad,est_bias_q_radps,est_bias_r_radps,est_dphi_radps,"
         "fdi_isolated,fdi_code\n";
}

TraceCsvWriter::TraceCsvWriter(const std::filesystem::path& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write trace file " + path.string());
  // A run's trace is ~8 MB: in 1 MiB writes rather than stdio's 4 KiB (2000 system calls).
  buffer_ = std::make_unique<char[]>(kBufferBytes);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
  std::fputs(header(), file_);
}

TraceCsvWriter::~TraceCsvWriter() {
  if (file_) std::fclose(file_);
}

namespace {

/// A row's text, built with std::to_chars: doubles in their shortest form that reads back to
/// the same bits (lossless as %.17g, and several times faster than printf).
class Row {
 public:
  template <class T>
  Row& operator<<(T v) {
    if (end_ != buf_) *end_++ = ',';
    end_ = std::to_chars(end_, buf_ + sizeof buf_, v).ptr;
    return *this;
  }
  void writeTo(std::FILE* f) {
    *end_++ = '\n';
    std::fwrite(buf_, 1, static_cast<std::size_t>(end_ - buf_), f);
  }

 private:
  char buf_[1300];  // 46 fields of at most 24 characters (-2.2250738585072014e-308) and a comma each
  char* end_ = buf_;
};

}  // namespace

void TraceCsvWriter::write(const ClosedLoopSample& s) {
  const PlantTruth& t = s.truth;
  const SensorVector& y = s.measured.y;
  const Vec5& e = s.estimate.x_hat;
  const Vec3& c = s.delta_cmd;  // what the controller sent: trim in hold trim
  Row row;
  row << t.t_s << s.y_r[0] << s.y_r[1] << s.y_r[2] << s.control.y_c[0] << s.control.y_c[1] << s.control.y_c[2]
      << t.x[rb::kPhi] << t.x[rb::kTheta] << t.x[rb::kPsi] << t.alpha_rad << t.beta_rad << t.x[rb::kP] << t.x[rb::kQ]
      << t.x[rb::kR] << t.V_mps << -t.x[rb::kPd] << y[ch::kAlpha] << y[ch::kBeta] << y[ch::kP] << y[ch::kQ]
      << y[ch::kR] << y[ch::kPhi] << y[ch::kTheta] << y[ch::kV] << e[0] << e[1] << e[2] << e[3] << e[4] << c[0]
      << c[1] << c[2] << t.surface_rad[0] << t.surface_rad[1] << t.surface_rad[2] << static_cast<int>(s.mode)
      << s.rejected << (s.estimate.valid ? 1 : 0) << s.estimate.bias_hat[xf::kAlpha]
      << s.estimate.bias_hat[xf::kBeta] << s.estimate.bias_hat[xf::kQ] << s.estimate.bias_hat[xf::kR]
      << s.estimate.phi_model_error_hat_radps << static_cast<int>(s.estimate.isolated)
      << isolationCode(s.estimate.isolated, s.estimate.isolation_cause);
  row.writeTo(file_);
}

void TraceCsvWriter::close() {
  if (!file_) return;
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw std::runtime_error("error writing trace file " + path_.string());
}

}  // namespace fcs::sim

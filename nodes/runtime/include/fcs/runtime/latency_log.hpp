#pragma once
// Preallocated sample buffer for latency figures: record() never allocates
// (samples beyond the capacity are counted, not stored); percentiles are
// computed once, at the end of a run.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

namespace fcs::runtime {

class LatencyLog {
 public:
  explicit LatencyLog(std::size_t capacity) : samples_(capacity) {}

  /// One writer thread.
  void record(std::int64_t ns) {
    const std::size_t i = n_.load(std::memory_order_relaxed);
    if (i < samples_.size()) {
      samples_[i] = ns;
      n_.store(i + 1, std::memory_order_release);
    } else {
      dropped_.fetch_add(1, std::memory_order_relaxed);
    }
  }

  /// Writes the stored samples, one per line in microseconds, for histograms (bench/);
  /// call after the writer stopped. Returns false if the file cannot be written.
  bool write(const std::string& path) const {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return false;
    for (std::size_t i = 0; i < n_.load(); ++i) std::fprintf(f, "%.3f\n", static_cast<double>(samples_[i]) * 1e-3);
    return std::fclose(f) == 0;
  }

  /// "p50 12.3 us, p99 45.6 us, max 78.9 us (n 4000)"; call after the writer stopped.
  std::string summary() const {
    std::vector<std::int64_t> v(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(n_.load()));
    if (v.empty()) return "no samples";
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]) * 1e-3; };
    char buf[160];
    std::snprintf(buf, sizeof buf, "p50 %.1f us, p99 %.1f us, max %.1f us (n %zu%s)", at(0.5), at(0.99), at(1.0),
                  v.size(), dropped_.load() ? ", more not stored" : "");
    return buf;
  }

 private:
  std::vector<std::int64_t> samples_;
  std::atomic<std::size_t> n_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

}  // namespace fcs::runtime

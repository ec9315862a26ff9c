// The floor for executor lateness: a bare 200 Hz clock_nanosleep(TIMER_ABSTIME)
// loop, scheduled as the node executor is (SCHED_FIFO 80 + mlockall when
// permitted, or SCHED_OTHER), doing nothing else.
//   fcs_bare_sleep_loop SECONDS [fifo|other] [SAMPLES_FILE]
//   -> "bare loop lateness: p50 .. us, p99 .. us, max .. us (n .., SCHED_..)";
//      SAMPLES_FILE gets every lateness in us, one per line.
// SIGTERM/SIGINT end the loop early; what was measured until then is reported
// (bench/scale_bench.py stops it when the sets it runs beside are done).
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {
volatile sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 20.0;
  const char* sched = argc > 2 ? argv[2] : "fifo";
  if (!(seconds > 0.0 && seconds <= 3600.0) || (std::strcmp(sched, "fifo") != 0 && std::strcmp(sched, "other") != 0)) {
    std::fprintf(stderr, "usage: fcs_bare_sleep_loop SECONDS [fifo|other] [SAMPLES_FILE] (0 < SECONDS <= 3600)\n");
    return 2;
  }
  bool fifo = false;
  if (std::strcmp(sched, "fifo") == 0) {
    sched_param p{};
    p.sched_priority = 80;
    fifo = sched_setscheduler(0, SCHED_FIFO, &p) == 0;
    mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT);
  }
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const long period = 5000000;
  std::size_t n = static_cast<std::size_t>(seconds * 200.0);
  std::vector<long> lateness(n);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  for (std::size_t i = 0; i < n; ++i) {
    next.tv_nsec += period;
    if (next.tv_nsec >= 1000000000L) {
      next.tv_nsec -= 1000000000L;
      ++next.tv_sec;
    }
    if (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) != 0 || g_stop) {
      n = i;  // interrupted: this deadline was not waited for
      lateness.resize(n);
      break;
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    lateness[i] = (now.tv_sec - next.tv_sec) * 1000000000L + (now.tv_nsec - next.tv_nsec);
  }
  if (argc > 3) {
    std::FILE* f = std::fopen(argv[3], "w");
    if (!f) {
      std::fprintf(stderr, "fcs_bare_sleep_loop: cannot write %s\n", argv[3]);
      return 1;
    }
    for (long v : lateness) std::fprintf(f, "%.3f\n", static_cast<double>(v) * 1e-3);
    std::fclose(f);
  }
  if (n == 0) {
    std::printf("bare loop lateness: no wake-up (stopped before the first deadline)\n");
    return 0;
  }
  std::sort(lateness.begin(), lateness.end());
  const auto at = [&](double q) { return static_cast<double>(lateness[static_cast<std::size_t>(q * static_cast<double>(n - 1))]) * 1e-3; };
  std::printf("bare loop lateness: p50 %.1f us, p99 %.1f us, max %.1f us (n %zu, %s)\n", at(0.5), at(0.99), at(1.0), n,
              fifo ? "SCHED_FIFO" : "SCHED_OTHER");
  return 0;
}

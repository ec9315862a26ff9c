#include "fcs/runtime/teardown_watchdog.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

namespace fcs::runtime {
namespace {
std::atomic<int> g_exit_code{0};
std::once_flag g_armed;
}  // namespace

void armTeardownWatchdog(double limit_s, int rc) {
  g_exit_code.store(rc);
  std::call_once(g_armed, [limit_s] {
    std::thread([limit_s] {
      std::this_thread::sleep_for(std::chrono::duration<double>(limit_s));
      const int code = g_exit_code.load();
      std::fprintf(stderr,
                   "teardown watchdog: the DDS teardown did not end within %.1f s of the run's end; "
                   "exiting %d without it\n",
                   limit_s, code);
      std::fflush(stderr);
      std::_Exit(code);  // no destructors, no atexit: those are what hung
    }).detach();
  });
}

}  // namespace fcs::runtime

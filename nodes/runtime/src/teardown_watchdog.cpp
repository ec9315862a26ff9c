#include "fcs/runtime/teardown_watchdog.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace fcs::runtime {

void armTeardownWatchdog(double limit_s, int rc) {
  std::thread([limit_s, rc] {
    std::this_thread::sleep_for(std::chrono::duration<double>(limit_s));
    std::fprintf(stderr,
                 "teardown watchdog: the DDS teardown did not end within %.1f s of the run's end; "
                 "exiting %d without it\n",
                 limit_s, rc);
    std::fflush(stderr);
    std::_Exit(rc);  // no destructors, no atexit: those are what hung
  }).detach();
}

}  // namespace fcs::runtime

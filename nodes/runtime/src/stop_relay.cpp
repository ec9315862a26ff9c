#include "fcs/runtime/stop_relay.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace fcs::runtime {
namespace {

std::atomic<int> g_write_fd{-1};  // the pipe's write end, for the signal handler
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads it");

struct Registry {
  std::mutex mutex;
  std::vector<Wakeup*> wakeups;
  bool stopping = false;  // a request came: a Wakeup registered later is interrupted at once
};

// Never destroyed: the detached relay thread may still use it while the process exits.
Registry& registry() {
  static auto* r = new Registry;
  return *r;
}

void relay(int read_fd) {
  char buf[64];
  for (;;) {
    const ssize_t n = ::read(read_fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.stopping = true;
    for (Wakeup* w : r.wakeups) w->interrupt();
  }
}

}  // namespace

void startStopRelay() {
  static std::once_flag once;
  std::call_once(once, [] {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::system_error(errno, std::generic_category(), "stop relay: pipe2");
    // The handler's end never blocks: a full pipe already holds a request.
    ::fcntl(fds[1], F_SETFL, ::fcntl(fds[1], F_GETFL) | O_NONBLOCK);
    std::thread(relay, fds[0]).detach();
    g_write_fd.store(fds[1]);
  });
}

void relayStopRequest() noexcept {
  const int fd = g_write_fd.load();
  if (fd < 0) return;
  const char byte = 1;
  [[maybe_unused]] const ssize_t n = ::write(fd, &byte, 1);
}

StopSubscription::StopSubscription(Wakeup& wakeup) : wakeup_(wakeup) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.wakeups.push_back(&wakeup_);
  if (r.stopping) wakeup_.interrupt();
}

StopSubscription::~StopSubscription() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.wakeups.erase(std::remove(r.wakeups.begin(), r.wakeups.end(), &wakeup_), r.wakeups.end());
}

}  // namespace fcs::runtime

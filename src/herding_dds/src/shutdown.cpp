#include "herding_dds/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

namespace herding_dds {
namespace {
sigset_t shutdown_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}
std::atomic<bool> g_exiting{false};
}  // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = shutdown_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // inherited by every thread made from now on
  thread_ = std::thread([this, set] {
    int sig = 0;
    while (sigwait(&set, &sig) == 0) {
      if (g_exiting.load()) return;
      fire(sig);
    }
  });
}

ShutdownSignal::~ShutdownSignal() {
  g_exiting.store(true);
  // Wakes the sigwait above (SIGTERM is blocked in that thread), it does not kill the thread.
  pthread_kill(thread_.native_handle(), SIGTERM);  // NOLINT(bugprone-bad-signal-to-kill-thread)
  thread_.join();
  g_exiting.store(false);
}

void ShutdownSignal::on_shutdown(std::function<void()> callback) {
  std::lock_guard<std::mutex> lock(mutex_);
  callbacks_.push_back(std::move(callback));
}

void ShutdownSignal::request() { fire(0); }

void ShutdownSignal::fire(int signal_number) {
  signal_.store(signal_number);
  requested_.store(true);
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& callback : callbacks_) callback();
}

}  // namespace herding_dds

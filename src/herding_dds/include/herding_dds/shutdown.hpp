#pragma once
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace herding_dds {

// Turns SIGINT/SIGTERM into an orderly shutdown. Construct it first in main(), before any DDS
// entity exists: it blocks those signals in every thread created afterwards and waits for them
// on a thread of its own, which sets requested() and runs the registered callbacks (typically
// WaitSet::wake), outside signal context.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  bool requested() const { return requested_.load(); }
  int signal_number() const { return signal_.load(); }
  void on_shutdown(std::function<void()> callback);
  // Requests shutdown from inside the program, as a signal would.
  void request();

 private:
  void fire(int signal_number);

  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::vector<std::function<void()>> callbacks_;
  std::thread thread_;
};

}  // namespace herding_dds

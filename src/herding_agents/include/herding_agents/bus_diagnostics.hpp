// Counters of dropped bus input, and warnings about it at most once per interval per kind.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace herding_agents {

class BusDiagnostics {
 public:
  using Sink = std::function<void(const std::string& line)>;
  // `interval_s`: at most one warning per kind in that time; later ones are counted and the
  // next printed warning says how many were suppressed. Default sink: stderr.
  explicit BusDiagnostics(double interval_s = 1.0, Sink sink = {});

  // Counts one event of `kind` (e.g. "world_state.nan_pose") and warns if allowed.
  void drop(const std::string& kind, const std::string& detail);
  // Informational line (not rate limited, not counted), e.g. a peer leaving.
  void info(const std::string& line);

  std::uint64_t count(const std::string& kind) const;
  std::uint64_t total() const;
  std::map<std::string, std::uint64_t> counts() const;
  // "kind=n kind=n ..." for the exit summary.
  std::string summary() const;
  // Forgets every count (a reused process's next episode counts from zero).
  void reset();

 private:
  struct Kind {
    std::uint64_t count = 0;
    std::uint64_t suppressed = 0;
    std::chrono::steady_clock::time_point last{};
    bool warned = false;
  };
  double interval_s_;
  Sink sink_;
  mutable std::mutex mutex_;
  std::map<std::string, Kind> kinds_;
};

}  // namespace herding_agents

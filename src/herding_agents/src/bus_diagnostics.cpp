#include "herding_agents/bus_diagnostics.hpp"

#include <cstdio>
#include <sstream>

namespace herding_agents {

BusDiagnostics::BusDiagnostics(double interval_s, Sink sink)
    : interval_s_(interval_s), sink_(std::move(sink)) {
  if (!sink_) {
    sink_ = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  }
}

void BusDiagnostics::drop(const std::string& kind, const std::string& detail) {
  std::string line;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Kind& k = kinds_[kind];
    ++k.count;
    const auto now = std::chrono::steady_clock::now();
    if (k.warned && std::chrono::duration<double>(now - k.last).count() < interval_s_) {
      ++k.suppressed;
      return;
    }
    std::ostringstream s;
    s << "[warn] dropped bad bus input (" << kind << ", total " << k.count << "): " << detail;
    if (k.suppressed > 0) s << " (" << k.suppressed << " similar suppressed)";
    line = s.str();
    k.suppressed = 0;
    k.last = now;
    k.warned = true;
  }
  sink_(line);
}

void BusDiagnostics::info(const std::string& line) { sink_(line); }

void BusDiagnostics::reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  kinds_.clear();
}

std::uint64_t BusDiagnostics::count(const std::string& kind) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = kinds_.find(kind);
  return it == kinds_.end() ? 0 : it->second.count;
}

std::uint64_t BusDiagnostics::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t n = 0;
  for (const auto& kv : kinds_) n += kv.second.count;
  return n;
}

std::map<std::string, std::uint64_t> BusDiagnostics::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::map<std::string, std::uint64_t> out;
  for (const auto& kv : kinds_) out[kv.first] = kv.second.count;
  return out;
}

std::string BusDiagnostics::summary() const {
  std::ostringstream s;
  for (const auto& [kind, n] : counts()) s << (s.tellp() > 0 ? " " : "") << kind << "=" << n;
  return s.str();
}

}  // namespace herding_agents

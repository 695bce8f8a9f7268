// What tests read back from the folders episodes and batches leave: a file's text, every
// summary.json under a folder, and a summary's result without what depends on the machine's
// speed and load, for comparing runs that must agree (reused against fresh processes).
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace herding_testing {

// The whole file as text, empty if it cannot be opened.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Every summary.json below `dir`, sorted (none if `dir` does not exist).
inline std::vector<std::filesystem::path> summaries(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().filename() == "summary.json") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A summary without what depends on the machine's speed: timing, and the bus counters in
// `faults`, which count late re-sends and the like and vary from run to run with the load
// whatever the processes (seen in CI: 2 stale commands in a fresh-process episode, whose
// trajectories were identical). Whether a fault degraded the episode (`degraded`) is kept.
inline nlohmann::json result_fields(const std::filesystem::path& summary) {
  nlohmann::json j = nlohmann::json::parse(read_text(summary));
  for (const char* k : {"cpu_s", "realtime_factor", "wall_phases_s", "wall_time_s", "faults"}) {
    j.erase(k);
  }
  return j;
}

}  // namespace herding_testing

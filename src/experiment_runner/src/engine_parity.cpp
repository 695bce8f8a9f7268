#include "engine_parity.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "inproc_episode.hpp"

namespace experiment_runner {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What describes how an episode was run, not what happened in it; `memory`, the memory
// base's statistics, which only the in-process engine reports (its decisions are compared);
// and `faults`, the bus's counters (a join's commands for a robot not yet spawned, samples
// refused), which only DDS has. A fault that changes what happens shows in the rest, and
// `degraded` is compared.
const std::set<std::string>& run_keys() {
  static const std::set<std::string> keys = {
      "mode",  "engine",        "wall_time_s", "realtime_factor",
      "cpu_s", "wall_phases_s", "memory",      "faults"};
  return keys;
}

void compare_json(const std::string& path, const nlohmann::json& a, const nlohmann::json& b,
                  std::vector<std::string>* out, std::size_t limit) {
  if (out->size() >= limit) return;
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (auto it = a.begin(); it != a.end(); ++it) keys.insert(it.key());
    for (auto it = b.begin(); it != b.end(); ++it) keys.insert(it.key());
    for (const auto& k : keys) {
      if (path.empty() && run_keys().count(k)) continue;
      const std::string sub = path.empty() ? k : path + "." + k;
      if (!a.contains(k) || !b.contains(k)) {
        out->push_back("summary.json: " + sub + ": only in " +
                       (a.contains(k) ? "first" : "second"));
      } else {
        compare_json(sub, a[k], b[k], out, limit);
      }
      if (out->size() >= limit) return;
    }
    return;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      compare_json(path + "[" + std::to_string(i) + "]", a[i], b[i], out, limit);
    }
    return;
  }
  if (a != b) out->push_back("summary.json: " + path + ": " + a.dump() + " vs " + b.dump());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

std::vector<std::string> compare_episode_results(const std::string& dir_a, const std::string& dir_b,
                                                 std::size_t limit) {
  std::vector<std::string> out;
  compare_json("", nlohmann::json::parse(read_text(dir_a + "/summary.json")),
               nlohmann::json::parse(read_text(dir_b + "/summary.json")), &out, limit);
  const auto a = lines_of(read_text(dir_a + "/trajectories.csv"));
  const auto b = lines_of(read_text(dir_b + "/trajectories.csv"));
  for (std::size_t i = 0; i < std::max(a.size(), b.size()) && out.size() < limit; ++i) {
    const std::string la = i < a.size() ? a[i] : "<none>";
    const std::string lb = i < b.size() ? b[i] : "<none>";
    if (la != lb) {
      out.push_back("trajectories.csv: line " + std::to_string(i + 1) + ": " + la + " vs " + lb);
    }
  }
  return out;
}

ParityResult check_engine_parity(const EpisodePlan& planned, const std::string& out_dir,
                                 const DdsEpisodeOptions& dds) {
  EpisodePlan plan = planned;
  plan.engine = "ode";
  plan.realtime = false;
  ParityResult r;
  r.seed = plan.seeds.episode;
  r.strategy = plan.strategy.name;
  const std::string dir = out_dir + "/" + r.strategy + "_seed" + std::to_string(r.seed);
  InprocEpisodeOptions in;
  in.out_dir = dir + "/inproc";
  in.stall_timeout_s = dds.stall_timeout_s;  // one stall limit for both engines
  r.inproc = run_inproc_episode(plan, in).outcome;
  DdsEpisodeOptions d = dds;
  d.out_dir = dir + "/dds";
  r.dds = run_dds_episode(plan, d).outcome;
  if (ended_by_fault(r.inproc) || ended_by_fault(r.dds)) {
    r.differences = compare_fault_endings(in.out_dir, d.out_dir);
    for (auto& difference : r.differences) difference += " (see " + dir + ")";
    return r;
  }
  r.differences = compare_episode_results(in.out_dir, d.out_dir);
  return r;
}

bool ended_by_fault(Outcome o) { return o != Outcome::kSuccess && o != Outcome::kTimeLimit; }

std::vector<std::string> compare_fault_endings(const std::string& dir_a, const std::string& dir_b) {
  const auto a = nlohmann::json::parse(read_text(dir_a + "/summary.json"));
  const auto b = nlohmann::json::parse(read_text(dir_b + "/summary.json"));
  std::vector<std::string> out;
  for (const char* key : {"outcome", "reason", "degraded", "degraded_by"}) {
    if (a.value(key, nlohmann::json()) != b.value(key, nlohmann::json())) {
      out.push_back(std::string("summary.json: ") + key + ": " +
                    a.value(key, nlohmann::json()).dump() + " vs " +
                    b.value(key, nlohmann::json()).dump());
    }
  }
  // The fault that ended the episode is counted by both (the bus's own counters are DDS's).
  const nlohmann::json none = nlohmann::json::object();
  for (const char* kind : {"controller_exception", "agent_killed"}) {
    const bool in_a = a.value("faults", none).contains(kind);
    const bool in_b = b.value("faults", none).contains(kind);
    if (in_a != in_b) {
      out.push_back(std::string("summary.json: faults.") + kind + ": only in " +
                    (in_a ? "first" : "second"));
    }
  }
  return out;
}

}  // namespace experiment_runner

#include "episode_report.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <vector>

namespace experiment_runner {

namespace {

using nlohmann::json;

// Beyond this many robots or phases, counts and ranges instead of lists.
constexpr std::size_t kListed = 8;

// snprintf into a string: the report's numbers keep the fixed decimals of summary lines.
template <typename... Args>
std::string format(const char* f, Args... args) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), f, args...);
  return buf;
}

void outcome_lines(const json& s, std::ostringstream& o) {
  o << "== " << s["scenario"].get<std::string>() << "  seed " << s["seed"] << "  strategy "
    << s["strategy"].get<std::string>() << "  (" << s["mode"].get<std::string>() << ")\n";
  o << "outcome: " << s["outcome"].get<std::string>();
  if (!s["time_to_herd_s"].is_null()) {
    o << format("  time to herd %.2f s", s["time_to_herd_s"].get<double>());
  }
  o << format("  (sim %.2f s, %llu ticks)\n", s["sim_time_s"].get<double>(),
              static_cast<unsigned long long>(s["ticks"].get<std::uint64_t>()));
  if (!s["reason"].get<std::string>().empty()) {
    o << "reason: " << s["reason"].get<std::string>() << "\n";
  }
  if (s.value("degraded", false)) {
    o << "DEGRADED (not a plain result):";
    for (const auto& why : s.value("degraded_by", json::array()))
      o << " " << why.get<std::string>();
    o << "\n";
  }
}

// What a reader must not miss: lost ticks, stalls, dog failures and who took over, faults.
void warning_lines(const json& s, std::ostringstream& o) {
  const auto missing = s["missing_ticks"].get<std::uint64_t>();
  if (missing > 0) {
    const auto& ranges = s["missing_tick_ranges"];
    o << "WARNING: " << missing << " world state(s) never reached the runner (ticks";
    for (std::size_t i = 0; i < ranges.size() && i < 4; ++i) {
      const auto first = ranges[i][0].get<std::uint64_t>(),
                 last = ranges[i][1].get<std::uint64_t>();
      o << (i ? ", " : " ") << first;
      if (last != first) o << "-" << last;
    }
    o << (ranges.size() > 4 ? ", ..." : "")
      << "): the record and the judging lack them (summary.json missing_tick_ranges)\n";
  }
  if (s.value("missing_signals", 0) > 0) {
    o << "WARNING: " << s["missing_signals"].get<std::uint64_t>()
      << " dog signal(s) never reached the runner (events.jsonl signals_missing): allocation "
         "figures lack them\n";
  }
  if (s["stalled_s"].get<double>() > 0.0) {
    o << format("stalled: %.2f s (longest %.2f s) with every dog still while sheep were out\n",
                s["stalled_s"].get<double>(), s["stalled_longest_s"].get<double>());
  }
  for (const auto& f : s["reallocations_after_failure"]) {
    o << format("%s failed at %.2f s: ", f["dog"].get<std::string>().c_str(),
                f["failed_s"].get<double>());
    o << (f["first_reallocation_after_s"].is_null()
              ? std::string("no other dog took a sheep after it\n")
              : format("first reallocation by another dog %.2f s later\n",
                       f["first_reallocation_after_s"].get<double>()));
  }
  // Samples refused from the bus (forged, flooded, oversize): judged without them, but a flood
  // also costs time, which shows as missing ticks or signals if it cost any.
  std::uint64_t refused = 0;
  for (const auto& [kind, n] : s["faults"].items()) {
    if (kind.rfind("rejected.", 0) == 0) refused += n.get<std::uint64_t>();
  }
  if (refused > 0) {
    o << "refused " << refused
      << " bus sample(s) not of this episode (faults rejected.*): judged without them\n";
  }
  if (!s["faults"].empty()) {
    o << (s["degraded"].get<bool>() ? "DEGRADED, faults:" : "faults:");
    for (const auto& [kind, n] : s["faults"].items()) o << " " << kind << "=" << n;
    o << "\n";
  }
}

void sheep_line(const json& sheep, std::ostringstream& o) {
  o << "sheep:";
  if (sheep.size() <= kListed) {
    for (const auto& [name, v] : sheep.items()) {
      o << "  " << name << " ";
      o << (v["first_entry_s"].is_null()
                ? std::string("never in")
                : format("in at %.2f s", v["first_entry_s"].get<double>()));
    }
    return;
  }
  std::vector<double> entries;
  std::vector<std::string> never;
  for (const auto& [name, v] : sheep.items()) {
    if (v["first_entry_s"].is_null()) {
      never.push_back(name);
    } else {
      entries.push_back(v["first_entry_s"].get<double>());
    }
  }
  o << format("  %zu sheep, %zu in", sheep.size(), entries.size());
  if (!entries.empty()) {
    o << format(" (first at %.2f s, last at %.2f s)",
                *std::min_element(entries.begin(), entries.end()),
                *std::max_element(entries.begin(), entries.end()));
  }
  if (!never.empty()) {
    o << ", " << never.size() << " never in:";
    for (std::size_t i = 0; i < never.size() && i < kListed; ++i) o << " " << never[i];
    if (never.size() > kListed) o << " ...";
  }
}

void dogs_line(const json& dogs, std::ostringstream& o) {
  o << "\ndogs: ";
  if (dogs.size() <= kListed) {
    for (const auto& [name, v] : dogs.items()) {
      o << format("  %s %.2f m, %d switches", name.c_str(), v["path_length_m"].get<double>(),
                  v["allocation_switches"].get<int>());
    }
    return;
  }
  double lo = 1e300, hi = 0.0;
  int switches = 0;
  for (const auto& [name, v] : dogs.items()) {
    lo = std::min(lo, v["path_length_m"].get<double>());
    hi = std::max(hi, v["path_length_m"].get<double>());
    switches += v["allocation_switches"].get<int>();
  }
  o << format("  %zu dogs, paths %.2f-%.2f m, %d switches in all", dogs.size(), lo, hi, switches);
}

void phases_line(const json& phases, std::ostringstream& o) {
  o << "\nphases:";
  const auto phase = [&](const json& p) {
    o << format("  %s %.2f-%.2f s", p["phase"].get<std::string>().c_str(),
                p["start_s"].get<double>(), p["end_s"].get<double>());
  };
  if (phases.size() <= kListed) {
    for (const auto& p : phases) phase(p);
  } else {
    for (std::size_t i = 0; i < 3; ++i) phase(phases[i]);
    o << "  ... (" << phases.size() - 5 << " more)";
    for (std::size_t i = phases.size() - 2; i < phases.size(); ++i) phase(phases[i]);
  }
  o << "\n";
}

}  // namespace

std::string episode_text_summary(const nlohmann::json& s) {
  std::ostringstream o;
  outcome_lines(s, o);
  warning_lines(s, o);
  sheep_line(s["sheep"], o);
  dogs_line(s["dogs"], o);
  o << "\nborder contacts: " << s["border_contacts_total"];
  phases_line(s["phases"], o);
  return o.str();
}

}  // namespace experiment_runner

#include "experiment_runner/batch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "experiment_runner/job_domains.hpp"
#include "experiment_runner/process_supervisor.hpp"
#include "experiment_runner/result_writer.hpp"
#include "herding_dds/domain_config.hpp"

namespace experiment_runner {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

WilsonInterval wilson_interval(std::size_t k, std::size_t n, double z) {
  if (n == 0) return {0.0, 1.0};
  const double p = static_cast<double>(k) / static_cast<double>(n);
  const double nn = static_cast<double>(n);
  const double denom = 1.0 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

namespace {
std::string format_duration(double s) {
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof(buf), "%dh%02dm", int(s / 3600), int(std::fmod(s, 3600) / 60));
  else if (s >= 60)
    std::snprintf(buf, sizeof(buf), "%dm%02ds", int(s / 60), int(std::fmod(s, 60)));
  else
    std::snprintf(buf, sizeof(buf), "%.0fs", s);
  return buf;
}
void progress_bar(std::size_t done, std::size_t total, double elapsed_s, std::size_t ran) {
  const int width = 30;
  const double f = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int fill = static_cast<int>(f * width);
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar.resize(width, '.');
  const double rate = elapsed_s > 0 ? static_cast<double>(ran) / elapsed_s : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  std::fprintf(stderr, "\r[%s] %zu/%zu  %.1f ep/s  ETA %s   ", bar.c_str(), done, total, rate,
               rate > 0 ? format_duration(eta).c_str() : "?");
  std::fflush(stderr);
}

// An episode stopped by Ctrl-C keeps a partial summary with this outcome: not an experiment
// result, so resume runs it again and merge leaves it out.
bool interrupted_episode(const nlohmann::json& summary) {
  return summary.value("outcome", "") == "interrupted";
}

// True when the episode's summary.json holds a result. A missing, unreadable or interrupted
// summary means the episode has to run (again).
bool finished_episode(const std::string& summary_path) {
  std::ifstream in(summary_path);
  if (!in) return false;
  try {
    nlohmann::json j;
    in >> j;
    return j.contains("outcome") && j["outcome"].is_string() && !interrupted_episode(j);
  } catch (const std::exception&) {
    return false;
  }
}
}  // namespace

BatchReport run_batch(const BatchOptions& o) {
  const auto start = Clock::now();
  BatchReport rep;
  struct Item {
    std::string strategy;
    std::uint64_t seed;
    std::string dir;
    int domain_id = -1;  // DDS episodes: the domain it holds while it runs
  };
  std::vector<Item> todo;
  std::size_t index = 0;
  for (std::uint64_t k = 0; k < o.seeds; ++k) {
    for (const auto& st : o.strategies) {
      const std::size_t i = index++;
      if (static_cast<int>(i % static_cast<std::size_t>(o.shard_count)) != o.shard_index) continue;
      const std::uint64_t seed = o.first_seed + k;
      const std::string dir = o.out_dir + "/episodes/" + st + "/seed_" + std::to_string(seed);
      ++rep.planned;
      if (finished_episode(dir + "/summary.json")) {
        ++rep.skipped;  // resumable: finished before
        continue;
      }
      todo.push_back({st, seed, dir});
    }
  }
  fs::create_directories(o.out_dir + "/episodes");
  // DDS episodes of parallel jobs must not share a domain: ROS_DOMAIN_ID .. + jobs - 1, each
  // held by one running episode (before any child starts: a bad range starts nothing).
  std::optional<JobDomains> domains;
  if (!o.inproc) domains.emplace(herding_dds::domain_id_from_environment(), o.jobs);
  ProcessSupervisor sup;
  std::size_t next = 0, done = rep.skipped;
  std::map<std::string, Item> running;  // child name -> item
  if (o.progress) progress_bar(done, rep.planned, 0.0, 0);
  while (next < todo.size() || sup.running() > 0) {
    if (o.interrupted()) {
      rep.interrupted = true;
      // An episode stopped here leaves no summary.json or one that says "interrupted" (Ctrl-C
      // keeps partial results): either way resume runs it again.
      sup.stop_all(2.0);
      break;
    }
    while (next < todo.size() && static_cast<int>(sup.running()) < o.jobs) {
      Item it = todo[next++];
      fs::create_directories(it.dir);
      std::vector<std::string> argv = {
          o.self_exe,  "run",   o.scenario_path, "--seed",  std::to_string(it.seed), "--strategy",
          it.strategy, "--out", it.dir,          "--quiet", "--no-figures"};
      if (o.start_jitter_m >= 0) {
        argv.push_back("--start-jitter-m");
        argv.push_back(std::to_string(o.start_jitter_m));
      }
      if (o.inproc) {
        argv.push_back("--inproc");
        argv.push_back("--no-trajectories");
        if (!o.engine.empty()) {
          argv.push_back("--engine");
          argv.push_back(o.engine);
        }
      }
      const std::string name = it.strategy + "/" + std::to_string(it.seed);
      std::map<std::string, std::string> env;
      if (domains) {
        it.domain_id = domains->acquire();
        env["ROS_DOMAIN_ID"] = std::to_string(it.domain_id);
      }
      try {
        sup.start(name, argv, it.dir + "/run.log", env);
        running[name] = it;
      } catch (const std::exception& e) {
        if (domains) domains->release(it.domain_id);
        std::cerr << "\nexperiment_runner batch: " << e.what() << "\n";
        ++rep.failed_to_run;
      }
    }
    for (const auto& exit : sup.poll()) {
      ++done;
      ++rep.ran;
      const Item it = running[exit.name];
      running.erase(exit.name);
      if (domains) domains->release(it.domain_id);
      if (!fs::exists(it.dir + "/summary.json")) {
        ++rep.failed_to_run;
        std::cerr << "\nexperiment_runner batch: episode " << exit.name
                  << " left no summary: " << exit.describe() << " (see " << it.dir << "/run.log)\n";
      }
    }
    if (o.progress)
      progress_bar(done, rep.planned, std::chrono::duration<double>(Clock::now() - start).count(),
                   rep.ran);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (o.progress) std::fprintf(stderr, "\n");
  rep.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return rep;
}

nlohmann::json merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir) {
  struct Cell {
    std::size_t n = 0, success = 0;
    std::vector<double> herd_s, path_m, border, switches;
  };
  std::map<std::string, Cell> cells;
  std::string scenario;
  std::ostringstream episodes_csv;
  episodes_csv << "strategy,seed,outcome,time_to_herd_s,dog_path_length_total_m,"
                  "border_contacts_total,allocation_switches_total,sim_time_s,wall_time_s\n";
  std::set<std::pair<std::string, std::uint64_t>> seen;
  for (const auto& d : dirs) {
    const fs::path root = fs::path(d) / "episodes";
    if (!fs::exists(root)) continue;
    for (const auto& sdir : fs::directory_iterator(root)) {
      if (!sdir.is_directory()) continue;
      for (const auto& ep : fs::directory_iterator(sdir.path())) {
        const fs::path f = ep.path() / "summary.json";
        if (!fs::exists(f)) continue;
        std::ifstream in(f);
        nlohmann::json j;
        try {
          in >> j;
        } catch (const std::exception& e) {
          throw std::runtime_error(f.string() + ": " + e.what());
        }
        const std::string st = j.value("strategy", sdir.path().filename().string());
        const std::uint64_t seed = j.value("seed", 0ull);
        if (!seen.insert({st, seed}).second) continue;  // shards overlapping: count once
        scenario = j.value("scenario", scenario);
        const std::string outcome = j.value("outcome", "error");
        if (interrupted_episode(j)) continue;
        Cell& c = cells[st];
        ++c.n;
        const bool ok = outcome == "success";
        if (ok) {
          ++c.success;
          c.herd_s.push_back(j["time_to_herd_s"].get<double>());
        }
        c.path_m.push_back(j.value("dog_path_length_total_m", 0.0));
        c.border.push_back(j.value("border_contacts_total", 0.0));
        c.switches.push_back(j.value("allocation_switches_total", 0.0));
        episodes_csv << st << "," << seed << "," << outcome << ","
                     << (ok ? std::to_string(j["time_to_herd_s"].get<double>()) : "") << ","
                     << j.value("dog_path_length_total_m", 0.0) << ","
                     << j.value("border_contacts_total", 0) << ","
                     << j.value("allocation_switches_total", 0) << "," << j.value("sim_time_s", 0.0)
                     << "," << j.value("wall_time_s", 0.0) << "\n";
      }
    }
  }
  if (cells.empty()) throw std::runtime_error("merge: no episode summary found");
  nlohmann::json res;
  res["scenario"] = scenario;
  res["strategies"] = nlohmann::json::object();
  std::ostringstream csv;
  csv << "strategy,episodes,successes,success_rate,wilson_low,wilson_high,herd_median_s,"
         "herd_q25_s,herd_q75_s,path_median_m,path_q25_m,path_q75_m,border_mean,switches_mean\n";
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  for (const auto& [st, c] : cells) {
    const auto w = wilson_interval(c.success, c.n);
    nlohmann::json j = {{"episodes", c.n},
                        {"successes", c.success},
                        {"success_rate", static_cast<double>(c.success) / static_cast<double>(c.n)},
                        {"wilson95", {w.low, w.high}},
                        {"time_to_herd_s",
                         {{"median", num(quantile(c.herd_s, 0.5))},
                          {"q25", num(quantile(c.herd_s, 0.25))},
                          {"q75", num(quantile(c.herd_s, 0.75))},
                          {"values", c.herd_s}}},
                        {"dog_path_length_m",
                         {{"median", num(quantile(c.path_m, 0.5))},
                          {"q25", num(quantile(c.path_m, 0.25))},
                          {"q75", num(quantile(c.path_m, 0.75))}}},
                        {"border_contacts_mean", mean(c.border)},
                        {"allocation_switches_mean", mean(c.switches)}};
    res["strategies"][st] = j;
    csv << st << "," << c.n << "," << c.success << "," << j["success_rate"].get<double>() << ","
        << w.low << "," << w.high << "," << quantile(c.herd_s, 0.5) << ","
        << quantile(c.herd_s, 0.25) << "," << quantile(c.herd_s, 0.75) << ","
        << quantile(c.path_m, 0.5) << "," << quantile(c.path_m, 0.25) << ","
        << quantile(c.path_m, 0.75) << "," << mean(c.border) << "," << mean(c.switches) << "\n";
  }
  fs::create_directories(out_dir);
  write_file_atomic(out_dir + "/episodes.csv", episodes_csv.str());
  write_file_atomic(out_dir + "/table.csv", csv.str());
  write_file_atomic(out_dir + "/table.md", results_table_markdown(res));
  write_file_atomic(out_dir + "/results.json", res.dump(2) + "\n");
  return res;
}

std::string results_table_markdown(const nlohmann::json& res) {
  std::ostringstream o;
  char buf[512];
  o << "| strategy | episodes | success | 95% Wilson | time to herd median [IQR] (s) | dog path "
       "median [IQR] (m) | border contacts (mean) | allocation switches (mean) |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  auto f = [](const nlohmann::json& v) {
    char b[32];
    if (v.is_null()) return std::string("-");
    std::snprintf(b, sizeof(b), "%.1f", v.get<double>());
    return std::string(b);
  };
  for (const auto& [st, j] : res["strategies"].items()) {
    std::snprintf(
        buf, sizeof(buf),
        "| %s | %zu | %.0f%% | %.0f-%.0f%% | %s [%s-%s] | %s [%s-%s] | %.1f | %.1f |\n", st.c_str(),
        j["episodes"].get<std::size_t>(), 100 * j["success_rate"].get<double>(),
        100 * j["wilson95"][0].get<double>(), 100 * j["wilson95"][1].get<double>(),
        f(j["time_to_herd_s"]["median"]).c_str(), f(j["time_to_herd_s"]["q25"]).c_str(),
        f(j["time_to_herd_s"]["q75"]).c_str(), f(j["dog_path_length_m"]["median"]).c_str(),
        f(j["dog_path_length_m"]["q25"]).c_str(), f(j["dog_path_length_m"]["q75"]).c_str(),
        j["border_contacts_mean"].get<double>(), j["allocation_switches_mean"].get<double>());
    o << buf;
  }
  return o.str();
}

}  // namespace experiment_runner

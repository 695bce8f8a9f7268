#include "batch.hpp"

#include <poll.h>
#include <unistd.h>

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

#include "duration_text.hpp"
#include "fingerprint.hpp"
#include "herding_dds/domain_config.hpp"
#include "herding_dds/episode_channel.hpp"
#include "herding_scenario/scenario.hpp"
#include "immune_core/registry.hpp"
#include "job_domains.hpp"
#include "process_supervisor.hpp"
#include "result_writer.hpp"

namespace experiment_runner {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
// On a terminal, a bar redrawn in place; elsewhere (a log file, CI) one line per tenth of the
// batch, so that a log does not collect thousands of carriage-return updates.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO) == 1) {}
  void show(std::size_t done, std::size_t total, double elapsed_s, std::size_t ran) {
    if (!enabled_) return;
    const double rate = elapsed_s > 0 ? static_cast<double>(ran) / elapsed_s : 0.0;
    const std::string eta =
        rate > 0 ? duration_text(static_cast<double>(total - done) / rate) : std::string("?");
    if (tty_) {
      const int width = 30;
      const double f = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
      std::string bar(static_cast<std::size_t>(f * width), '#');
      bar.resize(width, '.');
      std::fprintf(stderr, "\r[%s] %zu/%zu  %.1f ep/s  ETA %s   ", bar.c_str(), done, total, rate,
                   eta.c_str());
      std::fflush(stderr);
      return;
    }
    const std::size_t step = std::max<std::size_t>(1, total / 10);
    if (printed_ && done != total && done < last_done_ + step) return;
    if (printed_ && done == last_done_) return;
    printed_ = true;
    last_done_ = done;
    std::fprintf(stderr, "batch: %zu/%zu episodes done, %.1f ep/s, ETA %s\n", done, total, rate,
                 eta.c_str());
  }
  void end() {
    if (enabled_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_, tty_;
  bool printed_ = false;
  std::size_t last_done_ = 0;
};

// Only success and time_limit are herding results. Any other outcome says the episode did not
// run to a result: interrupted (Ctrl-C keeps a partial summary), error (the runner failed),
// child_failed (a DDS process exited): resume runs it again, merge leaves it out of the
// statistics and counts it as a failed run.
bool no_herding_result(const nlohmann::json& summary) {
  const auto it = summary.find("outcome");
  if (it == summary.end() || !it->is_string()) return true;
  const auto& outcome = it->get_ref<const std::string&>();
  return outcome != "success" && outcome != "time_limit";
}

// A string field of a summary, or `fallback` if absent or not a string.
std::string text(const nlohmann::json& j, const std::string& key, const std::string& fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : fallback;
}

// The episode's summary.json; nullopt when it is missing or cannot be read.
std::optional<nlohmann::json> read_summary(const std::string& summary_path) {
  std::ifstream in(summary_path);
  if (!in) return std::nullopt;
  try {
    nlohmann::json j;
    in >> j;
    return j;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// True when the episode's summary.json holds a herding result. A missing or unreadable summary,
// or one without a herding result, means the episode has to run (again).
bool finished_episode(const std::string& summary_path) {
  const auto j = read_summary(summary_path);
  return j && !no_herding_result(*j);
}

const char* kManifestFile = "batch.json";

// DIR/batch.json; nullopt if the folder has none. Throws if it cannot be read.
std::optional<nlohmann::json> read_manifest(const std::string& dir) {
  const fs::path path = fs::path(dir) / kManifestFile;
  if (!fs::exists(path)) return std::nullopt;
  std::ifstream in(path);
  try {
    nlohmann::json j;
    in >> j;
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
    return j;
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

// The first field in which two manifests differ: "engine: \"point\" in A, \"ode\" in B";
// a field of a nested object by its path ("plugins.libx.so: ..."); empty when they agree.
std::string manifest_difference(const nlohmann::json& a, const std::string& a_name,
                                const nlohmann::json& b, const std::string& b_name,
                                const std::string& prefix = "") {
  auto value = [](const nlohmann::json& m, const std::string& key) {
    return m.contains(key) ? m[key].dump() : std::string("(absent)");
  };
  // What tells batches apart best first (JSON objects sort their keys): the scenario before
  // its parameters, the settings before the code.
  std::vector<std::string> keys;
  if (prefix.empty()) {
    keys = {"format", "scenario",       "scenario_hash", "robot_urdf_hash", "mode",
            "engine", "start_jitter_m", "parameters",    "plugins",         "build"};
  }
  for (const auto& [k, v] : a.items())
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  for (const auto& [k, v] : b.items())
    if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  for (const auto& k : keys) {
    if (!a.contains(k) && !b.contains(k)) continue;
    if (a.contains(k) && b.contains(k) && a[k] == b[k]) continue;
    if (a.contains(k) && b.contains(k) && a[k].is_object() && b[k].is_object()) {
      return manifest_difference(a[k], a_name, b[k], b_name, prefix + k + ".");
    }
    return prefix + k + ": " + value(a, k) + " in " + a_name + ", " + value(b, k) + " in " + b_name;
  }
  return "";
}

bool has_episodes(const std::string& dir) {
  const fs::path root = fs::path(dir) / "episodes";
  std::error_code ec;
  return fs::exists(root, ec) && !fs::is_empty(root, ec);
}
}  // namespace

void check_has_memory_base(const Scenario& s, const std::vector<std::string>& strategies,
                           const std::string& option) {
  for (const auto& name : strategies) {
    const BehaviourSpec b = s.dogs.behaviour(name);
    auto dog = immune_core::make_dog_strategy(name, {b.params.begin(), b.params.end()});
    if (dog->memory_base() == nullptr) {
      throw StrategyChoiceError(option + ": strategy '" + name +
                                "' has no memory base to carry (leave it out of --strategies)");
    }
  }
}

nlohmann::json batch_manifest(const BatchOptions& o) {
  const Scenario s = load_scenario(o.scenario_path);
  nlohmann::json m;
  m["format"] = 1;
  m["scenario"] = s.name;
  m["scenario_hash"] = file_hash(o.scenario_path);
  if (!s.robot_urdf.empty()) m["robot_urdf_hash"] = file_hash(s.robot_urdf_path());
  m["mode"] = o.inproc ? "inproc" : "dds";
  // DDS episodes run ode_world whatever --engine says; in-process ones the override or the
  // scenario's engine.
  m["engine"] = !o.inproc ? "ode" : o.engine.empty() ? s.engine : o.engine;
  // As the children get it (std::to_string's 6 decimals).
  if (o.carry_memory > 0) m["carry_memory"] = o.carry_memory;  // absent: fresh memory (older)
  m["start_jitter_m"] =
      o.start_jitter_m >= 0 ? std::stod(std::to_string(o.start_jitter_m)) : s.start_jitter_m;
  // The code that produced the episodes: a rebuilt plugin, runner or agent is another batch.
  // Parameters are in the scenario file (scenario_hash), listed for a readable difference.
  m["parameters"] = {
      {"dogs", s.dogs.params}, {"sheep_model", s.sheep.strategy}, {"sheep", s.sheep.params}};
  m["plugins"] = plugin_fingerprint(s.plugins);
  std::vector<std::string> programs = {o.self_exe};
  if (!o.inproc) {
    for (const auto& [package, exe] :
         {std::pair<const char*, const char*>{"ode_world", "ode_world"},
          {"herding_agents", "dog_agent"},
          {"herding_agents", "sheep_agent"}}) {
      const std::string path = find_executable(package, exe);
      if (!path.empty()) programs.push_back(path);
    }
  }
  m["build"] = build_fingerprint(programs, s.plugins);
  return m;
}

namespace {

// Results of other settings must not be resumed into (or mixed with) this batch's: a folder
// with another batch.json is refused, one without gets this batch's.
void claim_out_dir(const BatchOptions& o) {
  const nlohmann::json manifest = batch_manifest(o);
  if (const auto there = read_manifest(o.out_dir)) {
    const std::string diff = manifest_difference(*there, o.out_dir, manifest, "this run");
    if (!diff.empty()) {
      throw BatchMismatchError(
          o.out_dir + " holds episodes of other settings or other code (" + diff +
          "); nothing was run: its episodes are not this batch's results. Use another --out, "
          "or delete " +
          o.out_dir + " to rerun them all (the same settings and build resume)");
    }
    return;
  }
  if (has_episodes(o.out_dir)) {
    std::cerr << "experiment_runner batch: warning: " << o.out_dir << " has episodes but no "
              << kManifestFile
              << " (an older experiment_runner's): its finished episodes are taken to be of "
                 "this batch's settings, unchecked\n";
  }
  fs::create_directories(o.out_dir);
  write_file_atomic(o.out_dir + "/" + kManifestFile, manifest.dump(2) + "\n");
}

struct BatchItem {
  std::string strategy;
  std::uint64_t seed;
  std::string dir;
  int domain_id = -1;     // DDS episodes: the domain it holds while it runs
  std::string after_dir;  // carry_memory: the episode whose memory base this one loads
};

// This shard's episodes that have no herding result yet; counts planned and skipped ones.
std::vector<BatchItem> plan_items(const BatchOptions& o, BatchReport& rep) {
  std::vector<BatchItem> todo;
  std::size_t index = 0;
  for (std::uint64_t k = 0; k < o.seeds; ++k) {
    for (const auto& st : o.strategies) {
      const std::size_t i = index++;
      if (static_cast<int>(i % static_cast<std::size_t>(o.shard_count)) != o.shard_index) continue;
      const std::uint64_t seed = o.first_seed + k;
      const std::string base = o.out_dir + "/episodes/" + st + "/seed_";
      const std::string dir = base + std::to_string(seed);
      ++rep.planned;
      if (finished_episode(dir + "/summary.json")) {
        ++rep.skipped;  // resumable: finished before
        continue;
      }
      const bool follows = o.carry_memory > 0 && k % o.carry_memory != 0;
      todo.push_back({st, seed, dir, -1, follows ? base + std::to_string(seed - 1) : ""});
    }
  }
  return todo;
}

// What every episode's command line says for the batch: start jitter and, over DDS, the bus.
void add_episode_args(const BatchOptions& o, std::vector<std::string>* argv) {
  if (o.start_jitter_m >= 0) {
    argv->push_back("--start-jitter-m");
    argv->push_back(std::to_string(o.start_jitter_m));
  }
  if (o.inproc) return;
  if (o.security_dir.empty()) {
    argv->push_back("--insecure");
  } else {
    argv->insert(argv->end(), {"--secure", o.security_dir});
  }
}

// The `experiment_runner run` command line of one episode.
std::vector<std::string> episode_argv(const BatchOptions& o, const BatchItem& it) {
  std::vector<std::string> argv = {
      o.self_exe,  "run",   o.scenario_path, "--seed",  std::to_string(it.seed), "--strategy",
      it.strategy, "--out", it.dir,          "--quiet", "--no-figures"};
  if (o.carry_memory > 0) {
    argv.insert(argv.end(), {"--memory-out", it.dir + "/memory"});
    if (!it.after_dir.empty()) argv.insert(argv.end(), {"--memory-in", it.after_dir + "/memory"});
  }
  add_episode_args(o, &argv);
  if (o.inproc) {
    argv.push_back("--inproc");
    if (o.keep == "none") argv.push_back("--no-trajectories");
    if (o.keep == "failed") argv.push_back("--trajectories-on-failure");
    if (!o.engine.empty()) {
      argv.push_back("--engine");
      argv.push_back(o.engine);
    }
  }
  return argv;
}

// --keep: an episode that is kept gets its figures (unless `figures` is off); one that is
// not loses trajectories.csv and events.jsonl (written because it might have failed), DDS
// runs their bus.mcap too.
void keep_or_drop_trajectories(const std::string& keep, bool figures, const std::string& dir) {
  if (keep == "none") return;
  const auto j = read_summary(dir + "/summary.json");
  const bool success = j && text(*j, "outcome", "") == "success";
  if (keep == "all" || !success) {
    if (j && figures) run_plot_script(find_plot_script("plot_episode.py"), dir);
    return;
  }
  std::error_code ec;
  for (const char* f : {"trajectories.csv", "events.jsonl", "bus.mcap"}) {
    fs::remove(dir + "/" + f, ec);
  }
}

// carry_memory: the first episode not started whose predecessor (if any) has ended.
std::optional<std::size_t> next_ready(const std::vector<BatchItem>& todo,
                                      const std::vector<char>& launched, std::size_t from,
                                      const std::set<std::string>& unfinished) {
  for (std::size_t i = from; i < todo.size(); ++i) {
    if (!launched[i] && (todo[i].after_dir.empty() || !unfinished.count(todo[i].after_dir))) {
      return i;
    }
  }
  return std::nullopt;
}

// Counts and explains an ended episode that left no herding result; `how` says how its run
// ended, `log` where its run's output is.
void check_ended(const std::string& name, const std::string& how, const std::string& log,
                 const BatchItem& it, BatchReport& rep) {
  if (const auto j = read_summary(it.dir + "/summary.json"); !j) {
    ++rep.failed_to_run;
    std::cerr << "\nexperiment_runner batch: episode " << name << " left no summary: " << how
              << " (see " << log << ")\n";
  } else if (no_herding_result(*j)) {
    ++rep.failed_to_run;
    std::cerr << "\nexperiment_runner batch: episode " << name
              << " ended without a herding result: outcome " << text(*j, "outcome", "(none)")
              << ", " << text(*j, "reason", how) << " (see " << log
              << "; rerunning the batch retries it)\n";
  }
}

void check_exited(const ChildExit& exit, const BatchItem& it, BatchReport& rep) {
  check_ended(exit.name, exit.describe(), it.dir + "/run.log", it, rep);
}

// One `experiment_runner run --episodes-from-stdin` of a DDS batch with reused processes: it
// keeps a world and agents on its own domain and runs the episodes sent on its channel.
struct BatchWorker {
  std::string name, log;
  std::optional<herding_dds::LineChannel> channel;
  int domain_id = -1;
  std::optional<std::size_t> item;  // the episode it runs
};

// DDS batch, reused processes: J workers, each given its next episode when it reports the last
// one done ("run SEED STRATEGY DIR MEMORY_IN MEMORY_OUT", "-" for none; answer "done DIR").
// A worker that dies loses at most its episode (no summary: the batch counts it and a rerun
// retries it); the next episode starts a new worker. Workers that die running episodes, twice
// per job with none finished in between, end the batch: something is wrong with every start.
class ReusedBatch {
 public:
  ReusedBatch(const BatchOptions& o, const std::vector<BatchItem>& todo, BatchReport& rep,
              JobDomains& domains)
      : o_(o),
        todo_(todo),
        rep_(rep),
        domains_(domains),
        launched_(todo.size(), 0),
        workers_(static_cast<std::size_t>(o.jobs)) {
    for (const auto& it : todo) unfinished_.insert(it.dir);
    fs::create_directories(o.out_dir + "/workers");
  }

  void run(Progress& progress, std::size_t done, Clock::time_point start) {
    done_ = done;
    while (next_ < todo_.size() || busy()) {
      if (o_.interrupted()) {
        rep_.interrupted = true;
        sup_.stop_all(2.0);
        return;
      }
      reap();
      if (deaths_ >= 2 * workers_.size()) {
        std::cerr << "\nexperiment_runner batch: " << deaths_
                  << " workers died running episodes; stopping (see " << o_.out_dir
                  << "/workers/)\n";
        rep_.failed_to_run += todo_.size() - next_;
        return;
      }
      if (!dispatch()) return;
      collect();
      progress.show(done_, rep_.planned,
                    std::chrono::duration<double>(Clock::now() - start).count(), rep_.ran);
    }
  }

 private:
  bool busy() const {
    for (const auto& w : workers_)
      if (w.item) return true;
    return false;
  }

  void finish_item(BatchWorker& w, const std::string& how) {
    const BatchItem& it = todo_[*w.item];
    ++done_;
    ++rep_.ran;
    unfinished_.erase(it.dir);
    check_ended(it.strategy + "/" + std::to_string(it.seed), how, w.log, it, rep_);
    keep_or_drop_trajectories(o_.keep, o_.episode_figures, it.dir);
    w.item.reset();
  }

  // Workers that exited: the episode each ran ends with its exit.
  void reap() {
    for (const auto& exit : sup_.poll()) {
      for (auto& w : workers_) {
        if (w.name != exit.name || !w.channel) continue;
        if (w.item) {
          finish_item(w, exit.describe());
          ++deaths_;
        }
        w.channel.reset();
        domains_.release(w.domain_id);
      }
    }
  }

  // A new worker on a domain of its own; false (counted) if it cannot be started.
  bool start_worker(BatchWorker& w) {
    w.name = "worker_" + std::to_string(started_++);
    w.log = o_.out_dir + "/workers/" + w.name + ".log";
    std::vector<std::string> argv = {o_.self_exe,      "run",
                                     o_.scenario_path, "--episodes-from-stdin",
                                     "--out",          o_.out_dir + "/workers/" + w.name,
                                     "--quiet",        "--no-figures"};
    add_episode_args(o_, &argv);
    w.domain_id = domains_.acquire();
    auto [channel, child_end] = herding_dds::LineChannel::socket_pair();
    try {
      sup_.start(w.name, argv, w.log, {{"ROS_DOMAIN_ID", std::to_string(w.domain_id)}}, child_end);
    } catch (const std::exception& e) {
      ::close(child_end);
      domains_.release(w.domain_id);
      std::cerr << "\nexperiment_runner batch: " << e.what() << "\n";
      rep_.failed_to_run += todo_.size() - next_;
      return false;
    }
    ::close(child_end);
    w.channel.emplace(std::move(channel));
    return true;
  }

  // Every idle worker gets the next episode that may start; false if no worker can start.
  bool dispatch() {
    for (auto& w : workers_) {
      if (w.item) continue;
      const auto ready = next_ready(todo_, launched_, next_, unfinished_);
      if (!ready) break;
      if (!w.channel && !start_worker(w)) return false;
      launched_[*ready] = 1;
      while (next_ < todo_.size() && launched_[next_]) ++next_;
      const BatchItem& it = todo_[*ready];
      fs::create_directories(it.dir);
      const std::string memory_out = o_.carry_memory > 0 ? it.dir + "/memory" : "-";
      const std::string memory_in =
          o_.carry_memory > 0 && !it.after_dir.empty() ? it.after_dir + "/memory" : "-";
      w.item = *ready;
      // A worker gone meanwhile: its exit reports the episode.
      w.channel->send("run " + std::to_string(it.seed) + " " + it.strategy + " " + it.dir + " " +
                      memory_in + " " + memory_out);
    }
    return true;
  }

  // Waits for a worker's answer (or its end: the channel closes) rather than on a timer.
  void collect() {
    std::vector<pollfd> fds;
    for (const auto& w : workers_)
      if (w.channel && w.item) fds.push_back({w.channel->fd(), POLLIN, 0});
    if (!fds.empty()) ::poll(fds.data(), fds.size(), 100);
    for (auto& w : workers_) {
      if (!w.channel || !w.item) continue;
      const auto line = w.channel->read_line(0.0);
      if (!line) continue;  // nothing yet, or closed: reap() has its exit
      if (*line != "done " + todo_[*w.item].dir) {
        std::cerr << "\nexperiment_runner batch: " << w.name << " answered '" << *line
                  << "', expected 'done " << todo_[*w.item].dir << "'\n";
      }
      finish_item(w, w.name + " ran it");
      deaths_ = 0;
    }
  }

  const BatchOptions& o_;
  const std::vector<BatchItem>& todo_;
  BatchReport& rep_;
  JobDomains& domains_;
  ProcessSupervisor sup_;
  std::set<std::string> unfinished_;  // carry_memory: episodes whose successors wait
  std::vector<char> launched_;
  std::vector<BatchWorker> workers_;
  std::size_t next_ = 0, started_ = 0, deaths_ = 0, done_ = 0;
};

}  // namespace

BatchReport run_batch(const BatchOptions& o) {
  const auto start = Clock::now();
  BatchReport rep;
  claim_out_dir(o);
  const std::vector<BatchItem> todo = plan_items(o, rep);
  fs::create_directories(o.out_dir + "/episodes");
  // DDS episodes of parallel jobs must not share a domain: ROS_DOMAIN_ID .. + jobs - 1, each
  // held by one running episode (before any child starts: a bad range starts nothing).
  std::optional<JobDomains> domains;
  if (!o.inproc) domains.emplace(herding_dds::domain_id_from_environment(), o.jobs);
  Progress progress(o.progress);
  if (!o.inproc && o.reuse_processes) {
    progress.show(rep.skipped, rep.planned, 0.0, 0);
    ReusedBatch(o, todo, rep, *domains).run(progress, rep.skipped, start);
    progress.end();
    rep.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
    return rep;
  }
  ProcessSupervisor sup;
  std::size_t next = 0, done = rep.skipped;
  std::map<std::string, BatchItem> running;  // child name -> item
  // carry_memory: an episode waits until the one whose memory it loads has ended.
  std::set<std::string> unfinished;
  for (const auto& it : todo) unfinished.insert(it.dir);
  std::vector<char> launched(todo.size(), 0);
  progress.show(done, rep.planned, 0.0, 0);
  while (next < todo.size() || sup.running() > 0) {
    if (o.interrupted()) {
      rep.interrupted = true;
      // An episode stopped here leaves no summary.json or one that says "interrupted" (Ctrl-C
      // keeps partial results): either way resume runs it again.
      sup.stop_all(2.0);
      break;
    }
    while (static_cast<int>(sup.running()) < o.jobs) {
      const auto ready = next_ready(todo, launched, next, unfinished);
      if (!ready) break;
      launched[*ready] = 1;
      while (next < todo.size() && launched[next]) ++next;
      BatchItem it = todo[*ready];
      fs::create_directories(it.dir);
      const std::string name = it.strategy + "/" + std::to_string(it.seed);
      std::map<std::string, std::string> env;
      if (domains) {
        it.domain_id = domains->acquire();
        env["ROS_DOMAIN_ID"] = std::to_string(it.domain_id);
      }
      try {
        sup.start(name, episode_argv(o, it), it.dir + "/run.log", env);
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
      const BatchItem it = running[exit.name];
      running.erase(exit.name);
      unfinished.erase(it.dir);
      if (domains) domains->release(it.domain_id);
      check_exited(exit, it, rep);
      keep_or_drop_trajectories(o.keep, o.episode_figures, it.dir);
    }
    progress.show(done, rep.planned, std::chrono::duration<double>(Clock::now() - start).count(),
                  rep.ran);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  progress.end();
  rep.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return rep;
}

namespace {

using Manifest = std::optional<std::pair<std::string, nlohmann::json>>;  // (folder, batch.json)

// The batch.json every folder agrees on; folders without one (older versions) merge unchecked.
Manifest common_manifest(const std::vector<std::string>& dirs) {
  Manifest manifest;
  for (const auto& d : dirs) {
    const auto m = read_manifest(d);
    if (!m) {
      if (has_episodes(d)) {
        std::cerr << "experiment_runner merge: warning: " << d << " has no " << kManifestFile
                  << " (an older experiment_runner's): its episodes are merged unchecked\n";
      }
      continue;
    }
    if (!manifest) {
      manifest.emplace(d, *m);
      continue;
    }
    const std::string diff = manifest_difference(manifest->second, manifest->first, *m, d);
    if (!diff.empty()) {
      throw BatchMismatchError("merge: " + manifest->first + " and " + d +
                               " are different batches (" + diff + "); nothing was written");
    }
  }
  return manifest;
}

using Summaries = std::map<std::pair<std::string, std::uint64_t>, nlohmann::json>;

// One summary per (strategy, seed): shards may overlap; a herding result beats a failed run.
Summaries episode_summaries(const std::vector<std::string>& dirs) {
  Summaries summaries;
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
        auto [it, inserted] = summaries.try_emplace({st, seed}, j);
        if (!inserted && no_herding_result(it->second) && !no_herding_result(j)) it->second = j;
      }
    }
  }
  return summaries;
}

// One strategy's episodes.
struct Cell {
  std::size_t n = 0, success = 0, failed = 0;
  std::size_t degraded = 0;  // herding results reached with a controller lost or late
  std::map<std::string, std::size_t> failed_outcomes;
  std::vector<double> herd_s, path_m, border, switches;
  std::vector<double> fraction_end;
  std::vector<double> stalled_s;  // summaries of older versions have none: left out
  std::map<std::string, std::vector<double>> reach_s;  // "50" -> times, +inf: never
  std::set<std::string> distinct_episodes;             // episode_identity() of each herding result
};

// What an episode was, whatever seed or machine ran it: its summary without the seed and the
// run's own fields. Equal for two seeds: the seed changed nothing (issue 28, item 6).
std::string episode_identity(const nlohmann::json& summary) {
  nlohmann::json j = summary;
  for (const char* run_key : {"seed", "mode", "engine", "wall_time_s", "realtime_factor", "cpu_s",
                              "wall_phases_s", "memory", "faults", "scenario_file"}) {
    j.erase(run_key);
  }
  return j.dump();
}

// An episode stalled longer than this is counted apart (table.md; issue 27's target is none).
constexpr double kStalledLongS = 5.0;

// The summaries by strategy, and episodes.csv: a row per episode.
struct Tally {
  std::map<std::string, Cell> cells;
  std::string scenario;
  std::ostringstream episodes_csv;
};

// Partial success of one episode into its cell; returns its episodes.csv columns (",f,t50,t90,
// t100"). Summaries of older versions have none: left out of those statistics.
std::string tally_partial_success(const nlohmann::json& j, Cell& c) {
  if (!j.contains("fraction_in_zone_at_end")) return ",,,,";
  c.fraction_end.push_back(j["fraction_in_zone_at_end"].get<double>());
  std::string out = "," + std::to_string(c.fraction_end.back());
  for (const char* level : {"50", "90", "100"}) {
    const auto& t = j["time_to_fraction_s"][level];
    c.reach_s[level].push_back(t.is_number() ? t.get<double>()
                                             : std::numeric_limits<double>::infinity());
    out += "," + (t.is_number() ? std::to_string(t.get<double>()) : std::string());
  }
  return out;
}

void tally_summaries(const Summaries& summaries, Tally& t) {
  t.episodes_csv << "strategy,seed,outcome,time_to_herd_s,dog_path_length_total_m,"
                    "border_contacts_total,allocation_switches_total,sim_time_s,wall_time_s,"
                    "fraction_in_zone_at_end,t50_s,t90_s,t100_s,stalled_s,degraded\n";
  for (const auto& [key, j] : summaries) {
    const auto& [st, seed] = key;
    t.scenario = j.value("scenario", t.scenario);
    const std::string outcome = text(j, "outcome", "(none)");
    Cell& c = t.cells[st];
    if (no_herding_result(j)) {
      // Not a herding failure: the tool failed or was stopped. Listed, not counted.
      ++c.failed;
      ++c.failed_outcomes[outcome];
      t.episodes_csv << st << "," << seed << "," << outcome << ",,,,," << j.value("sim_time_s", 0.0)
                     << "," << j.value("wall_time_s", 0.0) << ",,,,,,"
                     << (j.value("degraded", false) ? "true" : "false") << "\n";
      continue;
    }
    ++c.n;
    c.distinct_episodes.insert(episode_identity(j));
    if (j.value("degraded", false)) ++c.degraded;
    const bool ok = outcome == "success";
    if (ok) {
      ++c.success;
      c.herd_s.push_back(j["time_to_herd_s"].get<double>());
    }
    c.path_m.push_back(j.value("dog_path_length_total_m", 0.0));
    c.border.push_back(j.value("border_contacts_total", 0.0));
    c.switches.push_back(j.value("allocation_switches_total", 0.0));
    const std::string partial = tally_partial_success(j, c);
    std::string stalled;
    if (j.contains("stalled_s")) {
      c.stalled_s.push_back(j["stalled_s"].get<double>());
      stalled = std::to_string(c.stalled_s.back());
    }
    t.episodes_csv << st << "," << seed << "," << outcome << ","
                   << (ok ? std::to_string(j["time_to_herd_s"].get<double>()) : "") << ","
                   << j.value("dog_path_length_total_m", 0.0) << ","
                   << j.value("border_contacts_total", 0) << ","
                   << j.value("allocation_switches_total", 0) << "," << j.value("sim_time_s", 0.0)
                   << "," << j.value("wall_time_s", 0.0) << partial << "," << stalled << ","
                   << (j.value("degraded", false) ? "true" : "false") << "\n";
  }
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// The partial-success statistics of a cell (results.json), their table.csv columns to csv: the
// mean share in the zone at the end with its interval, the median times to 50/90/100% in with
// the intervals of the median ("never": not reached by half of the episodes).
nlohmann::json partial_success_statistics(const Cell& c, std::ostream& csv) {
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  auto time = [&](double v) { return std::isinf(v) ? nlohmann::json("never") : num(v); };
  const MeanInterval fe = mean_interval(c.fraction_end, 0.0, 1.0);
  nlohmann::json j;
  j["fraction_in_zone_at_end"] = {{"mean", num(fe.mean)},
                                  {"ci95", {num(fe.low), num(fe.high)}},
                                  {"median", num(median_interval(c.fraction_end).median)},
                                  {"values", c.fraction_end}};
  csv << "," << fe.mean << "," << fe.low << "," << fe.high << ","
      << median_interval(c.fraction_end).median;
  for (const char* level : {"50", "90", "100"}) {
    const auto it = c.reach_s.find(level);
    const std::vector<double> v = it == c.reach_s.end() ? std::vector<double>{} : it->second;
    const MedianInterval m = median_interval(v);
    const auto reached = static_cast<std::size_t>(
        std::count_if(v.begin(), v.end(), [](double t) { return std::isfinite(t); }));
    j["time_to_fraction_s"][level] = {
        {"median", time(m.median)}, {"ci95", {time(m.low), time(m.high)}}, {"reached", reached}};
    csv << "," << m.median << "," << m.low << "," << m.high;
  }
  return j;
}

// A strategy's statistics for results.json; its row of table.csv goes to csv.
nlohmann::json cell_statistics(const std::string& st, const Cell& c, std::ostream& csv) {
  auto num = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  const auto w = wilson_interval(c.success, c.n);
  // No herding result at all: no rate (null), the interval of no trials.
  const double rate = c.n ? static_cast<double>(c.success) / static_cast<double>(c.n)
                          : std::numeric_limits<double>::quiet_NaN();
  csv << st << "," << c.n << "," << c.failed << "," << c.success << "," << rate << "," << w.low
      << "," << w.high << "," << quantile(c.herd_s, 0.5) << "," << quantile(c.herd_s, 0.25) << ","
      << quantile(c.herd_s, 0.75) << "," << quantile(c.path_m, 0.5) << ","
      << quantile(c.path_m, 0.25) << "," << quantile(c.path_m, 0.75) << "," << mean(c.border) << ","
      << mean(c.switches);
  nlohmann::json partial = partial_success_statistics(c, csv);
  const auto over = static_cast<std::size_t>(std::count_if(
      c.stalled_s.begin(), c.stalled_s.end(), [](double s) { return s > kStalledLongS; }));
  const double stalled_max = c.stalled_s.empty()
                                 ? std::numeric_limits<double>::quiet_NaN()
                                 : *std::max_element(c.stalled_s.begin(), c.stalled_s.end());
  csv << "," << quantile(c.stalled_s, 0.5) << "," << quantile(c.stalled_s, 0.9) << ","
      << stalled_max << "," << (c.stalled_s.empty() ? std::string() : std::to_string(over)) << "\n";
  nlohmann::json j = {{"episodes", c.n},
                      {"failed_runs", c.failed},
                      {"failed_outcomes", c.failed_outcomes},
                      {"successes", c.success},
                      {"degraded", c.degraded},
                      {"success_rate", num(rate)},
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
  j.update(partial);
  j["stalled_s"] = {{"median", num(quantile(c.stalled_s, 0.5))},
                    {"q90", num(quantile(c.stalled_s, 0.9))},
                    {"max", num(stalled_max)},
                    {"over_5s", c.stalled_s.empty() ? nlohmann::json() : nlohmann::json(over)},
                    {"values", c.stalled_s}};
  return j;
}

// Seeds that are not samples: every episode of the strategy the same (fixed starts, no noise,
// no random layout). Said on stderr and in results.json, with what would make them differ.
std::optional<std::string> identical_seeds_warning(const std::string& st, const Cell& c) {
  if (c.n < 2 || c.distinct_episodes.size() != 1) return std::nullopt;
  return st + ": all " + std::to_string(c.n) +
         " seeds gave the same episode (the scenario has no source of randomness: fixed "
         "starts, no perception noise, no random layout), so they are one sample, not " +
         std::to_string(c.n) +
         "; add randomness with --start-jitter-m M (or episode.start_jitter_m, robot regions, "
         "placement.zone_region, perception noise)";
}

void warn_failed_runs(const std::string& st, const Cell& c) {
  if (c.failed == 0) return;
  std::string which;
  for (const auto& [outcome, k] : c.failed_outcomes)
    which += (which.empty() ? "" : ", ") + std::to_string(k) + " " + outcome;
  std::cerr << "experiment_runner merge: " << st << ": " << c.failed
            << " failed run(s) without a herding result (" << which
            << ") left out of the statistics; listed in episodes.csv, rerun the batch to "
               "retry them\n";
}

}  // namespace

nlohmann::json merge_batches(const std::vector<std::string>& dirs, const std::string& out_dir) {
  const Manifest manifest = common_manifest(dirs);
  Tally t;
  tally_summaries(episode_summaries(dirs), t);
  if (t.cells.empty()) throw std::runtime_error("merge: no episode summary found");
  nlohmann::json res;
  res["scenario"] = t.scenario;
  res["batch"] = manifest ? manifest->second : nlohmann::json();
  res["strategies"] = nlohmann::json::object();
  std::ostringstream csv;
  csv << "strategy,episodes,failed_runs,successes,success_rate,wilson_low,wilson_high,"
         "herd_median_s,herd_q25_s,herd_q75_s,path_median_m,path_q25_m,path_q75_m,border_mean,"
         "switches_mean,in_zone_end_mean,in_zone_end_low,in_zone_end_high,in_zone_end_median,"
         "t50_median_s,t50_low_s,t50_high_s,t90_median_s,t90_low_s,t90_high_s,t100_median_s,"
         "t100_low_s,t100_high_s,stalled_median_s,stalled_q90_s,stalled_max_s,stalled_over_5s\n";
  res["warnings"] = nlohmann::json::array();
  for (const auto& [st, c] : t.cells) {
    res["strategies"][st] = cell_statistics(st, c, csv);
    res["strategies"][st]["distinct_episodes"] = c.distinct_episodes.size();
    warn_failed_runs(st, c);
    if (const auto same = identical_seeds_warning(st, c)) {
      std::cerr << "experiment_runner merge: warning: " << *same << "\n";
      res["warnings"].push_back(*same);
    }
  }
  fs::create_directories(out_dir);
  write_file_atomic(out_dir + "/episodes.csv", t.episodes_csv.str());
  write_file_atomic(out_dir + "/table.csv", csv.str());
  write_file_atomic(out_dir + "/table.md", results_table_markdown(res));
  write_file_atomic(out_dir + "/results.json", res.dump(2) + "\n");
  return res;
}

namespace {
// " mean% [lo-hi%] | t50 [lo-hi] | t90 [lo-hi] |" of one strategy; "-" where a batch of an
// older version has none, "never" for a level not reached (median or bound beyond every time).
std::string partial_success_cells(const nlohmann::json& j) {
  char b[160];
  const auto fe = j.find("fraction_in_zone_at_end");
  if (fe == j.end() || (*fe)["mean"].is_null()) return " - | - | - |";
  std::snprintf(b, sizeof(b), " %.0f%% [%.0f-%.0f%%] |", 100 * (*fe)["mean"].get<double>(),
                100 * (*fe)["ci95"][0].get<double>(), 100 * (*fe)["ci95"][1].get<double>());
  std::string out = b;
  auto t = [](const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_null()) return std::string("-");
    char c[32];
    std::snprintf(c, sizeof(c), "%.1f", v.get<double>());
    return std::string(c);
  };
  for (const char* level : {"50", "90"}) {
    const auto& m = j["time_to_fraction_s"][level];
    out += " " + t(m["median"]) + " [" + t(m["ci95"][0]) + "-" + t(m["ci95"][1]) + "] |";
  }
  return out;
}

// " episodes over 5 s (max) |" of one strategy; "-" where a batch of an older version has none.
std::string stalled_cells(const nlohmann::json& j) {
  const auto st = j.find("stalled_s");
  if (st == j.end() || (*st)["max"].is_null()) return " - |";
  char b[64];
  std::snprintf(b, sizeof(b), " %zu (%.1f) |", (*st)["over_5s"].get<std::size_t>(),
                (*st)["max"].get<double>());
  return b;
}
}  // namespace

std::string results_table_markdown(const nlohmann::json& res) {
  std::ostringstream o;
  char buf[512];
  o << "| strategy | episodes | failed runs | success | 95% Wilson | time to herd median [IQR] (s) "
       "| dog path median [IQR] (m) | border contacts (mean) | allocation switches (mean) "
       "| in zone at end, mean [95% CI] | 50% in, median [95% CI] (s) "
       "| 90% in, median [95% CI] (s) | stalled > 5 s (max s) |\n";
  o << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto f = [](const nlohmann::json& v) {
    char b[32];
    if (v.is_null()) return std::string("-");
    std::snprintf(b, sizeof(b), "%.1f", v.get<double>());
    return std::string(b);
  };
  auto percent = [](const nlohmann::json& v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.0f", 100 * v.get<double>());
    return std::string(b);
  };
  for (const auto& [st, j] : res["strategies"].items()) {
    // No herding result in this cell (only failed runs): no rate, no interval.
    const bool none = j["success_rate"].is_null();
    std::string rate = none ? "-" : percent(j["success_rate"]) + "%";
    // Results reached with a controller lost or a deadline missed are not plain ones.
    const std::size_t degraded = j.value("degraded", std::size_t{0});
    if (degraded > 0) rate += " (" + std::to_string(degraded) + " degraded)";
    const std::string wilson =
        none ? "-" : percent(j["wilson95"][0]) + "-" + percent(j["wilson95"][1]) + "%";
    std::snprintf(
        buf, sizeof(buf), "| %s | %zu | %zu | %s | %s | %s [%s-%s] | %s [%s-%s] | %.1f | %.1f |\n",
        st.c_str(), j["episodes"].get<std::size_t>(), j.value("failed_runs", std::size_t{0}),
        rate.c_str(), wilson.c_str(), f(j["time_to_herd_s"]["median"]).c_str(),
        f(j["time_to_herd_s"]["q25"]).c_str(), f(j["time_to_herd_s"]["q75"]).c_str(),
        f(j["dog_path_length_m"]["median"]).c_str(), f(j["dog_path_length_m"]["q25"]).c_str(),
        f(j["dog_path_length_m"]["q75"]).c_str(), j["border_contacts_mean"].get<double>(),
        j["allocation_switches_mean"].get<double>());
    std::string line = buf;
    line.pop_back();  // the newline: the partial-success columns follow
    o << line << partial_success_cells(j) << stalled_cells(j) << "\n";
  }
  // Under the table, where its numbers are read: seeds that were not samples.
  for (const auto& w : res.value("warnings", nlohmann::json::array()))
    o << "\n**Warning:** " << w.get<std::string>() << "\n";
  return o.str();
}

}  // namespace experiment_runner

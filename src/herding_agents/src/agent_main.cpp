#include "herding_agents/agent_main.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "herding_agents/agent_runtime.hpp"
#include "herding_agents/bus_diagnostics.hpp"
#include "herding_agents/strategy_plugins.hpp"
#include "herding_cli/program.hpp"
#include "herding_control/agent_config.hpp"
#include "herding_control/dog_brain.hpp"
#include "herding_control/sheep_brain.hpp"
#include "herding_dds/credentials.hpp"
#include "herding_dds/episode_channel.hpp"
#include "herding_dds/parent_watch.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/scheduling.hpp"
#include "herding_dds/shutdown.hpp"
#include "immune_core/plugin_loader.hpp"
#include "immune_core/registry.hpp"

namespace herding_agents {

using herding_control::BehaviourConfig;
using herding_control::ConfigError;
using herding_control::DogBrain;
using herding_control::load_agent_config;
using herding_control::SheepBrain;

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::vector<std::uint32_t> parse_ids(const std::string& text) {
  std::vector<std::uint32_t> ids;
  std::set<std::uint32_t> seen;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    std::size_t used = 0;
    unsigned long long v = 0;
    try {
      v = std::stoull(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || item[0] == '-' || v > 0xFFFFFFFFULL) {
      throw CLI::ValidationError("--robot-ids", "'" + item + "' is not a robot id (uint32)");
    }
    if (!seen.insert(static_cast<std::uint32_t>(v)).second) {
      throw CLI::ValidationError("--robot-ids", "robot id " + item + " given twice");
    }
    ids.push_back(static_cast<std::uint32_t>(v));
  }
  if (ids.empty()) throw CLI::ValidationError("--robot-ids", "no robot id given");
  return ids;
}

void print_exit_stats(const RuntimeStats& s, const BusDiagnostics& diagnostics, const char* what) {
  // %llu is unsigned long long, which std::uint64_t need not be.
  const auto llu = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  std::fprintf(stderr,
               "[info] %s exiting: ticks=%llu resends=%llu skipped=%llu peer_wait_timeouts=%llu "
               "sessions=%llu peers_joined=%llu peers_left=%llu decide_us=%.1f dropped{%s}\n",
               what, llu(s.ticks_answered), llu(s.resends), llu(s.ticks_skipped),
               llu(s.peer_wait_timeouts), llu(s.sessions), llu(s.peers_joined), llu(s.peers_left),
               s.ticks_answered ? s.decide_s / static_cast<double>(s.ticks_answered) * 1e6 : 0.0,
               diagnostics.summary().c_str());
}

// The counters of every unit as JSON (agent --stats FILE), for experiment_runner's summary:
// {"units": [{"what": ..., "ticks": n, ..., "dropped": {"kind": n}}]}.
void write_stats(const std::string& path, const std::vector<std::string>& what,
                 const std::vector<RuntimeStats>& stats,
                 const std::vector<std::map<std::string, std::uint64_t>>& dropped) {
  auto quoted = [](const std::string& text) {
    std::string q = "\"";
    for (unsigned char c : text) {
      if (c == '"' || c == '\\') q += '\\';
      if (c >= 0x20) q += static_cast<char>(c);
    }
    return q + "\"";
  };
  std::ofstream out(path);
  out << "{\"units\": [";
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const RuntimeStats& s = stats[i];
    out << (i ? ", " : "") << "{\"what\": " << quoted(what[i])
        << ", \"ticks\": " << s.ticks_answered
        << ", \"peer_wait_timeouts\": " << s.peer_wait_timeouts << ", \"sessions\": " << s.sessions
        << ", \"peers_joined\": " << s.peers_joined << ", \"peers_left\": " << s.peers_left;
    if (!s.controller_error.empty())
      out << ", \"controller_error\": " << quoted(s.controller_error);
    out << ", \"dropped\": {";
    bool first = true;
    for (const auto& [kind, n] : dropped[i]) {
      out << (first ? "" : ", ") << "\"" << kind << "\": " << n;
      first = false;
    }
    out << "}}";
  }
  out << "]}\n";
  if (!out) std::fprintf(stderr, "[warn] cannot write %s\n", path.c_str());
}

// One robot controller of this process, and how its log lines name it.
struct Unit {
  std::unique_ptr<RobotController> controller;
  std::string what;
};

// How this process makes its controllers from a configuration: at start and, with --episodes,
// for every episode's file, in the order of the first episode's units.
using ControllerFactory =
    std::function<std::vector<std::unique_ptr<RobotController>>(const AgentConfig&)>;

struct Served {
  std::unique_ptr<BusDiagnostics> diagnostics;
  std::unique_ptr<herding_dds::Participant> participant;
  std::unique_ptr<AgentRuntime> runtime;
  std::string what;
};

// The end of an episode (or of the process): the counters on stderr and in `stats_path`, and
// each controller's finish() (a dog's memory base). Returns false if a finish() failed.
bool finish_units(std::vector<Served>& served, const std::string& stats_path) {
  for (auto& u : served) print_exit_stats(u.runtime->stats(), *u.diagnostics, u.what.c_str());
  for (auto& u : served) {
    try {
      u.runtime->host().controller().finish();  // a dog's memory base, if it keeps one
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", u.what.c_str(), e.what());
      return false;
    }
  }
  if (!stats_path.empty()) {
    std::vector<std::string> what;
    std::vector<RuntimeStats> stats;
    std::vector<std::map<std::string, std::uint64_t>> dropped;
    for (auto& u : served) {
      what.push_back(u.what);
      stats.push_back(u.runtime->stats());
      dropped.push_back(u.diagnostics->counts());
    }
    write_stats(stats_path, what, stats, dropped);
  }
  return true;
}

// The supervisor's episode commands (herding_dds/episode_channel.hpp), until it is gone, a
// signal stops the process or a runtime fails (`failed`). Returns the exit code.
int serve_episodes(herding_dds::ShutdownSignal& shutdown, std::vector<Served>& served,
                   const ControllerFactory& factory, std::string stats_path,
                   const std::atomic<bool>& failed) {
  herding_dds::LineChannel channel(STDIN_FILENO);
  bool running = true;  // an episode is on (the first from the command line)
  auto refuse = [&](const std::string& why) {
    channel.send("error " + why);
    std::fprintf(stderr, "agent: %s\n", why.c_str());
    return 2;
  };
  for (;;) {
    herding_dds::EpisodeCommand command;
    try {
      const auto line = channel.next_line([&] { return shutdown.requested() || failed.load(); });
      if (!line) break;
      command = herding_dds::parse_episode_command(*line);
    } catch (const std::exception& e) {
      return refuse(e.what());
    }
    if (command.kind == herding_dds::EpisodeCommand::Kind::kEnd) {
      if (!running) return refuse("'end' with no episode running");
      for (auto& u : served) u.runtime->end_episode();
      if (!finish_units(served, stats_path)) return refuse("a controller's finish() failed");
      running = false;
      channel.send("ended");
      continue;
    }
    if (running) return refuse("episode command while an episode runs: send 'end' first");
    try {
      AgentConfig config = load_agent_config(command.config_path);
      config.comm.session_id = command.session_id;
      config.comm.stats_path = command.stats_path;
      std::vector<std::unique_ptr<RobotController>> controllers = factory(config);
      if (controllers.size() != served.size()) {
        return refuse(command.config_path + ": makes " + std::to_string(controllers.size()) +
                      " controllers for " + std::to_string(served.size()) + " units");
      }
      for (std::size_t i = 0; i < served.size(); ++i) {
        served[i].runtime->start_episode(config, std::move(controllers[i]));
      }
      stats_path = command.stats_path;
    } catch (const std::exception& e) {
      return refuse(e.what());
    }
    running = true;
    channel.send("ready");
  }
  // The process ends: the episode running, if any, ends with it.
  return running && !finish_units(served, stats_path) ? 1 : 0;
}

// Everything after the command line, shared by both executables. Each unit gets its own
// participant and runtime, so several dogs in one process hear each other's signals as peers
// on other robots would. One unit answers on Cyclone's receive thread (the fast path); several
// answer on their run() threads (AnswerThread, agent_runtime.hpp). `episodes` (not null):
// episode after episode on the same participants, as the supervisor commands.
int serve(herding_dds::ShutdownSignal& shutdown, const AgentConfig& config, std::vector<Unit> units,
          const ControllerFactory* episodes = nullptr) {
  const AnswerThread answer_thread =
      units.size() > 1 ? AnswerThread::kRunThread : AnswerThread::kReceiveThread;
  std::vector<Served> served(units.size());
  for (std::size_t i = 0; i < units.size(); ++i) {
    Served& u = served[i];
    u.what = std::move(units[i].what);
    u.diagnostics = std::make_unique<BusDiagnostics>(config.comm.warn_interval_s);
    u.participant = std::make_unique<herding_dds::Participant>();
    u.runtime = std::make_unique<AgentRuntime>(
        *u.participant, config, std::move(units[i].controller), u.diagnostics.get(), answer_thread);
  }
  auto stop_all = [&served] {
    for (auto& u : served) u.runtime->stop();
  };
  const auto stop_registration = shutdown.on_shutdown(stop_all);
  if (shutdown.requested()) stop_all();
  if (served.size() > 1) {
    std::fprintf(stderr, "[info] dog_agent: %zu dogs in one process\n", served.size());
  }
  std::vector<std::exception_ptr> errors(served.size());
  std::atomic<bool> failed{false};
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < served.size(); ++i) {
    std::fprintf(stderr, "[info] %s running on domain %d\n", served[i].what.c_str(),
                 static_cast<int>(served[i].participant->domain_id()));
    threads.emplace_back([&, i] {
      try {
        served[i].runtime->run();
      } catch (...) {
        errors[i] = std::current_exception();
        failed.store(true);
        stop_all();  // one failing ends the process
      }
    });
  }
  int rc = 0;
  if (episodes != nullptr) {
    rc = serve_episodes(shutdown, served, *episodes, config.comm.stats_path, failed);
    stop_all();
  }
  for (auto& t : threads) t.join();
  if (episodes == nullptr && !finish_units(served, config.comm.stats_path)) rc = 1;
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return rc;
}

// The behaviour is named by the file alone: an unknown name or a bad parameter is reported
// where it was written.
std::string behaviour_error(const AgentConfig& c, const char* section, const std::exception& e) {
  if (auto* p = dynamic_cast<const immune_core::ParameterError*>(&e)) {
    return c.source + ": " + section + ".params." + p->key() + ": " + p->what();
  }
  return c.source + ": " + section + ".name: " + e.what();
}

// The options experiment_runner gives both agents for its episode (docs/agents.md).
struct SessionOptions {
  std::string sched = "default";
  std::uint32_t session = 0;
  std::string stats_path;
  bool episodes = false;
  bool exit_with_world = false;
};

void add_session_options(CLI::App& app, SessionOptions* o) {
  app.add_option("--sched", o->sched,
                 "scheduling policy: default, or batch for lockstep simulation (no preemption "
                 "on wake-up; docs/agents.md)")
      ->check(CLI::IsMember({"default", "batch"}));
  app.add_option("--session", o->session,
                 "world session id to follow (experiment_runner's); WorldStates of other "
                 "sessions or other writers are dropped. 0 or absent: any session");
  app.add_option("--stats", o->stats_path, "write the counters as JSON to this file at exit");
  app.add_flag("--exit-with-world", o->exit_with_world,
               "exit 0 once the world this agent followed has left the bus (ode_world at its "
               "max_ticks, a stopped robot_bridge): for agents started by hand; "
               "experiment_runner stops its own");
  app.add_flag("--episodes", o->episodes,
               "serve episode after episode on the same participants, each ended and set up by "
               "the supervisor's commands on stdin (experiment_runner's reused processes; "
               "docs/architecture.md)");
}

// What differs between the two agents; everything else about starting one is run_agent's.
struct AgentKind {
  const char* program;                       // "dog_agent"
  const char* description;                   // --help's first paragraph
  const char* behaviour_section;             // the agent file's section naming the behaviour
  BehaviourConfig AgentConfig::*behaviour;   // that section's value in the parsed file
  std::vector<std::string> behaviour_names;  // built in and loaded before the command line
  bool one_robot_option;  // dogs: --robot-id ID, one process per dog as on real robots
  // Its controllers for `ids`: one per dog, one for all the sheep.
  std::function<std::vector<std::unique_ptr<RobotController>>(const std::vector<std::uint32_t>&,
                                                              const AgentConfig&)>
      make;
};

// The agent's robot ids from --robot-id or --robot-ids; throws CLI::Error naming the option.
std::vector<std::uint32_t> robot_ids(const AgentKind& kind, const CLI::Option* one,
                                     std::uint32_t robot_id, const std::string& ids_text) {
  if (kind.one_robot_option && one->count()) return {robot_id};
  if (!ids_text.empty()) return parse_ids(ids_text);
  throw CLI::ValidationError(kind.one_robot_option ? "--robot-id" : "--robot-ids",
                             kind.one_robot_option ? "give --robot-id ID or --robot-ids ID,ID,..."
                                                   : "give --robot-ids ID,ID,...");
}

// The agent's command line: its own options, then the session's.
struct AgentOptions {
  std::string config_path, ids_text;
  std::uint32_t robot_id = 0;
  std::vector<std::string> plugins;
  SessionOptions session;
  bool insecure = false;       // --insecure: an unsecured bus
  CLI::Option* one = nullptr;  // --robot-id, for an agent that has it
};

void add_agent_options(CLI::App& app, const AgentKind& kind, AgentOptions* o) {
  app.add_option("--config", o->config_path,
                 std::string("agent YAML file; its ") + kind.behaviour_section +
                     ".name is the behaviour (built in: " + join(kind.behaviour_names) + ")")
      ->required();
  auto* many = app.add_option("--robot-ids", o->ids_text,
                              kind.one_robot_option
                                  ? "comma-separated ids: several dogs in this process (for "
                                    "large scenes), each with its own participant, as if on its "
                                    "own robot"
                                  : "comma-separated ids of the robots, e.g. 10,11,12");
  if (kind.one_robot_option) {
    o->one = app.add_option("--robot-id", o->robot_id,
                            "id of the robot this process controls (one process per dog, as on "
                            "real robots)")
                 ->default_str("none");
    o->one->excludes(many);
    many->excludes(o->one);
  }
  app.add_option("--plugin", o->plugins,
                 std::string("shared library registering extra behaviours (repeatable; also ") +
                     kind.behaviour_section + ".plugins and HERDING_AGENTS_PLUGINS)");
  add_session_options(app, &o->session);
  app.add_flag("--insecure", o->insecure,
               "join an unsecured bus (default: DDS Security with the credentials "
               "experiment_runner uses: $HERDING_DDS_SECURITY, else the user cache, made on "
               "first use; docs/reliability.md)");
  app.footer("Exit codes: 0 after SIGINT/SIGTERM, 1 DDS failure, 2 bad command line or config.");
}

// The plugins of the agent file, of HERDING_AGENTS_PLUGINS and of --plugin, in that order.
void load_plugins(const AgentConfig& config, const std::vector<std::string>& from_command_line) {
  std::vector<std::string> libs = config.plugins;
  for (auto& p : plugins_from_environment()) libs.push_back(p);
  for (auto& p : from_command_line) libs.push_back(p);
  immune_core::load_strategy_plugins(libs);
}

// The configuration and plugins, the controllers, then serve(). Throws what they throw, but
// a bad behaviour, which is reported here where the file names it (exit code 2).
int start_agent(herding_dds::ShutdownSignal& shutdown, const AgentKind& kind, const AgentOptions& o,
                const std::vector<std::uint32_t>& ids) {
  herding_dds::apply_scheduling(
      herding_dds::parse_scheduling(o.session.sched));  // before DDS threads
  AgentConfig config = load_agent_config(o.config_path);
  config.comm.session_id = o.session.session;
  config.comm.stats_path = o.session.stats_path;
  config.comm.exit_with_world = o.session.exit_with_world && !o.session.episodes;
  load_plugins(config, o.plugins);
  const ControllerFactory factory = [&kind, ids](const AgentConfig& c) {
    return kind.make(ids, c);
  };
  std::vector<Unit> units;
  try {
    for (auto& controller : factory(config)) units.push_back({std::move(controller), ""});
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", kind.program,
                 behaviour_error(config, kind.behaviour_section, e).c_str());
    return 2;
  }
  const std::string& behaviour = (config.*kind.behaviour).name;
  for (std::size_t i = 0; i < units.size(); ++i) {  // dogs: one unit per id; sheep: one
    const std::string robots =
        kind.one_robot_option ? "robot " + std::to_string(ids[i]) : "robots " + o.ids_text;
    units[i].what = std::string(kind.program) + " " + robots + " (" + behaviour + ")";
  }
  // The runner's credentials unless --insecure (or the identity its environment names).
  // One identity per robot (docs/reliability.md): a dog signs and commands as dog_<id> only,
  // and Cyclone 0.10 keeps one identity's permissions per process, so several dogs of one
  // process cannot each be themselves on the secured bus.
  if (kind.one_robot_option && ids.size() > 1 && !o.insecure) {
    std::fprintf(stderr,
                 "%s: robots %s: several dogs in one process need --insecure: on the secured "
                 "bus each dog is its own identity (dog_<id>) and a process presents one; "
                 "start one %s per dog\n",
                 kind.program, o.ids_text.c_str(), kind.program);
    return 2;
  }
  herding_dds::ProgramSecurity security;
  security.program = kind.program;
  security.identity = kind.one_robot_option ? "dog_" + std::to_string(ids.front()) : "sheep";
  if (kind.one_robot_option) security.dog_ids = ids;
  security.insecure = o.insecure;
  security.insecure_risk =
      "forge the WorldState and ArenaInfo these agents steer by, stop or drive their robots, "
      "and send VelocityCommands and ImmuneSignals in their name";
  herding_dds::secure_this_program(security);
  return serve(shutdown, config, std::move(units), o.session.episodes ? &factory : nullptr);
}

// The options, then start_agent(): one start for both agents. Exit codes as the footer says.
int run_agent(const AgentKind& kind, int argc, char** argv) {
  herding_dds::exit_with_parent();       // started by experiment_runner: never outlive it
  herding_dds::ShutdownSignal shutdown;  // first: before any DDS thread exists
  CLI::App app{kind.description};
  AgentOptions options;
  add_agent_options(app, kind, &options);
  if (const auto rc = herding_cli::parse(app, argc, argv)) return *rc;
  std::vector<std::uint32_t> ids;
  try {
    ids = robot_ids(kind, options.one, options.robot_id, options.ids_text);
  } catch (const CLI::Error& e) {
    std::fprintf(stderr, "%s: %s\n", kind.program, e.what());
    return 2;
  }
  try {
    return start_agent(shutdown, kind, options, ids);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", kind.program, e.what());
    return 2;
  } catch (const immune_core::PluginError& e) {
    std::fprintf(stderr, "%s: %s\n", kind.program, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", kind.program, e.what());
    return 1;
  }
}

}  // namespace

int dog_agent_main(int argc, char** argv) {
  AgentKind dogs{
      "dog_agent",
      "dog_agent: one herding dog as a DDS process. Reads WorldState and ArenaInfo, exchanges "
      "ImmuneSignals with the other dogs, answers every lockstep tick with a VelocityCommand. "
      "Configuration format: docs/agents.md.",
      "strategy",
      &AgentConfig::strategy,
      immune_core::StrategyRegistry::instance().dog_strategy_names(),
      true,
      [](const std::vector<std::uint32_t>& ids, const AgentConfig& c) {
        std::vector<std::unique_ptr<RobotController>> made;
        for (std::uint32_t id : ids) made.push_back(DogBrain::make(id, c));
        return made;
      }};
  return run_agent(dogs, argc, argv);
}

int sheep_agent_main(int argc, char** argv) {
  AgentKind sheep{
      "sheep_agent",
      "sheep_agent: one or many sheep robots in one DDS process. Reads WorldState and ArenaInfo "
      "and answers every lockstep tick with one VelocityCommand per robot. Configuration "
      "format: docs/agents.md.",
      "sheep_model",
      &AgentConfig::sheep_model,
      immune_core::StrategyRegistry::instance().sheep_model_names(),
      false,
      [](const std::vector<std::uint32_t>& ids, const AgentConfig& c) {
        std::vector<std::unique_ptr<RobotController>> made;
        made.push_back(SheepBrain::make(ids, c));
        return made;
      }};
  return run_agent(sheep, argc, argv);
}

}  // namespace herding_agents

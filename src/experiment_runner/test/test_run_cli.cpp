// End-to-end tests of `experiment_runner run` as a user runs it (a child process).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "herding_recording/cdr_decoder.hpp"
#include "herding_recording/mcap_reader.hpp"
#include "herding_scenario/episode_plan.hpp"
#include "herding_testing/child_process.hpp"
#include "inproc_episode.hpp"
#include "process_supervisor.hpp"

namespace er = experiment_runner;
namespace hr = herding_recording;
namespace fs = std::filesystem;
using herding_testing::ChildProcess;
using herding_testing::run;

namespace {
std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "/cli_" + std::to_string(::getpid()) + "_" + name;
}
// The runner with its children's executables replaced by stand-ins.
ChildProcess::Options stand_ins(const std::string& world, const std::string& agents) {
  ChildProcess::Options o;
  o.env = {{"HERDING_ODE_WORLD_EXE", world},
           {"HERDING_DOG_AGENT_EXE", agents},
           {"HERDING_SHEEP_AGENT_EXE", agents}};
  return o;
}
nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}
std::string script(const std::string& name, const std::string& body) {
  const std::string p = tmp(name);
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  fs::permissions(p, fs::perms::owner_all);
  return p;
}
std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
}  // namespace

// Tests that a bad scenario stops everything before it starts: exit code 2, the error names
// file, line and key, and no output folder is created.
TEST(RunCli, BadScenarioStartsNothing) {
  const std::string bad = tmp("bad.yaml");
  std::ofstream(bad)
      << "format_version: 1\nname: b\nsafety_zone: {x_m: 0, y_m: 0, radius_m: -1}\n"
         "robots: [{id: 1, role: dog, pose: {x_m: 0, y_m: 0}}]\nepisode: {time_limit_s: 5}\n";
  const std::string out = tmp("bad_out");
  std::string text;
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "run", bad, "--out", out}, 30, &text), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(text.find(bad + ":3:"), std::string::npos) << text;
  EXPECT_NE(text.find("safety_zone.radius_m"), std::string::npos) << text;
}

// Tests that Ctrl-C during a multi-process run stops every child and keeps a readable
// partial result: summary.json (outcome interrupted) and a complete bus.mcap with all channels.
// The children here are stand-ins that never publish, so the test needs no other package.
TEST(RunCli, CtrlCOverDdsStopsChildrenAndKeepsResults) {
  const std::string stay = script("stay.sh", "exec sleep 1234");
  const std::string out = tmp("ctrlc_dds");
  ChildProcess runner(
      {EXPERIMENT_RUNNER_EXE, "run", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
       "--out", out, "--no-figures"},
      stand_ins(stay, stay));
  // The runner says so once every child is started: Ctrl-C then lands in the episode.
  const bool started = runner.wait_for_line("experiment_runner: started", 20).has_value();
  runner.signal(SIGINT);
  const int code = runner.wait_exit(20);
  ASSERT_TRUE(started) << "the runner never said it started its children:\n" << runner.output();
  EXPECT_EQ(code, 130);
  const auto j = read_json(out + "/summary.json");
  EXPECT_EQ(j["outcome"], "interrupted");
  const auto f = hr::McapReader::read(out + "/bus.mcap");
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.channels.size(), 7u);
  EXPECT_TRUE(fs::exists(out + "/config/world.yaml"));
  EXPECT_TRUE(fs::exists(out + "/config/dogs.yaml"));
  // No stand-in survived.
  EXPECT_NE(run({"pgrep", "-f", "sleep 123[4]"}, 10), 0);
}

// Tests that a child that dies ends the episode at once with a report naming it and its exit
// status (no hang), exit code 3.
TEST(RunCli, CrashedChildEndsEpisodeWithReport) {
  const std::string stay = script("stay2.sh", "exec sleep 120");
  const std::string crash = script("crash.sh", "echo 'world: something broke' >&2; exit 5");
  const std::string out = tmp("crash");
  EXPECT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "run", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
           "--out", out, "--no-figures"},
          30, nullptr, stand_ins(crash, stay)),
      3);
  const auto j = read_json(out + "/summary.json");
  EXPECT_EQ(j["outcome"], "child_failed");
  const std::string reason = j["reason"];
  EXPECT_NE(reason.find("ode_world"), std::string::npos) << reason;
  EXPECT_NE(reason.find("exited with code 5"), std::string::npos) << reason;
  EXPECT_NE(reason.find("something broke"), std::string::npos) << reason;
}

// Tests that Ctrl-C during an in-process run keeps readable partial results.
TEST(RunCli, CtrlCInProcessKeepsPartialResults) {
  const std::string out = tmp("ctrlc_inproc");
  ChildProcess runner({EXPERIMENT_RUNNER_EXE, "run",
                       std::string(SCENARIO_DIR) + "/large_flock.yaml", "--inproc", "--out", out,
                       "--no-figures"});
  // Said as the episode loop begins; a Ctrl-C sent after it lands after the first tick.
  const bool running =
      runner.wait_for_line("experiment_runner: in-process episode running", 30).has_value();
  runner.signal(SIGINT);
  const int code = runner.wait_exit(30);
  ASSERT_TRUE(running) << "the runner never said the episode runs:\n" << runner.output();
  EXPECT_EQ(code, 130);
  const auto j = read_json(out + "/summary.json");
  EXPECT_EQ(j["outcome"], "interrupted");
  EXPECT_GT(j["ticks"].get<int>(), 0);
  EXPECT_GT(slurp(out + "/trajectories.csv").size(), 1000u);
}

// Tests that --trajectories-on-failure (what batch --keep failed passes) writes no
// trajectories.csv or events.jsonl for a success, and for an episode that ends at its time
// limit the same files, byte for byte, as a run without the flag.
TEST(RunCli, TrajectoriesOnFailureKeepsOnlyTheFailedEpisodesRows) {
  const std::string dir = tmp("traj_on_failure");
  fs::create_directories(dir);
  const std::string herded = std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml";
  // The same episode cut off after 2 s: the dog has not herded the sheep yet.
  std::string yaml = slurp(herded);
  const std::string limit = "time_limit_s: 60";
  ASSERT_NE(yaml.find(limit), std::string::npos);
  yaml.replace(yaml.find(limit), limit.size(), "time_limit_s: 2");
  const std::string cut = dir + "/cut.yaml";
  std::ofstream(cut) << yaml;
  const auto episode = [&](const std::string& scenario, const std::string& out, bool flag) {
    std::vector<std::string> argv = {
        EXPERIMENT_RUNNER_EXE, "run",     scenario, "--inproc",     "--engine", "point",
        "--no-figures",        "--quiet", "--out",  dir + "/" + out};
    if (flag) argv.push_back("--trajectories-on-failure");
    std::string text;
    run(argv, 60, &text);
    return read_json(dir + "/" + out + "/summary.json")["outcome"].get<std::string>();
  };
  ASSERT_EQ(episode(herded, "success", true), "success");
  EXPECT_FALSE(fs::exists(dir + "/success/trajectories.csv"));
  EXPECT_FALSE(fs::exists(dir + "/success/events.jsonl"));
  ASSERT_EQ(episode(cut, "failed", true), "time_limit");
  ASSERT_EQ(episode(cut, "plain", false), "time_limit");
  const std::string rows = slurp(dir + "/failed/trajectories.csv");
  EXPECT_GT(rows.size(), 1000u);
  EXPECT_EQ(rows, slurp(dir + "/plain/trajectories.csv"));
  EXPECT_EQ(slurp(dir + "/failed/events.jsonl"), slurp(dir + "/plain/events.jsonl"));
}

// Tests that the paper's 2 dogs / 2 sheep scenario runs over DDS with the real ode_world and
// agents and the dogs herd both sheep, with a bus recording that decodes, the wall time split
// into phases that add up, and the CPU of every process (each child and the runner).
TEST(RunCli, PaperScenarioOverDdsSucceeds) {
  const auto world = er::find_executable("ode_world", "ode_world");
  const auto dog = er::find_executable("herding_agents", "dog_agent");
  const auto sheep = er::find_executable("herding_agents", "sheep_agent");
  if (world.empty() || dog.empty() || sheep.empty()) {
    FAIL() << "ode_world / dog_agent / sheep_agent not installed: they are dependencies of "
              "experiment_runner";
  }
  const std::string out = tmp("paper_dds");
  std::string log;
  EXPECT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "run", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
           "--out", out, "--no-figures"},
          150, &log),
      0)
      << log;
  const auto j = read_json(out + "/summary.json");
  EXPECT_EQ(j["outcome"], "success") << j.dump(2);
  // Where the wall time went: start-up, episode and teardown, adding up to the whole.
  const auto& phases = j["wall_phases_s"];
  ASSERT_TRUE(phases.is_object()) << j.dump(2);
  const double startup_s = phases["startup"].get<double>(), run_s = phases["run"].get<double>(),
               teardown_s = phases["teardown"].get<double>();
  EXPECT_GT(startup_s, 0.0);
  EXPECT_GT(run_s, 0.0);
  EXPECT_GE(teardown_s, 0.0);
  EXPECT_NEAR(startup_s + run_s + teardown_s, j["wall_time_s"].get<double>(), 0.005);
  const auto& cpu = j["cpu_s"];
  ASSERT_TRUE(cpu.is_object()) << j.dump(2);
  for (const char* process :
       {"ode_world", "dog_agent[1]", "dog_agent[2]", "sheep_agent", "experiment_runner"}) {
    ASSERT_TRUE(cpu.contains(process)) << process << " missing in " << cpu.dump();
    // Every process ran a whole episode: more than a millisecond of CPU, less than the wall
    // time of the run times the cores it could have had.
    const double used_s = cpu[process]["user"].get<double>() + cpu[process]["system"].get<double>();
    EXPECT_GT(used_s, 0.001) << process;
    EXPECT_LT(used_s, j["wall_time_s"].get<double>() * std::thread::hardware_concurrency() + 0.01)
        << process;
  }
  // The real episode's recording: every message decodes with nothing but its channel's
  // schema, and what it says agrees with the episode (ticks in order, only its robots).
  const auto f = hr::McapReader::read(out + "/bus.mcap");
  EXPECT_TRUE(f.complete);
  EXPECT_GT(f.messages.size(), 100u);
  std::map<std::string, std::size_t> per_topic;
  std::uint64_t last_tick = 0;
  for (const auto& m : f.messages) {
    const auto& ch = f.channels.at(m.channel_id);
    const auto& schema = f.schemas.at(ch.schema_id);
    nlohmann::json d;
    ASSERT_NO_THROW(d = hr::CdrDecoder::of_schema(schema.encoding, schema.name, schema.data)
                            .decode(schema.name, m.data))
        << ch.topic;
    ++per_topic[ch.topic];
    if (ch.topic == "/herding/world_state") {
      EXPECT_GE(d["tick"].get<std::uint64_t>(), last_tick);  // republished ticks repeat
      last_tick = d["tick"].get<std::uint64_t>();
      EXPECT_EQ(d["robots"].size(), 4u);
    } else if (ch.topic == "/herding/cmd_vel") {
      const auto id = d["robot_id"].get<std::uint32_t>();
      EXPECT_TRUE(id == 1 || id == 2 || id == 11 || id == 12) << id;
    } else if (ch.topic == "/herding/immune_signal") {
      const auto sender = d["sender"].get<std::uint32_t>();
      EXPECT_TRUE(sender == 1 || sender == 2) << sender;
    }
  }
  EXPECT_GE(last_tick + 1, j["ticks"].get<std::uint64_t>());
  EXPECT_GE(per_topic["/herding/world_state"], j["ticks"].get<std::size_t>());
  // Every controller answered every tick: 4 robots' commands, 2 dogs' signals per tick.
  EXPECT_GE(per_topic["/herding/cmd_vel"], 4 * (j["ticks"].get<std::size_t>() - 1));
  EXPECT_GE(per_topic["/herding/immune_signal"], 2 * (j["ticks"].get<std::size_t>() - 1));
}

// Tests that `configs` writes a scenario's process configurations without starting anything
// and prints one command per process (the recorder, the world, each dog, the sheep, then the
// judge line), says which bus they use, with the seed and strategy asked for in the files.
// test_hand_run runs the commands on the secured bus.
TEST(RunCli, ConfigsWritesTheProcessFilesAndTheirCommands) {
  const std::string out = tmp("configs");
  std::string text;
  EXPECT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "configs", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
           "--out", out, "--seed", "3", "--strategy", "greedy", "--insecure"},
          30, &text),
      0);
  EXPECT_NE(text.find("# bus: ROS_DOMAIN_ID 71, UNSECURED (--insecure)"), std::string::npos)
      << text;
  for (const char* f : {"world.yaml", "world_model.yaml", "dogs.yaml", "sheep.yaml"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f << "\n" << text;
  }
  // The files by their absolute, normal path.
  const std::string dir = fs::absolute(out).lexically_normal().string();
  // The seed and the strategy are in the files, the one place the processes learn them from.
  EXPECT_NE(text.find("ode_world --config " + dir + "/world.yaml\n"), std::string::npos) << text;
  EXPECT_NE(text.find("dog_agent --config " + dir + "/dogs.yaml --robot-id 2 --exit-with-world\n"),
            std::string::npos)
      << text;
  // The recorder starts the world (it waits for its START): it is told the scenario.
  EXPECT_NE(
      text.find(" record " + dir + "/bus.mcap --scenario " +
                fs::absolute(std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml").string() +
                "\n"),
      std::string::npos)
      << text;
  EXPECT_NE(slurp(out + "/world.yaml").find("wait_for_start: true"), std::string::npos);
  EXPECT_NE(text.find(" judge " + dir + "/bus.mcap --scenario "), std::string::npos) << text;
  EXPECT_NE(text.find(" --seed 3 --strategy greedy --out " + dir + "\n"), std::string::npos)
      << text;
  EXPECT_NE(slurp(out + "/world_model.yaml").find("seed: 3"), std::string::npos);
  EXPECT_NE(text.find("sheep_agent --config " + dir + "/sheep.yaml --robot-ids 11,12"),
            std::string::npos)
      << text;
  EXPECT_NE(slurp(out + "/dogs.yaml").find("greedy"), std::string::npos);
  // Runnable as printed: every command starts with the full path of an existing program (the
  // agents live in lib/herding_agents/, not on PATH).
  std::istringstream lines(text);
  int commands = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] == '#' || line.rfind("wrote ", 0) == 0) continue;
    ++commands;
    EXPECT_TRUE(line.find(" judge ") != std::string::npos ||
                line.find("--strategy") == std::string::npos)
        << line;  // only the judge line: the processes read it from their files
    const std::string program = line.substr(0, line.find(' '));
    EXPECT_TRUE(fs::path(program).is_absolute()) << line;
    EXPECT_EQ(::access(program.c_str(), X_OK), 0) << line;
  }
  EXPECT_EQ(commands, 6) << text;                   // recorder, world, two dogs, the sheep, judge
  EXPECT_FALSE(fs::exists(out + "/summary.json"));  // nothing ran
  // A strategy nobody knows is refused before anything is written.
  const std::string bad_out = tmp("configs_bad");
  EXPECT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "configs", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
           "--out", bad_out, "--strategy", "gredy"},
          30),
      2);
  EXPECT_FALSE(fs::exists(bad_out));
}

// Tests that `experiment_runner parity` runs a user's scenario in both engines and reports
// them identical (exit 0), as a user checks their own scenario.
TEST(RunCli, ParityCommandFindsBothEnginesIdentical) {
  const std::string out = tmp("parity");
  std::string text;
  EXPECT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "parity", std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml",
           "--seeds", "1", "--strategies", "immune,greedy", "--out", out},
          60, &text),
      0);
  EXPECT_NE(text.find("2 of 2 episodes identical in both engines"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(out + "/greedy_seed1/dds/summary.json"));
  EXPECT_TRUE(fs::exists(out + "/greedy_seed1/inproc/trajectories.csv"));
}

// Tests that a strategy plugin that throws ends `run` with exit 4 in process and over DDS alike
// (over DDS it ran to the time limit, exit 0), and that `parity` finds the two endings
// identical (issue 28).
TEST(RunCli, ThrowingStrategyExitsFourInBothEnginesAndParityAgrees) {
  const std::string dir = tmp("throwing");
  fs::create_directories(dir);
  const std::string scenario = dir + "/throwing.yaml";
  std::ofstream(scenario) << "format_version: 1\nname: throwing\n"
                             "safety_zone: {x_m: 0.5, y_m: 0.3, radius_m: 0.25}\n"
                             "plugins: [\"" THROWING_PLUGIN
                             "\"]\n"
                             "robots:\n"
                             "  - {id: 1, role: dog, pose: {x_m: -0.9, y_m: 0.0}}\n"
                             "  - {id: 11, role: sheep, pose: {x_m: 0.0, y_m: -0.4}}\n"
                             "dogs: {strategy: test-throws}\n"
                             "episode: {time_limit_s: 30}\n";
  std::string text;
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "run", scenario, "--inproc", "--no-figures", "--out",
                 dir + "/inproc"},
                60, &text),
            4)
      << text;
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "run", scenario, "--no-figures", "--out", dir + "/dds"}, 60,
                &text),
            4)
      << text;
  EXPECT_NE(text.find("threw at tick 10: decide() failed on purpose"), std::string::npos) << text;
  EXPECT_EQ(
      run({EXPERIMENT_RUNNER_EXE, "parity", scenario, "--seeds", "1", "--out", dir + "/parity"}, 60,
          &text),
      0)
      << text;
  EXPECT_NE(text.find("in-process error, DDS error: identical"), std::string::npos) << text;
}

// Tests that a scenario name with shell metacharacters stays a folder name: the figures are
// drawn in results/<name>/figures and the command hidden in the name never runs.
TEST(RunCli, ScenarioNameWithShellMetacharactersRunsNothing) {
  const std::string cwd = tmp("metachar");
  fs::create_directories(cwd);
  const std::string name = "x';touch F;'";
  std::string yaml = slurp(std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml");
  const std::string key = "name: paper_1dog_1sheep";
  ASSERT_NE(yaml.find(key), std::string::npos);
  yaml.replace(yaml.find(key), key.size(), "name: \"" + name + "\"");
  std::ofstream(cwd + "/scenario.yaml") << yaml;
  ChildProcess::Options in_cwd;
  in_cwd.cwd = cwd;
  std::string log;
  EXPECT_EQ(run({EXPERIMENT_RUNNER_EXE, "run", "scenario.yaml", "--inproc"}, 120, &log, in_cwd), 0)
      << log;
  EXPECT_FALSE(fs::exists(cwd + "/F")) << "the scenario name was run as a shell command";
  const std::string out = cwd + "/results/" + name;
  EXPECT_TRUE(fs::exists(out + "/summary.json")) << log;
  EXPECT_TRUE(fs::exists(out + "/figures/trajectories.png")) << slurp(out + "/plot.log");
}

// Tests that the in-process engine has a stall check as the DDS run has: a tick that takes
// longer than stall_timeout_s of wall time ends the episode as an error saying so, in the
// DDS run's words (test_engine_parity's WorldThatStalls holds both engines to them).
TEST(RunCli, InprocTickSlowerThanTheStallTimeoutIsAnError) {
  const er::Scenario s = er::load_scenario(std::string(SCENARIO_DIR) + "/paper_1dog_1sheep.yaml");
  er::InprocEpisodeOptions o;
  o.out_dir = tmp("inproc_stall");
  o.stall_timeout_s = 1e-9;  // any tick is slower
  const er::EpisodeResult r = er::run_inproc_episode(er::plan_episode(s, {}), o);
  EXPECT_EQ(r.outcome, er::Outcome::kError);
  const auto j = read_json(o.out_dir + "/summary.json");
  EXPECT_NE(j["reason"].get<std::string>().find("world stalled: no new tick for"),
            std::string::npos)
      << j;
  EXPECT_NE(j["reason"].get<std::string>().find("(last tick 0;"), std::string::npos) << j;
}

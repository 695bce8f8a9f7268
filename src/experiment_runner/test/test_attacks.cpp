// Attack tests (docs/reliability.md): a rogue participant (rogue_peer) on the episode's
// loopback domain forges each kind of sample issue 17 found accepted; the episode's result
// must be the one it has without the rogue, and the forgeries must show as refused faults.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "attacked_run.hpp"
#include "herding_testing/child_process.hpp"

namespace fs = std::filesystem;
using herding_testing::ChildProcess;

namespace {
std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "/attack_" + std::to_string(::getpid()) + "_" + name;
}
nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

const std::string kScenario = std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml";

// clang-tidy 14 takes the implicit special members, through nlohmann::json's, for throwing.
struct Episode {  // NOLINT(bugprone-exception-escape)
  nlohmann::json summary;
  std::string log;
  bool attacked = false;  // the rogue said its first forgery was out
};

// One lockstep episode of the paper scenario, with `rogue_mode` forging meanwhile (or none).
// `secure_dir`: the episode runs on the secured bus; `rogue_identity`: the rogue presents
// that identity of it (empty: the rogue has no credentials at all).
Episode run_episode(const std::string& name, const std::string& rogue_mode,
                    const std::string& secure_dir = "", const std::string& rogue_identity = "") {
  Episode ep;
  const std::string out = tmp(name);
  std::optional<ChildProcess> rogue;
  if (!rogue_mode.empty()) {
    ChildProcess::Options options;
    if (!rogue_identity.empty()) {
      options.env = {{"HERDING_DDS_SECURITY", secure_dir},
                     {"HERDING_DDS_IDENTITY", rogue_identity}};
    }
    // Started first; it joins the episode under way (tick 25 of ~314), as the rogue of issue
    // 17 did, and forges from then on. A rogue there before a controller's first sample takes
    // its place on the unsecured bus (first come, docs/reliability.md): only the secured bus,
    // the default, closes that.
    rogue.emplace(std::vector<std::string>{ROGUE_PEER_EXE, rogue_mode, "--robot",
                                           rogue_mode == "signal" ? "2" : "1", "--from-tick", "25"},
                  options);
  }
  std::vector<std::string> argv = {EXPERIMENT_RUNNER_EXE, "run", kScenario, "--out", out,
                                   "--no-figures"};
  if (!secure_dir.empty()) {
    argv.push_back("--secure");
    argv.push_back(secure_dir);
  } else {
    argv.push_back("--insecure");
  }
  ChildProcess runner(argv);
  const experiment_runner_test::AttackedRun run =
      experiment_runner_test::finish_attacked_run(name, runner, rogue);
  ep.log = run.log;
  ep.attacked = run.attacked;
  ep.summary = read_json(out + "/summary.json");
  return ep;
}

std::uint64_t fault(const nlohmann::json& summary, const std::string& kind) {
  return summary.contains("faults") ? summary["faults"].value(kind, std::uint64_t{0}) : 0;
}

class Attacks : public ::testing::TestWithParam<std::pair<std::string, std::string>> {
 protected:
  static void SetUpTestSuite() { baseline_ = new Episode(run_episode("baseline", "")); }
  static void TearDownTestSuite() { delete baseline_; }
  static Episode* baseline_;
};
Episode* Attacks::baseline_ = nullptr;

}  // namespace

// Tests that a rogue on the unsecured loopback domain forging one kind of sample (the
// parameter: rogue_peer's mode, and the fault the refusal is counted as) changes nothing of
// the episode's result, and that the forgeries were seen and refused.
TEST_P(Attacks, ForgeryIsRefusedAndResultUnchanged) {
  const auto& [mode, refused] = GetParam();
  ASSERT_TRUE(baseline_->summary.is_object()) << baseline_->log;
  ASSERT_EQ(baseline_->summary["outcome"], "success") << baseline_->summary.dump(2);
  const Episode ep = run_episode(mode, mode);
  ASSERT_TRUE(ep.summary.is_object()) << ep.log;
  EXPECT_TRUE(ep.attacked) << "the rogue never attacked:\n" << ep.log;
  const auto& b = baseline_->summary;
  const auto& a = ep.summary;
  EXPECT_EQ(a["outcome"], b["outcome"]) << a.dump(2);
  EXPECT_EQ(a["degraded"], false) << a.dump(2);
  EXPECT_EQ(a["ticks"], b["ticks"]) << a.dump(2);
  EXPECT_EQ(a["time_to_herd_s"], b["time_to_herd_s"]) << a.dump(2);
  EXPECT_EQ(a["allocation_switches_total"], b["allocation_switches_total"]) << a.dump(2);
  EXPECT_EQ(a["dog_path_length_total_m"], b["dog_path_length_total_m"]) << a.dump(2);
  EXPECT_EQ(a["dogs"].size(), 2u) << a["dogs"].dump();  // no robot "R77"
  EXPECT_EQ(a["sheep"].size(), 2u) << a["sheep"].dump();
  EXPECT_GT(fault(a, refused), 0u) << "no " << refused << " among " << a["faults"].dump();
}

INSTANTIATE_TEST_SUITE_P(
    Rogue, Attacks,
    ::testing::Values(std::make_pair("world-state", "rejected.world_state.foreign_writer"),
                      std::make_pair("nan", "rejected.world_state.foreign_writer"),
                      std::make_pair("cmd", "foreign_commands"),
                      std::make_pair("signal", "rejected.immune_signal.foreign_writer"),
                      std::make_pair("unknown-sender", "rejected.immune_signal.unknown_sender"),
                      std::make_pair("control", "foreign_controls")),
    [](const auto& param_info) {
      std::string n = param_info.param.first;
      for (char& c : n)
        if (c == '-') c = '_';
      return n;
    });

namespace {
// The secured bus: credentials made by tools/make-security once for the suite.
class SecuredAttacks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(tmp("credentials"));
    std::string said;
    ASSERT_EQ(herding_testing::run(
                  {std::string(TOOLS_DIR) + "/make-security", *dir_, "--dogs", "1,2"}, 60.0, &said),
              0)
        << said;
    baseline_ = new Episode(run_episode("secured_baseline", "", *dir_));
  }
  static void TearDownTestSuite() {
    delete baseline_;
    fs::remove_all(*dir_);
    delete dir_;
  }
  static void expect_unchanged(const Episode& ep) {
    ASSERT_TRUE(baseline_->summary.is_object()) << baseline_->log;
    ASSERT_EQ(baseline_->summary["outcome"], "success") << baseline_->log;
    ASSERT_TRUE(ep.summary.is_object()) << ep.log;
    for (const char* key : {"outcome", "ticks", "time_to_herd_s", "allocation_switches_total",
                            "dog_path_length_total_m", "degraded"}) {
      EXPECT_EQ(ep.summary[key], baseline_->summary[key]) << key << "\n" << ep.log;
    }
    // Nothing forged even reached a reader to be refused there: access control stopped it.
    for (const auto& [kind, n] : ep.summary["faults"].items()) {
      EXPECT_TRUE(kind.find("foreign") == std::string::npos &&
                  kind.find("unknown_sender") == std::string::npos)
          << kind << " = " << n;
    }
  }
  static std::string* dir_;
  static Episode* baseline_;
};
std::string* SecuredAttacks::dir_ = nullptr;
Episode* SecuredAttacks::baseline_ = nullptr;
}  // namespace

// Tests that on the secured bus a rogue without credentials never even sees the episode
// (discovery is authenticated): it never attacks, and the result and faults are those of the
// secured run without it.
TEST_F(SecuredAttacks, RogueWithoutCredentialsSeesNothingAndChangesNothing) {
  const Episode ep = run_episode("secured_no_credentials", "world-state", *dir_);
  EXPECT_FALSE(ep.attacked) << ep.log;
  expect_unchanged(ep);
}

// Tests that a rogue with a valid identity of the project CA but no permission to write
// (tools/make-security's "intruder") cannot create a writer of any forged topic, and the
// result and faults are unchanged.
TEST_F(SecuredAttacks, RogueWithoutPermissionCannotWrite) {
  for (const char* mode : {"world-state", "control"}) {
    const Episode ep =
        run_episode(std::string("secured_intruder_") + mode, mode, *dir_, "intruder");
    EXPECT_FALSE(ep.attacked) << ep.log;
    EXPECT_NE(ep.log.find("dds_create_writer"), std::string::npos) << ep.log;
    expect_unchanged(ep);
  }
}

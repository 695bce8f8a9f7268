// Attack tests of one identity per robot (docs/reliability.md, "One identity per robot"): a
// rogue (rogue_peer) with a valid identity of the episode's own credentials forges for a robot
// that identity is not: a dog_2 key commanding sheep 11, the sheep key driving dog 1, a dog_1
// key signing as dog 2, each started before the runner (there first, forging from the first
// tick it sees) and after it (joining at tick 25). Every forgery must be refused and counted,
// and the result must be the secured run's without the rogue.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "attacked_run.hpp"
#include "herding_dds/endpoint_identity.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/writer.hpp"
#include "herding_dds/writer_identities.hpp"
#include "herding_msgs/msgs.hpp"
#include "herding_testing/child_process.hpp"
#include "herding_testing/poll_until.hpp"

namespace fs = std::filesystem;
using herding_testing::ChildProcess;

namespace {
std::string tmp(const std::string& name) {
  return ::testing::TempDir() + "/identity_attack_" + std::to_string(::getpid()) + "_" + name;
}

const std::string kScenario = std::string(SCENARIO_DIR) + "/paper_2dogs_2sheep.yaml";

struct Rogue {
  std::string mode;                  // rogue_peer's: cmd or signal
  std::string robot;                 // the robot commanded, or the dog impersonated
  std::string identity;              // the valid key it holds
  std::vector<std::string> refused;  // summary faults that must count its forgeries
};

// clang-tidy 14 takes the implicit special members, through nlohmann::json's, for throwing.
struct Episode {  // NOLINT(bugprone-exception-escape)
  nlohmann::json summary;
  std::string log;
  bool attacked = false;  // the rogue said its first forgery was out
};

// One secured lockstep episode of the paper scenario; with `rogue`, that rogue started before
// the runner (`rogue_first`) or after it.
Episode run_episode(const std::string& name, const std::string& creds,
                    const std::optional<Rogue>& rogue = std::nullopt, bool rogue_first = true) {
  Episode ep;
  const std::string out = tmp(name);
  std::optional<ChildProcess> rogue_process;
  auto start_rogue = [&] {
    ChildProcess::Options options;
    options.env = {{"HERDING_DDS_SECURITY", creds}, {"HERDING_DDS_IDENTITY", rogue->identity}};
    // It publishes where its key allows (its own identity's partition) and offers the lease
    // the agents' readers ask for, so that the dogs hear it as well as the runner.
    rogue_process.emplace(
        std::vector<std::string>{ROGUE_PEER_EXE, rogue->mode, "--robot", rogue->robot,
                                 "--partition", rogue->identity, "--lease-s", "0.5", "--from-tick",
                                 rogue_first ? "0" : "25"},
        options);
  };
  if (rogue && rogue_first) start_rogue();
  ChildProcess runner(
      {EXPERIMENT_RUNNER_EXE, "run", kScenario, "--out", out, "--no-figures", "--secure", creds});
  if (rogue && !rogue_first) start_rogue();
  const experiment_runner_test::AttackedRun run =
      experiment_runner_test::finish_attacked_run(name, runner, rogue_process);
  ep.log = run.log;
  ep.attacked = run.attacked;
  std::ifstream in(out + "/summary.json");
  ep.summary = nlohmann::json::parse(in, nullptr, false);
  return ep;
}

std::uint64_t fault(const nlohmann::json& summary, const std::string& kind) {
  return summary.contains("faults") ? summary["faults"].value(kind, std::uint64_t{0}) : 0;
}

class IdentityAttacks : public ::testing::TestWithParam<std::tuple<std::string, bool>> {
 protected:
  static void SetUpTestSuite() {
    creds_ = new std::string(tmp("credentials"));
    std::string said;
    ASSERT_EQ(
        herding_testing::run({std::string(TOOLS_DIR) + "/make-security", *creds_, "--dogs", "1,2"},
                             60.0, &said),
        0)
        << said;
    baseline_ = new Episode(run_episode("baseline", *creds_));
  }
  static void TearDownTestSuite() {
    delete baseline_;
    fs::remove_all(*creds_);
    delete creds_;
  }
  static std::string* creds_;
  static Episode* baseline_;
};
std::string* IdentityAttacks::creds_ = nullptr;
Episode* IdentityAttacks::baseline_ = nullptr;

Rogue rogue_named(const std::string& name) {
  if (name == "dog2_commands_sheep11") return {"cmd", "11", "dog_2", {"wrong_identity_commands"}};
  if (name == "sheep_drives_dog1") return {"cmd", "1", "sheep", {"wrong_identity_commands"}};
  // The runner refuses them for the record, dog 1's agent for its decisions, and dog 2's as
  // signals of its own id from another writer.
  return {"signal",
          "2",
          "dog_1",
          {"rejected.immune_signal.wrong_identity", "agent.immune_signal.wrong_identity",
           "agent.immune_signal.own_id"}};
}

}  // namespace

// Tests that a rogue holding a valid key of one robot (the parameter: which forgery, and
// whether it starts before the runner) cannot act for another: its forgeries are refused and
// counted, and the episode's result is the one without it.
TEST_P(IdentityAttacks, ForgeryForAnotherRobotIsRefusedAndResultUnchanged) {
  const auto& [name, rogue_first] = GetParam();
  ASSERT_TRUE(baseline_->summary.is_object()) << baseline_->log;
  ASSERT_EQ(baseline_->summary["outcome"], "success") << baseline_->log;
  const Rogue rogue = rogue_named(name);
  // A lockstep episode lasts about 0.4 s of wall time: a rogue started first may still be in
  // its security handshakes when it ends, and never see a tick to forge. Such a run is
  // judged too (it must be unchanged) and the episode run again, at most three times.
  Episode ep;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    ep = run_episode(name + (rogue_first ? "_before_" : "_after_") + std::to_string(attempt),
                     *creds_, rogue, rogue_first);
    ASSERT_TRUE(ep.summary.is_object()) << ep.log;
    for (const char* key : {"outcome", "ticks", "time_to_herd_s", "allocation_switches_total",
                            "dog_path_length_total_m", "degraded"}) {
      EXPECT_EQ(ep.summary[key], baseline_->summary[key]) << key << "\n" << ep.summary.dump(2);
    }
    if (ep.attacked) break;
  }
  EXPECT_TRUE(ep.attacked) << "the rogue never attacked in 3 episodes:\n" << ep.log;
  for (const std::string& kind : rogue.refused) {
    EXPECT_GT(fault(ep.summary, kind), 0u)
        << "no " << kind << " among " << ep.summary["faults"].dump();
  }
  // A refused writer is no peer to wait for: dog 2, which dropped the signals "of its own id"
  // unjudged, counted the rogue live and waited for it on 313-337 of about 316 ticks.
  EXPECT_LT(fault(ep.summary, "peer_wait_timeouts"), 30u) << ep.summary["faults"].dump();
  std::printf(
      "%s: outcome %s, %s ticks; refused:", (name + (rogue_first ? " before" : " after")).c_str(),
      ep.summary["outcome"].dump().c_str(), ep.summary["ticks"].dump().c_str());
  for (const std::string& kind : rogue.refused) {
    std::printf(" %s=%llu", kind.c_str(), static_cast<unsigned long long>(fault(ep.summary, kind)));
  }
  std::printf(" peer_wait_timeouts=%llu\n",
              static_cast<unsigned long long>(fault(ep.summary, "peer_wait_timeouts")));
}

INSTANTIATE_TEST_SUITE_P(ValidKeyOfAnotherRobot, IdentityAttacks,
                         ::testing::Combine(::testing::Values("dog2_commands_sheep11",
                                                              "sheep_drives_dog1",
                                                              "dog1_signals_as_dog2"),
                                            ::testing::Bool()),
                         [](const auto& param_info) {
                           return std::get<0>(param_info.param) + (std::get<1>(param_info.param)
                                                                       ? "_rogue_first"
                                                                       : "_runner_first");
                         });

// Tests that access control itself keeps each key to its own partition: a dog_2 or sheep
// identity may create a command writer only in its own, never in dog_1's, and a dog_1
// identity a signal writer only in dog_1's (DDS_RETCODE_NOT_ALLOWED_BY_SECURITY); a patched
// library that skipped this local check is refused the same way where the remote writer is
// matched (Cyclone's check_remote_datawriter checks the same partitions).
TEST(IdentityPermissions, AKeyPublishesOnlyInItsOwnPartition) {
  const std::string creds = tmp("permissions");
  std::string said;
  ASSERT_EQ(herding_testing::run(
                {std::string(TOOLS_DIR) + "/make-security", creds, "--dogs", "1,2"}, 60.0, &said),
            0)
      << said;
  namespace hd = herding_dds;
  namespace hm = herding_msgs;
  auto command_writer = [&](const std::string& identity, const std::string& partition) {
    hd::Participant p(std::nullopt, hd::SecurityFiles{creds, identity});
    try {
      hd::Writer<hm::VelocityCommand> w(p, hm::topics::kVelocityCommand, hd::QosProfile::kCommands,
                                        {}, {}, hd::Batching::kOff,
                                        hd::identity_partitions(partition));
      return DDS_RETCODE_OK;
    } catch (const hd::DdsError& e) {
      return e.code();
    }
  };
  EXPECT_EQ(command_writer("dog_2", "dog_2"), DDS_RETCODE_OK);
  EXPECT_EQ(command_writer("dog_2", "dog_1"), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  EXPECT_EQ(command_writer("dog_2", "sheep"), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  EXPECT_EQ(command_writer("sheep", "sheep"), DDS_RETCODE_OK);
  EXPECT_EQ(command_writer("sheep", "dog_1"), DDS_RETCODE_NOT_ALLOWED_BY_SECURITY);
  hd::Participant dog_1(std::nullopt, hd::SecurityFiles{creds, "dog_1"});
  EXPECT_THROW(
      hd::Writer<hm::ImmuneSignal>(dog_1, hm::topics::kImmuneSignal, hd::QosProfile::kSignals, {},
                                   {}, hd::Batching::kOff, hd::identity_partitions("dog_2")),
      hd::DdsError);
  EXPECT_NO_THROW(hd::Writer<hm::ImmuneSignal>(dog_1, hm::topics::kImmuneSignal,
                                               hd::QosProfile::kSignals, {}, {}, hd::Batching::kOff,
                                               hd::identity_partitions("dog_1")));
  fs::remove_all(creds);
}

// Tests that a revoked key (make-security --revoke) is refused by every participant that
// has the CA's revocation list, though its holder kept the key, certificate and permissions
// from before: a dog_1 writer (another process: Cyclone keeps one identity per process)
// matches the world's command reader, the leaked dog_2 writer never does, and the folder
// will not make dog_2 again.
TEST(IdentityRevocation, ARevokedKeyCannotJoinAndIsNotMadeAgain) {
  namespace hd = herding_dds;
  namespace hm = herding_msgs;
  const std::string creds = tmp("revocation");
  const std::string leaked = tmp("leaked");
  const std::string maker = std::string(TOOLS_DIR) + "/make-security";
  std::string said;
  ASSERT_EQ(herding_testing::run({maker, creds, "--dogs", "1,2"}, 60.0, &said), 0) << said;
  fs::create_directories(leaked);
  for (const char* f : {"ca.pem", "governance.p7s"}) fs::copy(creds + "/" + f, leaked + "/" + f);
  fs::copy(creds + "/dog_2", leaked + "/dog_2", fs::copy_options::recursive);
  ASSERT_EQ(herding_testing::run({maker, creds, "--revoke", "dog_2"}, 60.0, &said), 0) << said;
  EXPECT_FALSE(fs::exists(creds + "/dog_2"));

  hd::Participant world(std::nullopt, hd::SecurityFiles{creds, "world"});
  hd::Reader<hm::VelocityCommand> commands(world, hm::topics::kVelocityCommand,
                                           hd::QosProfile::kCommands);
  auto writer_of = [](const std::string& dir, const std::string& identity) {
    ChildProcess::Options options;
    options.env = {{"HERDING_DDS_SECURITY", dir}, {"HERDING_DDS_IDENTITY", identity}};
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{ROGUE_PEER_EXE, "cmd", "--partition", identity}, options);
  };
  // Whether a writer in `partition` is among those the world's reader matched.
  auto matched_in = [&](const std::string& partition) {
    dds_instance_handle_t writers[16];
    const dds_return_t n = dds_get_matched_publications(commands.handle(), writers, 16);
    for (dds_return_t i = 0; i < n && i < 16; ++i) {
      const auto parts = hd::writer_partitions(commands.handle(), writers[i]);
      if (parts && std::find(parts->begin(), parts->end(), partition) != parts->end()) {
        return true;
      }
    }
    return false;
  };
  const auto dog_1 = writer_of(creds, "dog_1");
  const auto dog_2 = writer_of(leaked, "dog_2");
  ASSERT_TRUE(herding_testing::poll_until([&] { return matched_in("dog_1"); }, 20.0))
      << "the unrevoked dog_1 never matched\n"
      << dog_1->output();
  // Authentication is refused at the handshake, which the unrevoked dog has passed by now.
  EXPECT_FALSE(herding_testing::poll_until([&] { return matched_in("dog_2"); }, 3.0))
      << "the revoked dog_2 matched";

  const int rc = herding_testing::run({maker, creds, "--dogs", "1,2"}, 60.0, &said);
  EXPECT_EQ(rc, 2) << said;
  EXPECT_NE(said.find("dog_2 was revoked"), std::string::npos) << said;
  fs::remove_all(creds);
  fs::remove_all(leaked);
}

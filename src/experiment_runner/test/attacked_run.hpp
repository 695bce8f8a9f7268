// The end of an attack test's episode (test_attacks, test_identity_attacks): the runner's
// exit, then the rogue beside it, if any, stopped and heard.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>

#include <optional>
#include <string>

#include "herding_testing/child_process.hpp"

namespace experiment_runner_test {

struct AttackedRun {
  std::string log;        // the runner's output, then the rogue's
  bool attacked = false;  // the rogue said its first forgery was out
};

// Waits for `runner` (an `experiment_runner run`, which must exit 0 within 150 s), then stops
// `rogue`. `name` labels the failures.
inline AttackedRun finish_attacked_run(const std::string& name,
                                       herding_testing::ChildProcess& runner,
                                       std::optional<herding_testing::ChildProcess>& rogue) {
  AttackedRun r;
  const int rc = runner.wait_exit(150.0);
  EXPECT_NE(rc, herding_testing::ChildProcess::kRunning) << name << ": the runner hung";
  EXPECT_EQ(rc, 0) << name << ": runner exit " << rc << "\n" << runner.output_tail();
  r.log = runner.output();
  if (rogue) {
    // It says so on its first forgery; by the runner's end that has happened or never will.
    r.attacked = rogue->wait_for_line("attacking", 1.0).has_value();
    rogue->stop(SIGTERM, 3.0);
    r.log += rogue->output();
  }
  return r;
}

}  // namespace experiment_runner_test

// The executables' command lines: --help, and clear exit-code-2 errors for bad input.
#include <gtest/gtest.h>

#include "process_util.hpp"

using namespace agents_test;

// Tests that --help of both executables succeeds and documents the contract flags.
TEST(AgentsCli, HelpDocumentsFlags) {
  const std::string out = tmp("help.out");
  ASSERT_EQ(wait_exit(spawn({env("HERDING_DOG_AGENT"), "--help"}, out), 20.0), 0);
  std::string text = slurp(out);
  for (const char* flag : {"--config", "--robot-id", "--strategy", "--plugin", "immune-dynamic"}) {
    EXPECT_NE(text.find(flag), std::string::npos) << flag << "\n" << text;
  }
  ASSERT_EQ(wait_exit(spawn({env("HERDING_SHEEP_AGENT"), "--help"}, out), 20.0), 0);
  text = slurp(out);
  for (const char* flag : {"--config", "--robot-ids", "--model", "paper"}) {
    EXPECT_NE(text.find(flag), std::string::npos) << flag << "\n" << text;
  }
}

// Tests that a bad config, unknown strategy or parameter, or bad robot id list exits with 2 and
// a message naming the file, line and key.
TEST(AgentsCli, BadInputExitsTwoWithMessage) {
  const std::string err = tmp("bad.err");
  const std::string bad = write_file("bad.yaml", "seed: 1\ncontrol:\n  max_speed: 3\n");
  EXPECT_EQ(
      wait_exit(spawn({env("HERDING_DOG_AGENT"), "--config", bad, "--robot-id", "1"}, "", err),
                20.0),
      2);
  EXPECT_NE(slurp(err).find(bad + ":3:3: control.max_speed: unknown key"), std::string::npos)
      << slurp(err);
  const std::string good = write_file("good.yaml", "strategy: {name: immune, params: {nope: 1}}\n");
  EXPECT_EQ(
      wait_exit(spawn({env("HERDING_DOG_AGENT"), "--config", good, "--robot-id", "1"}, "", err),
                20.0),
      2);
  EXPECT_NE(slurp(err).find("strategy.params.nope"), std::string::npos) << slurp(err);
  EXPECT_EQ(wait_exit(spawn({env("HERDING_DOG_AGENT"), "--config", good, "--robot-id", "1",
                             "--strategy", "no-such"},
                            "", err),
                      20.0),
            2);
  EXPECT_NE(slurp(err).find("unknown dog strategy 'no-such'"), std::string::npos) << slurp(err);
  EXPECT_EQ(wait_exit(spawn({env("HERDING_DOG_AGENT"), "--config", good, "--robot-id", "1",
                             "--plugin", "/nonexistent/libx.so"},
                            "", err),
                      20.0),
            2);
  EXPECT_NE(slurp(err).find("cannot load strategy plugin"), std::string::npos) << slurp(err);
  EXPECT_EQ(wait_exit(spawn({env("HERDING_SHEEP_AGENT"), "--config", good, "--robot-ids", "1,x"},
                            "", err),
                      20.0),
            2);
  EXPECT_EQ(wait_exit(spawn({env("HERDING_DOG_AGENT"), "--config", "/nonexistent.yaml",
                             "--robot-id", "1"},
                            "", err),
                      20.0),
            2);
  EXPECT_NE(slurp(err).find("/nonexistent.yaml: cannot open agent configuration"),
            std::string::npos)
      << slurp(err);
}

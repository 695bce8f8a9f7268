#include "herding_cli/program.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace {

// argv for CLI11 from strings that outlive the call.
std::optional<int> parse_args(CLI::App& app, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return herding_cli::parse(app, static_cast<int>(argv.size()), argv.data());
}

int throws_runtime_error(int, char**) { throw std::runtime_error("boom"); }
int throws_int(int, char**) { throw 7; }
int returns_three(int, char**) { return 3; }

}  // namespace

// Tests that --help stops the program with 0, a bad command line with 2 (not CLI11's 109),
// and a good one lets it go on with the values parsed.
TEST(Program, ParseMapsHelpAndErrorsToTheWorkspaceExitCodes) {
  CLI::App app{"test"};
  int n = 0;
  app.add_option("--n", n, "a number");
  EXPECT_EQ(parse_args(app, {"prog", "--help"}), 0);
  CLI::App bad{"test"};
  bad.add_option("--n", n, "a number");
  EXPECT_EQ(parse_args(bad, {"prog", "--nope"}), herding_cli::kBadCommandLine);
  CLI::App typo{"test"};
  typo.add_option("--n", n, "a number");
  EXPECT_EQ(parse_args(typo, {"prog", "--n", "x"}), herding_cli::kBadCommandLine);
  CLI::App good{"test"};
  good.add_option("--n", n, "a number");
  EXPECT_EQ(parse_args(good, {"prog", "--n", "5"}), std::nullopt);
  EXPECT_EQ(n, 5);
}

// Tests that --help shows the default (CLI11: "--jobs INT=4") of every kind of option, in
// subcommands too, keeps a default_str given by hand, and shows none for an empty string or
// list or for a required option.
TEST(Program, HelpShowsEveryDefault) {
  CLI::App app{"test"};
  int jobs = 4;
  double rate_hz = 2.5;
  std::string name = "paper";
  std::string empty;
  std::vector<std::string> strategies{"immune", "greedy"};
  std::vector<std::string> plugins;
  int seeds = 10;
  app.add_option("--jobs", jobs, "episodes at once");
  app.add_option("--rate", rate_hz, "a rate");
  app.add_option("--empty", empty, "no default");
  app.add_option("--domain", name, "named by hand")->default_str("ROS_DOMAIN_ID");
  app.add_option("--plugin", plugins, "an empty list");
  app.add_option("--seeds", seeds, "required")->required();
  CLI::App* batch = app.add_subcommand("batch", "a subcommand");
  batch->add_option("--strategies", strategies, "a list");
  batch->add_option("--name", name, "a string");
  herding_cli::show_defaults(app);
  const std::string help = app.help();
  EXPECT_NE(help.find("INT=4 "), std::string::npos) << help;
  EXPECT_NE(help.find("FLOAT=2.5 "), std::string::npos) << help;
  EXPECT_NE(help.find("TEXT=ROS_DOMAIN_ID "), std::string::npos) << help;
  EXPECT_NE(help.find("--empty TEXT  "), std::string::npos) << help;
  EXPECT_EQ(help.find("[]"), std::string::npos) << help;
  EXPECT_EQ(help.find("=10"), std::string::npos) << help;
  const std::string sub_help = batch->help();
  EXPECT_NE(sub_help.find("TEXT=[immune,greedy]"), std::string::npos) << sub_help;
  EXPECT_NE(sub_help.find("TEXT=paper "), std::string::npos) << sub_help;
  // parse() does it itself: what every executable's --help prints.
  CLI::App program{"test"};
  program.add_option("--jobs", jobs, "episodes at once");
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(parse_args(program, {"prog", "--help"}), 0);
  EXPECT_NE(::testing::internal::GetCapturedStdout().find("INT=4 "), std::string::npos);
}

// Tests that guarded_main passes run_main's own exit code through and turns any exception,
// standard or not, into the failure code with a message naming the program.
TEST(Program, GuardedMainTurnsExceptionsIntoTheFailureCode) {
  char name[] = "prog";
  char* argv[] = {name, nullptr};
  EXPECT_EQ(herding_cli::guarded_main("prog", returns_three, 1, argv), 3);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(herding_cli::guarded_main("prog", throws_runtime_error, 1, argv, 4), 4);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "prog: boom\n");
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(herding_cli::guarded_main("prog", throws_int, 1, argv), 1);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "prog: unknown exception\n");
}

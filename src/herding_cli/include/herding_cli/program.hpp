// The top of every herding program. Its command line is parsed under one contract: --help and
// --version print and exit 0, a bad command line prints CLI11's message and exits 2 (CLI11's
// own codes, 105-114, would say nothing to a script). Its main() is guarded: an exception that
// escapes run_main becomes "PROGRAM: what" on stderr and the program's exit code for a
// failure, instead of std::terminate and a core dump.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <optional>

namespace herding_cli {

constexpr int kBadCommandLine = 2;

/// Makes --help show the default of every option of `app` and its subcommands ("--jobs
/// INT=4"): the value its variable holds now, before parsing. An option given a default_str of
/// its own keeps it (a sentinel such as -1 should say what it stands for); a required option,
/// and one whose default prints as nothing (an empty string or list), shows none.
inline void show_defaults(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (!option->get_default_str().empty() || option->get_required()) continue;
    option->capture_default_str();
    if (option->get_default_str() == "[]") option->default_str("");
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) show_defaults(*sub);
}

/// Parses argv into `app`, whose --help shows every default (show_defaults). Returns the exit
/// code when the program should stop now (0 after --help, kBadCommandLine after an error),
/// nothing when it should go on.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  show_defaults(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kBadCommandLine;
  }
  return std::nullopt;
}

/// The one main(): `run_main(argc, argv)`, with any exception it lets through reported as
/// "`program`: what" and turned into `failure_exit_code`.
inline int guarded_main(const char* program, int (*run_main)(int, char**), int argc, char** argv,
                        int failure_exit_code = 1) {
  try {
    return run_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: unknown exception\n", program);
  }
  return failure_exit_code;
}

}  // namespace herding_cli

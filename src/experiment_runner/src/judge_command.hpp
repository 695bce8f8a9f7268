// `experiment_runner judge RECORDING --scenario S`: a recorded run (processes started by hand,
// a real fleet through robot_bridge, or a runner's own bus.mcap) judged as a simulated episode
// of scenario S: summary.json, trajectories.csv, events.jsonl, the text summary on stdout and
// the figures, in the output folder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "episode_monitor.hpp"

namespace experiment_runner {

struct JudgeOptions {
  std::string recording;  // the MCAP file
  std::string scenario;   // the scenario YAML the run played
  std::optional<std::uint64_t> seed;
  std::string strategy;  // empty: the scenario's
  // Empty: the recording's folder (refused if a run's own summary.json is there).
  std::string out_dir;
  bool figures = true;
  bool quiet = false;  // no text summary on stdout
};

// Judges and writes the results; returns the outcome. Throws RecordingError, ScenarioError,
// StrategyChoiceError or std::runtime_error (an output folder it must not write).
Outcome judge_command(const JudgeOptions& options);

}  // namespace experiment_runner

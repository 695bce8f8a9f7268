// Judges a run from its recording (an MCAP file: experiment_runner's bus.mcap, `robot_bridge
// --record`, `experiment_runner record` beside hand-started processes) with the rules of a
// simulated episode: the recorded WorldStates, dog ImmuneSignals and world EpisodeEvents go,
// in log order, into an EpisodeMonitor of the scenario, as a DDS episode's taps feed them. The
// samples are decoded with the file's own schemas, as a tool knowing only the file would.
//
// Time: the world's stamps are sim time from 0 (ode_world); a real fleet's (robot_bridge) are
// ROS time, the system clock. A fleet's episode starts with its first WorldState in which every
// robot is alive (seen by the camera or its odometry): time and ticks count from there. Only
// the first world session is judged (a restarted world is a new episode); states after the
// world's ENDED event are not.
#pragma once

#include <nlohmann/json.hpp>

#include <memory>
#include <stdexcept>
#include <string>

#include "episode_monitor.hpp"

namespace experiment_runner {

// A recording that cannot be judged: not MCAP, no WorldState channel, a sample its schema
// does not decode, an arena that is not the scenario's. what() names the file and the topic.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// clang-tidy 14 takes the implicit special members, through nlohmann::json's, for throwing.
struct JudgedRecording {                    // NOLINT(bugprone-exception-escape)
  std::unique_ptr<EpisodeMonitor> monitor;  // finished: success, time limit or interrupted
  // summary.json's "recording": the file, what of it was judged and how time was counted.
  nlohmann::json recording;
};

// Judges `mcap_path` as an episode of `plan`. A recording that ends before the outcome is
// decided ends the episode as interrupted, saying when. Throws RecordingError.
JudgedRecording judge_recording(const std::string& mcap_path, const EpisodePlan& plan);

}  // namespace experiment_runner

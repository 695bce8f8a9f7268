// `experiment_runner record`: the recorder of a run whose processes were started by hand (the
// commands `experiment_runner configs` prints, or agents beside robot_bridge), so that
// `experiment_runner judge` can judge it afterwards. Records every herding topic, as a
// runner's bus.mcap does, until the world ends (its ENDED event, or its WorldState writer
// leaving the bus) or `interrupted` says so. On a secured bus it presents the identity its
// environment names (HERDING_DDS_IDENTITY=runner, which may read every topic).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <string>

namespace experiment_runner {

struct HandRunRecording {
  std::uint64_t messages = 0;
  bool world_ended = false;  // false: interrupted first
};

// Records to `mcap_path` (written as `mcap_path`.partial, renamed when closed); says on
// `log` when it is ready and when it stops. Throws std::runtime_error on a DDS or file error.
// With `dogs_at_start` (the ids of the scenario's dogs present at tick 0; `record --scenario`) it
// starts the world as the runner starts its own DDS episodes (StartGate): the world of
// `configs` waits for START (clock.wait_for_start), sent once every writer of the start has
// matched this recorder, and steps past tick 0 once this recorder answered it RECORDED, so the
// recording has the run from tick 0 whatever the load (issue 28).
HandRunRecording record_hand_run(const std::string& mcap_path,
                                 std::optional<std::set<std::uint32_t>> dogs_at_start,
                                 const std::function<bool()>& interrupted,
                                 const std::function<void(const std::string&)>& log);

}  // namespace experiment_runner

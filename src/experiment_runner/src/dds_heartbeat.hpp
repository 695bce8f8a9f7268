// The heartbeat interval of a DDS episode's bus, chosen by the flock's size. Reliable writers
// with unacknowledged data heartbeat every interval, and on the secured bus each heartbeat and
// each acknowledgement is a MAC to compute and check. The built-in 5 ms makes small lockstep
// flocks recover a late packet and end sooner; a dense flock pays it on every writer every
// 5 ms (docs/performance.md "Dense flocks").
#pragma once

#include <cstddef>

namespace experiment_runner {

/// Robots from which a DDS episode's processes heartbeat every kDenseFlockHeartbeatMs.
constexpr std::size_t kDenseFlockRobots = 200;
constexpr int kDenseFlockHeartbeatMs = 100;

/// Before a DDS episode or batch of a scenario with `robots`: for a dense flock sets
/// HERDING_DDS_HEARTBEAT_MS to kDenseFlockHeartbeatMs in this process's environment, which
/// its participant and every child it starts then use, unless the user set it or gave their
/// own CYCLONEDDS_URI. Returns the interval the built-in configuration will use (ms), or 0
/// when CYCLONEDDS_URI decides. A bad HERDING_DDS_HEARTBEAT_MS throws std::invalid_argument
/// naming it.
int choose_dds_heartbeat(std::size_t robots);

}  // namespace experiment_runner

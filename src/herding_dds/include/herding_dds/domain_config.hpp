#pragma once
// Where a process joins: the domain id (ROS_DOMAIN_ID) and the Cyclone configuration
// (the built-in loopback-only one unless CYCLONEDDS_URI is set).
#include <dds/dds.h>

#include <string>

namespace herding_dds {

// Largest participant index the built-in configuration hands out: enough for ~60 processes
// (world, agents, recorder, tools) on one machine.
constexpr int kMaxAutoParticipantIndex = 80;
// Highest domain id whose ports (7400 + 250 * id + ...) still fit below 65536.
constexpr dds_domainid_t kMaxDomainId = 232;

// The built-in configuration's heartbeat interval (ms) unless HERDING_DDS_HEARTBEAT_MS says
// otherwise: small lockstep flocks recover a late packet and end sooner with 5 ms; a dense
// flock's signed heartbeats cost CPU every 5 ms (docs/performance.md "Dense flocks").
constexpr int kDefaultHeartbeatMs = 5;
constexpr int kMinHeartbeatMs = 5;  // the configuration's minimum scheduling interval
constexpr int kMaxHeartbeatMs = 1000;
constexpr const char* kHeartbeatEnv = "HERDING_DDS_HEARTBEAT_MS";

// The loopback-only configuration: interface 127.0.0.1, no multicast, unicast discovery of
// peer 127.0.0.1 with automatic participant indices. Nothing leaves the machine. Reliable
// writers with unacknowledged data heartbeat every heartbeat_ms.
std::string localhost_config_xml(int heartbeat_ms = kDefaultHeartbeatMs);

// The heartbeat interval from HERDING_DDS_HEARTBEAT_MS (kDefaultHeartbeatMs when unset). A
// value that is not an integer in [kMinHeartbeatMs, kMaxHeartbeatMs] is an error naming the
// variable.
int heartbeat_ms_from_environment();

// The domain id from ROS_DOMAIN_ID (0 when unset). A value that is not an integer in
// [0, kMaxDomainId] is an error naming the variable.
dds_domainid_t domain_id_from_environment();

// True when the user's CYCLONEDDS_URI is set and non-empty: their configuration wins.
bool user_config_present();

}  // namespace herding_dds

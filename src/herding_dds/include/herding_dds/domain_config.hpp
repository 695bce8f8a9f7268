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

// The loopback-only configuration: interface 127.0.0.1, no multicast, unicast discovery of
// peer 127.0.0.1 with automatic participant indices. Nothing leaves the machine.
std::string localhost_config_xml();

// The domain id from ROS_DOMAIN_ID (0 when unset). A value that is not an integer in
// [0, kMaxDomainId] is an error naming the variable.
dds_domainid_t domain_id_from_environment();

// True when the user's CYCLONEDDS_URI is set and non-empty: their configuration wins.
bool user_config_present();

}  // namespace herding_dds

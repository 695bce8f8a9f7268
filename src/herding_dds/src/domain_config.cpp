#include "herding_dds/domain_config.hpp"

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace herding_dds {

std::string localhost_config_xml(int heartbeat_ms) {
  if (heartbeat_ms < kMinHeartbeatMs || heartbeat_ms > kMaxHeartbeatMs) {
    throw std::invalid_argument("heartbeat interval " + std::to_string(heartbeat_ms) +
                                " ms: expected an integer in [" + std::to_string(kMinHeartbeatMs) +
                                ", " + std::to_string(kMaxHeartbeatMs) + "]");
  }
  const std::string heartbeat = std::to_string(heartbeat_ms) + "ms";
  // Unicast discovery among the participant indices of 127.0.0.1; with AllowMulticast false
  // Cyclone needs both the peer and automatic indices to find anyone.
  return "<CycloneDDS><Domain Id=\"any\">"
         "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" +
         std::to_string(kMaxAutoParticipantIndex) +
         "</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
         // Heartbeats every 5 ms (by default) instead of Cyclone's 100 ms while a reliable
         // writer has unacknowledged data: dds_wait_for_acks before exit (the world's last state,
         // the agents' last commands) then returns in ms rather than up to 160 ms, and endpoint
         // discovery settles sooner. Measured: no change of the lockstep round
         // (docs/performance.md). A reader asks for what a heartbeat shows it missed after 1 ms,
         // not 100 ms, and a new reader acknowledges after 1 ms, not 10: late joiners (an agent
         // whose reader matched after the first WorldState) get the data sooner. Measured over 12
         // alternating episodes: start-up median 96 -> 91 ms, worst 181 -> 139 ms.
         "<Internal><HeartbeatInterval minsched=\"5ms\">" +
         heartbeat +
         "</HeartbeatInterval>"
         // Up to 4 MB of socket receive buffer (the kernel may grant less; no minimum is
         // demanded): a process starved of CPU on a loaded 2-core machine overflowed
         // Cyclone's default and lost WorldStates of a 510-robot flock, repaired only at the
         // writer's next heartbeat (issue 32: 5 and 15 ticks missing with 100 ms, none with
         // the larger buffer).
         "<SocketReceiveBufferSize max=\"4MB\"/>"
         "<NackDelay>1ms</NackDelay><PreEmptiveAckDelay>1ms</PreEmptiveAckDelay></Internal>"
         "</Domain></CycloneDDS>";
}

namespace {
// The integer in environment variable `name`, `fallback` when unset or empty; anything but an
// integer in [low, high] is an error naming the variable (`unit`, if any, said after the range).
long integer_from_environment(const char* name, long fallback, long low, long high,
                              const char* unit) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return fallback;
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < low || value > high) {
    throw std::invalid_argument(std::string(name) + "='" + text + "': expected an integer in [" +
                                std::to_string(low) + ", " + std::to_string(high) + "]" + unit);
  }
  return value;
}
}  // namespace

int heartbeat_ms_from_environment() {
  return static_cast<int>(integer_from_environment(
      kHeartbeatEnv, kDefaultHeartbeatMs, kMinHeartbeatMs, kMaxHeartbeatMs, " (milliseconds)"));
}

dds_domainid_t domain_id_from_environment() {
  return static_cast<dds_domainid_t>(
      integer_from_environment("ROS_DOMAIN_ID", 0, 0, kMaxDomainId, ""));
}

bool user_config_present() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && *uri != '\0';
}

}  // namespace herding_dds

#include "dds_heartbeat.hpp"

#include <cstdlib>
#include <string>

#include "herding_dds/domain_config.hpp"

namespace experiment_runner {

int choose_dds_heartbeat(std::size_t robots) {
  if (herding_dds::user_config_present()) return 0;
  const char* set = std::getenv(herding_dds::kHeartbeatEnv);
  if (set != nullptr && *set != '\0') return herding_dds::heartbeat_ms_from_environment();
  if (robots < kDenseFlockRobots) return herding_dds::kDefaultHeartbeatMs;
  setenv(herding_dds::kHeartbeatEnv, std::to_string(kDenseFlockHeartbeatMs).c_str(), 1);
  return kDenseFlockHeartbeatMs;
}

}  // namespace experiment_runner

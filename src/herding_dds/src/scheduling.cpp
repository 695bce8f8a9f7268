#include "herding_dds/scheduling.hpp"

#include <sched.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace herding_dds {

Scheduling parse_scheduling(const std::string& text) {
  if (text == "default") return Scheduling::kDefault;
  if (text == "batch") return Scheduling::kBatch;
  throw std::invalid_argument("scheduling '" + text + "': expected one of default, batch");
}

const char* to_string(Scheduling scheduling) {
  return scheduling == Scheduling::kBatch ? "batch" : "default";
}

void apply_scheduling(Scheduling scheduling) {
  const sched_param param{0};  // both policies take priority 0
  const int policy = scheduling == Scheduling::kBatch ? SCHED_BATCH : SCHED_OTHER;
  if (sched_setscheduler(0, policy, &param) != 0) {
    throw std::system_error(errno, std::generic_category(),
                            std::string("sched_setscheduler(") + to_string(scheduling) + ")");
  }
}

Scheduling current_scheduling() {
  return sched_getscheduler(0) == SCHED_BATCH ? Scheduling::kBatch : Scheduling::kDefault;
}

}  // namespace herding_dds

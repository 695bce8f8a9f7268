#include "herding_dds/waitset.hpp"

#include <array>

#include "herding_dds/error.hpp"

namespace herding_dds {

WaitSet::WaitSet(const Participant& participant) : participant_(participant.handle()) {
  const dds_entity_t ws = dds_create_waitset(participant_);
  check(ws, "dds_create_waitset");
  waitset_ = Entity(ws);
  const dds_entity_t guard = dds_create_guardcondition(participant_);
  check(guard, "dds_create_guardcondition");
  guard_ = Entity(guard);
  check(dds_waitset_attach(ws, guard, kWakeToken), "dds_waitset_attach(guard)");
}

void WaitSet::attach_reader(dds_entity_t reader, dds_attach_t token) {
  // A read condition (not the DATA_AVAILABLE status) keeps triggering while samples remain,
  // so a visitor that stops early cannot strand data. Measured: no latency difference.
  const dds_entity_t cond = dds_create_readcondition(reader, DDS_ANY_STATE);
  check(cond, "dds_create_readcondition");
  conditions_.emplace_back(cond);
  check(dds_waitset_attach(waitset_.handle(), cond, token), "dds_waitset_attach(reader)");
}

void WaitSet::wake() {
  check(dds_set_guardcondition(guard_.handle(), true), "dds_set_guardcondition");
}

std::vector<dds_attach_t> WaitSet::wait(double timeout_s) {
  std::array<dds_attach_t, 16> triggered{};
  const dds_duration_t timeout =
      timeout_s < 0 ? DDS_INFINITY : static_cast<dds_duration_t>(timeout_s * 1e9);
  const dds_return_t n =
      dds_waitset_wait(waitset_.handle(), triggered.data(), triggered.size(), timeout);
  check(n, "dds_waitset_wait");
  std::vector<dds_attach_t> result(triggered.begin(),
                                   triggered.begin() + std::min<size_t>(n, triggered.size()));
  for (dds_attach_t token : result) {
    if (token == kWakeToken) {
      bool was_set = false;
      check(dds_take_guardcondition(guard_.handle(), &was_set), "dds_take_guardcondition");
    }
  }
  return result;
}

}  // namespace herding_dds

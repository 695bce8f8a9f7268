#pragma once
#include <dds/dds.h>

#include <vector>

#include "herding_dds/entity.hpp"
#include "herding_dds/participant.hpp"

namespace herding_dds {

// Blocks until data arrives on attached readers, a timeout passes or wake() is called
// (from another thread, e.g. on shutdown).
class WaitSet {
 public:
  // Token wait() reports when wake() ended the wait.
  static constexpr dds_attach_t kWakeToken = -1;

  explicit WaitSet(const Participant& participant);

  // Triggers while `reader` holds any sample; `token` identifies it in wait()'s result.
  void attach_reader(dds_entity_t reader, dds_attach_t token);
  void wake();
  // Waits at most timeout_s (negative: forever). Returns the tokens that triggered (empty on
  // timeout); kWakeToken is among them after wake(), which is then reset.
  std::vector<dds_attach_t> wait(double timeout_s);

 private:
  dds_entity_t participant_;
  Entity waitset_;
  Entity guard_;
  std::vector<Entity> conditions_;
};

}  // namespace herding_dds

#pragma once
// Every Cyclone DDS return code goes through check(): a negative code becomes a DdsError
// carrying dds_strretcode's text and what was being attempted.
#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace herding_dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Throws DdsError if `rc` is negative (a DDS error or an invalid entity handle).
inline dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

}  // namespace herding_dds

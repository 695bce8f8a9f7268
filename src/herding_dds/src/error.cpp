#include "herding_dds/error.hpp"

namespace herding_dds {

DdsError::DdsError(const std::string& what, dds_return_t code)
    : std::runtime_error(what + " failed: " + dds_strretcode(code) + " (" + std::to_string(code) +
                         ")"),
      code_(code) {}

}  // namespace herding_dds

#include "test_sample_support.hpp"

#include <spawn.h>

#include <cstdlib>
#include <stdexcept>

extern char** environ;

namespace herding_dds_test {

int spawn(const char* const* argv) {
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
    throw std::runtime_error(std::string("posix_spawn failed for ") + argv[0]);
  }
  return pid;
}

const char* peer_path() {
  const char* path = std::getenv("HERDING_DDS_TEST_PEER");
  if (!path) throw std::runtime_error("HERDING_DDS_TEST_PEER is not set (run through ctest)");
  return path;
}

}  // namespace herding_dds_test

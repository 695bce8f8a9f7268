// The ConfigError a piece of configuration reading throws, for the tests' expectations.
#pragma once

#include <gtest/gtest.h>

#include "herding_config/config_error.hpp"

namespace herding_config::test {

// Runs `read`, returns its ConfigError; a test failure when it throws none.
template <typename F>
ConfigError error_of(F read) {
  try {
    read();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError";
  return ConfigError("", 0, 0, "", "");
}

}  // namespace herding_config::test

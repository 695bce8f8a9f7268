// What experiment_runner's tests read back from the files a run leaves (logs, results, job
// scripts): the whole file as text, empty if it cannot be opened.
#pragma once

#include "herding_testing/episode_files.hpp"

namespace experiment_runner_test {

using herding_testing::read_text;

}  // namespace experiment_runner_test

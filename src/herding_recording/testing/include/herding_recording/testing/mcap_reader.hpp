// Moved to herding_recording/mcap_reader.hpp, which the library ships (experiment_runner judge
// reads recordings with it); this path stays for tests written against it.
#pragma once

#include "herding_recording/mcap_reader.hpp"

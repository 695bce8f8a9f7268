// Moved to herding_recording/cdr_decoder.hpp, which the library ships (experiment_runner judge
// reads recordings with it); this path stays for tests written against it.
#pragma once

#include "herding_recording/cdr_decoder.hpp"

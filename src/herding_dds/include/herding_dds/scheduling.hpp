// The Linux scheduling policy of a program on the bus. In lockstep every process runs a short
// burst per tick and sleeps. Under the default policy a thread that sends to a sleeping peer is
// often preempted by the peer it has just woken, before its own next send (traced on the
// reference VM: a dog's command left 21 us after its signal, with the world waiting for it).
// SCHED_BATCH threads are not preempted on wake-up. Measured (docs/performance.md): rounds
// 17-20 % shorter in one state of the reference VM, no difference in another, episodes ~9 %
// shorter on average. Programs that keep time on the wall clock (a real fleet) keep the
// default.
#pragma once

#include <string>

namespace herding_dds {

enum class Scheduling { kDefault, kBatch };

// "default" or "batch"; std::invalid_argument naming the accepted values otherwise.
Scheduling parse_scheduling(const std::string& text);
const char* to_string(Scheduling scheduling);

// Sets the policy of the calling thread; threads it creates afterwards inherit it, so call it
// in main() before the Participant (whose Cyclone threads then inherit it too). Throws
// std::system_error when the kernel refuses.
void apply_scheduling(Scheduling scheduling);

// The policy of the calling thread (for tests and diagnostics).
Scheduling current_scheduling();

}  // namespace herding_dds

#include "start_gate.hpp"

#include <gtest/gtest.h>

#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_testing/poll_until.hpp"

namespace er = experiment_runner;
namespace hm = herding_msgs;

// Tests that the gate answers tick 0 with RECORDED only once the recorder has both tick 0's
// state and every starting dog's tick-0 signal, whichever comes last, and then each copy of
// tick 0 (a republished one means the world has not heard us yet); later ticks and other
// senders' signals are no answer. Issue 28: a reused dog's tick-0 signal missed the recorder,
// and the world had stepped on. The taps only mark RECORDED due and wake the poller, which
// writes it (issue 30: a tap's write beside the poller's START deadlocked).
TEST(StartGate, RecordedOnceTickZerosStateAndEveryStartingDogsSignalAreHere) {
  herding_dds::Participant runner, world;
  herding_dds::Writer<hm::WorldControl> control(runner, hm::topics::kWorldControl,
                                                herding_dds::QosProfile::kEvents);
  herding_dds::Reader<hm::WorldControl> heard(world, hm::topics::kWorldControl,
                                              herding_dds::QosProfile::kEvents);
  ASSERT_TRUE(control.wait_for_readers(1, 10.0));
  ASSERT_TRUE(heard.wait_for_writers(1, 10.0));
  int recorded = 0, markers = 0;
  // Samples of one writer arrive in order: once a marker (a START) sent after some calls is
  // here, every RECORDED those calls sent is here too.
  auto count_until_marker = [&] {
    hm::WorldControl marker{};
    marker.action = hm::control::kStart;
    control.write(marker);
    const int want = markers + 1;
    return herding_testing::poll_until(
        [&] {
          heard.take_valid([&](const hm::WorldControl& c) {
            if (c.action == hm::control::kRecorded) ++recorded;
            if (c.action == hm::control::kStart) ++markers;
          });
          return markers >= want;
        },
        10.0);
  };
  int wakes = 0;
  er::StartGate gate(control, {1, 2}, [&] { ++wakes; });
  gate.on_world_state(0);  // the dogs' signals are not here yet
  gate.on_signal(1, 0);
  gate.on_signal(7, 0);  // no starting dog
  gate.on_signal(2, 1);  // not tick 0
  gate.on_world_state(1);
  gate.write_recorded_if_due();
  ASSERT_TRUE(count_until_marker());
  EXPECT_EQ(recorded, 0) << "RECORDED before dog 2's tick-0 signal was here";
  EXPECT_EQ(wakes, 0);
  gate.on_signal(2, 0);  // the last one: tick 0 is complete
  EXPECT_TRUE(gate.recorded_due());
  EXPECT_EQ(wakes, 1);
  ASSERT_TRUE(count_until_marker());
  EXPECT_EQ(recorded, 0) << "a tap wrote RECORDED itself (the poller's thread must: issue 30)";
  gate.write_recorded_if_due();
  ASSERT_TRUE(count_until_marker());
  EXPECT_EQ(recorded, 1);
  gate.on_signal(2, 0);  // a dog's resent signal is no new answer
  gate.write_recorded_if_due();
  gate.on_world_state(0);  // a republished tick 0 is
  gate.write_recorded_if_due();
  ASSERT_TRUE(count_until_marker());
  EXPECT_EQ(recorded, 2);
}

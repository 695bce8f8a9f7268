#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "herding_dds/reader.hpp"
#include "herding_dds/writer.hpp"
#include "test_sample_support.hpp"

using Sample = herding_dds_test_Sample;
using Clock = std::chrono::steady_clock;

// Tests that a SIGKILLed writer process is reported as liveliness lost within its lease plus
// a margin, through the reader's liveliness-changed callback.
TEST(Liveliness, KilledWriterIsReportedWithinLease) {
  constexpr double kLease_s = 0.5;
  constexpr double kMargin_s = 0.5;
  std::atomic<int> alive{0};
  std::atomic<bool> lost{false};
  std::atomic<int64_t> lost_at_ns{0};
  herding_dds::ReaderCallbacks callbacks;
  callbacks.on_liveliness_changed = [&](const dds_liveliness_changed_status_t& s) {
    alive = static_cast<int>(s.alive_count);
    if (s.alive_count_change < 0 || s.not_alive_count_change > 0) {
      lost_at_ns = Clock::now().time_since_epoch().count();
      lost = true;
    }
  };
  herding_dds::Participant p;
  herding_dds::QosOptions options;
  options.liveliness_lease_s = kLease_s;
  herding_dds::Reader<Sample> reader(p, "rt/test/alive", herding_dds::QosProfile::kState, options,
                                     callbacks);
  const char* argv[] = {herding_dds_test::peer_path(), "alive", "rt/test/alive", "0.5", nullptr};
  const int pid = herding_dds_test::spawn(argv);
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  while (alive.load() < 1 && Clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(alive.load(), 1) << "writer never became alive";
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // > one lease: it stays alive
  EXPECT_FALSE(lost.load()) << "liveliness lost while the writer was running";
  const auto killed_at = Clock::now();
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  while (!lost.load() && Clock::now() < killed_at + std::chrono::seconds(5)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(lost.load()) << "liveliness loss never reported";
  const double delay_s =
      static_cast<double>(lost_at_ns.load() - killed_at.time_since_epoch().count()) * 1e-9;
  EXPECT_LE(delay_s, kLease_s + kMargin_s);
  EXPECT_EQ(alive.load(), 0);
}

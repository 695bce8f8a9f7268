#include <gtest/gtest.h>
#include <sched.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <dirent.h>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "herding_dds/participant.hpp"
#include "herding_dds/scheduling.hpp"

namespace {

// The policy of every thread of this process, from /proc (the threads Cyclone started too).
std::vector<int> thread_policies() {
  std::vector<int> out;
  DIR* dir = opendir("/proc/self/task");
  if (!dir) return out;
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    out.push_back(sched_getscheduler(std::stoi(e->d_name)));
  }
  closedir(dir);
  return out;
}

}  // namespace

// Tests that the two accepted names parse and anything else is an error naming them.
TEST(Scheduling, ParsesTheTwoPoliciesAndRejectsOthers) {
  EXPECT_EQ(herding_dds::parse_scheduling("default"), herding_dds::Scheduling::kDefault);
  EXPECT_EQ(herding_dds::parse_scheduling("batch"), herding_dds::Scheduling::kBatch);
  try {
    herding_dds::parse_scheduling("fifo");
    ADD_FAILURE() << "accepted 'fifo'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("default, batch"), std::string::npos) << e.what();
  }
}

// Tests that batch scheduling set in a thread holds there, is inherited by the threads it
// creates, Cyclone's included, and can be set back to the default.
TEST(Scheduling, BatchIsInheritedByLaterThreadsIncludingCyclones) {
  std::thread worker([] {
    herding_dds::apply_scheduling(herding_dds::Scheduling::kBatch);
    EXPECT_EQ(herding_dds::current_scheduling(), herding_dds::Scheduling::kBatch);
    herding_dds::Scheduling child = herding_dds::Scheduling::kDefault;
    std::thread([&] { child = herding_dds::current_scheduling(); }).join();
    EXPECT_EQ(child, herding_dds::Scheduling::kBatch);
    const std::size_t before = thread_policies().size();
    {
      herding_dds::Participant participant;
      const std::vector<int> policies = thread_policies();
      ASSERT_GT(policies.size(), before) << "the participant started no thread";
      int batch = 0;
      for (int p : policies) batch += p == SCHED_BATCH ? 1 : 0;
      // Every thread but the test's own main thread and the gtest runner's.
      EXPECT_GE(batch, static_cast<int>(policies.size() - before) + 1);
    }
    herding_dds::apply_scheduling(herding_dds::Scheduling::kDefault);
    EXPECT_EQ(herding_dds::current_scheduling(), herding_dds::Scheduling::kDefault);
  });
  worker.join();
}

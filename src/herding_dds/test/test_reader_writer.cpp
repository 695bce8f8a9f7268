#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

#include "herding_dds/reader.hpp"
#include "herding_dds/waitset.hpp"
#include "herding_dds/writer.hpp"
#include "test_sample_support.hpp"

using Sample = herding_dds_test_Sample;
using herding_dds::QosProfile;

namespace {
// Takes from `reader` until `done` says so or the timeout passes.
template <typename Done>
bool wait_until(herding_dds::Participant& p, herding_dds::Reader<Sample>& reader, double timeout_s,
                Done&& done) {
  herding_dds::WaitSet ws(p);
  ws.attach_reader(reader.handle(), 1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    ws.wait(0.2);
    if (done()) return true;
  }
  return done();
}
}  // namespace

// Tests that a latched sample written before a reader existed reaches that late joiner
// in another process (reliable, transient-local).
TEST(ReaderWriter, LatchedSampleReachesLateJoiner) {
  const char* argv[] = {herding_dds_test::peer_path(), "latched", "rt/test/latched", "arena-v1",
                        nullptr};
  int peer_stdout = -1;
  const int pid = herding_dds_test::spawn_reading_stdout(argv, &peer_stdout);
  // The peer prints "ready" once its sample is written: only then does the reader exist, so
  // the reader truly joins late (it cannot have matched the writer before the write).
  const bool written = herding_dds_test::wait_for_line(peer_stdout, "ready", 15.0);
  close(peer_stdout);
  if (!written) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    FAIL() << "the writer never said it wrote the latched sample";
  }
  herding_dds::Participant p;
  herding_dds::Reader<Sample> reader(p, "rt/test/latched", QosProfile::kLatched);
  std::string got;
  const bool ok = wait_until(p, reader, 15.0, [&] {
    reader.take_valid([&](const Sample& s) { got = s.text; });
    return !got.empty();
  });
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_TRUE(ok) << "late joiner never got the latched sample";
  EXPECT_EQ(got, "arena-v1");
}

// Tests that samples round-trip in order through another process and that strings survive.
TEST(ReaderWriter, RoundTripThroughAnotherProcess) {
  const int count = 50;
  const char* argv[] = {
      herding_dds_test::peer_path(), "echo", "rt/test/ping", "rt/test/pong", "50", nullptr};
  const int pid = herding_dds_test::spawn(argv);
  herding_dds::Participant p;
  herding_dds::Writer<Sample> ping(p, "rt/test/ping", QosProfile::kCommands);
  herding_dds::Reader<Sample> pong(p, "rt/test/pong", QosProfile::kCommands);
  ASSERT_TRUE(ping.wait_for_readers(1, 15.0));
  ASSERT_TRUE(pong.wait_for_writers(1, 15.0));
  int received = 0;
  for (int i = 0; i < count; ++i) {
    std::string text = "sample-" + std::to_string(i);
    Sample s{};
    s.id = 1;
    s.seq = static_cast<uint64_t>(i);
    s.text = text.data();
    ping.write(s);
    bool ok = wait_until(p, pong, 5.0, [&] {
      bool got = false;
      pong.take_valid([&](const Sample& r) {
        EXPECT_EQ(r.seq, static_cast<uint64_t>(i));
        EXPECT_EQ(std::string(r.text), text);
        got = true;
      });
      return got;
    });
    ASSERT_TRUE(ok) << "no reply to sample " << i;
    ++received;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_EQ(received, count);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

// Tests that publication-matched callbacks fire when a reader appears.
TEST(ReaderWriter, PublicationMatchedCallbackFires) {
  herding_dds::Participant p;
  std::atomic<int> matched{0};
  herding_dds::WriterCallbacks callbacks;
  callbacks.on_publication_matched = [&](const dds_publication_matched_status_t& s) {
    matched = static_cast<int>(s.current_count);
  };
  herding_dds::Writer<Sample> writer(p, "rt/test/matched", QosProfile::kState, {}, callbacks);
  EXPECT_EQ(matched.load(), 0);
  herding_dds::Participant p2;
  herding_dds::Reader<Sample> reader(p2, "rt/test/matched", QosProfile::kState);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (matched.load() == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(matched.load(), 1);
}

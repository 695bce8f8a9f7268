#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>

#include "herding_dds/episode_channel.hpp"

namespace herding_dds {
namespace {

// Tests that both commands survive a format and parse round trip.
TEST(EpisodeChannel, CommandsRoundTrip) {
  EpisodeCommand e;
  e.kind = EpisodeCommand::Kind::kEpisode;
  e.session_id = 4000000000U;
  e.config_path = "/tmp/run/episodes/immune/seed_3/config/world.yaml";
  e.stats_path = "/tmp/run/episodes/immune/seed_3/logs/ode_world.stats.json";
  const EpisodeCommand back = parse_episode_command(format_episode_command(e));
  EXPECT_EQ(back.kind, EpisodeCommand::Kind::kEpisode);
  EXPECT_EQ(back.session_id, e.session_id);
  EXPECT_EQ(back.config_path, e.config_path);
  EXPECT_EQ(back.stats_path, e.stats_path);
  EXPECT_EQ(parse_episode_command("end").kind, EpisodeCommand::Kind::kEnd);
}

// Tests that a bad command names the line and what was expected.
TEST(EpisodeChannel, BadCommandsAreNamed) {
  auto message = [](const std::string& line) {
    try {
      parse_episode_command(line);
    } catch (const EpisodeCommandError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(message("").find("empty"), std::string::npos);
  EXPECT_NE(message("restart").find("unknown command 'restart'"), std::string::npos);
  EXPECT_NE(message("end now").find("takes no arguments"), std::string::npos);
  EXPECT_NE(message("episode 12 a.yaml").find("4 words, got 3"), std::string::npos);
  EXPECT_NE(message("episode 0 a.yaml b.json").find("SESSION '0'"), std::string::npos);
  EXPECT_NE(message("episode -3 a.yaml b.json").find("SESSION '-3'"), std::string::npos);
  EXPECT_NE(message("episode 99999999999 a b").find("not a session id"), std::string::npos);
  EXPECT_NE(message("episode 7x a b").find("SESSION '7x'"), std::string::npos);
}

// Tests that lines cross a socket pair whole, in order, several per read, that a read times
// out, that next_line waits until a line or its stop, and that both see the other end close.
TEST(EpisodeChannel, LinesTimeoutAndClose) {
  auto [ours, theirs_fd] = LineChannel::socket_pair();
  {
    LineChannel theirs(theirs_fd);
    ASSERT_TRUE(theirs.send("ready"));
    ASSERT_TRUE(theirs.send("ended"));
    EXPECT_EQ(ours.read_line(1.0).value_or("?"), "ready");
    EXPECT_EQ(ours.read_line(1.0).value_or("?"), "ended");
    const auto t0 = std::chrono::steady_clock::now();
    bool closed = true;
    EXPECT_FALSE(ours.read_line(0.05, &closed).has_value());
    EXPECT_FALSE(closed);
    EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(45));
    ASSERT_TRUE(ours.send("end"));
    EXPECT_EQ(theirs.read_line(1.0).value_or("?"), "end");
    // next_line waits for a line however long, until stop() says otherwise.
    ASSERT_TRUE(theirs.send("ready"));
    EXPECT_EQ(ours.next_line([] { return false; }).value_or("?"), "ready");
    int checks = 0;
    EXPECT_FALSE(ours.next_line([&] { return ++checks == 2; }).has_value());
    EXPECT_EQ(checks, 2);
  }
  bool closed = false;
  EXPECT_FALSE(ours.read_line(1.0, &closed).has_value());
  EXPECT_TRUE(closed);
  EXPECT_FALSE(ours.send("end"));                                  // no SIGPIPE: a false return
  EXPECT_FALSE(ours.next_line([] { return false; }).has_value());  // closed: no wait
}

}  // namespace
}  // namespace herding_dds

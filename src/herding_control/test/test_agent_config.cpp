#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "herding_control/agent_config.hpp"

using herding_control::ConfigError;
using herding_control::parse_agent_config;

// Tests that an empty file yields every documented default.
TEST(AgentConfig, EmptyFileGivesDefaults) {
  const auto c = parse_agent_config("", "a.yaml");
  EXPECT_EQ(c.strategy.name, "immune");
  EXPECT_EQ(c.sheep_model.name, "paper");
  EXPECT_DOUBLE_EQ(c.comm.liveliness_lease_s, 0.5);
  EXPECT_DOUBLE_EQ(c.comm.peer_wait_timeout_s, 0.05);
  EXPECT_DOUBLE_EQ(c.control.max_linear_mps, 0.5);
  EXPECT_TRUE(c.faults.empty());
}

// Tests that every section of the documented format is read into the config.
TEST(AgentConfig, ReadsEverySection) {
  const auto c = parse_agent_config(R"(
format_version: 1
seed: 42
strategy:
  name: greedy
  params: {max_speed_mps: 0.4, memory_enabled: false}
  plugins: [libx.so]
sheep_model: {name: strombom, params: {seed: 3}}
perception: {detection_range_m: 0.7, bearing_noise_std_rad: 0.1, distance_noise_std_m: 0.01, dropout_probability: 0.2}
control: {max_linear_mps: 0.3, max_angular_radps: 4, heading_gain: 3, position_gain: 1, arrival_tolerance_m: 0.01, allow_reverse: false, default_dt_s: 0.01, robot_radius_m: 0.04}
comm: {liveliness_lease_s: 0.3, peer_wait_timeout_s: 0.1, resend_interval_s: 0.02, warn_interval_s: 2, world_robots: [1, 11]}
faults:
  - {start_s: 5, end_s: 6, signal_drop_rate: 1.0, perception: {bearing_noise_std_rad: 0.3}}
  - {start_s: 1, end_s: 2}
)",
                                    "a.yaml");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_EQ(c.strategy.name, "greedy");
  EXPECT_DOUBLE_EQ(c.strategy.params.at("max_speed_mps"), 0.4);
  EXPECT_DOUBLE_EQ(c.strategy.params.at("memory_enabled"), 0.0);
  ASSERT_EQ(c.plugins.size(), 1u);
  EXPECT_EQ(c.sheep_model.name, "strombom");
  EXPECT_DOUBLE_EQ(c.perception.dropout_probability, 0.2);
  EXPECT_FALSE(c.control.allow_reverse);
  EXPECT_DOUBLE_EQ(c.comm.liveliness_lease_s, 0.3);
  EXPECT_EQ(c.comm.world_robots, (std::vector<std::uint32_t>{1, 11}));
  ASSERT_EQ(c.faults.size(), 2u);
  EXPECT_DOUBLE_EQ(c.faults[0].start_s, 1.0);  // sorted by start
  EXPECT_TRUE(c.faults[1].has_bearing_noise);
  EXPECT_FALSE(c.faults[1].has_dropout);
  EXPECT_DOUBLE_EQ(c.faults[1].perception.bearing_noise_std_rad, 0.3);
}

ConfigError error_of(const std::string& text) {
  try {
    parse_agent_config(text, "bad.yaml");
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", 0, 0, "", "");
}

// Tests that an unknown key is an error naming the file, its line and the full key.
TEST(AgentConfig, UnknownKeyNamesFileLineKey) {
  const auto e = error_of("seed: 1\nperception:\n  detection_range_m: 1\n  bearing_noise: 0.1\n");
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "perception.bearing_noise");
  EXPECT_EQ(e.column(), 3);
  EXPECT_NE(std::string(e.what()).find("bad.yaml:4:3: perception.bearing_noise: unknown key"),
            std::string::npos)
      << e.what();
}

// Tests that wrong types, out-of-range values and inconsistent windows are errors with the key.
TEST(AgentConfig, BadValuesAreErrors) {
  EXPECT_EQ(error_of("perception: {dropout_probability: 1.5}").key(),
            "perception.dropout_probability");
  EXPECT_EQ(error_of("control: {max_linear_mps: fast}").key(), "control.max_linear_mps");
  EXPECT_EQ(error_of("control: {allow_reverse: 3}").key(), "control.allow_reverse");
  EXPECT_EQ(error_of("seed: 1.5").key(), "seed");
  EXPECT_EQ(error_of("strategy: {params: {alpha: .nan}}").key(), "strategy.params.alpha");
  EXPECT_EQ(error_of("strategy: {params: {alpha: [1]}}").key(), "strategy.params.alpha");
  EXPECT_EQ(error_of("faults: [{start_s: 2, end_s: 1}]").key(), "faults[0].end_s");
  EXPECT_EQ(error_of("faults: [{end_s: 1}]").key(), "faults[0].start_s");
  EXPECT_EQ(error_of("faults: [{start_s: 0, end_s: 1, drop: 1}]").key(), "faults[0].drop");
  EXPECT_EQ(error_of("format_version: 2").key(), "format_version");
  const auto root = error_of("- 1\n- 2");
  EXPECT_EQ(root.key(), "");  // the file's top level
  EXPECT_EQ(root.message(), "expected a map, got a list");
  EXPECT_EQ(error_of("seed: 1\nseed: 2").key(), "seed");
}

// Tests that the dogs' start barrier is read (ids and bound) and that a list of anything but
// robot ids is an error naming the item.
TEST(AgentConfig, StartBarrierDogs) {
  const auto c =
      parse_agent_config("comm: {start_with_dogs: [1, 2, 7], startup_peer_wait_s: 2.5}", "a.yaml");
  EXPECT_EQ(c.comm.start_with_dogs, (std::vector<std::uint32_t>{1, 2, 7}));
  EXPECT_DOUBLE_EQ(c.comm.startup_peer_wait_s, 2.5);
  EXPECT_TRUE(parse_agent_config("", "a.yaml").comm.start_with_dogs.empty());
  EXPECT_EQ(error_of("comm: {start_with_dogs: 1}").key(), "comm.start_with_dogs");
  EXPECT_EQ(error_of("comm: {start_with_dogs: [1, 2.5]}").key(), "comm.start_with_dogs[1]");
  EXPECT_EQ(error_of("comm: {start_with_dogs: [-1]}").key(), "comm.start_with_dogs[0]");
  EXPECT_EQ(error_of("comm: {start_with_dogs: [dog]}").key(), "comm.start_with_dogs[0]");
}

// Tests that the command-reader part of the start barrier is read, defaults to no wait, and
// takes whole numbers only.
TEST(AgentConfig, StartBarrierCommandReaders) {
  EXPECT_EQ(parse_agent_config("comm: {command_readers: 2}", "a.yaml").comm.command_readers, 2u);
  EXPECT_EQ(parse_agent_config("", "a.yaml").comm.command_readers, 0u);
  EXPECT_EQ(error_of("comm: {command_readers: 1.5}").key(), "comm.command_readers");
  EXPECT_EQ(error_of("comm: {command_readers: -1}").key(), "comm.command_readers");
  EXPECT_EQ(parse_agent_config("comm: {signal_readers: 1}", "a.yaml").comm.signal_readers, 1u);
  EXPECT_EQ(error_of("comm: {signal_readers: 0.5}").key(), "comm.signal_readers");
}

// Tests that YAML syntax errors carry the line of the problem.
TEST(AgentConfig, SyntaxErrorHasLine) {
  const auto e = error_of("seed: 1\nperception: {detection_range_m: 1\n");
  EXPECT_EQ(e.key(), "");  // the file as a whole
  EXPECT_GE(e.line(), 2);
  EXPECT_NE(e.message().find("not valid YAML"), std::string::npos) << e.what();
}

// Tests that a missing file is a ConfigError naming the path, and a real file is read.
TEST(AgentConfig, LoadsFiles) {
  EXPECT_THROW(herding_control::load_agent_config("/nonexistent/agent.yaml"), ConfigError);
  const std::string path = ::testing::TempDir() + "agent_config_test.yaml";
  std::ofstream(path) << "seed: 9\n";
  EXPECT_EQ(herding_control::load_agent_config(path).seed, 9u);
  EXPECT_EQ(herding_control::load_agent_config(path).source, path);
  std::remove(path.c_str());
}

// Tests that the memory section names the folders of a dog's memory base, and that an unknown
// key in it is an error naming its line.
TEST(AgentConfig, MemoryFolders) {
  const auto c = parse_agent_config("memory: {load: /tmp/a, save: /tmp/b}\n", "m.yaml");
  EXPECT_EQ(c.memory.load_dir, "/tmp/a");
  EXPECT_EQ(c.memory.save_dir, "/tmp/b");
  EXPECT_TRUE(parse_agent_config("seed: 1\n", "m.yaml").memory.load_dir.empty());
  const auto e = error_of("seed: 1\nmemory:\n  lod: /tmp/a\n");
  EXPECT_EQ(e.key(), "memory.lod");
  EXPECT_EQ(e.line(), 3);
}

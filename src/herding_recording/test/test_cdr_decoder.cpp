#include "herding_recording/cdr_decoder.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "herding_msgs/msgs.hpp"
#include "herding_recording/ros2_message_definition.hpp"

namespace hr = herding_recording;

namespace {
// Hand-written XCDR1 little-endian writer (the layout the decoder must agree with).
struct Out {
  std::vector<std::uint8_t> b{0x00, 0x01, 0x00, 0x00};
  void align(std::size_t n) {
    while ((b.size() - 4) % n) b.push_back(0);
  }
  template <typename T>
  void put(T v) {
    align(sizeof(T));
    std::uint8_t tmp[sizeof(T)];
    std::memcpy(tmp, &v, sizeof(T));
    b.insert(b.end(), tmp, tmp + sizeof(T));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
};
}  // namespace

// Tests that herding_msgs' own EpisodeEvent schema parses and a hand-serialized sample
// (uint64, nested Time, uint8, uint32 after padding, string) decodes to its field values.
TEST(CdrDecoder, DecodesEpisodeEventWithAlignment) {
  const std::string type = "herding_msgs::msg::dds_::EpisodeEvent_";
  const hr::CdrDecoder d{std::string(herding_msgs::idl_schema(type))};
  ASSERT_TRUE(d.has_struct(type.c_str()));
  Out o;
  o.put<std::uint64_t>(42);
  o.put<std::int32_t>(3);
  o.put<std::uint32_t>(500);
  o.put<std::uint8_t>(6);
  o.put<std::uint32_t>(7);
  o.str("sheep 7 entered");
  const auto j = d.decode(type, o.b);
  EXPECT_EQ(j["tick"], 42);
  EXPECT_EQ(j["stamp"]["sec"], 3);
  EXPECT_EQ(j["stamp"]["nanosec"], 500);
  EXPECT_EQ(j["kind"], 6);
  EXPECT_EQ(j["robot_id"], 7);
  EXPECT_EQ(j["detail"], "sheep 7 entered");
}

// Tests that sequences of structs decode (WorldState's robots) and that extra or missing bytes
// are reported as a mismatch instead of being ignored.
TEST(CdrDecoder, DecodesSequencesAndRejectsWrongSizes) {
  const std::string type = "herding_msgs::msg::dds_::WorldState_";
  const hr::CdrDecoder d{std::string(herding_msgs::idl_schema(type))};
  Out o;
  o.put<std::uint64_t>(9);
  o.put<std::int32_t>(0);
  o.put<std::uint32_t>(20000000);
  o.put<std::uint32_t>(77);
  o.put<std::uint32_t>(2);
  for (std::uint32_t id : {1u, 2u}) {
    o.put<std::uint32_t>(id);
    o.put<std::uint8_t>(id == 1 ? 0 : 1);
    o.put<double>(0.5 * id);
    o.put<double>(-0.25);
    o.put<double>(1.0);
    o.put<double>(0.1);
    o.put<double>(0.0);
    o.put<std::uint8_t>(1);
  }
  const auto j = d.decode(type, o.b);
  ASSERT_EQ(j["robots"].size(), 2u);
  EXPECT_EQ(j["robots"][1]["robot_id"], 2);
  EXPECT_DOUBLE_EQ(j["robots"][1]["x"].get<double>(), 1.0);
  EXPECT_EQ(j["robots"][1]["alive"], true);

  auto longer = o.b;
  longer.insert(longer.end(), 16, 0);
  EXPECT_THROW(d.decode(type, longer), hr::CdrError);
  auto shorter = o.b;
  shorter.resize(shorter.size() - 10);
  EXPECT_THROW(d.decode(type, shorter), hr::CdrError);
  auto big_endian = o.b;
  big_endian[1] = 0x00;
  EXPECT_THROW(d.decode(type, big_endian), hr::CdrError);
}

// Tests that every herding_msgs schema parses, and that IDL the decoder cannot read
// correctly (XCDR2 extensibility, unknown member types) is an error naming the line.
TEST(CdrDecoder, ParsesAllSchemasAndRejectsUnsupportedIdl) {
  for (const char* t : {"WorldState_", "VelocityCommand_", "ImmuneSignal_", "ArenaInfo_",
                        "rosgraph_msgs::msg::dds_::Clock_", "EpisodeEvent_", "WorldControl_"}) {
    // rt/clock carries ROS 2's rosgraph_msgs Clock, the rest are herding_msgs types.
    const std::string type = std::string(t).find("::") != std::string::npos
                                 ? std::string(t)
                                 : std::string("herding_msgs::msg::dds_::") + t;
    const auto idl = herding_msgs::idl_schema(type);
    ASSERT_FALSE(idl.empty()) << type;
    const hr::CdrDecoder d{std::string(idl)};
    EXPECT_TRUE(d.has_struct(type)) << type;
  }
  try {
    hr::CdrDecoder d("module m {\n @appendable struct S { long x; };\n};");
    FAIL();
  } catch (const hr::CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(hr::CdrDecoder("module m { struct S { Foo x; }; };"), hr::CdrError);
}

// Tests that a ros2msg schema (WorldState's .msg with its dependencies, as rosbag2 writes it)
// decodes a sample to exactly what the wire IDL decodes it to: the .msg files describe the
// bytes the workspace puts on the wire.
TEST(CdrDecoder, Ros2msgSchemaDecodesLikeTheWireIdl) {
  const std::string dds_type = "herding_msgs::msg::dds_::WorldState_";
  const hr::CdrDecoder idl{std::string(herding_msgs::idl_schema(dds_type))};
  const auto msg = hr::CdrDecoder::of_schema("ros2msg", "herding_msgs/msg/WorldState",
                                             hr::ros2msg_definition("herding_msgs/msg/WorldState"));
  EXPECT_TRUE(msg.has_struct("herding_msgs/msg/RobotState"));
  EXPECT_TRUE(msg.has_struct("builtin_interfaces/msg/Time"));
  Out o;
  o.put<std::uint64_t>(12);
  o.put<std::int32_t>(1);
  o.put<std::uint32_t>(250000000);
  o.put<std::uint32_t>(5);
  o.put<std::uint32_t>(1);
  o.put<std::uint32_t>(11);
  o.put<std::uint8_t>(1);
  for (double v : {0.5, -1.25, 3.0, 0.2, -0.1}) o.put<double>(v);
  o.put<std::uint8_t>(0);
  const auto from_msg = msg.decode("herding_msgs/msg/WorldState", o.b);
  EXPECT_EQ(from_msg, idl.decode(dds_type, o.b));
  EXPECT_EQ(msg.decode("herding_msgs/WorldState", o.b), from_msg);
  EXPECT_DOUBLE_EQ(from_msg["robots"][0]["y"].get<double>(), -1.25);
  EXPECT_EQ(from_msg["robots"][0]["alive"], false);
  EXPECT_EQ(from_msg["stamp"]["nanosec"], 250000000);
}

// Tests that arrays, bounded types and constants of a ros2msg text are read as on the wire,
// and that what the decoder cannot use (a field type without its MSG: section, an unknown
// schema encoding, a missing MSG: line, a bad array length, a type containing itself) is an
// error naming the type and line.
TEST(CdrDecoder, Ros2msgArraysConstantsAndErrors) {
  const std::string text =
      "# comment\nuint8 KIND=3\nfloat64[2] xy  # fixed\nint32[<=4] ids\nstring<=8 name\n"
      "Inner inner\n"
      "================================================================================\n"
      "MSG: pkg/Inner\nbool on false\n";
  const auto d = hr::CdrDecoder::of_schema("ros2msg", "pkg/msg/Outer", text);
  Out o;
  o.put<double>(1.5);
  o.put<double>(-2.5);
  o.put<std::uint32_t>(2);
  o.put<std::int32_t>(7);
  o.put<std::int32_t>(8);
  o.str("dog");
  o.put<std::uint8_t>(1);
  const auto j = d.decode("pkg/msg/Outer", o.b);
  EXPECT_EQ(j, nlohmann::json::parse(
                   R"({"xy": [1.5, -2.5], "ids": [7, 8], "name": "dog", "inner": {"on": true}})"));
  try {
    hr::CdrDecoder::of_schema("ros2msg", "pkg/msg/Outer", "Missing m\n");
    FAIL() << "missing section accepted";
  } catch (const hr::CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("ros2msg pkg/msg/Outer line 1: type 'Missing'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(hr::CdrDecoder::of_schema("jsonschema", "x", "{}"), hr::CdrError);
  EXPECT_THROW(hr::CdrDecoder::of_schema("ros2msg", "pkg/msg/A", "int32 a\n=====\nint32 b\n"),
               hr::CdrError);
  EXPECT_THROW(hr::CdrDecoder::of_schema("ros2msg", "pkg/msg/A", "int32[x] a\n"), hr::CdrError);
  EXPECT_THROW(hr::CdrDecoder::of_schema("ros2msg", "pkg/msg/A", "int32[3x] a\n"), hr::CdrError);
  // A type that contains itself parses, but decoding it stops with an error, not a crash.
  const auto looped = hr::CdrDecoder::of_schema("ros2msg", "pkg/msg/A", "A inner\n");
  try {
    looped.decode("pkg/msg/A", std::vector<std::uint8_t>{0x00, 0x01, 0x00, 0x00});
    FAIL() << "a self-containing type decoded";
  } catch (const hr::CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than"), std::string::npos) << e.what();
  }
}

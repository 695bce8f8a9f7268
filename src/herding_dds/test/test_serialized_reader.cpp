#include "herding_dds/serialized_reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "herding_dds/reader.hpp"
#include "herding_dds/writer.hpp"
#include "test_sample_support.hpp"

using herding_dds::QosProfile;
using herding_dds::SerializedReader;
using herding_dds::SerializedSample;
using herding_dds::TopicType;
using Sample = herding_dds_test_Sample;

namespace {
// Takes from `reader` until `count` samples were kept or 10 s passed (polling a status is how
// herding_dds waits for anything it has no listener on).
std::vector<SerializedSample> take_n(SerializedReader& reader, std::size_t count) {
  std::vector<SerializedSample> kept;
  herding_dds::poll_until(
      [&] {
        reader.take([&](SerializedSample& s) { kept.push_back(std::move(s)); });
        return kept.size() >= count;
      },
      10.0);
  return kept;
}
}  // namespace

// Tests that a serialized take hands out the CDR bytes as written (little-endian encapsulation
// header, then the fields), with the writer's timestamp, and that a kept sample decodes into
// the generated type after the take returned.
TEST(SerializedReader, HandsOutWireBytesThatDecodeLater) {
  herding_dds::Participant p;
  SerializedReader reader(p, "rt/test/serialized", TopicType::of<Sample>(), QosProfile::kEvents);
  herding_dds::Writer<Sample> writer(p, "rt/test/serialized", QosProfile::kEvents);
  ASSERT_TRUE(reader.wait_for_writers(1, 5.0));
  EXPECT_STREQ(reader.type().name(), "herding_dds_test::Sample");
  for (std::uint32_t i = 1; i <= 3; ++i) {
    Sample s{};
    s.id = i;
    s.seq = 100 + i;
    s.text = const_cast<char*>("wire");
    writer.write(s);
  }
  std::vector<SerializedSample> kept = take_n(reader, 3);
  ASSERT_EQ(kept.size(), 3u);
  for (std::uint32_t i = 0; i < 3; ++i) {
    const SerializedSample& s = kept[i];
    ASSERT_TRUE(s.valid_data());
    EXPECT_GT(s.source_timestamp_ns(), 0u);
    std::vector<std::uint8_t> bytes;
    s.copy_to(&bytes);
    ASSERT_EQ(bytes.size(), s.size());
    // CDR_LE encapsulation, id (u32), padding to 8, seq (u64), string length 5, "wire\0",
    // padded by Cyclone to a multiple of 4.
    ASSERT_EQ(bytes.size(), 4u + 4 + 4 + 8 + 4 + 5 + 3);
    EXPECT_EQ(bytes[0], 0x00);
    EXPECT_EQ(bytes[1], 0x01);
    std::uint32_t id = 0;
    std::memcpy(&id, bytes.data() + 4, 4);
    EXPECT_EQ(id, i + 1);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data()) + 24), "wire");
    Sample decoded{};
    std::string text;
    EXPECT_TRUE(s.decode<Sample>([&](const Sample& d) {
      decoded = d;
      text = d.text;
    }));
    EXPECT_EQ(decoded.id, i + 1);
    EXPECT_EQ(decoded.seq, 101u + i);
    EXPECT_EQ(text, "wire");
  }
}

// Tests that decoding a sample as another type than its reader's is refused, and that a
// disposed instance arrives as a sample without data that decodes to nothing.
TEST(SerializedReader, RejectsWrongTypeAndReportsSamplesWithoutData) {
  herding_dds::Participant p;
  SerializedReader reader(p, "rt/test/serialized_dispose", TopicType::of<Sample>(),
                          QosProfile::kEvents);
  herding_dds::Writer<Sample> writer(p, "rt/test/serialized_dispose", QosProfile::kEvents);
  ASSERT_TRUE(reader.wait_for_writers(1, 5.0));
  Sample s{};
  s.id = 7;
  s.text = const_cast<char*>("x");
  writer.write(s);
  std::vector<SerializedSample> kept = take_n(reader, 1);
  // Disposed after the take: a dispose of an instance with unread data only marks that data.
  writer.dispose(s);
  for (SerializedSample& later : take_n(reader, 1)) kept.push_back(std::move(later));
  ASSERT_EQ(kept.size(), 2u);
  ASSERT_TRUE(kept[0].valid_data());
  EXPECT_THROW(kept[0].decode<herding_dds_test_Stamp>([](const herding_dds_test_Stamp&) {}),
               std::logic_error);
  EXPECT_FALSE(kept[1].valid_data());
  EXPECT_EQ(kept[1].size(), 0u);
  bool visited = false;
  EXPECT_FALSE(kept[1].decode<Sample>([&](const Sample&) { visited = true; }));
  EXPECT_FALSE(visited);
}

// Tests that the data-available listener fires for serialized readers, so a recorder can take
// on the receive thread.
TEST(SerializedReader, ListenerRunsOnArrival) {
  herding_dds::Participant p;
  SerializedReader reader(p, "rt/test/serialized_listen", TopicType::of<Sample>(),
                          QosProfile::kEvents);
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::uint32_t> ids;
  reader.listen(herding_dds::ReaderCallbacks{[&] {
                                               std::lock_guard<std::mutex> lock(mutex);
                                               reader.take([&](SerializedSample& s) {
                                                 s.decode<Sample>(
                                                     [&](const Sample& d) { ids.push_back(d.id); });
                                               });
                                               cv.notify_all();
                                             },
                                             {},
                                             {},
                                             {}});
  herding_dds::Writer<Sample> writer(p, "rt/test/serialized_listen", QosProfile::kEvents);
  ASSERT_TRUE(reader.wait_for_writers(1, 5.0));
  Sample s{};
  s.id = 42;
  s.text = const_cast<char*>("");
  writer.write(s);
  std::unique_lock<std::mutex> lock(mutex);
  ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return !ids.empty(); }));
  EXPECT_EQ(ids, std::vector<std::uint32_t>{42});
}

// Tests that a kSensorData (best-effort) reader hears both a reliable and a best-effort
// writer, as the bridge's odometry readers must (ROS 2 default and sensor-data publishers).
TEST(QosProfiles, SensorDataReaderMatchesReliableAndBestEffortWriters) {
  // Separate participants: one topic cannot have two QoS within one participant.
  herding_dds::Participant reader_side, reliable_side, best_effort_side;
  herding_dds::Reader<Sample> reader(reader_side, "rt/test/sensor", QosProfile::kSensorData);
  herding_dds::Writer<Sample> reliable(reliable_side, "rt/test/sensor", QosProfile::kState);
  herding_dds::Writer<Sample> best_effort(best_effort_side, "rt/test/sensor",
                                          QosProfile::kSensorData);
  ASSERT_TRUE(reader.wait_for_writers(2, 5.0));
  std::vector<std::uint32_t> ids;
  Sample s{};
  s.text = const_cast<char*>("");
  s.id = 1;
  reliable.write(s);
  s.id = 2;
  best_effort.write(s);
  herding_dds::poll_until(
      [&] {
        reader.take_valid([&](const Sample& got) { ids.push_back(got.id); });
        return ids.size() >= 2;
      },
      10.0);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{1, 2}));
}

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "herding_dds/domain_config.hpp"
#include "herding_dds/error.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/writer.hpp"
#include "herding_testing/poll_until.hpp"
#include "test_sample_support.hpp"

using Sample = herding_dds_test_Sample;

// Tests that the built-in configuration keeps DDS on loopback: 127.0.0.1, no multicast,
// unicast peer discovery with enough automatic participant indices for ~60 processes.
TEST(DomainConfig, BuiltInConfigurationIsLoopbackOnly) {
  const std::string xml = herding_dds::localhost_config_xml();
  EXPECT_NE(xml.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  // A request, not a demand: a kernel with a smaller net.core.rmem_max still starts.
  EXPECT_NE(xml.find("<SocketReceiveBufferSize max=\"4MB\"/>"), std::string::npos);
  EXPECT_GE(herding_dds::kMaxAutoParticipantIndex, 60);
}

// Tests that ROS_DOMAIN_ID picks the domain and that a bad value is an error naming it.
TEST(DomainConfig, DomainIdComesFromRosDomainId) {
  const char* saved = std::getenv("ROS_DOMAIN_ID");
  const std::string keep = saved ? saved : "";
  setenv("ROS_DOMAIN_ID", "17", 1);
  EXPECT_EQ(herding_dds::domain_id_from_environment(), 17u);
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(herding_dds::domain_id_from_environment(), 0u);
  for (const char* bad : {"abc", "-1", "233", "12x"}) {
    setenv("ROS_DOMAIN_ID", bad, 1);
    try {
      herding_dds::domain_id_from_environment();
      ADD_FAILURE() << "accepted ROS_DOMAIN_ID=" << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("ROS_DOMAIN_ID"), std::string::npos);
    }
  }
  if (saved)
    setenv("ROS_DOMAIN_ID", keep.c_str(), 1);
  else
    unsetenv("ROS_DOMAIN_ID");
}

// Tests that two domains do not see each other: a writer in one never matches a reader of
// the same topic in another.
TEST(DomainConfig, TwoDomainsDoNotSeeEachOther) {
  const dds_domainid_t base = herding_dds::domain_id_from_environment();
  herding_dds::Participant a(base);
  herding_dds::Participant b(base + 100);
  herding_dds::Participant a2(base);
  herding_dds::Writer<Sample> writer(a, "rt/test/isolation", herding_dds::QosProfile::kState);
  herding_dds::Reader<Sample> other_domain(b, "rt/test/isolation", herding_dds::QosProfile::kState);
  herding_dds::Reader<Sample> same_domain(a2, "rt/test/isolation", herding_dds::QosProfile::kState);
  ASSERT_TRUE(writer.wait_for_readers(1, 10.0)) << "same-domain reader never matched";
  // No match across domains is what is tested: 1.5 s (several discovery periods) for the leak
  // to show, ending at once if it does.
  EXPECT_FALSE(herding_testing::poll_until(
      [&] { return writer.matched_readers() > 1 || other_domain.matched_writers() > 0; }, 1.5));
  EXPECT_EQ(writer.matched_readers(), 1u);
  EXPECT_EQ(other_domain.matched_writers(), 0u);
}

// Tests that a malformed CYCLONEDDS_URI gives a clear error naming it, not a crash.
TEST(DomainConfig, MalformedCycloneUriIsAClearError) {
  setenv("CYCLONEDDS_URI", "<CycloneDDS><Domain><General><Bogus>", 1);
  try {
    herding_dds::Participant p(herding_dds::domain_id_from_environment() + 50);
    ADD_FAILURE() << "a participant was created from a malformed configuration";
  } catch (const herding_dds::DdsError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("CYCLONEDDS_URI"), std::string::npos) << what;
    EXPECT_NE(what.find("dds_create_participant"), std::string::npos) << what;
  }
  unsetenv("CYCLONEDDS_URI");
}

// Tests that HERDING_DDS_HEARTBEAT_MS sets the built-in configuration's heartbeat interval,
// 5 ms when unset, and that a bad value is an error naming the variable.
TEST(DomainConfig, HeartbeatIntervalComesFromTheEnvironment) {
  unsetenv(herding_dds::kHeartbeatEnv);
  EXPECT_EQ(herding_dds::heartbeat_ms_from_environment(), 5);
  EXPECT_NE(herding_dds::localhost_config_xml().find(">5ms</HeartbeatInterval>"),
            std::string::npos);
  setenv(herding_dds::kHeartbeatEnv, "100", 1);
  EXPECT_EQ(herding_dds::heartbeat_ms_from_environment(), 100);
  EXPECT_NE(herding_dds::localhost_config_xml(100).find(">100ms</HeartbeatInterval>"),
            std::string::npos);
  for (const char* bad : {"abc", "0", "4", "1001", "100ms", "-5"}) {
    setenv(herding_dds::kHeartbeatEnv, bad, 1);
    try {
      herding_dds::heartbeat_ms_from_environment();
      ADD_FAILURE() << "accepted " << herding_dds::kHeartbeatEnv << "=" << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(herding_dds::kHeartbeatEnv), std::string::npos);
    }
  }
  EXPECT_THROW(herding_dds::localhost_config_xml(4), std::invalid_argument);
  unsetenv(herding_dds::kHeartbeatEnv);
}

// Tests that Cyclone accepts the built-in configuration with a dense flock's 100 ms heartbeat:
// a sample written on it arrives.
TEST(DomainConfig, SlowHeartbeatConfigurationCarriesSamples) {
  setenv(herding_dds::kHeartbeatEnv, "100", 1);
  {
    const dds_domainid_t id = herding_dds::domain_id_from_environment() + 100;
    herding_dds::Participant a(id);
    herding_dds::Participant b(id);
    herding_dds::Writer<Sample> writer(a, "rt/test/heartbeat", herding_dds::QosProfile::kState);
    herding_dds::Reader<Sample> reader(b, "rt/test/heartbeat", herding_dds::QosProfile::kState);
    ASSERT_TRUE(writer.wait_for_readers(1, 10.0)) << "the reader never matched";
    Sample s{};
    s.id = 1;
    s.seq = 7;
    s.text = const_cast<char*>("heartbeat");
    writer.write(s);
    std::uint64_t seq = 0;
    ASSERT_TRUE(herding_testing::poll_until(
        [&] {
          reader.take_valid([&](const Sample& x) { seq = x.seq; });
          return seq != 0;
        },
        10.0));
    EXPECT_EQ(seq, 7u);
  }
  unsetenv(herding_dds::kHeartbeatEnv);
}

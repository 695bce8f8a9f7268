#include "herding_dds/writer_identities.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "herding_dds/endpoint_identity.hpp"
#include "herding_dds/participant.hpp"
#include "herding_dds/reader.hpp"
#include "herding_dds/writer.hpp"
#include "herding_testing/poll_until.hpp"
#include "test_sample_support.hpp"

using herding_dds::partitions_entitle;

// Tests that a writer speaks for an identity only from that identity's partition on a secured
// bus, whatever else it publishes in, and that an unsecured bus also takes a writer of the
// default partition alone (a ROS 2 node) but never one of another identity's partition.
TEST(WriterIdentities, OnlyTheIdentitysPartitionEntitlesOnASecuredBus) {
  EXPECT_TRUE(partitions_entitle({"", "dog_2"}, "dog_2", true));
  EXPECT_FALSE(partitions_entitle({"", "dog_2"}, "dog_1", true));
  EXPECT_FALSE(partitions_entitle({"", "dog_2"}, "sheep", true));
  EXPECT_FALSE(partitions_entitle({""}, "dog_1", true));       // any identity may write there
  EXPECT_FALSE(partitions_entitle({"dog_*"}, "dog_1", true));  // a pattern is no name
  EXPECT_TRUE(partitions_entitle({""}, "dog_1", false));
  EXPECT_FALSE(partitions_entitle({"", "dog_2"}, "dog_1", false));
  EXPECT_EQ(herding_dds::identity_partitions("sheep"), (std::vector<std::string>{"", "sheep"}));
  EXPECT_EQ(herding_dds::dog_identity(7), "dog_7");
}

// Tests that a writer's partitions are looked up once, and that a writer no longer matched
// (the lookup finds nothing) speaks for nobody.
TEST(WriterIdentities, LooksEachWriterUpOnceAndRefusesAnUnmatchedOne) {
  std::map<dds_instance_handle_t, int> lookups;
  herding_dds::WriterIdentities ids(
      [&](dds_instance_handle_t w) -> std::optional<std::vector<std::string>> {
        ++lookups[w];
        if (w == 1) return std::vector<std::string>{"", "dog_1"};
        return std::nullopt;
      },
      true);
  EXPECT_TRUE(ids.speaks_for(1, "dog_1"));
  EXPECT_FALSE(ids.speaks_for(1, "dog_2"));
  EXPECT_FALSE(ids.speaks_for(2, "dog_2"));
  EXPECT_EQ(lookups[1], 1);
}

// Tests that a writer remembered while it was matched still speaks for its identity after it
// left (its last samples taken late), and that remembering looks up each writer once.
TEST(WriterIdentities, AWriterRememberedAtMatchingSpeaksForItsIdentityAfterLeaving) {
  bool matched = true;
  int lookups = 0;
  herding_dds::WriterIdentities ids(
      [&](dds_instance_handle_t) -> std::optional<std::vector<std::string>> {
        ++lookups;
        if (!matched) return std::nullopt;
        return std::vector<std::string>{"", "dog_1"};
      },
      true);
  ids.remember({1});
  ids.remember({1});
  matched = false;
  EXPECT_TRUE(ids.speaks_for(1, "dog_1"));
  EXPECT_FALSE(ids.speaks_for(1, "sheep"));
  EXPECT_EQ(lookups, 1);
}

// Tests that a writer's identity is its partition other than "" on a secured bus, and that
// an unsecured bus, where partitions prove nothing, names no identity.
TEST(WriterIdentities, IdentityOfAWriterIsItsOwnPartitionOnASecuredBusOnly) {
  const auto lookup = [](dds_instance_handle_t w) -> std::optional<std::vector<std::string>> {
    if (w == 1) return std::vector<std::string>{"", "dog_4"};
    if (w == 2) return std::vector<std::string>{""};
    return std::nullopt;
  };
  herding_dds::WriterIdentities secured(lookup, true), unsecured(lookup, false);
  EXPECT_EQ(secured.identity_of(1), std::optional<std::string>("dog_4"));
  EXPECT_EQ(secured.identity_of(2), std::nullopt);
  EXPECT_EQ(secured.identity_of(3), std::nullopt);
  EXPECT_EQ(unsecured.identity_of(1), std::nullopt);
}

// Tests that matched_writers lists every writer a reader matches, past the first guess of room.
TEST(WriterIdentities, MatchedWritersListsEveryMatchedWriter) {
  herding_dds::Participant p;
  herding_dds::Reader<herding_dds_test_Keyless> reader(p, "identity_list_test",
                                                       herding_dds::QosProfile::kEvents);
  std::vector<std::unique_ptr<herding_dds::Writer<herding_dds_test_Keyless>>> writers;
  for (int i = 0; i < 20; ++i) {
    writers.push_back(std::make_unique<herding_dds::Writer<herding_dds_test_Keyless>>(
        p, "identity_list_test", herding_dds::QosProfile::kEvents));
  }
  ASSERT_TRUE(reader.wait_for_writers(20, 10.0));
  std::vector<dds_instance_handle_t> listed = herding_dds::matched_writers(reader.handle());
  ASSERT_EQ(listed.size(), 20u);
  for (const auto& w : writers) {
    dds_instance_handle_t h = 0;
    ASSERT_EQ(dds_get_instance_handle(w->handle(), &h), DDS_RETCODE_OK);
    EXPECT_NE(std::find(listed.begin(), listed.end(), h), listed.end());
  }
}

// Tests that a reader learns the partitions a matched writer publishes in (the writer's
// QoS, as Writer's `partitions` set it), and the default partition of one without any.
TEST(WriterIdentities, AReaderSeesTheMatchedWritersPartitions) {
  herding_dds::Participant p;
  herding_dds::Reader<herding_dds_test_Keyless> reader(p, "identity_test",
                                                       herding_dds::QosProfile::kEvents);
  herding_dds::Writer<herding_dds_test_Keyless> dog(
      p, "identity_test", herding_dds::QosProfile::kEvents, {}, {}, herding_dds::Batching::kOff,
      herding_dds::identity_partitions("dog_3"));
  herding_dds::Writer<herding_dds_test_Keyless> plain(p, "identity_test",
                                                      herding_dds::QosProfile::kEvents);
  ASSERT_TRUE(dog.wait_for_readers(1, 10.0));
  ASSERT_TRUE(plain.wait_for_readers(1, 10.0));
  dds_instance_handle_t dog_handle = 0, plain_handle = 0;
  ASSERT_EQ(dds_get_instance_handle(dog.handle(), &dog_handle), DDS_RETCODE_OK);
  ASSERT_EQ(dds_get_instance_handle(plain.handle(), &plain_handle), DDS_RETCODE_OK);
  ASSERT_TRUE(herding_testing::poll_until(
      [&] { return herding_dds::writer_partitions(reader.handle(), plain_handle).has_value(); },
      10.0));
  EXPECT_EQ(herding_dds::writer_partitions(reader.handle(), dog_handle),
            (std::vector<std::string>{"", "dog_3"}));
  EXPECT_EQ(herding_dds::writer_partitions(reader.handle(), plain_handle),
            (std::vector<std::string>{""}));
  EXPECT_EQ(herding_dds::writer_partitions(reader.handle(), 12345), std::nullopt);
}

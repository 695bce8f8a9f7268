#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "test_sample_support.hpp"

// Two "hosts" are two network namespaces of this test joined by a veth pair, with addresses
// that exist only inside them. Nothing crosses the machine's real interfaces.

namespace {

int sh(const std::string& command) {
  const int status = std::system(("( " + command + " ) >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string host_config(const std::string& self, const std::string& peer) {
  return "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"" + self +
         "\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</"
         "MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"" +
         peer + "\"/></Peers></Discovery></Domain></CycloneDDS>";
}

class MultiHost : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string id = std::to_string(getpid() % 100000);
    ns_a_ = "herding-a-" + id;
    ns_b_ = "herding-b-" + id;
    const std::string veth_a = "hva" + id, veth_b = "hvb" + id;
    // A /30 of its own per run, so parallel runs never share addresses.
    const int net = static_cast<int>(getpid() % 250) + 1;
    addr_a_ = "10.231." + std::to_string(net) + ".1";
    addr_b_ = "10.231." + std::to_string(net) + ".2";
    ASSERT_EQ(sh("ip netns add " + ns_a_), 0)
        << "cannot create network namespaces (needs root and iproute2)";
    ASSERT_EQ(sh("ip netns add " + ns_b_), 0);
    ASSERT_EQ(sh("ip link add " + veth_a + " netns " + ns_a_ + " type veth peer name " + veth_b +
                 " netns " + ns_b_),
              0);
    for (const auto& [ns, dev, addr] :
         {std::tuple{ns_a_, veth_a, addr_a_}, std::tuple{ns_b_, veth_b, addr_b_}}) {
      ASSERT_EQ(sh("ip -n " + ns + " addr add " + addr + "/30 dev " + dev), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set " + dev + " up"), 0);
      ASSERT_EQ(sh("ip -n " + ns + " link set lo up"), 0);
    }
  }
  void TearDown() override {
    sh("ip netns del " + ns_a_);  // deleting a namespace removes its end of the veth pair
    sh("ip netns del " + ns_b_);
  }
  std::string in_host(const std::string& ns, const std::string& self, const std::string& peer,
                      const std::string& args) const {
    return "ip netns exec " + ns + " env CYCLONEDDS_URI='" + host_config(self, peer) + "' " +
           herding_dds_test::peer_path() + " " + args;
  }
  std::string ns_a_, ns_b_, addr_a_, addr_b_;
};

}  // namespace

// Tests that with a user's CYCLONEDDS_URI naming real interfaces and peers, samples round-trip
// between two hosts (network namespaces joined by a veth pair).
TEST_F(MultiHost, UserConfigurationConnectsTwoHosts) {
  const std::string echo = in_host(ns_b_, addr_b_, addr_a_, "echo rt/mh/ping rt/mh/pong 20");
  const std::string ping = in_host(ns_a_, addr_a_, addr_b_, "ping rt/mh/ping rt/mh/pong 20");
  // Both ends finish before the namespaces go away.
  const int rc = sh("timeout 30 " + echo + " & timeout 30 " + ping + "; rc=$?; wait; exit $rc");
  EXPECT_EQ(rc, 0) << "round trips between the two hosts failed";
}

// Tests that the built-in configuration stays on loopback: a host using it never hears the
// other host, even with the other host configured to reach it.
TEST_F(MultiHost, BuiltInConfigurationDoesNotLeaveTheHost) {
  const std::string echo =
      "timeout 6 " + in_host(ns_b_, addr_b_, addr_a_, "echo rt/mh/ping rt/mh/pong 3");
  const std::string ping = "ip netns exec " + ns_a_ + " env -u CYCLONEDDS_URI timeout 5 " +
                           herding_dds_test::peer_path() + " ping rt/mh/ping rt/mh/pong 3";
  const int rc = sh(echo + " & " + ping + "; rc=$?; wait; exit $rc");
  EXPECT_NE(rc, 0) << "a loopback-only participant reached another host";
}

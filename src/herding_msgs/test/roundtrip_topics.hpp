#pragma once
// Topics of the two-process round-trip test: the test writes on ping, the peer echoes on pong.
#include <string>

namespace herding_msgs_test {
inline std::string ping_topic(const char* type) { return std::string("rt/test/") + type + "/ping"; }
inline std::string pong_topic(const char* type) { return std::string("rt/test/") + type + "/pong"; }
}  // namespace herding_msgs_test

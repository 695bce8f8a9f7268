#pragma once
// Test-only message type for exercising the layer without herding_msgs.
#include "TestSample.h"
#include "herding_dds/type_support.hpp"

#include <string>

template <>
struct herding_dds::TypeSupport<herding_dds_test_Sample> {
  static const dds_topic_descriptor_t* descriptor() { return &herding_dds_test_Sample_desc; }
};

namespace herding_dds_test {
// Runs `argv` as a child process; returns its pid.
int spawn(const char* const* argv);
// Runs `argv` as a child process with its stdout on a pipe; returns its pid and sets
// `*stdout_fd` to the pipe's read end (the caller closes it).
int spawn_reading_stdout(const char* const* argv, int* stdout_fd);
// Reads `fd` until a line equal to `line` arrives (true) or `timeout_s` passes or the
// writer closes it (false): how a test waits for a child to say it reached a point.
bool wait_for_line(int fd, const std::string& line, double timeout_s);
// Path of the peer helper executable (HERDING_DDS_TEST_PEER).
const char* peer_path();
}  // namespace herding_dds_test

template <>
struct herding_dds::TypeSupport<herding_dds_test_Stamp> {
  static const dds_topic_descriptor_t* descriptor() { return &herding_dds_test_Stamp_desc; }
};

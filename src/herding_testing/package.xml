<?xml version="1.0"?>
<package format="3">
  <name>herding_testing</name>
  <version>0.1.0</version>
  <description>Test support for every package's tests: ChildProcess runs a program as a child (arguments, environment, working folder, its own process group), reads its stdout and stderr line by line, waits with a deadline for a line matching a pattern or for its exit, signals it, and stops its whole group when it goes out of scope; episode_files.hpp reads back what episodes leave (text, summaries, their machine-independent result). Linked by tests only; no production code depends on it.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>nlohmann-json-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

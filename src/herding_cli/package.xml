<?xml version="1.0"?>
<package format="3">
  <name>herding_cli</name>
  <version>0.1.0</version>
  <description>The top of every herding program: its command line parsed with CLI11 under the workspace's exit codes (--help 0, a bad command line 2) and one guarded main() that turns an escaped exception into a message naming the program. Header-only.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>cli11</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

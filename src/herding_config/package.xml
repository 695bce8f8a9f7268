<?xml version="1.0"?>
<package format="3">
  <name>herding_config</name>
  <version>0.1.0</version>
  <description>Strict YAML configuration reading for every file format of the workspace (scenario, world, server, agent, fleet): keys, types and ranges declared once per format, unknown and repeated keys refused, one error type whose message is file:line:column: key: problem.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

<?xml version="1.0"?>
<package format="3">
  <name>example_strategy</name>
  <version>0.1.0</version>
  <description>Example of a new dog strategy in its own package: one class plus a registration, built as a plugin that dog_agent loads by name (docs/extending.md).</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_agents</depend>
  <test_depend>gtest</test_depend>
  <test_depend>experiment_runner</test_depend>
  <test_depend>herding_testing</test_depend>
  <test_depend>nlohmann-json-dev</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

<?xml version="1.0"?>
<package format="3">
  <name>herding_cmake</name>
  <version>0.1.0</version>
  <description>Shared CMake conventions of the herding workspace: compiler settings, exported targets, GoogleTest and Google Benchmark registration.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

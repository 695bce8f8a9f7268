<?xml version="1.0"?>
<package format="3">
  <name>experiment_runner</name>
  <version>0.1.0</version>
  <description>Scenarios, episode supervision (multi-process over DDS or in-process), MCAP bus recording, results and batch experiments for the herding workspace.</description>
  <maintainer email="dev@herding.local">herding developers</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>cmake</buildtool_depend>
  <buildtool_depend>herding_cmake</buildtool_depend>
  <depend>herding_cli</depend>
  <depend>herding_dds</depend>
  <depend>herding_geometry</depend>
  <depend>herding_msgs</depend>
  <depend>herding_control</depend>
  <depend>herding_recording</depend>
  <depend>herding_live</depend>
  <depend>immune_core</depend>
  <depend>ode_world</depend>
  <!-- dog_agent / sheep_agent are started as processes (DDS episodes) -->
  <exec_depend>herding_agents</exec_depend>
  <depend>herding_config</depend>
  <depend>herding_scenario</depend>
  <depend>herding_stats</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>
  <depend>cli11</depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>openssl</test_depend>
  <test_depend>herding_agents</test_depend>
  <test_depend>herding_testing</test_depend>
  <!-- test_live_view runs Node with Foxglove's npm packages (test/live/package-lock.json):
       tools/setup installs Debian's nodejs and npm when no node is there (rosdep keys nodejs,
       npm; not listed here since another build of Node serves as well) and runs npm ci. -->
  <test_depend>benchmark</test_depend>
  <!-- test_slurm_batch: a single-node Slurm (experiment_runner slurm writes sbatch scripts);
       no rosdep key (tools/setup installs Debian's slurm-wlm) -->
  <test_depend>slurm-wlm</test_depend>
  <test_depend>munge</test_depend>  <!-- Slurm's authentication; no rosdep key either -->
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

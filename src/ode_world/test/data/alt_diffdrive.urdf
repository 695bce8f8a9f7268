<?xml version="1.0"?>
<!-- A differently built two-wheel robot (TurtleBot-like conventions): massless base_footprint
     root, wheel frames rolled -90 degrees with the axis along their z, a spinning sensor on a
     third continuous joint, a damped revolute flap. Used to check the loader needs no edits. -->
<robot name="alt_diffdrive">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.03 0 0.04" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.006"/>
    </inertial>
    <collision name="body">
      <origin xyz="-0.03 0 0.045" rpy="0 0 0"/>
      <geometry><box size="0.14 0.14 0.07"/></geometry>
    </collision>
    <collision name="skid_back">
      <origin xyz="-0.09 0 0.0" rpy="0 0 0"/>
      <geometry><sphere radius="0.010"/></geometry>
    </collision>
  </link>
  <link name="wheel_left_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.5e-5" ixy="0" ixz="0" iyy="1.5e-5" iyz="0" izz="2.7e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.08 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="0.5" velocity="15.0"/>
  </joint>
  <link name="wheel_right_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.5e-5" ixy="0" ixz="0" iyy="1.5e-5" iyz="0" izz="2.7e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0"/>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.08 0.023" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.5" velocity="15.0"/>
  </joint>
  <link name="lidar">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.02" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="lidar_joint" type="continuous">
    <parent link="base_link"/>
    <child link="lidar"/>
    <origin xyz="-0.03 0 0.09" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.001" friction="0.0"/>
  </joint>
  <link name="flap">
    <inertial>
      <origin xyz="0.01 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="2e-6"/>
    </inertial>
  </link>
  <joint name="flap_joint" type="revolute">
    <parent link="base_link"/>
    <child link="flap"/>
    <origin xyz="0.04 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.25" effort="1.0" velocity="2.0"/>
    <dynamics damping="0.0005" friction="0.001"/>
  </joint>
</robot>

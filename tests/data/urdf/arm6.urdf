<?xml version="1.0"?>
<!-- A 6-axis arm written the way arm makers write URDF: joint axes along z, y, -y, x, -z, y,
     joint origins with rpy rotations, inertial frames offset and rotated from the link frames,
     a full (off-diagonal) inertia, a fixed tool with its own mass and a massless tool0 frame
     (the end point), meshes referenced but ignored. Used against Orocos KDL and MuJoCo in
     tests/test_urdf_oracles.cpp. -->
<robot name="arm6" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="base_link">
    <visual><geometry><mesh filename="package://arm6/meshes/base.stl"/></geometry></visual>
    <inertial>
      <origin xyz="0.1 0 0.05" rpy="0 0 0"/>
      <mass value="50"/>
      <inertia ixx="2" ixy="0" ixz="0" iyy="3" iyz="0" izz="4"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
  </joint>
  <link name="link1">
    <visual><geometry><mesh filename="package://arm6/meshes/link1.stl"/></geometry></visual>
    <inertial>
      <origin xyz="0 0.02 0.1" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.1 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="2"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 1.5707963267948966"/>
      <mass value="3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.07"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.3 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="2.5" effort="60" velocity="2"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0.3 -0.2 0.1"/>
      <mass value="2"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.028" iyz="0.0015" izz="0.01"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.25" rpy="0 0 0.4"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="30" velocity="3"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <joint name="joint5" type="continuous">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 -0.06" rpy="0.2 0.1 -0.3"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0.02 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link6"/>
    <child link="tool"/>
    <origin xyz="0 0.05 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="tool">
    <visual><geometry><mesh filename="package://arm6/meshes/tool.stl"/></geometry></visual>
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0.5 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="tool0_joint" type="fixed">
    <parent link="tool"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>

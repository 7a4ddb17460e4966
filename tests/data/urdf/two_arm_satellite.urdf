<?xml version="1.0"?>
<!-- A satellite with two arms, in the style of real files: a massless world link with a
     floating joint to the bus, joint axes along y, x (prismatic) and -z, an inertial offset
     from the bus frame, a rotated joint origin, a fixed camera with its own mass (merged into
     its link) and a massless gripper frame, and meshes that the loader must ignore.
     tests/test_urdf_models.cpp holds the SpaceDyn parameters derived from it by hand. -->
<robot name="two_arm_satellite">
  <link name="world"/>
  <joint name="float" type="floating">
    <parent link="world"/>
    <child link="bus"/>
  </joint>
  <link name="bus">
    <visual>
      <geometry><mesh filename="package://satellite/meshes/bus.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="gold"><color rgba="0.8 0.7 0.2 1"/></material>
    </visual>
    <collision>
      <geometry><box size="2 2 2"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1000"/>
      <inertia ixx="100" ixy="0" ixz="0" iyy="120" iyz="0" izz="140"/>
    </inertial>
  </link>

  <!-- arm A: shoulder about y, then a prismatic boom along x -->
  <joint name="a_shoulder" type="revolute">
    <parent link="bus"/>
    <child link="a_upper"/>
    <origin xyz="1.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="1"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="a_upper">
    <visual><geometry><mesh filename="package://satellite/meshes/upper.dae"/></geometry></visual>
    <inertial>
      <mass value="10"/>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="1.0" iyz="0" izz="1.0"/>
    </inertial>
  </link>
  <joint name="a_boom" type="prismatic">
    <parent link="a_upper"/>
    <child link="a_boom_link"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="100" velocity="0.1"/>
  </joint>
  <link name="a_boom_link">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <joint name="a_gripper_joint" type="fixed">
    <parent link="a_boom_link"/>
    <child link="a_gripper"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
  <link name="a_gripper"/>

  <!-- arm B: one link about -z on a mount turned by pi, with a heavy camera at its tip -->
  <joint name="b_pan" type="continuous">
    <parent link="bus"/>
    <child link="b_link"/>
    <origin xyz="-0.9 0 0.5" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <link name="b_link">
    <inertial>
      <origin xyz="0 0 -0.3" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <joint name="b_camera_joint" type="fixed">
    <parent link="b_link"/>
    <child link="b_camera"/>
    <origin xyz="0 0 -0.6" rpy="0 0 0"/>
  </joint>
  <link name="b_camera">
    <visual><geometry><mesh filename="file:///opt/meshes/camera.stl"/></geometry></visual>
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="bus"><material>Gazebo/Gold</material></gazebo>
</robot>

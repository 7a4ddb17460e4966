<?xml version="1.0"?>
<robot name="slider">
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>
  </link>
  <link name="carriage">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0 0.1 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="100" velocity="0.5"/>
  </joint>
  <joint name="mount" type="fixed">
    <parent link="carriage"/><child link="tool"/>
    <origin xyz="0 0 0.1" rpy="1.5707963 0 0"/>
  </joint>
</robot>

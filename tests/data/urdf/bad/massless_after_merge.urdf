<!-- expect: link 'arm': has no mass (moved by joint 'j1') (with the links fixed to it: 'tool') -->
<robot name="bad">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <link name="arm"/>
  <link name="tool"/>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="j2" type="fixed">
    <parent link="arm"/>
    <child link="tool"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    
  </joint>
</robot>

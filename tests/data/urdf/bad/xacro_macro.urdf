<!-- expect: unexpanded xacro | run `xacro -->
<robot name="bad" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="arm"/>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
</robot>

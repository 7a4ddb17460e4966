<?xml version="1.0" encoding="UTF-8"?>
<robot name="rrc7">
    <!-- The built-in rrc7 model (docs/models/rrc7.md: a 7-DOF Robotics Research arm on a 2469 kg
         satellite), written by spacedyn's URDF export from rrc7_parameters(). The base frame sits
         on the satellite's centroid; each link frame sits on its joint with SpaceDyn's link axes
         (joint axis z), so <origin rpy> of joint i is SpaceDyn's Qi in URDF's Rz Ry Rx order.
         end_effector is the end point (ce, Qe). URDF has no base type: spacedyn loads the root
         as a free-floating base unless asked for a fixed one. -->
    <link name="satellite">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 0"/>
            <mass value="2469"/>
            <inertia ixx="7010" ixy="0" ixz="0" iyy="2320" iyz="0" izz="6200"/>
        </inertial>
    </link>
    <link name="link1">
        <inertial>
            <origin xyz="0 0 0.2" rpy="0 0 0"/>
            <mass value="20"/>
            <inertia ixx="0.2452" ixy="0" ixz="0" iyy="0.2452" iyz="0" izz="0.1"/>
        </inertial>
    </link>
    <joint name="joint1" type="continuous">
        <parent link="satellite"/>
        <child link="link1"/>
        <origin xyz="1 2.6 1" rpy="0 0 0"/>
        <axis xyz="0 0 1"/>
    </joint>
    <link name="link2">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 0"/>
            <mass value="20"/>
            <inertia ixx="0.1" ixy="0" ixz="0" iyy="1.315" iyz="0" izz="1.315"/>
        </inertial>
    </link>
    <joint name="joint2" type="continuous">
        <parent link="link1"/>
        <child link="link2"/>
        <origin xyz="0.12319 0 0.4" rpy="-1.5707963267948966 0 0"/>
        <axis xyz="0 0 1"/>
    </joint>
    <link name="link3">
        <inertial>
            <origin xyz="0 0 0.3" rpy="0 0 0"/>
            <mass value="20"/>
            <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.7115" iyz="0" izz="0.7115"/>
        </inertial>
    </link>
    <joint name="joint3" type="continuous">
        <parent link="link2"/>
        <child link="link3"/>
        <origin xyz="-0.10795 -0.5461 0" rpy="-1.5707963267948966 -1.2246467991473532e-16 3.141592653589793"/>
        <axis xyz="0 0 1"/>
    </joint>
    <link name="link4">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 0"/>
            <mass value="20"/>
            <inertia ixx="0.1464" ixy="0" ixz="0" iyy="0.1464" iyz="0" izz="0.064"/>
        </inertial>
    </link>
    <joint name="joint4" type="continuous">
        <parent link="link3"/>
        <child link="link4"/>
        <origin xyz="-0.07938 0 0" rpy="-1.5707963267948966 -1.2246467991473532e-16 3.141592653589793"/>
        <axis xyz="0 0 1"/>
    </joint>
    <link name="link5">
        <inertial>
            <origin xyz="0 0 0.3" rpy="0 0 0"/>
            <mass value="20"/>
            <inertia ixx="0.1599" ixy="0" ixz="0" iyy="0.1599" iyz="0" izz="0.064"/>
        </inertial>
    </link>
    <joint name="joint5" type="continuous">
        <parent link="link4"/>
        <child link="link5"/>
        <origin xyz="0.07938 0.5461 0" rpy="-1.5707963267948966 -1.2246467991473532e-16 3.141592653589793"/>
        <axis xyz="0 0 1"/>
    </joint>
    <link name="link6">
        <inertial>
            <origin xyz="0 0 0" rpy="0 0 0"/>
            <mass value="20"/>
            <inertia ixx="0.1599" ixy="0" ixz="0" iyy="0.1599" iyz="0" izz="0.064"/>
        </inertial>
    </link>
    <joint name="joint6" type="continuous">
        <parent link="link5"/>
        <child link="link6"/>
        <origin xyz="-0.0492 0 0" rpy="1.5707963267948966 0 0"/>
        <axis xyz="0 0 1"/>
    </joint>
    <link name="link7">
        <inertial>
            <origin xyz="0 0 -0.05" rpy="0 0 0"/>
            <mass value="37"/>
            <inertia ixx="0.9652" ixy="0" ixz="0" iyy="0.9652" iyz="0" izz="0.185"/>
        </inertial>
    </link>
    <joint name="joint7" type="continuous">
        <parent link="link6"/>
        <child link="link7"/>
        <origin xyz="0.0492 0 0.05" rpy="-1.5707963267948966 0 0"/>
        <axis xyz="0 0 1"/>
    </joint>
    <link name="end_effector"/>
    <joint name="joint7_end_point" type="fixed">
        <parent link="link7"/>
        <child link="end_effector"/>
        <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    </joint>
</robot>

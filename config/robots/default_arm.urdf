<?xml version="1.0"?>
<!-- canny_planner's default robot: a 3-DOF arm, all joints revolute about z,
     links are boxes in the horizontal plane between z = 0.1 and z = 0.2.
     Link lengths (joint to joint) 0.5, 0.4, 0.3 m. -->
<robot name="default_arm">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.08"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="50" velocity="1.5"/>
  </joint>
  <link name="link1">
    <visual>
      <origin xyz="0.25 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.58 0.08 0.1"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.25 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.58 0.08 0.1"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="30" velocity="1.5"/>
  </joint>
  <link name="link2">
    <visual>
      <origin xyz="0.2 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.48 0.07 0.1"/></geometry>
      <material name="steel"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.2 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.48 0.07 0.1"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="20" velocity="2.0"/>
  </joint>
  <link name="link3">
    <visual>
      <origin xyz="0.15 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.36 0.06 0.1"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.15 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.36 0.06 0.1"/></geometry>
    </collision>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/><child link="tool0"/>
    <origin xyz="0.3 0 0.15" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>

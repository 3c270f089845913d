<?xml version="1.0"?>
<!-- The first three joints of the Puma 560 from its published standard DH
     parameters: a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318,
     alpha1 = pi/2, alpha3 = -pi/2; shoulder height 0.6718 on a pedestal.
     Joint limits as published (joint 2: -225..45 deg, joint 3: -45..225 deg:
     ranges over pi, so these joints use the tan-half chart about the midpoint). -->
<robot name="puma3">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.29" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.58"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.29" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.58"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.6718" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.7925" upper="2.7925" effort="97" velocity="1.5"/>
  </joint>
  <link name="link1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.16"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.927" upper="0.7854" effort="186" velocity="1.5"/>
  </joint>
  <link name="link2">
    <visual>
      <origin xyz="0.2159 0 0" rpy="0 0 0"/>
      <geometry><box size="0.54 0.1 0.1"/></geometry>
      <material name="steel"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.2159 0 0" rpy="0 0 0"/>
      <geometry><box size="0.54 0.1 0.1"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.7854" upper="3.927" effort="89" velocity="1.5"/>
  </joint>
  <link name="link3">
    <visual>
      <origin xyz="0.0203 0.2159 0.15005" rpy="0 0 0"/>
      <geometry><box size="0.08 0.5 0.08"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.0203 0.2159 0.15005" rpy="0 0 0"/>
      <geometry><box size="0.08 0.5 0.08"/></geometry>
    </collision>
  </link>
</robot>

<?xml version="1.0"?>
<!-- planar_3r.urdf with joints 2 and 3 limited to +-0.6 rad (joint1 keeps
     +-3.0): link 2 cannot pass an upright post at 0.75 m from the base (its
     tip is always farther out, joint 2 always nearer), so posts there split
     free space, and its silhouette roadmap builds in seconds (bench_roadmap's
     growth rows, test/node_roadmap_3r.test). -->
<robot name="planar_3r">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.07"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.12 0.12 0.07"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="50" velocity="1.5"/>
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
    <limit lower="-0.6" upper="0.6" effort="30" velocity="1.5"/>
  </joint>
  <link name="link2">
    <visual>
      <origin xyz="0.2 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.48 0.07 0.09"/></geometry>
      <material name="steel"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.2 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.48 0.07 0.09"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="20" velocity="2.0"/>
  </joint>
  <link name="link3">
    <visual>
      <origin xyz="0.15 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.36 0.06 0.07"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.15 0 0.15" rpy="0 0 0"/>
      <geometry><box size="0.36 0.06 0.07"/></geometry>
    </collision>
  </link>
</robot>

<?xml version="1.0"?>
<!-- A box (0.2 m cube) carried by a three-axis gantry: three prismatic joints,
     so the configuration space is a box of R^3 and every constraint is linear
     in it. The translating polyhedron of the thesis' chapter 5 without
     rotation: its simplified Voronoi diagram is piecewise linear (planner
     voronoi). -->
<robot name="gantry_box">
  <link name="world"/>
  <link name="bridge"/>
  <link name="carriage"/>
  <link name="body">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.2"/></geometry>
    </collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="bridge"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.0" upper="1.0" effort="10" velocity="0.5"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="bridge"/><child link="carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.0" effort="10" velocity="0.5"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="carriage"/><child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.2" upper="1.2" effort="10" velocity="0.5"/>
  </joint>
</robot>

<?xml version="1.0"?>
<!-- A triangle prism (0.05 <= z <= 0.25) translating in the plane on two
     prismatic joints: the configuration space is the plane itself, the
     setting of the thesis' figure 5.1 (simplified Voronoi diagram). -->
<robot name="planar_slider">
  <link name="world"/>
  <link name="carriage"/>
  <link name="body">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://canny_planner/../config/robots/meshes/triangle_prism.obj"/></geometry>
    </collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="0.5"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="carriage"/><child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="0.5"/>
  </joint>
</robot>

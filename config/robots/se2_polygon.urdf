<?xml version="1.0"?>
<!-- A planar (SE(2)) robot: a prism over an irregular convex pentagon,
     0.05 <= z <= 0.25, moving on a planar joint with normal z. -->
<robot name="se2_polygon">
  <link name="world"/>
  <joint name="base" type="planar">
    <parent link="world"/><child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="body">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://canny_planner/../config/robots/meshes/pentagon_prism.obj"/></geometry>
    </collision>
  </link>
</robot>

<?xml version="1.0"?>
<!-- A free-flying box (floating joint): position in the workspace bounds of
     free_box.yaml, orientation as a unit quaternion (thesis section 2.3). -->
<robot name="free_box">
  <link name="world"/>
  <joint name="free" type="floating">
    <parent link="world"/><child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="body">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.2 0.1"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.2 0.1"/></geometry>
    </collision>
  </link>
</robot>

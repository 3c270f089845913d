<?xml version="1.0"?>
<!-- A UR5-like 6-DOF arm written from the published standard DH parameters of
     the UR5: d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915,
     d5 = 0.09465, d6 = 0.0823, alpha1 = pi/2, alpha4 = pi/2, alpha5 = -pi/2.
     Link i's frame is DH frame i-1 turned by theta_i, so joint i+1 sits at
     (a_i, 0, d_i) with roll alpha_i in link i. Collision geometry: boxes and
     cylinders around the DH segments (not the vendor's meshes). -->
<robot name="ur5_like">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.05"/></geometry>
      <material name="grey"><color rgba="0.55 0.57 0.6 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <visual>
      <origin xyz="-0.2125 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.5 0.09 0.08"/></geometry>
      <material name="steel"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.2125 0 0.07" rpy="0 0 0"/>
      <geometry><box size="0.5 0.09 0.08"/></geometry>
    </collision>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <visual>
      <origin xyz="-0.196 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.46 0.07 0.06"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.196 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.46 0.07 0.06"/></geometry>
    </collision>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <visual>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="steel"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="wrist_3_joint" type="continuous">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.04"/></geometry>
      <material name="steel"><color rgba="0.3 0.5 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.04"/></geometry>
    </collision>
  </link>
  <joint name="tool0_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>

<?xml version="1.0"?>
<package format="2">
  <name>canny_rviz</name>
  <version>0.1.0</version>
  <description>
    rviz configurations for canny_planner: the robot, workspace traces of the
    roadmap, and a configuration-space view of silhouette curves, slices,
    linking curves, critical points and planned paths.
  </description>
  <maintainer email="canny-planner@example.org">canny_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>canny_msgs</exec_depend>
</package>

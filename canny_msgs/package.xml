<?xml version="1.0"?>
<package format="2">
  <name>canny_msgs</name>
  <version>0.1.0</version>
  <description>
    Messages, services and actions of canny_planner: scene input (collision
    objects, OctoMaps), plan and exact path-check services, roadmap statistics,
    graph and build action. Field names and error codes follow MoveIt's where
    they mean the same thing.
  </description>
  <maintainer email="canny-planner@example.org">canny_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>shape_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>

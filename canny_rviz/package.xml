<?xml version="1.0"?>
<package format="2">
  <name>canny_rviz</name>
  <version>0.1.0</version>
  <description>
    rviz views of canny_planner: configurations showing the robot, workspace
    traces of the roadmap and a configuration-space view of C-obstacle
    boundary points, silhouette curves, slices, linking curves, critical
    points and planned paths; a planner panel (choose planner, set start and
    goal, plan, build the roadmap with progress and cancel, read the answer,
    play the path); and a joint-state source that plays planned paths.
  </description>
  <maintainer email="canny-planner@example.org">canny_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rviz</depend>
  <depend>roscpp</depend>
  <depend>urdf</depend>
  <depend>actionlib</depend>
  <depend>pluginlib</depend>
  <depend>canny_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>tf2_ros</depend>
  <test_depend>rosunit</test_depend>
  <build_depend>qtbase5-dev</build_depend>
  <exec_depend>robot_state_publisher</exec_depend>

  <export>
    <rviz plugin="${prefix}/plugin_description.xml"/>
  </export>
</package>

<?xml version="1.0"?>
<package format="2">
  <name>canny_tests</name>
  <version>0.1.0</version>
  <description>
    rostest integration suites of canny_planner: a real roscore, the planning
    node, its services and topics, probed by test scripts.
  </description>
  <maintainer email="canny-planner@example.org">canny_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>rostest</test_depend>
  <test_depend>canny_planner</test_depend>
  <test_depend>canny_msgs</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>std_msgs</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
  <test_depend>trajectory_msgs</test_depend>
  <test_depend>visualization_msgs</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>shape_msgs</test_depend>
  <test_depend>actionlib</test_depend>
  <test_depend>actionlib_msgs</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>canny_rviz</test_depend>
  <test_depend>rviz</test_depend>
  <test_depend>robot_state_publisher</test_depend>
</package>

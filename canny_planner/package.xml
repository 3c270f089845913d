<?xml version="1.0"?>
<package format="2">
  <name>canny_planner</name>
  <version>0.1.0</version>
  <description>
    Motion planning with the algorithms of Canny's "The Complexity of Robot Motion
    Planning": configuration-space constraints from URDF and scene, exact path
    checking, a certified silhouette roadmap and the simplified Voronoi diagram.
    A ROS-free core library, a command line tool and a ROS 1 planning node.
  </description>
  <maintainer email="canny-planner@example.org">canny_planner developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>actionlib</depend>
  <depend>diagnostic_updater</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>shape_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>canny_msgs</depend>
  <depend>urdfdom</depend>
  <depend>eigen</depend>
  <depend>fcl</depend>
  <depend>octomap</depend>
  <depend>assimp</depend>
  <depend>yaml-cpp</depend>
  <build_depend>libcgal-dev</build_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
</package>

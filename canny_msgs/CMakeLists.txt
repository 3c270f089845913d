cmake_minimum_required(VERSION 3.10)
project(canny_msgs)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs geometry_msgs sensor_msgs shape_msgs
  trajectory_msgs actionlib_msgs)

add_message_files(DIRECTORY msg)
add_service_files(DIRECTORY srv)
add_action_files(DIRECTORY action)

generate_messages(DEPENDENCIES
  std_msgs geometry_msgs sensor_msgs shape_msgs trajectory_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs
  shape_msgs trajectory_msgs actionlib_msgs)

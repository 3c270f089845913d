# Top level of the catkin source space. catkin_make passes this directory as
# the source space; the real work happens in each package's CMakeLists.txt.
cmake_minimum_required(VERSION 3.10)
project(canny_workspace)

find_file(CANNY_CATKIN_TOPLEVEL toplevel.cmake
  PATHS /usr/share/catkin/cmake /opt/ros/noetic/share/catkin/cmake
  NO_DEFAULT_PATH)
if(NOT CANNY_CATKIN_TOPLEVEL)
  message(FATAL_ERROR "catkin's toplevel.cmake not found: install the Debian package 'catkin' "
                      "(or source ROS Noetic's setup.bash)")
endif()
include(${CANNY_CATKIN_TOPLEVEL})

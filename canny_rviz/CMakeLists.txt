cmake_minimum_required(VERSION 3.10)
project(canny_rviz)

find_package(catkin REQUIRED)
catkin_package()

install(DIRECTORY rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

cmake_minimum_required(VERSION 3.10)
project(canny_tests)

find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB CANNY_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/*.test)
  foreach(t ${CANNY_ROSTESTS})
    add_rostest(${t} DEPENDENCIES canny_planner_node canny_plan)
  endforeach()
endif()

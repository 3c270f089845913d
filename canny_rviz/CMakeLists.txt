cmake_minimum_required(VERSION 3.10)
project(canny_rviz)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  rviz roscpp urdf actionlib canny_msgs sensor_msgs trajectory_msgs geometry_msgs tf2_ros pluginlib)
find_package(Qt5 REQUIRED COMPONENTS Core Widgets)

catkin_package(CATKIN_DEPENDS rviz roscpp urdf actionlib canny_msgs sensor_msgs trajectory_msgs)

# Qt's moc runs on the headers that declare Q_OBJECT (on its own line).
set(CMAKE_AUTOMOC ON)
set(CMAKE_INCLUDE_CURRENT_DIR ON)

# The planner panel (pluginlib class canny_rviz/PlannerPanel).
add_library(canny_rviz_panel
  src/planner_panel.cpp
  src/planner_panel.h
  src/joint_state_editor.cpp
  src/joint_state_editor.h
  src/named_states.cpp
  src/named_states.h
  src/group_joints.cpp
  src/group_joints.h)
target_include_directories(canny_rviz_panel SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(canny_rviz_panel ${catkin_LIBRARIES} Qt5::Widgets)
target_compile_options(canny_rviz_panel PRIVATE -Wall -Wextra -Wno-unused-parameter)
add_dependencies(canny_rviz_panel ${catkin_EXPORTED_TARGETS})

# The joint-state source of the demo: holds a state, plays planned paths.
add_library(canny_rviz_playback STATIC src/trajectory_sampler.cpp)
target_compile_options(canny_rviz_playback PRIVATE -Wall -Wextra)
add_executable(joint_state_player src/joint_state_player.cpp)
target_include_directories(joint_state_player SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(joint_state_player canny_rviz_playback ${catkin_LIBRARIES})
target_compile_options(joint_state_player PRIVATE -Wall -Wextra -Wno-unused-parameter)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_canny_rviz test/test_trajectory_sampler.cpp test/test_named_states.cpp
    test/test_group_joints.cpp src/named_states.cpp src/group_joints.cpp)
  target_include_directories(test_canny_rviz PRIVATE src)
  target_include_directories(test_canny_rviz SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_canny_rviz canny_rviz_playback ${catkin_LIBRARIES} ${GTEST_MAIN_LIBRARIES})
  target_compile_definitions(test_canny_rviz PRIVATE CANNY_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../config")
endif()

install(TARGETS joint_state_player
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS canny_rviz_panel
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES plugin_description.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

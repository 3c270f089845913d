cmake_minimum_required(VERSION 3.10)
project(canny_planner)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# -DCANNY_CORE_ONLY=ON builds the ROS-free core, the CLI, the unit tests and
# the benchmarks with plain CMake (no catkin, no ROS): the fast loop while
# working on algorithms.
option(CANNY_CORE_ONLY "Build only the ROS-free core, CLI, unit tests and benchmarks" OFF)

include(cmake/core.cmake)

# -DCANNY_FUZZ=ON (clang, with CANNY_CORE_ONLY): the libFuzzer targets of fuzz/
# (scripts/fuzz.sh, make fuzz).
option(CANNY_FUZZ "Build the libFuzzer targets in fuzz/ (clang)" OFF)
if(CANNY_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---------------------------------------------------------------- catkin
if(NOT CANNY_CORE_ONLY)
  find_package(catkin REQUIRED COMPONENTS
    roscpp tf2 tf2_ros tf2_geometry_msgs actionlib diagnostic_updater
    sensor_msgs geometry_msgs shape_msgs trajectory_msgs visualization_msgs
    diagnostic_msgs canny_msgs)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES canny_algebra canny_geometry canny_cspace canny_constraints
              canny_collision canny_roadmap canny_voronoi canny_planner
    CATKIN_DEPENDS roscpp canny_msgs)
endif()

# ---------------------------------------------------------------- tools
# canny_plan: main.cpp plus one cmd_<name>.cpp per subcommand (self-registering).
add_library(canny_cli STATIC tools/canny_plan/cli.cpp)
target_include_directories(canny_cli PUBLIC tools/canny_plan)
target_link_libraries(canny_cli PRIVATE canny_warnings)
file(GLOB CANNY_PLAN_SRCS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/canny_plan/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/canny_plan/cmd_*.cpp)
find_package(ZLIB REQUIRED)
add_executable(canny_plan ${CANNY_PLAN_SRCS})
target_link_libraries(canny_plan PRIVATE canny_cli canny_core canny_warnings ZLIB::ZLIB)

# ---------------------------------------------------------------- benchmarks
file(GLOB CANNY_BENCH_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
foreach(src ${CANNY_BENCH_SRCS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE canny_core canny_warnings ${CANNY_FCL})
  if(name MATCHES "ompl|bench_planners")
    find_package(ompl REQUIRED)
    target_include_directories(${name} SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${OMPL_LIBRARIES})
  endif()
endforeach()

# ---------------------------------------------------------------- unit tests
# One gtest executable per layer from test/<layer>/test_*.cpp.
set(CANNY_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/..)
function(canny_add_unit_tests layer)
  file(GLOB tsrcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/${layer}/test_*.cpp)
  if(NOT tsrcs)
    return()
  endif()
  set(target test_canny_${layer})
  if(CANNY_CORE_ONLY)
    add_executable(${target} ${tsrcs})
    target_link_libraries(${target} GTest::gtest_main)
    add_test(NAME ${target} COMMAND ${target})
  else()
    catkin_add_gtest(${target} ${tsrcs})
    target_link_libraries(${target} ${GTEST_MAIN_LIBRARIES})
  endif()
  if(TARGET canny_${layer})
    target_link_libraries(${target} canny_${layer})
  endif()
  target_link_libraries(${target} canny_warnings ${CANNY_FCL})
  target_compile_definitions(${target} PRIVATE
    CANNY_SOURCE_DIR="${CANNY_TEST_DATA_DIR}")
endfunction()

if(CANNY_CORE_ONLY)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(CANNY_CORE_ONLY OR CATKIN_ENABLE_TESTING)
  foreach(layer ${CANNY_LAYERS} tools)
    canny_add_unit_tests(${layer})
  endforeach()
endif()
if(TARGET test_canny_tools)
  target_link_libraries(test_canny_tools canny_core canny_cli)
  add_dependencies(test_canny_tools canny_plan)
  target_compile_definitions(test_canny_tools PRIVATE
    CANNY_PLAN_EXE="$<TARGET_FILE:canny_plan>")
endif()

if(CANNY_CORE_ONLY)
  return()
endif()

# ---------------------------------------------------------------- ROS glue
file(GLOB CANNY_ROS_SRCS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ros/*.cpp)
add_library(canny_ros STATIC ${CANNY_ROS_SRCS})
target_include_directories(canny_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(canny_ros PUBLIC canny_core ${catkin_LIBRARIES} PRIVATE canny_warnings)
add_dependencies(canny_ros ${catkin_EXPORTED_TARGETS})

add_executable(canny_planner_node nodes/canny_planner_node.cpp)
target_link_libraries(canny_planner_node PRIVATE canny_ros canny_warnings)

# Python programs (the demo client) for rosrun/roslaunch from the devel space.
catkin_install_python(PROGRAMS scripts/demo_client.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The rostest suites live in the top-level test/ package (canny_tests).

install(TARGETS canny_planner_node canny_plan
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/ DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

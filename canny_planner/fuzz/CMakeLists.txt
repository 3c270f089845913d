# libFuzzer targets (clang only), built from canny_planner/CMakeLists.txt when
# -DCANNY_FUZZ=ON; scripts/fuzz.sh configures, builds and runs them. The whole
# core is compiled with -fsanitize=fuzzer-no-link,address,undefined there; the
# targets link libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CANNY_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

# The message targets convert canny_msgs types through the node's SceneManager;
# the generated message headers come from a catkin devel space (fuzz.sh makes one).
set(CANNY_MSGS_INCLUDE "" CACHE PATH "folder holding canny_msgs/CollisionObject.h (a devel/include)")

function(canny_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE canny_core canny_warnings ${CANNY_FCL} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE CANNY_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
endfunction()

canny_fuzzer(fuzz_urdf)
canny_fuzzer(fuzz_scene)
canny_fuzzer(fuzz_plan_check)
canny_fuzzer(fuzz_cache)

if(CANNY_MSGS_INCLUDE AND EXISTS "${CANNY_MSGS_INCLUDE}/canny_msgs/CollisionObject.h")
  find_library(ROSTIME_LIBRARY rostime)
  find_library(CPP_COMMON_LIBRARY cpp_common)
  add_library(canny_fuzz_ros STATIC
    ${CMAKE_CURRENT_SOURCE_DIR}/../src/ros/scene_manager.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/../src/ros/conversions.cpp)
  target_include_directories(canny_fuzz_ros SYSTEM PUBLIC ${CANNY_MSGS_INCLUDE})
  target_link_libraries(canny_fuzz_ros PUBLIC canny_core ${ROSTIME_LIBRARY} ${CPP_COMMON_LIBRARY}
                        PRIVATE canny_warnings)
  canny_fuzzer(fuzz_collision_object canny_fuzz_ros)
  canny_fuzzer(fuzz_octomap canny_fuzz_ros)
else()
  message(WARNING "CANNY_MSGS_INCLUDE not set: fuzz_collision_object and fuzz_octomap are skipped")
endif()

// The planning node: ROS glue around the core library (see src/ros/).
#include <chrono>
#include <cstdlib>
#include <memory>
#include <thread>

#include <ros/ros.h>

#include "canny_planner/ros/planner_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "canny_planner");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  auto node = std::make_unique<canny::ros_glue::PlannerNode>(nh, pnh);
  // Several threads: a plan request waiting for a roadmap build does not
  // block other services or scene updates.
  ros::AsyncSpinner spinner(4);
  spinner.start();
  ros::waitForShutdown();
  // A roadmap build stops at its next cancellation point; bound the wait so
  // that shutdown never hangs on a long certified solve.
  std::thread([] {
    std::this_thread::sleep_for(std::chrono::seconds(5));
    std::_Exit(0);
  }).detach();
  node.reset();
  return 0;
}

// The planning node: ROS glue around the core library (see src/ros/).
#include <ros/ros.h>

#include "canny_planner/ros/planner_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "canny_planner");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  canny::ros_glue::PlannerNode node(nh, pnh);
  // Two threads: service calls stay answered while a callback works.
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ros::waitForShutdown();
  return 0;
}

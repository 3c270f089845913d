// The planning node: ROS glue around the core library (see src/ros/).
#include <ros/ros.h>

#include "canny_planner/ros/planner_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "canny_planner");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  canny::ros_glue::PlannerNode node(nh, pnh);
  // Several threads: a plan request waiting for a roadmap build does not
  // block other services or scene updates.
  ros::AsyncSpinner spinner(4);
  spinner.start();
  ros::waitForShutdown();
  return 0;
}

#pragma once
/// \file
/// \brief The ROS face of the planner: parameters, scene topics, services,
/// markers. Algorithms stay in the core library; this file only translates.

#include <memory>
#include <mutex>
#include <string>

#include <ros/ros.h>

namespace canny::ros_glue {

class PlannerNode {
public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh);
  ~PlannerNode();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace canny::ros_glue

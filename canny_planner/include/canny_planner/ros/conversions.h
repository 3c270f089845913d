#pragma once
/// \file
/// \brief Translations between ROS messages and the core library's types.

#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <sensor_msgs/JointState.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <Eigen/Geometry>

namespace canny::ros_glue {

/// \brief Joint values in the group's order from a JointState with names in
/// any order (extra names ignored). Returns false with a message naming the
/// missing joint, a size mismatch, or a non-finite value.
bool groupValues(const sensor_msgs::JointState& state, const std::vector<std::string>& groupJoints,
                 std::vector<double>& values, std::string& error);

/// \brief Pose message to isometry; an all-zero quaternion means identity.
/// Returns false with a message for NaN or a non-normalizable quaternion.
bool toIsometry(const geometry_msgs::Pose& pose, Eigen::Isometry3d& X, std::string& error);

/// \brief A JointTrajectory with the given names, waypoints and times.
trajectory_msgs::JointTrajectory makeTrajectory(const std::vector<std::string>& names,
                                                const std::vector<std::vector<double>>& waypoints,
                                                const std::vector<double>& times);

} // namespace canny::ros_glue

#include "canny_planner/ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace canny::ros_glue {

bool groupValues(const sensor_msgs::JointState& state, const std::vector<std::string>& groupJoints,
                 std::vector<double>& values, std::string& error) {
  if (state.name.size() != state.position.size()) {
    error = "joint state has " + std::to_string(state.name.size()) + " names but " +
            std::to_string(state.position.size()) + " positions";
    return false;
  }
  std::map<std::string, double> byName;
  for (size_t i = 0; i < state.name.size(); ++i) byName[state.name[i]] = state.position[i];
  values.clear();
  for (const auto& j : groupJoints) {
    auto it = byName.find(j);
    if (it == byName.end()) {
      // Names outside the group are allowed (a full /joint_states), but when a
      // group joint is missing they are likely what was meant: name them.
      std::string others;
      int outside = 0;
      for (const auto& n : state.name)
        if (std::find(groupJoints.begin(), groupJoints.end(), n) == groupJoints.end() && ++outside <= 5)
          others += (others.empty() ? "" : ", ") + ("'" + n + "'");
      if (outside > 5) others += " and " + std::to_string(outside - 5) + " more";
      error = "joint '" + j + "' of the planning group is missing from the joint state" +
              (others.empty() ? std::string() : " (it names " + others + ", not in the group)");
      return false;
    }
    if (!std::isfinite(it->second)) {
      error = "joint '" + j + "' has a non-finite value";
      return false;
    }
    values.push_back(it->second);
  }
  return true;
}

bool toIsometry(const geometry_msgs::Pose& p, Eigen::Isometry3d& X, std::string& error) {
  const double v[7] = {p.position.x, p.position.y, p.position.z, p.orientation.x,
                       p.orientation.y, p.orientation.z, p.orientation.w};
  for (double x : v)
    if (!std::isfinite(x)) {
      error = "pose has a non-finite entry";
      return false;
    }
  Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  const double n = q.norm();
  if (n == 0.0) {
    q = Eigen::Quaterniond::Identity();
  } else if (std::abs(n - 1.0) > 1e-3) {
    error = "pose orientation is not a unit quaternion (norm " + std::to_string(n) + ")";
    return false;
  } else {
    q.normalize();
  }
  X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return true;
}

trajectory_msgs::JointTrajectory makeTrajectory(const std::vector<std::string>& names,
                                                const std::vector<std::vector<double>>& waypoints,
                                                const std::vector<double>& times) {
  trajectory_msgs::JointTrajectory t;
  t.joint_names = names;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    trajectory_msgs::JointTrajectoryPoint p;
    p.positions = waypoints[i];
    p.time_from_start = ros::Duration(times[i]);
    t.points.push_back(p);
  }
  return t;
}

} // namespace canny::ros_glue

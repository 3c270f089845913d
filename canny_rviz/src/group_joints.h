#pragma once
/// \file
/// \brief The planning group's joints with their limits, read from the URDF
/// text of robot_description and the node's /canny_planner/group_joints.

#include <string>
#include <vector>

namespace canny_rviz {

/// \brief A joint of the planning group as the panel sees it.
struct JointLimits {
  std::string name;
  double lower = 0.0, upper = 0.0;  ///< radians or metres (URDF limits; continuous: [-pi, pi])
};

/// \brief Limits of each joint of `group` (in that order). An empty group means
/// every movable joint that is not a mimic joint, in tree order from the root.
/// Revolute and prismatic joints use their URDF limits, continuous joints
/// [-pi, pi].
/// \returns false with `error` naming the problem: URDF that does not parse,
///          a joint that is not in the URDF, a fixed joint, or a planar or
///          floating joint (several values per joint: the panel's sliders take
///          one value per joint).
bool groupJointLimits(const std::string& urdfXml, const std::vector<std::string>& group,
                      std::vector<JointLimits>& out, std::string& error);

} // namespace canny_rviz

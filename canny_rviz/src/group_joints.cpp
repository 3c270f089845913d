#include "group_joints.h"

#include <cmath>
#include <functional>

#include <urdf/model.h>

namespace canny_rviz {

namespace {
bool movable(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS ||
         j.type == urdf::Joint::PRISMATIC || j.type == urdf::Joint::PLANAR || j.type == urdf::Joint::FLOATING;
}
} // namespace

bool groupJointLimits(const std::string& urdfXml, const std::vector<std::string>& group,
                      std::vector<JointLimits>& out, std::string& error) {
  out.clear();
  urdf::Model model;
  if (urdfXml.empty()) {
    error = "robot_description is empty";
    return false;
  }
  if (!model.initString(urdfXml)) {
    error = "robot_description does not parse as URDF";
    return false;
  }
  std::vector<std::string> names = group;
  if (names.empty()) {
    // Tree order from the root, children in URDF order.
    std::function<void(const urdf::LinkConstSharedPtr&)> walk = [&](const urdf::LinkConstSharedPtr& link) {
      for (const auto& child : link->child_links) {
        const auto& j = child->parent_joint;
        if (j && movable(*j) && !j->mimic) names.push_back(j->name);
        walk(child);
      }
    };
    if (model.getRoot()) walk(model.getRoot());
  }
  for (const auto& name : names) {
    auto j = model.getJoint(name);
    if (!j) {
      error = "joint '" + name + "' of the planning group is not in robot_description";
      return false;
    }
    JointLimits l;
    l.name = name;
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::PRISMATIC:
        if (!j->limits || !(j->limits->upper > j->limits->lower)) {
          error = "joint '" + name + "' has no valid <limit lower upper>";
          return false;
        }
        l.lower = j->limits->lower;
        l.upper = j->limits->upper;
        break;
      case urdf::Joint::CONTINUOUS:
        l.lower = -M_PI;
        l.upper = M_PI;
        break;
      case urdf::Joint::PLANAR:
      case urdf::Joint::FLOATING:
        error = "joint '" + name + "' is planar/floating: the panel's sliders take one value per joint";
        return false;
      default:
        error = "joint '" + name + "' is fixed, not a planning joint";
        return false;
    }
    out.push_back(l);
  }
  if (out.empty()) {
    error = "the planning group has no joints";
    return false;
  }
  return true;
}

} // namespace canny_rviz

#pragma once
/// \file
/// \brief The planning group and its side conditions: which joints the
/// planner moves, workspace bounds for planar and floating joints, values
/// of the joints it does not move, and pairs of links allowed to touch.
/// Read from `config/robots/<name>.yaml` (format in docs/cspace.md).

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace canny::cspace {

/// \brief An axis-aligned box for the position part of planar/floating joints.
struct WorkspaceBounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
};

/// \brief Group parameters. An empty `joints` list means every movable,
/// non-mimic joint in tree order.
struct GroupSpec {
  std::string name = "default";
  std::vector<std::string> joints;
  /// Bounds for every planar/floating joint without its own entry.
  bool hasWorkspace = false;
  WorkspaceBounds workspace;
  std::map<std::string, WorkspaceBounds> jointWorkspace; ///< per-joint overrides
  /// Values of movable joints outside the group (default: 0 clamped into the limits).
  std::map<std::string, double> fixedJointValues;
  /// Link pairs excluded from self-collision checking (both orders).
  std::vector<std::pair<std::string, std::string>> allowedCollisions;
};

/// \brief Parses group YAML (keys: group, workspace {min, max},
/// joint_workspace {joint: {min, max}}, fixed_joint_values {joint: value},
/// allowed_collisions [[a, b], ...]).
/// \throws canny::Error naming `source` and the offending key or entry.
GroupSpec parseGroupSpec(const std::string& yamlText, const std::string& source = "<group>");
/// Reads a file and calls parseGroupSpec().
GroupSpec loadGroupSpecFile(const std::string& path);
/// `config/robots/x.urdf` -> `config/robots/x.yaml` (the file need not exist).
std::string groupSpecPathFor(const std::string& urdfPath);

} // namespace canny::cspace

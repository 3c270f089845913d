#pragma once
/// \file
/// \brief A planning problem: robot (URDF), planning group and scene, loaded
/// from files or strings and turned into the immutable constraint set that
/// every planner, checker and cache works on.

#include <memory>
#include <string>
#include <vector>

#include "canny_planner/constraints/constraints.h"
#include "canny_planner/cspace/group_spec.h"
#include "canny_planner/geometry/scene.h"

namespace canny::planner {

/// \brief The inputs of a problem, before anything is built.
struct ProblemSpec {
  std::string urdfXml;
  std::string urdfBaseDir = "."; ///< folder that relative mesh paths resolve against
  std::string urdfSource = "<robot_description>"; ///< for messages
  cspace::GroupSpec group;
  geometry::Scene scene;          ///< empty scene when no file is given
};

/// \brief Reads a URDF file, the group YAML beside it (`x.urdf` -> `x.yaml`,
/// when present) and a scene file (none when `scenePath` is empty).
/// `joints`, when not empty, replaces the group's joint list.
/// \throws canny::Error naming the file and element at fault.
ProblemSpec loadProblemFiles(const std::string& urdfPath, const std::string& scenePath,
                             const std::vector<std::string>& joints = {});

/// \brief Builds robot model, configuration space and constraints.
/// \throws canny::Error naming the element at fault.
std::shared_ptr<const constraints::Constraints> buildProblem(const ProblemSpec& spec);

/// \brief Splits "a,b,c" (spaces ignored; empty string -> empty list).
std::vector<std::string> splitNames(const std::string& commaSeparated);

} // namespace canny::planner

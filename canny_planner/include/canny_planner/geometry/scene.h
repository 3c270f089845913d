#pragma once
/// \file
/// \brief The static environment: named obstacles, each a list of polyhedral
/// pieces in the scene frame (the obstacles B_j of thesis §2.1, (2.10)).

#include <string>
#include <vector>

#include "canny_planner/geometry/polyhedron.h"

namespace canny::geometry {

/// \brief One named obstacle. Pieces are convex or non-convex polyhedra
/// already placed in the scene frame; their names are `<id>/...`.
struct Obstacle {
  std::string id;
  std::vector<Polyhedron> pieces;
};

/// \brief All obstacles, expressed in `frame` (a URDF link name or "world").
struct Scene {
  std::string frame = "world";
  std::vector<Obstacle> obstacles;
};

} // namespace canny::geometry

#pragma once
/// \file
/// \brief Boundary representation of a polyhedron: the features (vertices, edges,
/// faces) that the primitive predicates of thesis §2.1 are written over.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace canny::geometry {

/// \brief A planar face. Its vertex loop runs counter-clockwise seen from
/// outside, so (v1 - v0) x (v2 - v1) points along `normal`.
struct Face {
  Eigen::Vector3d normal;    ///< unit outward normal n
  double offset = 0.0;       ///< c = n . p for every vertex p of the face
  std::vector<int> vertices; ///< indices into Polyhedron::vertices, ccw from outside
};

/// \brief An edge v0 -> v1 between two faces. `leftFace` is the face whose ccw
/// loop traverses v0 -> v1; `rightFace` traverses v1 -> v0. For a convex
/// polyhedron the pair (leftFace, rightFace) is the wedge of (2.9)-(2.13).
struct Edge {
  int v0 = -1;
  int v1 = -1;
  int leftFace = -1;
  int rightFace = -1;
  Eigen::Vector3d direction; ///< unit vector from v0 to v1
};

/// \brief A closed, consistently oriented polyhedron in its own frame.
///
/// `convex` selects the predicate: the conjunctive (wedge) form for convex
/// pieces, the disjunctive form with ray parity for non-convex ones (§2.1).
struct Polyhedron {
  std::string name; ///< for error messages and contact reports ("link3/collision0/piece1")
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Edge> edges;
  std::vector<Face> faces;
  bool convex = true;
  /// True where the piece encloses more than the source geometry (circumscribed
  /// cylinders and spheres, convex hulls asked for by the scene): a collision
  /// reported against it may be a false positive, never a false negative.
  bool conservative = false;
};

} // namespace canny::geometry

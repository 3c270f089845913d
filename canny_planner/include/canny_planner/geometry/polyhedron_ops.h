#pragma once
/// \file
/// \brief Operations on built polyhedra: rigid transformation of the features
/// (the substitution step of thesis §2, "there are only three types of
/// transformation ... one each for vertices, edges and faces"), convexity,
/// volume and bounding volumes.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "canny_planner/geometry/polyhedron.h"
#include "canny_planner/geometry/polyhedron_builder.h"

namespace canny::geometry {

/// \brief Axis-aligned bounding box.
struct Aabb {
  Eigen::Vector3d min;
  Eigen::Vector3d max;
};

/// \brief A sphere enclosing a polyhedron.
struct BoundingSphere {
  Eigen::Vector3d center;
  double radius = 0.0;
};

/// \brief The polyhedron B expressed in frame A: vertices p -> X_AB p, edge
/// directions and normals rotated, offsets c -> c + n' . t (n' the rotated
/// normal, t the translation of X_AB). Topology, name and flags are kept.
/// \param[in] X_AB pose of B's frame in A; must be a rigid transformation.
/// \throws canny::Error if X_AB's linear part is not a rotation.
Polyhedron transformed(const Polyhedron& body, const Eigen::Isometry3d& X_AB);

/// \brief A convex body turned by `angle` (rad) about `axis` through its
/// centroid and shrunk about the centroid just enough that the result lies
/// inside `convex` (every point of the result is inside every face plane of
/// the original): the general-position perturbation of the roadmap, which
/// may only make obstacles smaller. Throws for a non-convex body.
Polyhedron insetTurned(const Polyhedron& convex, double angle, const Eigen::Vector3d& axis);

/// \brief True when every vertex lies on the inner side of every face plane
/// (n . p <= c + tolerance * scale). For a closed connected shell this is
/// convexity of the solid and of each face.
bool isConvex(const Polyhedron& body, double tolerance = tolerance::kConvexity);

/// \brief Enclosed volume (divergence theorem over fan-triangulated faces).
/// Positive for outward-oriented faces.
double volume(const Polyhedron& body);

/// \brief Centroid of the enclosed solid (not of the vertices).
Eigen::Vector3d centroid(const Polyhedron& body);

/// \brief Axis-aligned bounding box of the vertices.
Aabb boundingBox(const Polyhedron& body);

/// \brief A sphere containing every vertex (centre: box centre; radius: the
/// largest vertex distance). Not the smallest one, but cheap and exact.
BoundingSphere boundingSphere(const Polyhedron& body);

/// \brief Number of vertices minus edges plus faces (2 for a genus-0 shell).
int eulerCharacteristic(const Polyhedron& body);

/// \brief Signed distance of p from the plane of face f (positive outside).
inline double faceDistance(const Face& f, const Eigen::Vector3d& p) {
  return f.normal.dot(p) - f.offset;
}

} // namespace canny::geometry

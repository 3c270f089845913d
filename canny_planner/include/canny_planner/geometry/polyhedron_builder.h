#pragma once
/// \file
/// \brief Validated construction of a Polyhedron from vertices and face loops:
/// the feature lists (vertices, edges with direction, faces with outward unit
/// normal and offset c = n . p) that the primitive predicates (2.3) and (2.7)
/// of thesis §2.1 are evaluated on.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/geometry/polyhedron.h"

namespace canny::geometry {

/// Named tolerances of the geometry layer. Lengths are relative to the
/// polyhedron's scale (the length of its bounding-box diagonal), so a model
/// in millimetres and the same model in metres are judged alike.
namespace tolerance {
/// A face is planar when every loop vertex lies within this (times scale) of
/// the face's best-fit plane.
inline constexpr double kPlanarity = 1e-9;
/// A face or triangle is degenerate when its area is below this (times
/// scale squared).
inline constexpr double kDegenerateArea = 1e-14;
/// A polyhedron is convex when no vertex lies more than this (times scale)
/// outside the plane of any face.
inline constexpr double kConvexity = 1e-9;
/// Mesh vertices closer than this (times scale) are welded into one.
inline constexpr double kWeld = 1e-7;
/// A pose's linear part is a rotation when |R^T R - I| (Frobenius) is below this.
inline constexpr double kRotation = 1e-9;
} // namespace tolerance

/// \brief Options of buildPolyhedron().
struct BuildOptions {
  double planarityTolerance = tolerance::kPlanarity; ///< relative to scale
  double degenerateAreaTolerance = tolerance::kDegenerateArea;
  double convexityTolerance = tolerance::kConvexity;
  bool conservative = false; ///< copied into Polyhedron::conservative
};

/// \brief Builds and validates a polyhedron.
///
/// \param[in] name      used in every error message and kept in Polyhedron::name
/// \param[in] vertices  vertex positions in the polyhedron's frame; every one must be used
/// \param[in] faceLoops one loop of vertex indices per face, counter-clockwise seen
///                      from outside (at least 3 distinct vertices each)
/// \param[in] options   tolerances
///
/// Validation: finite coordinates; indices in range; no repeated vertex in a
/// loop; every face planar and of non-zero area; closed 2-manifold (every
/// edge used by exactly two faces, in opposite directions, which also makes
/// the orientation consistent); one connected shell; positive enclosed
/// volume (so the normals point outward). Faces are *not* required to be
/// convex polygons here; isConvex() and meshes split faces where needed.
///
/// Edges follow the convention of polyhedron.h: one Edge per undirected edge
/// with v0 < v1, `leftFace` the face whose loop runs v0 -> v1. `convex` is set
/// from isConvex().
///
/// \throws canny::Error naming the polyhedron and the offending vertex, face or edge.
Polyhedron buildPolyhedron(const std::string& name, std::vector<Eigen::Vector3d> vertices,
                           const std::vector<std::vector<int>>& faceLoops,
                           const BuildOptions& options = {});

/// \brief Length of the bounding-box diagonal of the points (1 when that is
/// zero), the scale the relative tolerances are multiplied by.
double geometricScale(const std::vector<Eigen::Vector3d>& points);

} // namespace canny::geometry

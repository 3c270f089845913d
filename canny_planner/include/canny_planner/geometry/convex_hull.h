#pragma once
/// \file
/// \brief Three-dimensional convex hull (incremental, with a visibility
/// tolerance), its coplanar triangles merged into planar convex faces.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/geometry/polyhedron.h"

namespace canny::geometry {

/// \brief Convex hull of the points as a convex Polyhedron.
///
/// Points within tolerance::kConvexity * scale of the hull's boundary are
/// treated as on it; coplanar hull triangles are merged into one face and
/// vertices that are not extreme (inside a face or an edge) are dropped, so
/// the hull of the 27 points of a 3x3x3 grid is a cube with 8 vertices and 6
/// faces. Every input point satisfies n . p <= c + tolerance for each face.
/// Complexity O(n h) for n points and h hull faces.
///
/// \param[in] conservative copied into the result (true where the hull
///            replaces a non-convex source).
/// \throws canny::Error (naming `name`) for fewer than 4 points, non-finite
///         coordinates, or points that span no volume (all coplanar).
Polyhedron convexHull(const std::vector<Eigen::Vector3d>& points, const std::string& name = "hull",
                      bool conservative = false);

} // namespace canny::geometry

#pragma once
/// \file
/// \brief Merging the triangles of a closed, consistently oriented mesh
/// into planar convex faces: fewer features for the predicates of thesis
/// §2.1, and convex faces as the edge-face test (2.5)-(2.6) assumes.

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace canny::geometry {

/// \brief Groups edge-adjacent coplanar triangles (all vertices within
/// `planeTolerance` of a seed triangle's plane) into regions; a region whose
/// boundary is one convex loop becomes one face, any other region is split
/// greedily into convex polygons (triangles joined across shared edges while
/// the union stays convex).
///
/// \param[in] vertices       positions
/// \param[in] triangles      closed manifold, ccw seen from outside; no zero-area triangle
/// \param[in] planeTolerance absolute distance
/// \return face loops, ccw from outside; collinear boundary vertices are kept
///         (neighbouring faces share them). Vertices inside a merged face
///         appear in no loop.
std::vector<std::vector<int>> mergeCoplanarTriangles(
    const std::vector<Eigen::Vector3d>& vertices,
    const std::vector<std::array<int, 3>>& triangles, double planeTolerance);

/// \brief True when the loop is a convex polygon seen along `normal`
/// (collinear vertices allowed, total turning one full turn).
bool isConvexLoop(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& loop,
                  const Eigen::Vector3d& normal);

} // namespace canny::geometry

#pragma once
/// \file
/// \brief Triangle meshes (files through assimp, or vertices + triangles in
/// memory) turned into exact polyhedra: one per connected component, convex
/// where the component is convex, otherwise non-convex (`convex = false`, for
/// the disjunctive form with ray parity of thesis §2.1.1, (2.1)-(2.8)).

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/geometry/polyhedron.h"

namespace canny::geometry {

/// \brief Options of mesh conversion.
struct MeshOptions {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones(); ///< per-axis, applied in the file's frame
  /// Replace each connected component by its convex hull (`conservative =
  /// true` where the component was not convex). Off by default: a non-convex
  /// mesh is never silently replaced by its hull.
  bool convexHull = false;
};

/// \brief Converts a triangle soup to polyhedra.
///
/// Steps: scale; weld vertices closer than tolerance::kWeld * scale; drop
/// zero-area triangles; split into edge-connected components; orient each
/// component consistently (outward, by the sign of its volume); merge
/// coplanar neighbouring triangles into planar *convex* faces (a face of a
/// non-convex component that is not convex is split into convex pieces, as
/// the edge-face test (2.5)-(2.6) assumes). Pieces are named
/// `<name>/piece<i>`.
///
/// \param[in] name  used in piece names and error messages (a file path, an object id)
/// \throws canny::Error naming `name` for: no triangles; only zero-area
///         triangles; an index out of range; a component that is not closed
///         or not manifold (unless convexHull is set, which hulls it).
std::vector<Polyhedron> polyhedraFromTriangles(const std::vector<Eigen::Vector3d>& vertices,
                                               const std::vector<std::array<int, 3>>& triangles,
                                               const std::string& name,
                                               const MeshOptions& options = {});

/// \brief Loads a mesh file (STL, DAE, OBJ, anything assimp reads) with the
/// transforms of its node hierarchy applied (Collada's up-axis is ignored,
/// as URDF meshes are given in the link frame), then polyhedraFromTriangles().
/// \throws canny::Error naming the file: missing or unreadable file, no
///         triangles, degenerate or open mesh.
std::vector<Polyhedron> loadMeshFile(const std::string& path, const MeshOptions& options = {});

} // namespace canny::geometry

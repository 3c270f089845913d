#pragma once
/// \file
/// \brief Building obstacles from primitive descriptions and in-memory meshes:
/// what the scene file loader and the ROS node (CollisionObject messages) share.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "canny_planner/geometry/mesh_loader.h"
#include "canny_planner/geometry/scene.h"
#include "canny_planner/geometry/shapes.h"

namespace canny::geometry {

/// \brief The primitive solids (shape_msgs/SolidPrimitive's BOX, SPHERE, CYLINDER).
enum class PrimitiveType { Box, Cylinder, Sphere };

/// \brief "box" | "cylinder" | "sphere" -> type.
/// \throws canny::Error naming `context` and the unknown word.
PrimitiveType parsePrimitiveType(const std::string& word, const std::string& context);

/// \brief Facet counts of the circumscribed primitives.
struct ShapeResolution {
  int cylinderFacets = magic::kCylinderFacets;
  int sphereSegments = magic::kSphereSegments;
  int sphereRings = magic::kSphereRings;
};

/// \brief A polyhedron for one primitive, in its own frame.
/// \param[in] dimensions box [x, y, z]; cylinder [height, radius]; sphere [radius]
///            (shape_msgs/SolidPrimitive's order)
/// \param[in] name piece name, also named in errors
/// \throws canny::Error naming `name` and `dimensions` for a wrong count, a
///         non-finite or non-positive value.
Polyhedron makePrimitive(PrimitiveType type, const std::vector<double>& dimensions,
                         const std::string& name, const ShapeResolution& resolution = {});

/// \brief One obstacle from a primitive placed at X_SO in the scene frame.
/// Its single piece is named `<id>/<type>`.
Obstacle makePrimitiveObstacle(const std::string& id, PrimitiveType type,
                               const std::vector<double>& dimensions,
                               const Eigen::Isometry3d& X_SO,
                               const ShapeResolution& resolution = {});

/// \brief One obstacle from an in-memory triangle mesh (shape_msgs/Mesh)
/// placed at X_SO; pieces as polyhedraFromTriangles() makes them, named `<id>/piece<i>`.
/// \throws canny::Error naming `id` for an empty, open or degenerate mesh.
Obstacle makeMeshObstacle(const std::string& id, const std::vector<Eigen::Vector3d>& vertices,
                          const std::vector<std::array<int, 3>>& triangles,
                          const Eigen::Isometry3d& X_SO, const MeshOptions& options = {});

/// \brief Appends pieces to an obstacle, each transformed by X_SO (the
/// APPEND operation of CollisionObject, and multi-primitive objects).
void appendPieces(Obstacle& obstacle, const std::vector<Polyhedron>& pieces,
                  const Eigen::Isometry3d& X_SO);

/// \brief A pose from position and quaternion (x, y, z, w), normalizing the quaternion.
/// \throws canny::Error naming `context` for a non-finite value or a zero quaternion.
Eigen::Isometry3d makePose(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternionXyzw,
                           const std::string& context);

} // namespace canny::geometry

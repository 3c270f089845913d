#include "canny_planner/geometry/scene_builder.h"

#include <cmath>
#include <sstream>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_ops.h"

namespace canny::geometry {

PrimitiveType parsePrimitiveType(const std::string& word, const std::string& context) {
  if (word == "box") return PrimitiveType::Box;
  if (word == "cylinder") return PrimitiveType::Cylinder;
  if (word == "sphere") return PrimitiveType::Sphere;
  throw canny::Error(context + ": unknown type '" + word + "' (expected box, cylinder or sphere)");
}

Polyhedron makePrimitive(PrimitiveType type, const std::vector<double>& dimensions,
                         const std::string& name, const ShapeResolution& resolution) {
  const char* what = type == PrimitiveType::Box        ? "box needs 3 values [x, y, z]"
                     : type == PrimitiveType::Cylinder ? "cylinder needs 2 values [height, radius]"
                                                       : "sphere needs 1 value [radius]";
  const std::size_t count = type == PrimitiveType::Box ? 3 : type == PrimitiveType::Cylinder ? 2 : 1;
  if (dimensions.size() != count) {
    throw canny::Error("'" + name + "': dimensions: " + what + ", got " +
                       std::to_string(dimensions.size()));
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(dimensions[i]) || !(dimensions[i] > 0.0)) {
      std::ostringstream os;
      os << "'" << name << "': dimensions[" << i << "] must be positive and finite, got "
         << dimensions[i];
      throw canny::Error(os.str());
    }
  }
  switch (type) {
  case PrimitiveType::Box:
    return makeBox({dimensions[0], dimensions[1], dimensions[2]}, name);
  case PrimitiveType::Cylinder:
    return makeCylinder(dimensions[1], dimensions[0], resolution.cylinderFacets, name);
  case PrimitiveType::Sphere:
    return makeSphere(dimensions[0], resolution.sphereSegments, resolution.sphereRings, name);
  }
  throw canny::Error("'" + name + "': unhandled primitive type");
}

Obstacle makePrimitiveObstacle(const std::string& id, PrimitiveType type,
                               const std::vector<double>& dimensions, const Eigen::Isometry3d& X_SO,
                               const ShapeResolution& resolution) {
  static const char* names[] = {"box", "cylinder", "sphere"};
  Obstacle o;
  o.id = id;
  const std::string piece = id + "/" + names[static_cast<int>(type)];
  o.pieces.push_back(transformed(makePrimitive(type, dimensions, piece, resolution), X_SO));
  return o;
}

Obstacle makeMeshObstacle(const std::string& id, const std::vector<Eigen::Vector3d>& vertices,
                          const std::vector<std::array<int, 3>>& triangles,
                          const Eigen::Isometry3d& X_SO, const MeshOptions& options) {
  Obstacle o;
  o.id = id;
  appendPieces(o, polyhedraFromTriangles(vertices, triangles, id, options), X_SO);
  return o;
}

void appendPieces(Obstacle& obstacle, const std::vector<Polyhedron>& pieces,
                  const Eigen::Isometry3d& X_SO) {
  for (const auto& p : pieces) obstacle.pieces.push_back(transformed(p, X_SO));
}

Eigen::Isometry3d makePose(const Eigen::Vector3d& position, const Eigen::Vector4d& q,
                           const std::string& context) {
  if (!position.allFinite()) throw canny::Error(context + ": position is not finite");
  if (!q.allFinite()) throw canny::Error(context + ": orientation is not finite");
  const double norm = q.norm();
  if (!(norm > 0.0)) throw canny::Error(context + ": orientation quaternion has zero norm");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[3] / norm, q[0] / norm, q[1] / norm, q[2] / norm).toRotationMatrix();
  X.translation() = position;
  return X;
}

} // namespace canny::geometry

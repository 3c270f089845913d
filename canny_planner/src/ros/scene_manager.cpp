#include "canny_planner/ros/scene_manager.h"

#include <array>
#include <cmath>
#include <cstring>
#include <sstream>

#include <octomap/OcTree.h>
#include <shape_msgs/SolidPrimitive.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/octomap_boxes.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/scene_builder.h"
#include "canny_planner/ros/conversions.h"

namespace canny::ros_glue {

namespace {
using Msg = canny_msgs::CollisionObject;
}

SceneManager::SceneManager(geometry::Scene base, FrameResolver resolver)
    : base_(std::move(base)), resolver_(std::move(resolver)) {}

bool SceneManager::buildPieces(const Msg& msg, std::vector<geometry::Polyhedron>& pieces,
                               std::string& error) const {
  if (msg.primitives.size() != msg.primitive_poses.size()) {
    error = "object '" + msg.id + "': " + std::to_string(msg.primitives.size()) + " primitives but " +
            std::to_string(msg.primitive_poses.size()) + " primitive_poses";
    return false;
  }
  if (msg.meshes.size() != msg.mesh_poses.size()) {
    error = "object '" + msg.id + "': " + std::to_string(msg.meshes.size()) + " meshes but " +
            std::to_string(msg.mesh_poses.size()) + " mesh_poses";
    return false;
  }
  try {
    geometry::Obstacle o;
    o.id = msg.id;
    for (size_t i = 0; i < msg.primitives.size(); ++i) {
      const auto& p = msg.primitives[i];
      const std::string what = "object '" + msg.id + "' primitive " + std::to_string(i);
      geometry::PrimitiveType type;
      switch (p.type) {
        case shape_msgs::SolidPrimitive::BOX: type = geometry::PrimitiveType::Box; break;
        case shape_msgs::SolidPrimitive::CYLINDER: type = geometry::PrimitiveType::Cylinder; break;
        case shape_msgs::SolidPrimitive::SPHERE: type = geometry::PrimitiveType::Sphere; break;
        default:
          error = what + ": unsupported primitive type " + std::to_string(p.type) +
                  " (BOX, CYLINDER and SPHERE are supported)";
          return false;
      }
      Eigen::Isometry3d X;
      if (!toIsometry(msg.primitive_poses[i], X, error)) {
        error = what + ": " + error;
        return false;
      }
      auto shape = geometry::makePrimitive(type, p.dimensions, msg.id + "/p" + std::to_string(i));
      pieces.push_back(geometry::transformed(shape, X));
    }
    for (size_t i = 0; i < msg.meshes.size(); ++i) {
      const auto& m = msg.meshes[i];
      const std::string what = "object '" + msg.id + "' mesh " + std::to_string(i);
      if (m.triangles.size() > kMaxMeshTriangles || m.vertices.size() > 3 * kMaxMeshTriangles) {
        error = what + ": " + std::to_string(m.triangles.size()) + " triangles and " +
                std::to_string(m.vertices.size()) + " vertices; at most " + std::to_string(kMaxMeshTriangles) +
                " triangles are accepted (simplify the mesh, or send its convex pieces)";
        return false;
      }
      Eigen::Isometry3d X;
      if (!toIsometry(msg.mesh_poses[i], X, error)) {
        error = what + ": " + error;
        return false;
      }
      std::vector<Eigen::Vector3d> v;
      for (const auto& p : m.vertices) v.emplace_back(p.x, p.y, p.z);
      std::vector<std::array<int, 3>> t;
      for (const auto& tri : m.triangles)
        t.push_back({static_cast<int>(tri.vertex_indices[0]), static_cast<int>(tri.vertex_indices[1]),
                     static_cast<int>(tri.vertex_indices[2])});
      geometry::Obstacle mo = geometry::makeMeshObstacle(msg.id + "/m" + std::to_string(i), v, t, X);
      for (auto& piece : mo.pieces) pieces.push_back(std::move(piece));
    }
  } catch (const std::exception& e) {
    error = "object '" + msg.id + "': " + e.what();
    return false;
  }
  return true;
}

bool SceneManager::apply(const Msg& msg, std::string& error) {
  if (msg.operation == Msg::REMOVE) {
    if (msg.id.empty()) {
      objects_.clear();
    } else if (!objects_.erase(msg.id)) {
      error = "REMOVE: no object named '" + msg.id + "'";
      return false;
    }
    ++version_;
    return true;
  }
  if (msg.id.empty()) {
    error = "collision object without an id";
    return false;
  }
  Eigen::Isometry3d X_WF, X_FO;
  if (!resolver_(msg.header.frame_id, msg.header.stamp, X_WF, error)) {
    error = "object '" + msg.id + "': " + error;
    return false;
  }
  if (!toIsometry(msg.pose, X_FO, error)) {
    error = "object '" + msg.id + "': " + error;
    return false;
  }
  const Eigen::Isometry3d X_WO = X_WF * X_FO;
  if (msg.operation == Msg::MOVE) {
    auto it = objects_.find(msg.id);
    if (it == objects_.end()) {
      error = "MOVE: no object named '" + msg.id + "'";
      return false;
    }
    it->second.X_WO = X_WO;
    ++version_;
    return true;
  }
  if (msg.operation != Msg::ADD && msg.operation != Msg::APPEND) {
    error = "object '" + msg.id + "': unknown operation " + std::to_string(msg.operation);
    return false;
  }
  std::vector<geometry::Polyhedron> pieces;
  if (!buildPieces(msg, pieces, error)) return false;
  if (msg.operation == Msg::ADD) {
    if (pieces.empty()) {
      error = "ADD: object '" + msg.id + "' has no primitives or meshes";
      return false;
    }
    objects_[msg.id] = Object{X_WO, std::move(pieces)};
  } else {
    auto it = objects_.find(msg.id);
    if (it == objects_.end()) {
      objects_[msg.id] = Object{X_WO, std::move(pieces)};
    } else {
      // APPEND: new geometry is given relative to the message pose.
      const Eigen::Isometry3d X_OoldOnew = it->second.X_WO.inverse() * X_WO;
      for (auto& p : pieces) it->second.pieces.push_back(geometry::transformed(p, X_OoldOnew));
    }
  }
  ++version_;
  return true;
}

bool SceneManager::apply(const canny_msgs::Octomap& msg, std::string& error) {
  const std::string name = msg.object_id.empty() ? "octomap" : msg.object_id;
  if (msg.id != "OcTree") {
    error = "octomap '" + name + "': tree class '" + msg.id + "' is not supported (only OcTree)";
    return false;
  }
  if (!(msg.resolution > 0.0)) {
    error = "octomap '" + name + "': resolution must be positive";
    return false;
  }
  Eigen::Isometry3d X_WF, X_FO;
  if (!resolver_(msg.header.frame_id, msg.header.stamp, X_WF, error) || !toIsometry(msg.origin, X_FO, error)) {
    error = "octomap '" + name + "': " + error;
    return false;
  }
  if (msg.data.empty()) {
    // An empty tree: nothing is occupied, the obstacle goes away.
    octomaps_.erase(name);
    ++version_;
    return true;
  }
  try {
    // octomap's readers recurse without bound on truncated or crafted data.
    geometry::checkOctreeData(std::string(msg.data.begin(), msg.data.end()), msg.binary, name);
  } catch (const Error& e) {
    error = e.what();
    return false;
  }
  try {
    octomap::OcTree tree(msg.resolution);
    std::stringstream ss;
    ss.write(reinterpret_cast<const char*>(msg.data.data()), static_cast<std::streamsize>(msg.data.size()));
    const bool ok = msg.binary ? static_cast<bool>(tree.readBinaryData(ss)) : static_cast<bool>(tree.readData(ss));
    if (!ok) {
      error = "octomap '" + name + "': data could not be decoded";
      return false;
    }
    geometry::Obstacle o;
    o.id = name;
    o.pieces = geometry::octreeBoxes(tree, X_WF * X_FO, name);
    if (o.pieces.empty()) {
      octomaps_.erase(name);
    } else {
      octomaps_[name] = std::move(o);
    }
  } catch (const std::exception& e) {
    error = "octomap '" + name + "': " + e.what();
    return false;
  }
  ++version_;
  return true;
}

namespace {
bool sameVertices(const std::vector<geometry::Polyhedron>& a, const std::vector<geometry::Polyhedron>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].vertices != b[i].vertices) return false;
  return true;
}
} // namespace

bool SceneManager::apply(const sensor_msgs::PointCloud2& msg, double resolution, std::string& error,
                         const std::string& name, long maxPoints) {
  const std::string what = "point cloud '" + name + "'";
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    error = what + ": resolution must be positive";
    return false;
  }
  const long count = static_cast<long>(msg.width) * static_cast<long>(msg.height);
  if (count > maxPoints) {
    error = what + ": " + std::to_string(count) + " points, at most " + std::to_string(maxPoints) + " accepted";
    return false;
  }
  if (static_cast<size_t>(msg.row_step) * msg.height > msg.data.size() ||
      static_cast<size_t>(msg.point_step) * msg.width > msg.row_step) {
    error = what + ": data shorter than height x row_step, or point_step x width beyond row_step";
    return false;
  }
  if (msg.is_bigendian) {
    error = what + ": big-endian data is not supported";
    return false;
  }
  std::array<size_t, 3> offset{};
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    bool found = false;
    for (const auto& f : msg.fields)
      if (f.name == names[k]) {
        found = true;
        offset[k] = f.offset;
        if (f.datatype != sensor_msgs::PointField::FLOAT32 || f.offset + 4 > msg.point_step) {
          error = what + ": field '" + names[k] + "' must be FLOAT32 inside the point";
          return false;
        }
      }
    if (!found) {
      error = what + ": no field '" + names[k] + "'";
      return false;
    }
  }
  Eigen::Isometry3d X_WF;
  if (!resolver_(msg.header.frame_id, msg.header.stamp, X_WF, error)) {
    error = what + ": " + error;
    return false;
  }
  try {
    octomap::OcTree tree(resolution);
    long used = 0;
    for (size_t r = 0; r < msg.height; ++r)
      for (size_t c = 0; c < msg.width; ++c) {
        const size_t at = r * msg.row_step + c * msg.point_step;
        float v[3];
        for (int k = 0; k < 3; ++k) std::memcpy(&v[k], &msg.data[at + offset[k]], sizeof(float));
        if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;  // no return here
        const Eigen::Vector3d p = X_WF * Eigen::Vector3d(v[0], v[1], v[2]);
        tree.updateNode(octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())),
                        true);
        ++used;
      }
    geometry::Obstacle o;
    o.id = name;
    if (used > 0) o.pieces = geometry::octreeBoxes(tree, Eigen::Isometry3d::Identity(), name);
    // A sensor repeats itself: the same occupied cells are no change (no rebuild).
    const auto old = octomaps_.find(name);
    const bool same = old == octomaps_.end() ? o.pieces.empty() : sameVertices(old->second.pieces, o.pieces);
    if (same) return true;
    if (o.pieces.empty()) {
      octomaps_.erase(name);
    } else {
      octomaps_[name] = std::move(o);
    }
  } catch (const std::exception& e) {
    error = what + ": " + e.what();
    return false;
  }
  ++version_;
  return true;
}

geometry::Scene SceneManager::snapshot() const {
  geometry::Scene s = base_;
  for (const auto& kv : objects_) {
    geometry::Obstacle o;
    o.id = kv.first;
    for (const auto& p : kv.second.pieces) o.pieces.push_back(geometry::transformed(p, kv.second.X_WO));
    s.obstacles.push_back(std::move(o));
  }
  for (const auto& kv : octomaps_) s.obstacles.push_back(kv.second);
  return s;
}

size_t SceneManager::size() const { return base_.obstacles.size() + objects_.size() + octomaps_.size(); }

} // namespace canny::ros_glue

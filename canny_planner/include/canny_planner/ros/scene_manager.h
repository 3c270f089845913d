#pragma once
/// \file
/// \brief The live scene: the default scene file plus the objects and
/// OctoMaps that arrive on topics, with MoveIt's ADD / REMOVE / APPEND / MOVE
/// semantics. Poses arrive in any tf2 frame and are stored in the world frame.

#include <functional>
#include <map>
#include <string>

#include <canny_msgs/CollisionObject.h>
#include <canny_msgs/Octomap.h>
#include <sensor_msgs/PointCloud2.h>

#include <Eigen/Geometry>

#include "canny_planner/geometry/scene.h"

namespace canny::ros_glue {

/// Resolves the pose of a frame in the world frame; false with a reason when unknown.
using FrameResolver = std::function<bool(const std::string& frame, const ros::Time& stamp,
                                         Eigen::Isometry3d& X_WF, std::string& error)>;

/// Largest mesh (triangles) a collision object may carry: a bigger one would
/// hold the scene for seconds while its pieces are built. Refused with a reason.
inline constexpr size_t kMaxMeshTriangles = 200000;

class SceneManager {
public:
  /// \param[in] base the scene loaded from the scene file (its frame is the world frame).
  SceneManager(geometry::Scene base, FrameResolver resolver);

  /// Applies a collision object message. Returns false (scene unchanged) with a
  /// reason naming the object, frame or primitive at fault.
  bool apply(const canny_msgs::CollisionObject& msg, std::string& error);
  /// Inserts or replaces an OctoMap obstacle. Returns false with a reason.
  bool apply(const canny_msgs::Octomap& msg, std::string& error);
  /// Replaces the point-cloud obstacle `name` by the cloud's points: each
  /// finite point marks its cell of an OcTree of the given resolution
  /// occupied (no free-space carving: every return is an obstacle), and the
  /// occupied cells become boxes as for an OctoMap. An empty cloud removes
  /// the obstacle. Returns false (scene unchanged) with a reason naming the
  /// cloud, frame or field at fault; more than maxPoints points are refused.
  bool apply(const sensor_msgs::PointCloud2& msg, double resolution, std::string& error,
             const std::string& name = "points", long maxPoints = 2000000);

  /// The current scene (base + objects + octomaps).
  geometry::Scene snapshot() const;
  /// Increases with every accepted change.
  long version() const { return version_; }
  /// Number of obstacles in the snapshot.
  size_t size() const;

private:
  struct Object {
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    /// Pieces in the object's own frame.
    std::vector<geometry::Polyhedron> pieces;
  };
  bool buildPieces(const canny_msgs::CollisionObject& msg, std::vector<geometry::Polyhedron>& pieces,
                   std::string& error) const;

  geometry::Scene base_;
  FrameResolver resolver_;
  std::map<std::string, Object> objects_;
  std::map<std::string, geometry::Obstacle> octomaps_;
  long version_ = 0;
};

} // namespace canny::ros_glue

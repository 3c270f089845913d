#pragma once
// FCL copy of a built Constraints object for the benchmark peers: the same
// convex robot and obstacle pieces (Constraints::robotPieces() /
// obstaclePieces()), the same self-collision pairs, placed by our kinematics
// from joint values. Collision answers a state validity query; distance gives
// the clearance (robot pieces to obstacles) that every planner's path is
// measured with. One FclWorld per thread (FCL objects hold poses).

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/fcl.h>

#include "canny_planner/constraints/constraints.h"

namespace canny::bench {

inline std::shared_ptr<fcl::Convex<double>> fclConvex(const geometry::Polyhedron& p) {
  auto verts = std::make_shared<std::vector<fcl::Vector3d>>(p.vertices.begin(), p.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& f : p.faces) {
    faces->push_back(static_cast<int>(f.vertices.size()));
    faces->insert(faces->end(), f.vertices.begin(), f.vertices.end());
  }
  return std::make_shared<fcl::Convex<double>>(verts, static_cast<int>(p.faces.size()), faces);
}

class FclWorld {
public:
  explicit FclWorld(std::shared_ptr<const constraints::Constraints> con) : con_(std::move(con)) {
    for (const auto& rp : con_->robotPieces()) robot_.push_back(std::make_unique<fcl::CollisionObjectd>(fclConvex(rp.shape)));
    for (const auto& op : con_->obstaclePieces()) {
      obstacles_.push_back(std::make_unique<fcl::CollisionObjectd>(fclConvex(op.shape)));
      obstacles_.back()->computeAABB();
      manager_.registerObject(obstacles_.back().get());
    }
    manager_.setup();
  }

  /// Places the robot pieces at joint values (group order).
  void place(const std::vector<double>& jointValues) {
    const auto coords = con_->space().toCoordinates(jointValues);
    con_->space().bodyTransformsAt(coords.data(), X_);
    for (size_t k = 0; k < robot_.size(); ++k) {
      const auto& X = X_[con_->robotPieces()[k].body];
      fcl::Transform3d T = fcl::Transform3d::Identity();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) T.linear()(i, j) = X.m[3 * i + j];
      T.translation() = fcl::Vector3d(X.t.x, X.t.y, X.t.z);
      robot_[k]->setTransform(T);
      robot_[k]->computeAABB();
    }
  }

  /// True when no moving robot piece touches an obstacle and no checked
  /// self pair collides (root-body pieces are constant and left out, as in
  /// Constraints).
  bool valid(const std::vector<double>& jointValues) {
    place(jointValues);
    Hit hit;
    for (size_t k = 0; k < robot_.size() && !hit.any; ++k) {
      if (con_->robotPieces()[k].body == 0) continue;
      manager_.collide(robot_[k].get(), &hit, collideCallback);
    }
    for (const auto& p : con_->pairs()) {
      if (hit.any) break;
      if (p.self) collideCallback(robot_[p.robotPiece].get(), robot_[p.other].get(), &hit);
    }
    return !hit.any;
  }

  /// Smallest distance (m) between a moving robot piece and an obstacle
  /// piece; 0 when touching or penetrating; +inf without obstacles.
  double clearance(const std::vector<double>& jointValues) {
    place(jointValues);
    Nearest d;
    for (size_t k = 0; k < robot_.size(); ++k) {
      if (con_->robotPieces()[k].body == 0) continue;
      manager_.distance(robot_[k].get(), &d, distanceCallback);
    }
    return std::max(0.0, d.best);
  }

private:
  struct Hit {
    bool any = false;
  };
  struct Nearest {
    double best = std::numeric_limits<double>::infinity();
  };
  static bool collideCallback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    auto* h = static_cast<Hit*>(data);
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    fcl::collide(a, b, req, res);
    h->any = h->any || res.isCollision();
    return h->any;
  }
  static bool distanceCallback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
    auto* n = static_cast<Nearest*>(data);
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(a, b, req, res);
    n->best = std::min(n->best, res.min_distance);
    dist = n->best;
    return n->best <= 0.0;
  }

  std::shared_ptr<const constraints::Constraints> con_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> robot_, obstacles_;
  fcl::DynamicAABBTreeCollisionManagerd manager_;
  std::vector<cspace::HTransform<double>> X_;
};

} // namespace canny::bench

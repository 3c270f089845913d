#pragma once
// Shared fixtures of the collision tests: robots from URDF text or
// config/robots, scenes of boxes built in code, and the oracle's path points.

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/cspace/group_spec.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/shapes.h"

namespace canny::collision::testing {

inline geometry::Obstacle boxObstacle(const std::string& id, const Eigen::Vector3d& size, const Eigen::Vector3d& at,
                                      const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = at;
  geometry::Obstacle o;
  o.id = id;
  o.pieces.push_back(geometry::transformed(geometry::makeBox(size, id + "/box"), X));
  o.pieces.back().name = id + "/box";
  return o;
}

inline std::shared_ptr<const constraints::Constraints> build(std::shared_ptr<const cspace::RobotModel> robot,
                                                             const cspace::GroupSpec& spec,
                                                             const geometry::Scene& scene) {
  auto space = std::make_shared<const cspace::ConfigurationSpace>(robot, spec);
  return constraints::Constraints::build(space, scene);
}

inline std::shared_ptr<const constraints::Constraints> buildFromConfig(const std::string& robotName,
                                                                       const geometry::Scene& scene) {
  const std::string base = std::string(CANNY_SOURCE_DIR) + "/config/robots/" + robotName;
  auto robot = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfFile(base + ".urdf"));
  return build(robot, cspace::loadGroupSpecFile(base + ".yaml"), scene);
}

/// Coordinates of the algebraic segment at s (the charts of path_checker.h).
inline std::vector<double> algebraicPoint(const cspace::ConfigurationSpace& space, const std::vector<double>& c0,
                                          const std::vector<double>& c1, double s) {
  std::vector<double> c(c0.size());
  for (size_t k = 0; k < c.size(); ++k) c[k] = c0[k] + (c1[k] - c0[k]) * s;
  for (const auto& gj : space.groupJoints()) {
    int ci = -1;
    if (gj.chart == cspace::Chart::Circle) ci = gj.firstCoordinate;
    if (gj.chart == cspace::Chart::Planar) ci = gj.firstCoordinate + 2;
    if (gj.chart == cspace::Chart::Floating) {
      const int q = gj.firstCoordinate + 3;
      double d = 0;
      for (int i = 0; i < 4; ++i) d += c0[q + i] * c1[q + i];
      const double sg = d < 0 ? -1.0 : 1.0;
      for (int i = 0; i < 4; ++i) c[q + i] = c0[q + i] + (sg * c1[q + i] - c0[q + i]) * s;
    }
    if (ci < 0) continue;
    const double t0 = std::atan2(c0[ci + 1], c0[ci]), t1 = std::atan2(c1[ci + 1], c1[ci]);
    double h0[2] = {std::cos(t0 / 2), std::sin(t0 / 2)}, h1[2] = {std::cos(t1 / 2), std::sin(t1 / 2)};
    if (h0[0] * h1[0] + h0[1] * h1[1] < 0) h1[0] = -h1[0], h1[1] = -h1[1];
    const double v = h0[0] + (h1[0] - h0[0]) * s, u = h0[1] + (h1[1] - h0[1]) * s;
    const double th = 2 * std::atan2(u, v);
    c[ci] = std::cos(th);
    c[ci + 1] = std::sin(th);
  }
  return c;
}

/// Joint values of the joint-linear segment at s (floating joints: slerp).
inline std::vector<double> jointLinearPoint(const cspace::ConfigurationSpace& space, const std::vector<double>& q0,
                                            const std::vector<double>& q1, double s) {
  std::vector<double> q(q0.size());
  for (size_t k = 0; k < q.size(); ++k) q[k] = q0[k] + (q1[k] - q0[k]) * s;
  for (const auto& gj : space.groupJoints()) {
    if (gj.chart != cspace::Chart::Floating) continue;
    const int v = gj.firstValue + 3;
    Eigen::Quaterniond a(q0[v + 3], q0[v], q0[v + 1], q0[v + 2]), b(q1[v + 3], q1[v], q1[v + 1], q1[v + 2]);
    a.normalize();
    b.normalize();
    if (a.dot(b) < 0) b.coeffs() = -b.coeffs();
    const Eigen::Quaterniond rel = a.conjugate() * b;
    const Eigen::AngleAxisd aa(rel);
    const Eigen::Quaterniond c = a * Eigen::Quaterniond(Eigen::AngleAxisd(aa.angle() * s, aa.axis()));
    q[v] = c.x(), q[v + 1] = c.y(), q[v + 2] = c.z(), q[v + 3] = c.w();
  }
  return q;
}

/// Uniform random joint values inside the coordinate box / limits.
inline std::vector<double> randomJointValues(const cspace::ConfigurationSpace& space, std::mt19937& rng) {
  std::vector<double> c(space.dimension());
  for (int k = 0; k < space.dimension(); ++k) {
    const auto& b = space.box()[k];
    c[k] = std::uniform_real_distribution<double>(b.lo(), b.hi())(rng);
  }
  // Through joint values so circles and quaternions are normalized.
  return space.toJointValues(c);
}

} // namespace canny::collision::testing

#include "canny_planner/geometry/polyhedron_ops.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "canny_planner/algebra/error.h"

namespace canny::geometry {

Polyhedron transformed(const Polyhedron& body, const Eigen::Isometry3d& X_AB) {
  const Eigen::Matrix3d R = X_AB.linear();
  const double orthoError = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (!X_AB.matrix().allFinite() || orthoError > tolerance::kRotation || R.determinant() < 0.0) {
    throw canny::Error("transformed('" + body.name + "'): pose is not a rigid transformation");
  }
  const Eigen::Vector3d t = X_AB.translation();
  Polyhedron out = body;
  for (auto& p : out.vertices) p = R * p + t;
  for (auto& e : out.edges) e.direction = (R * e.direction).normalized();
  for (auto& f : out.faces) {
    f.normal = (R * f.normal).normalized();
    f.offset += f.normal.dot(t);
  }
  return out;
}

Polyhedron insetTurned(const Polyhedron& convex, double angle, const Eigen::Vector3d& axis) {
  if (!isConvex(convex)) throw canny::Error("insetTurned('" + convex.name + "'): body is not convex");
  const Eigen::Vector3d c = centroid(convex);
  double inner = std::numeric_limits<double>::infinity(), outer = 0.0;
  for (const auto& f : convex.faces) inner = std::min(inner, -faceDistance(f, c));
  for (const auto& v : convex.vertices) outer = std::max(outer, (v - c).norm());
  if (!(inner > 0.0)) throw canny::Error("insetTurned('" + convex.name + "'): centroid not interior");
  // A point p of the body scaled by (1 - s) about c is at least s * inner
  // inside every face; the turn moves it by at most |angle| (1 - s) outer.
  const double turn = std::abs(angle) * outer;
  const double s = std::min(0.5, 1.001 * turn / (inner + turn)) + 1e-12;
  Polyhedron out = convex;
  for (auto& v : out.vertices) v = c + (1.0 - s) * (v - c);
  for (auto& f : out.faces) f.offset = (1.0 - s) * f.offset + s * f.normal.dot(c);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = c - X.linear() * c;
  return transformed(out, X);
}

bool isConvex(const Polyhedron& body, double tolerance) {
  double scale = 0.0;
  {
    const Aabb box = boundingBox(body);
    scale = (box.max - box.min).norm();
    if (!(scale > 0.0)) scale = 1.0;
  }
  const double tol = tolerance * scale;
  for (const auto& f : body.faces) {
    for (const auto& p : body.vertices) {
      if (faceDistance(f, p) > tol) return false;
    }
  }
  return true;
}

namespace {
/// Six times the signed volume and the volume-weighted centroid sum, over
/// tetrahedra (origin, fan triangle) referenced to the first vertex.
void integrate(const Polyhedron& body, double& sixVolume, Eigen::Vector3d& moment) {
  sixVolume = 0.0;
  moment.setZero();
  if (body.vertices.empty()) return;
  const Eigen::Vector3d o = body.vertices.front();
  for (const auto& f : body.faces) {
    const Eigen::Vector3d a = body.vertices[f.vertices[0]] - o;
    for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      const Eigen::Vector3d b = body.vertices[f.vertices[k]] - o;
      const Eigen::Vector3d c = body.vertices[f.vertices[k + 1]] - o;
      const double v6 = a.dot(b.cross(c));
      sixVolume += v6;
      moment += v6 * (a + b + c) / 4.0;
    }
  }
}
} // namespace

double volume(const Polyhedron& body) {
  double six = 0.0;
  Eigen::Vector3d m;
  integrate(body, six, m);
  return six / 6.0;
}

Eigen::Vector3d centroid(const Polyhedron& body) {
  double six = 0.0;
  Eigen::Vector3d m;
  integrate(body, six, m);
  if (six == 0.0) throw canny::Error("centroid('" + body.name + "'): zero volume");
  return body.vertices.front() + m / six;
}

Aabb boundingBox(const Polyhedron& body) {
  if (body.vertices.empty())
    throw canny::Error("boundingBox('" + body.name + "'): polyhedron has no vertices");
  Aabb box{body.vertices.front(), body.vertices.front()};
  for (const auto& p : body.vertices) {
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

BoundingSphere boundingSphere(const Polyhedron& body) {
  const Aabb box = boundingBox(body);
  BoundingSphere s;
  s.center = 0.5 * (box.min + box.max);
  for (const auto& p : body.vertices) s.radius = std::max(s.radius, (p - s.center).norm());
  // One ulp-scale margin so that rounding in callers' distance tests cannot
  // put a vertex outside.
  s.radius *= 1.0 + 4.0 * std::numeric_limits<double>::epsilon();
  return s;
}

int eulerCharacteristic(const Polyhedron& body) {
  return static_cast<int>(body.vertices.size()) - static_cast<int>(body.edges.size()) +
         static_cast<int>(body.faces.size());
}

} // namespace canny::geometry

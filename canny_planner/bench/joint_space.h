#pragma once
// Joint-value helpers shared by the benchmark peers: the sampling range of
// every joint value, uniform sampling, the motion a controller executes
// between two waypoints (joint values linear, floating rotations by slerp,
// as collision::Interpolation::JointLinear) and one path length for all
// planners.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "canny_planner/cspace/configuration_space.h"

namespace canny::bench {

/// Range of one joint value; `rotation` marks the quaternion of a floating joint.
struct ValueRange {
  double lo = 0, hi = 0;
  bool quaternion = false;
};

/// One range per joint value (group order): limits of revolute and
/// prismatic joints, [-pi, pi] for continuous joints and planar angles,
/// workspace bounds for planar and floating positions, [-1, 1] for quaternions.
inline std::vector<ValueRange> valueRanges(const cspace::ConfigurationSpace& cs) {
  std::vector<ValueRange> r;
  for (const auto& gj : cs.groupJoints()) {
    const auto& jm = cs.robot().joints()[gj.joint];
    const auto coord = [&](int k) { return ValueRange{cs.coordinates()[gj.firstCoordinate + k].lo,
                                                      cs.coordinates()[gj.firstCoordinate + k].hi, false}; };
    switch (gj.chart) {
      case cspace::Chart::TanHalf:
      case cspace::Chart::Linear: r.push_back({jm.lower, jm.upper, false}); break;
      case cspace::Chart::Circle: r.push_back({-M_PI, M_PI, false}); break;
      case cspace::Chart::Planar: r.push_back(coord(0)); r.push_back(coord(1)); r.push_back({-M_PI, M_PI, false}); break;
      case cspace::Chart::Floating:
        for (int k = 0; k < 3; ++k) r.push_back(coord(k));
        for (int k = 0; k < 4; ++k) r.push_back({-1, 1, true});
        break;
    }
  }
  return r;
}

/// Index of the first quaternion value (qx) of each floating joint.
inline std::vector<int> quaternionStarts(const std::vector<ValueRange>& r) {
  std::vector<int> s;
  for (size_t i = 0; i < r.size(); ++i)
    if (r[i].quaternion && (i == 0 || !r[i - 1].quaternion)) s.push_back(static_cast<int>(i));
  return s;
}

/// Uniform joint values (quaternions uniform on S^3, Shoemake's method).
inline std::vector<double> sampleJointValues(const std::vector<ValueRange>& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> q(r.size());
  for (size_t i = 0; i < r.size(); ++i) q[i] = r[i].lo + (r[i].hi - r[i].lo) * U(rng);
  for (int s : quaternionStarts(r)) {
    const double u1 = U(rng), u2 = U(rng), u3 = U(rng);
    const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
    q[s] = a * std::sin(2 * M_PI * u2);
    q[s + 1] = a * std::cos(2 * M_PI * u2);
    q[s + 2] = b * std::sin(2 * M_PI * u3);
    q[s + 3] = b * std::cos(2 * M_PI * u3);
  }
  return q;
}

inline Eigen::Quaterniond quaternionAt(const std::vector<double>& q, int s) {
  return Eigen::Quaterniond(q[s + 3], q[s], q[s + 1], q[s + 2]).normalized();
}

/// The executed motion at s in [0, 1]: values linear, rotations by slerp.
inline std::vector<double> interpolate(const std::vector<ValueRange>& r, const std::vector<double>& a,
                                       const std::vector<double>& b, double s) {
  std::vector<double> q(a.size());
  for (size_t i = 0; i < a.size(); ++i) q[i] = a[i] + (b[i] - a[i]) * s;
  for (int k : quaternionStarts(r)) {
    const Eigen::Quaterniond Q = quaternionAt(a, k).slerp(s, quaternionAt(b, k));
    q[k] = Q.x(), q[k + 1] = Q.y(), q[k + 2] = Q.z(), q[k + 3] = Q.w();
  }
  return q;
}

/// Segment length: Euclidean over joint values, a rotation counting its angle (rad).
inline double segmentLength(const std::vector<ValueRange>& r, const std::vector<double>& a,
                            const std::vector<double>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (!r[i].quaternion) sum += (b[i] - a[i]) * (b[i] - a[i]);
  for (int k : quaternionStarts(r)) {
    const double angle = quaternionAt(a, k).angularDistance(quaternionAt(b, k));
    sum += angle * angle;
  }
  return std::sqrt(sum);
}

inline double pathLength(const std::vector<ValueRange>& r, const std::vector<std::vector<double>>& path) {
  double L = 0;
  for (size_t i = 1; i < path.size(); ++i) L += segmentLength(r, path[i - 1], path[i]);
  return L;
}

} // namespace canny::bench

#include "segment_motion.h"

#include <cmath>
#include <string>

#include "canny_planner/algebra/error.h"

namespace canny::collision::detail {

using cspace::Chart;
using cspace::GroupJoint;
using cspace::JointInput;

namespace {

/// Half-angle unit vectors (v, u) of the end angles, second flipped to the
/// same half-plane so the path takes the short way.
void halfAngles(double th0, double th1, double h0[2], double h1[2]) {
  h0[0] = std::cos(th0 / 2);
  h0[1] = std::sin(th0 / 2);
  h1[0] = std::cos(th1 / 2);
  h1[1] = std::sin(th1 / 2);
  if (h0[0] * h1[0] + h0[1] * h1[1] < 0) {
    h1[0] = -h1[0];
    h1[1] = -h1[1];
  }
}

/// Upward and downward nudges of bounds computed in round-to-nearest from a
/// handful of operations (relative error far below magic::kRateSlack).
double upper(double x) { return x * (1.0 + magic::kRateSlack) + magic::kRateTiny; }
double lower(double x) { return std::max(0.0, x * (1.0 - magic::kRateSlack) - magic::kRateTiny); }

/// min over s in [a, b] of |p0 + s d|^2 (a lower bound).
double minNormSq(const double* p0, const double* d, int n, double a, double b) {
  double dd = 0, pd = 0;
  for (int i = 0; i < n; ++i) dd += d[i] * d[i], pd += p0[i] * d[i];
  double s = dd > 0 ? -pd / dd : a;
  s = std::min(b, std::max(a, s));
  double v = 0;
  for (int i = 0; i < n; ++i) v += (p0[i] + s * d[i]) * (p0[i] + s * d[i]);
  // A minimizer misplaced by rounding still gives a value within the slack of the minimum
  // for the well-scaled data here (unit vectors); the floor is |p|^2 >= 0.
  return lower(v);
}

/// Mimic joints move at |multiplier| times their source.
void mimicRates(const cspace::RobotModel& robot, std::vector<double>& angular, std::vector<double>& linear) {
  const auto& joints = robot.joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].mimicOf.empty()) continue;
    const int src = robot.jointIndex(joints[j].mimicOf);
    angular[j] = upper(angular[src] * std::fabs(joints[j].mimicMultiplier));
    linear[j] = upper(linear[src] * std::fabs(joints[j].mimicMultiplier));
  }
}

} // namespace

void SegmentMotion::transformsOver(double a, double b, std::vector<HTI>& out) const {
  std::vector<JointInput<Interval>> in;
  inputsOver(a, b, in);
  space_.bodyTransforms(in, out);
}

AlgebraicMotion::AlgebraicMotion(const cspace::ConfigurationSpace& space, const std::vector<double>& c0,
                                 const std::vector<double>& c1)
    : SegmentMotion(space), c0_(c0), c1_(c1) {
  const auto& groups = space.groupJoints();
  half_.assign(groups.size(), {1, 0, 1, 0});
  quat1_.assign(groups.size(), {1, 0, 0, 0});
  for (size_t g = 0; g < groups.size(); ++g) {
    const GroupJoint& gj = groups[g];
    int ci = -1;
    if (gj.chart == Chart::Circle) ci = gj.firstCoordinate;
    if (gj.chart == Chart::Planar) ci = gj.firstCoordinate + 2;
    if (ci >= 0) {
      double h0[2], h1[2];
      halfAngles(std::atan2(c0[ci + 1], c0[ci]), std::atan2(c1[ci + 1], c1[ci]), h0, h1);
      half_[g] = {h0[0], h0[1], h1[0], h1[1]};
    }
    if (gj.chart == Chart::Floating) {
      // The quaternion line takes the short way (q and -q are one rotation).
      const int q = gj.firstCoordinate + 3;
      double dotq = 0;
      for (int i = 0; i < 4; ++i) dotq += c0[q + i] * c1[q + i];
      for (int i = 0; i < 4; ++i) quat1_[g][i] = dotq < 0 ? -c1[q + i] : c1[q + i];
    }
  }
}

template <class S>
void AlgebraicMotion::inputs(const S& s, std::vector<JointInput<S>>& in) const {
  const int n = space_.dimension();
  auto line = [&](double a, double b) { return S(Interval(a)) + (S(Interval(b)) - S(Interval(a))) * s; };
  std::vector<S> x(n);
  for (int k = 0; k < n; ++k) x[k] = line(c0_[k], c1_[k]);
  const auto& groups = space_.groupJoints();
  for (size_t g = 0; g < groups.size(); ++g)
    if (groups[g].chart == Chart::Floating)
      for (int i = 0; i < 4; ++i) {
        const int q = groups[g].firstCoordinate + 3 + i;
        x[q] = line(c0_[q], quat1_[g][i]);
      }
  space_.jointInputs(x.data(), in);
  for (size_t g = 0; g < groups.size(); ++g) {
    const GroupJoint& gj = groups[g];
    if (gj.chart != Chart::Circle && gj.chart != Chart::Planar) continue;
    const auto& h = half_[g];
    const S v = line(h[0], h[2]), u = line(h[1], h[3]);
    JointInput<S>& r = in[gj.joint];
    r.c = v * v - u * u;  // (2.46) with the (u^2 + v^2) factor kept as w
    r.s = u * v * 2.0;
    r.w = v * v + u * u;
  }
  applyMimics(space_.robot(), in);
}

std::vector<HTP> AlgebraicMotion::polynomialTransforms() const {
  std::vector<JointInput<PolyI>> in;
  inputs(PolyI::identity(), in);
  std::vector<HTP> X;
  space_.bodyTransforms(in, X);
  return X;
}

void AlgebraicMotion::inputsOver(double a, double b, std::vector<JointInput<Interval>>& in) const {
  inputs(Interval(a, b), in);
}

void AlgebraicMotion::rates(double a, double b, std::vector<double>& angular, std::vector<double>& linear) const {
  const auto& robot = space_.robot();
  angular.assign(robot.joints().size(), 0.0);
  linear.assign(robot.joints().size(), 0.0);
  const auto& groups = space_.groupJoints();
  for (size_t g = 0; g < groups.size(); ++g) {
    const GroupJoint& gj = groups[g];
    const int k = gj.firstCoordinate;
    const int j = gj.joint;
    switch (gj.chart) {
      case Chart::TanHalf: {
        // theta = center + 2 atan(u): |theta'| = 2 |u'| / (1 + u^2).
        const double du = c1_[k] - c0_[k];
        const double ua = c0_[k] + du * a, ub = c0_[k] + du * b;
        const double umin = (ua <= 0 && ub >= 0) || (ua >= 0 && ub <= 0) ? 0.0 : std::min(std::fabs(ua), std::fabs(ub));
        angular[j] = upper(2.0 * std::fabs(du) / (1.0 + lower(umin * umin)));
        break;
      }
      case Chart::Linear:
        linear[j] = upper(std::fabs(c1_[k] - c0_[k]));
        break;
      case Chart::Circle:
      case Chart::Planar: {
        // theta = 2 atan2(u, v) on the line h(s) = h0 + s (h1 - h0):
        // |theta'| = 2 |h0 x h1| / |h(s)|^2.
        const auto& h = half_[g];
        const double p0[2] = {h[0], h[1]}, d[2] = {h[2] - h[0], h[3] - h[1]};
        const double cr = std::fabs(h[0] * h[3] - h[1] * h[2]);
        const double mn = minNormSq(p0, d, 2, a, b);
        angular[j] = mn > 0 ? upper(2.0 * cr / mn) : std::numeric_limits<double>::infinity();
        if (gj.chart == Chart::Planar) {
          const double dx = c1_[k] - c0_[k], dy = c1_[k + 1] - c0_[k + 1];
          linear[j] = upper(std::sqrt(dx * dx + dy * dy));
        }
        break;
      }
      case Chart::Floating: {
        double dx2 = 0;
        for (int i = 0; i < 3; ++i) dx2 += (c1_[k + i] - c0_[k + i]) * (c1_[k + i] - c0_[k + i]);
        linear[j] = upper(std::sqrt(dx2));
        // Rotation of q / |q| on the line q(s): angular speed <= 2 |q'| / |q|.
        double p0[4], d[4], dq2 = 0;
        for (int i = 0; i < 4; ++i) {
          p0[i] = c0_[k + 3 + i];
          d[i] = quat1_[g][i] - p0[i];
          dq2 += d[i] * d[i];
        }
        const double mn = minNormSq(p0, d, 4, a, b);
        angular[j] = mn > 0 ? upper(2.0 * std::sqrt(dq2) / lower(std::sqrt(mn))) : std::numeric_limits<double>::infinity();
        break;
      }
    }
  }
  mimicRates(robot, angular, linear);
}

std::vector<double> AlgebraicMotion::coordinatesAt(double s) const {
  std::vector<double> c(c0_.size());
  for (size_t k = 0; k < c.size(); ++k) c[k] = c0_[k] + (c1_[k] - c0_[k]) * s;
  const auto& groups = space_.groupJoints();
  for (size_t g = 0; g < groups.size(); ++g) {
    const GroupJoint& gj = groups[g];
    if (gj.chart == Chart::Floating) {
      const int q = gj.firstCoordinate + 3;
      double n2 = 0;
      for (int i = 0; i < 4; ++i) {
        c[q + i] = c0_[q + i] + (quat1_[g][i] - c0_[q + i]) * s;
        n2 += c[q + i] * c[q + i];
      }
      for (int i = 0; i < 4; ++i) c[q + i] /= std::sqrt(n2);
    }
    int ci = -1;
    if (gj.chart == Chart::Circle) ci = gj.firstCoordinate;
    if (gj.chart == Chart::Planar) ci = gj.firstCoordinate + 2;
    if (ci < 0) continue;
    const auto& h = half_[g];
    const double v = h[0] + (h[2] - h[0]) * s, u = h[1] + (h[3] - h[1]) * s;
    const double th = 2 * std::atan2(u, v);
    c[ci] = std::cos(th);
    c[ci + 1] = std::sin(th);
  }
  return c;
}

std::vector<HTP> algebraicBodyTransforms(const cspace::ConfigurationSpace& space, const std::vector<double>& c0,
                                         const std::vector<double>& c1) {
  return AlgebraicMotion(space, c0, c1).polynomialTransforms();
}

void encloseTransforms(const std::vector<HTP>& X, double a, double b, std::vector<HTI>& out) {
  const Interval S(a, b);
  out.resize(X.size());
  for (size_t k = 0; k < X.size(); ++k) {
    for (int i = 0; i < 9; ++i) out[k].m[i] = X[k].m[i].enclose(S);
    for (int i = 0; i < 3; ++i) out[k].t[i] = X[k].t[i].enclose(S);
    out[k].w = X[k].w.enclose(S);
  }
}

JointLinearMotion::JointLinearMotion(const cspace::ConfigurationSpace& space, const std::vector<double>& q0,
                                     const std::vector<double>& q1)
    : SegmentMotion(space), q0_(q0), q1_(q1) {
  const std::vector<double> c0 = space.toCoordinates(q0);
  space.toCoordinates(q1);  // validates q1
  std::vector<Interval> ci(c0.begin(), c0.end());
  space.jointInputs(ci.data(), base_);
  axis_.assign(space.groupJoints().size(), Eigen::Vector3d::UnitX());
  angle_.assign(space.groupJoints().size(), 0.0);
  for (size_t g = 0; g < space.groupJoints().size(); ++g) {
    const GroupJoint& gj = space.groupJoints()[g];
    if (gj.chart != Chart::Floating) continue;
    const int v = gj.firstValue + 3;  // qx, qy, qz, qw
    Eigen::Quaterniond a(q0[v + 3], q0[v], q0[v + 1], q0[v + 2]);
    Eigen::Quaterniond b(q1[v + 3], q1[v], q1[v + 1], q1[v + 2]);
    a.normalize();
    b.normalize();
    if (a.dot(b) < 0) b.coeffs() = -b.coeffs();
    const Eigen::Quaterniond rel = a.conjugate() * b;
    const double sn = rel.vec().norm();
    angle_[g] = 2.0 * std::atan2(sn, rel.w());
    if (sn > 0) axis_[g] = rel.vec() / sn;
  }
}

std::vector<double> JointLinearMotion::coordinatesAt(double s) const {
  std::vector<double> q(q0_.size());
  for (size_t k = 0; k < q.size(); ++k) q[k] = q0_[k] + (q1_[k] - q0_[k]) * s;
  for (size_t g = 0; g < space_.groupJoints().size(); ++g) {
    const GroupJoint& gj = space_.groupJoints()[g];
    if (gj.chart != Chart::Floating) continue;
    const int v = gj.firstValue + 3;
    Eigen::Quaterniond a(q0_[v + 3], q0_[v], q0_[v + 1], q0_[v + 2]);
    a.normalize();
    const Eigen::Quaterniond r(Eigen::AngleAxisd(angle_[g] * s, axis_[g]));
    const Eigen::Quaterniond c = a * r;
    q[v] = c.x();
    q[v + 1] = c.y();
    q[v + 2] = c.z();
    q[v + 3] = c.w();
  }
  return space_.toCoordinates(q);
}

void JointLinearMotion::rates(double, double, std::vector<double>& angular, std::vector<double>& linear) const {
  const auto& robot = space_.robot();
  angular.assign(robot.joints().size(), 0.0);
  linear.assign(robot.joints().size(), 0.0);
  const auto& groups = space_.groupJoints();
  for (size_t g = 0; g < groups.size(); ++g) {
    const GroupJoint& gj = groups[g];
    const int v = gj.firstValue, j = gj.joint;
    switch (gj.chart) {
      case Chart::TanHalf:
      case Chart::Circle:
        angular[j] = upper(std::fabs(q1_[v] - q0_[v]));
        break;
      case Chart::Linear:
        linear[j] = upper(std::fabs(q1_[v] - q0_[v]));
        break;
      case Chart::Planar: {
        const double dx = q1_[v] - q0_[v], dy = q1_[v + 1] - q0_[v + 1];
        linear[j] = upper(std::sqrt(dx * dx + dy * dy));
        angular[j] = upper(std::fabs(q1_[v + 2] - q0_[v + 2]));
        break;
      }
      case Chart::Floating: {
        double dx2 = 0;
        for (int i = 0; i < 3; ++i) dx2 += (q1_[v + i] - q0_[v + i]) * (q1_[v + i] - q0_[v + i]);
        linear[j] = upper(std::sqrt(dx2));
        angular[j] = upper(std::fabs(angle_[g]));  // slerp: constant rate
        break;
      }
    }
  }
  mimicRates(robot, angular, linear);
}

void JointLinearMotion::inputsOver(double a, double b, std::vector<JointInput<Interval>>& in) const {
  in = base_;
  const Interval S(a, b);
  auto linExact = [&](int k) {
    // q0 + (q1 - q0) s with the difference itself enclosed.
    const Interval d = Interval(q1_[k]) - Interval(q0_[k]);
    return Interval(q0_[k]) + d * S;
  };
  for (size_t g = 0; g < space_.groupJoints().size(); ++g) {
    const GroupJoint& gj = space_.groupJoints()[g];
    JointInput<Interval>& r = in[gj.joint];
    const int v = gj.firstValue;
    switch (gj.chart) {
      case Chart::TanHalf:
      case Chart::Circle: {
        const Interval th = linExact(v);
        r.c = algebra::cos(th);
        r.s = algebra::sin(th);
        r.w = Interval(1.0);
        break;
      }
      case Chart::Linear:
        r.d = linExact(v);
        break;
      case Chart::Planar: {
        const Interval x = linExact(v), y = linExact(v + 1), th = linExact(v + 2);
        r.x = {x * gj.e1.x() + y * gj.e2.x(), x * gj.e1.y() + y * gj.e2.y(), x * gj.e1.z() + y * gj.e2.z()};
        r.c = algebra::cos(th);
        r.s = algebra::sin(th);
        r.w = Interval(1.0);
        break;
      }
      case Chart::Floating: {
        r.x = {linExact(v), linExact(v + 1), linExact(v + 2)};
        Eigen::Quaterniond q0(q0_[v + 6], q0_[v + 3], q0_[v + 4], q0_[v + 5]);
        q0.normalize();
        const Interval half = Interval(angle_[g] * 0.5) * S;
        const Interval C = algebra::cos(half), Sn = algebra::sin(half);
        const Eigen::Vector3d& ax = axis_[g];
        // q0 * (C, Sn ax), Hamilton product with q0 exact doubles.
        const Interval rx = Sn * ax.x(), ry = Sn * ax.y(), rz = Sn * ax.z();
        r.qw = C * q0.w() - (rx * q0.x() + ry * q0.y() + rz * q0.z());
        r.qx = rx * q0.w() + C * q0.x() + (rz * q0.y() - ry * q0.z());
        r.qy = ry * q0.w() + C * q0.y() + (rx * q0.z() - rz * q0.x());
        r.qz = rz * q0.w() + C * q0.z() + (ry * q0.x() - rx * q0.y());
        break;
      }
    }
  }
  applyMimics(space_.robot(), in);
}

} // namespace canny::collision::detail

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

} // namespace

std::vector<HTP> algebraicBodyTransforms(const cspace::ConfigurationSpace& space, const std::vector<double>& c0,
                                         const std::vector<double>& c1) {
  const int n = space.dimension();
  std::vector<PolyI> x(n);
  for (int k = 0; k < n; ++k) x[k] = PolyI::line(Interval(c0[k]), Interval(c1[k]));
  // Floating joints: the quaternion line takes the short way (q and -q are one rotation).
  for (const GroupJoint& gj : space.groupJoints()) {
    if (gj.chart != Chart::Floating) continue;
    const int q = gj.firstCoordinate + 3;
    double dotq = 0;
    for (int i = 0; i < 4; ++i) dotq += c0[q + i] * c1[q + i];
    if (dotq < 0)
      for (int i = 0; i < 4; ++i) x[q + i] = PolyI::line(Interval(c0[q + i]), Interval(-c1[q + i]));
  }
  std::vector<JointInput<PolyI>> in;
  space.jointInputs(x.data(), in);
  for (const GroupJoint& gj : space.groupJoints()) {
    int ci = -1;
    if (gj.chart == Chart::Circle) ci = gj.firstCoordinate;
    if (gj.chart == Chart::Planar) ci = gj.firstCoordinate + 2;
    if (ci < 0) continue;
    double h0[2], h1[2];
    halfAngles(std::atan2(c0[ci + 1], c0[ci]), std::atan2(c1[ci + 1], c1[ci]), h0, h1);
    const PolyI v = PolyI::line(Interval(h0[0]), Interval(h1[0]));
    const PolyI u = PolyI::line(Interval(h0[1]), Interval(h1[1]));
    JointInput<PolyI>& r = in[gj.joint];
    r.c = v * v - u * u;  // (2.46) with the (u^2 + v^2) factor kept as w
    r.s = u * v * 2.0;
    r.w = v * v + u * u;
  }
  applyMimics(space.robot(), in);
  std::vector<HTP> X;
  space.bodyTransforms(in, X);
  return X;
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
    : space_(space), q0_(q0), q1_(q1) {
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

void JointLinearMotion::transformsOver(double a, double b, std::vector<HTI>& out) const {
  std::vector<JointInput<Interval>> in = base_;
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
  space_.bodyTransforms(in, out);
}

} // namespace canny::collision::detail

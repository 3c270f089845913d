#pragma once
// Derivatives of the type A and B primitives from the joint twists (private
// to the constraints library; see Constraints::centredPieceBounds).
//
// A face (world normal N, on body F) and a vertex (world position X, on body
// V) give the piece f = N . (X - t_F) - c. Turning joint i (world axis w_i
// through J_i) by d theta moves the points of the bodies below it by
// w_i x (p - J_i) d theta and turns their directions by w_i x (.) d theta, so
//
//   df/dtheta_i = (s_V - s_F) (X - J_i) . (N x w_i)        (revolute)
//   df/dd_i     = (s_V - s_F) N . e_i                       (prismatic)
//
// with s_B = 1 when joint i moves body B (a joint above both moves the pair
// rigidly). Differentiating these expressions once more, with J_i, w_i and
// e_i carried by the parent body of joint i, gives the second derivatives.
// The chart maps them to the coordinates: theta = m + 2 atan(u), so
// theta' = 2 / (1 + u^2), theta'' = -4 u / (1 + u^2)^2 and
// theta^(3) = (12 u^2 - 4) / (1 + u^2)^3.
//
// Third derivatives (twistThird) differentiate the Hessian's expression once
// more: its inputs (N, X, the joint axes and origins, theta' and theta'') are
// evaluated as duals that carry their rates under each coordinate, which
// are the same rules again (w_k x v for a direction, w_k x (p - J_k) for a
// point, on the bodies joint k moves).

#include <vector>

#include "canny_planner/algebra/dual.h"
#include "canny_planner/cspace/configuration_space.h"
#include "canny_planner/cspace/homogeneous_transform.h"

namespace canny::constraints::detail {

inline double square(double x) { return x * x; }
inline algebra::Interval square(const algebra::Interval& x) { return algebra::sqr(x); }

/// Per coordinate: the joint's world axis (revolute) or direction
/// (prismatic), its origin, the chart's first and second derivatives, and the
/// body that carries the joint frame.
template <class S>
struct Twists {
  std::vector<cspace::Vec3<S>> axis, origin;
  std::vector<S> d1, d2, d3;
  std::vector<int> carrier;
  std::vector<char> revolute;
};

/// Fills t from body transforms X (w = 1) at coordinates u.
template <class S>
void twistsAt(const cspace::ConfigurationSpace& space, const std::vector<cspace::HTransform<S>>& X, const S* u,
              Twists<S>& t) {
  const int n = space.dimension();
  t.axis.resize(n);
  t.origin.resize(n);
  t.d1.resize(n);
  t.d2.resize(n);
  t.d3.resize(n);
  t.carrier.resize(n);
  t.revolute.resize(n);
  const cspace::RobotModel& robot = space.robot();
  for (int i = 0; i < n; ++i) {
    const cspace::Coordinate& co = space.coordinates()[i];
    const cspace::JointModel& j = robot.joints()[space.groupJoints()[co.groupJoint].joint];
    // X_B = X_parent X_PJ motion: the motion turns about (slides along) the
    // axis through the joint frame's origin. The joint frame is taken from the
    // parent, so the enclosures do not depend on the joint's own angle.
    const cspace::Body& body = robot.bodies()[j.body];
    const cspace::HTransform<S> frame = cspace::compose(X[body.parent], cspace::HTransform<S>::fromIsometry(body.X_PJ));
    t.axis[i] = frame.rotate(j.axis);
    t.origin[i] = frame.t;
    t.carrier[i] = body.parent;
    t.revolute[i] = co.kind == cspace::CoordinateKind::TanHalfAngle;
    if (t.revolute[i]) {
      const S w = S(1.0) + square(u[i]);
      t.d1[i] = S(2.0) / w;
      t.d2[i] = S(-4.0) * u[i] / (w * w);
      t.d3[i] = (S(12.0) * square(u[i]) - S(4.0)) / (w * w * w);
    } else {
      t.d1[i] = S(1.0);
      t.d2[i] = S(0.0);
      t.d3[i] = S(0.0);
    }
  }
}

/// Gradient (and, when hess is not null, Hessian, row-major n x n) in the
/// coordinates of the piece with world normal N on body F and world vertex X
/// on body V (-1: the fixed world). moves is row-major bodies x n.
template <class S>
void twistDerivatives(const cspace::Vec3<S>& N, const cspace::Vec3<S>& X, int F, int V, const Twists<S>& t,
                      const char* moves, int n, S* grad, S* hess) {
  using cspace::cross;
  using cspace::dot;
  using V3 = cspace::Vec3<S>;
  auto mv = [&](int body, int i) { return body >= 0 && moves[static_cast<size_t>(body) * n + i] != 0; };
  const V3 zero{S(0.0), S(0.0), S(0.0)};
  for (int i = 0; i < n; ++i) {
    const int sigma = static_cast<int>(mv(V, i)) - static_cast<int>(mv(F, i));
    S gi(0.0);
    if (sigma != 0) gi = t.revolute[i] ? dot(X - t.origin[i], cross(N, t.axis[i])) : dot(N, t.axis[i]);
    if (sigma < 0) gi = gi * -1.0;
    grad[i] = gi * t.d1[i];
    if (!hess) continue;
    for (int j = 0; j < n; ++j) {
      S h(0.0);
      if (sigma != 0) {
        // Rates of change under joint j of X, N, and of joint i's origin and axis.
        V3 dX = zero, dN = zero, dJ = zero, dW = zero;
        const bool movesCarrier = mv(t.carrier[i], j);
        if (t.revolute[j]) {
          if (mv(V, j)) dX = cross(t.axis[j], X - t.origin[j]);
          if (mv(F, j)) dN = cross(t.axis[j], N);
          if (movesCarrier) {
            dJ = cross(t.axis[j], t.origin[i] - t.origin[j]);
            dW = cross(t.axis[j], t.axis[i]);
          }
        } else {
          if (mv(V, j)) dX = t.axis[j];
          if (movesCarrier) dJ = t.axis[j];
        }
        S d = t.revolute[i] ? dot(dX - dJ, cross(N, t.axis[i])) + dot(X - t.origin[i], cross(dN, t.axis[i]) + cross(N, dW))
                            : dot(dN, t.axis[i]) + dot(N, dW);
        if (sigma < 0) d = d * -1.0;
        h = d * t.d1[i] * t.d1[j];
        if (i == j) h = h + gi * t.d2[i];
      }
      hess[i * n + j] = h;
    }
  }
}

/// out[k] = sum_ab dir_a dir_b d^3 f / (du_a du_b du_k) for the piece of
/// twistDerivatives (same arguments), from the derivative of its Hessian.
template <class S>
void twistThird(const cspace::Vec3<S>& N, const cspace::Vec3<S>& X, int F, int V, const Twists<S>& t,
                const char* moves, int n, const S* dir, S* out) {
  using D = algebra::Dual<S, Eigen::Dynamic>;
  using V3 = cspace::Vec3<S>;
  auto mv = [&](int body, int k) { return body >= 0 && moves[static_cast<size_t>(body) * n + k] != 0; };
  // A vector of S with its rates (one vector per coordinate) as a vector of duals.
  auto lift = [&](const V3& v, const std::vector<V3>& rate) {
    cspace::Vec3<D> r;
    for (int c = 0; c < 3; ++c) {
      typename D::Vec g = D::Vec::Constant(n, S(0.0));
      for (int k = 0; k < n; ++k) g[k] = rate[k][c];
      r[c] = D(v[c], g);
    }
    return r;
  };
  const V3 zero{S(0.0), S(0.0), S(0.0)};
  std::vector<V3> rate(n);
  // A point (or direction) on `body` turns about (slides along) joint k when k moves the body.
  auto pointRates = [&](const V3& p, int body) {
    for (int k = 0; k < n; ++k)
      rate[k] = !mv(body, k) ? zero
                              : (t.revolute[k] ? cspace::scale(cspace::cross(t.axis[k], p - t.origin[k]), t.d1[k]) : t.axis[k]);
  };
  auto directionRates = [&](const V3& v, int body) {
    for (int k = 0; k < n; ++k)
      rate[k] = mv(body, k) && t.revolute[k] ? cspace::scale(cspace::cross(t.axis[k], v), t.d1[k]) : zero;
  };
  Twists<D> td;
  td.axis.resize(n);
  td.origin.resize(n);
  td.d1.resize(n);
  td.d2.resize(n);
  td.carrier = t.carrier;
  td.revolute = t.revolute;
  for (int i = 0; i < n; ++i) {
    directionRates(t.axis[i], t.carrier[i]);
    td.axis[i] = lift(t.axis[i], rate);
    pointRates(t.origin[i], t.carrier[i]);
    td.origin[i] = lift(t.origin[i], rate);
    td.d1[i] = D::variable(t.d1[i], i, n);  // d theta'_i / du_k = delta_ik theta''_i
    td.d1[i].d[i] = t.d2[i];
    td.d2[i] = D::variable(t.d2[i], i, n);
    td.d2[i].d[i] = t.d3[i];
  }
  directionRates(N, F);
  const cspace::Vec3<D> Nd = lift(N, rate);
  pointRates(X, V);
  const cspace::Vec3<D> Xd = lift(X, rate);
  std::vector<D> g(n), h(static_cast<size_t>(n) * n);
  twistDerivatives(Nd, Xd, F, V, td, moves, n, g.data(), h.data());
  for (int k = 0; k < n; ++k) {
    S s(0.0);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) s = s + h[a * n + b].grad(k) * dir[a] * dir[b];
    out[k] = s;
  }
}

}  // namespace canny::constraints::detail

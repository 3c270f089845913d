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
// theta' = 2 / (1 + u^2) and theta'' = -4 u / (1 + u^2)^2.

#include <vector>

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
  std::vector<S> d1, d2;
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
    } else {
      t.d1[i] = S(1.0);
      t.d2[i] = S(0.0);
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

}  // namespace canny::constraints::detail

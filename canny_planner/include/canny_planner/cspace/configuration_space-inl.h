#pragma once
/// \file
/// \brief Template definitions of ConfigurationSpace (included by its header).

#include <cmath>
#include <type_traits>

namespace canny::cspace {

template <class S>
S ConfigurationSpace::equality(int k, const S* x) const {
  const auto& idx = equalities_[k];
  S r = x[idx[0]] * x[idx[0]];
  for (size_t i = 1; i < idx.size(); ++i) r = r + x[idx[i]] * x[idx[i]];
  return r - 1.0;
}

template <class S>
void ConfigurationSpace::jointInputs(const S* q, std::vector<JointInput<S>>& in) const {
  const auto& joints = robot_->joints();
  const S zero(0.0), one(1.0);
  in.assign(joints.size(), JointInput<S>{one, zero, one, zero, one, zero, zero, zero,
                                         Vec3<S>{zero, zero, zero}});
  for (size_t j = 0; j < joints.size(); ++j) {
    const JointModel& jm = joints[j];
    JointInput<S>& r = in[j];
    const int g = groupOfJoint_[j];
    if (g < 0) {
      if (!jm.mimicOf.empty()) continue;
      const double v = fixedValue_[j];
      if (jm.kind == JointKind::Prismatic) {
        r.d = S(v);
      } else if (jm.kind == JointKind::Revolute || jm.kind == JointKind::Continuous) {
        r.c = S(std::cos(v));
        r.s = S(std::sin(v));
      }
      continue;
    }
    const GroupJoint& gj = group_[g];
    const S* x = q + gj.firstCoordinate;
    switch (gj.chart) {
      case Chart::TanHalf: {
        const S u = x[0];
        const S c0 = one - u * u, s0 = u * 2.0;
        if (gj.center == 0.0) {
          r.c = c0;
          r.s = s0;
        } else {
          const double cm = std::cos(gj.center), sm = std::sin(gj.center);
          r.c = c0 * cm - s0 * sm;
          r.s = c0 * sm + s0 * cm;
        }
        r.w = one + u * u;
        break;
      }
      case Chart::Circle:
        r.c = x[0];
        r.s = x[1];
        break;
      case Chart::Linear:
        r.d = x[0];
        break;
      case Chart::Planar:
        r.x = {x[0] * gj.e1.x() + x[1] * gj.e2.x(), x[0] * gj.e1.y() + x[1] * gj.e2.y(),
               x[0] * gj.e1.z() + x[1] * gj.e2.z()};
        r.c = x[2];
        r.s = x[3];
        break;
      case Chart::Floating:
        r.x = {x[0], x[1], x[2]};
        r.qw = x[3];
        r.qx = x[4];
        r.qy = x[5];
        r.qz = x[6];
        break;
    }
  }
  applyMimics(in);
}

template <class S>
void ConfigurationSpace::applyMimics(std::vector<JointInput<S>>& in) const {
  const auto& joints = robot_->joints();
  for (size_t j = 0; j < joints.size(); ++j) {
    const JointModel& jm = joints[j];
    if (jm.mimicOf.empty()) continue;
    const JointInput<S>& src = in[robot_->jointIndex(jm.mimicOf)];
    JointInput<S>& r = in[j];
    if (jm.kind == JointKind::Prismatic) {
      r.d = src.d * jm.mimicMultiplier + S(jm.mimicOffset);
    } else {
      const S s = src.s * jm.mimicMultiplier;
      const double co = std::cos(jm.mimicOffset), so = std::sin(jm.mimicOffset);
      r.c = src.c * co - s * so;
      r.s = src.c * so + s * co;
      r.w = src.w;
    }
  }
}

template <class S>
void ConfigurationSpace::bodyTransforms(const std::vector<JointInput<S>>& in,
                                        std::vector<HTransform<S>>& X) const {
  const auto& bodies = robot_->bodies();
  const auto& joints = robot_->joints();
  X.resize(bodies.size());
  X[0] = HTransform<S>::identity();
  for (size_t b = 1; b < bodies.size(); ++b) {
    const Body& body = bodies[b];
    const JointModel& jm = joints[body.joint];
    const JointInput<S>& r = in[body.joint];
    HTransform<S> motion;
    switch (jm.kind) {
      case JointKind::Revolute:
      case JointKind::Continuous:
        motion = revoluteMotion(jm.axis, r.c, r.s, r.w);
        break;
      case JointKind::Prismatic:
        motion = prismaticMotion(jm.axis, r.d);
        break;
      case JointKind::Planar:
        motion = revoluteMotion(jm.axis, r.c, r.s, r.w);
        motion.t = scale(r.x, r.w);
        break;
      case JointKind::Floating:
        motion = floatingMotion(r.qw, r.qx, r.qy, r.qz, r.x);
        break;
    }
    X[b] = compose(compose(X[body.parent], HTransform<S>::fromIsometry(body.X_PJ)), motion);
  }
}

template <class S>
void ConfigurationSpace::bodyTransformsAt(const S* coords, std::vector<HTransform<S>>& X) const {
  std::vector<JointInput<S>> in;
  jointInputs(coords, in);
  if constexpr (std::is_same_v<S, double>) {
    // Divide the denominators out: cheaper and better conditioned in floating point.
    for (auto& r : in) {
      r.c /= r.w;
      r.s /= r.w;
      r.w = 1.0;
    }
    bodyTransforms(in, X);
    for (auto& x : X) {
      const double iw = 1.0 / x.w;
      for (auto& v : x.m) v *= iw;
      x.t = scale(x.t, iw);
      x.w = 1.0;
    }
  } else {
    if constexpr (std::is_same_v<S, algebra::Interval> || std::is_same_v<S, DualInterval>) tightRotations(coords, in);
    bodyTransforms(in, X);
  }
}

extern template void ConfigurationSpace::bodyTransformsAt<double>(const double*,
                                                                  std::vector<HTransform<double>>&) const;
extern template void ConfigurationSpace::bodyTransformsAt<algebra::Interval>(
    const algebra::Interval*, std::vector<HTransform<algebra::Interval>>&) const;

} // namespace canny::cspace

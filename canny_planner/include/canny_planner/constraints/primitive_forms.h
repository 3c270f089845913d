#pragma once
/// \file
/// \brief Primitive predicates of thesis §2.2 through the kinematic chain,
/// templated on the scalar: the generalized forms of §2.5 ((2.33)-(2.37))
/// for two moving bodies, written with the homogeneous transforms of
/// cspace/homogeneous_transform.h, so no monomial expansion happens.
///
/// Each primitive is returned as a fraction num / den with den > 0
/// (den = w_P^2 w_Q for type A, w_Q^2 w_P for type B, w_P^2 w_Q^2 for type
/// C; w are the chain denominators: products of 1 + u^2 and |q|^2), so
/// sign(num) = sign(primitive). With S = algebra::UPoly<double> and
/// u-linear paths the numerator is the polynomial in s that the path
/// checker needs (thesis §2.4); for S = double / Dual / Interval use
/// value() = num / den, which is in metres for types A and B (unit normals,
/// rotations exact in the tan-half chart) and metres times the sine of the
/// edge angle for type C.
///
/// Free polyhedron: for a floating body with quaternion Q and w = |Q|^2
/// these are exactly (2.22), (2.24) and (2.26) multiplied out by |Q|^2
/// factors: type A is w_P * [Q N Q* (...)] style, homogeneous of even degree
/// in Q, so signs are independent of |Q| as §2.3.1 requires.

#include "canny_planner/constraints/wedge_form.h"
#include "canny_planner/cspace/homogeneous_transform.h"
#include "canny_planner/geometry/polyhedron.h"

namespace canny::constraints {

template <class S>
struct Fraction {
  S num, den;
  S value() const { return num / den; }
};

/// \brief Primitive `ref` of pieces P (on a body at X_P) and Q (at X_Q),
/// each given in its own body frame.
template <class S>
Fraction<S> primitiveFraction(const PrimitiveRef& ref, const geometry::Polyhedron& P,
                              const cspace::HTransform<S>& X_P, const geometry::Polyhedron& Q,
                              const cspace::HTransform<S>& X_Q) {
  using cspace::Vec3;
  auto vertexFace = [](const Eigen::Vector3d& v, const cspace::HTransform<S>& Xv, const geometry::Face& f,
                       const cspace::HTransform<S>& Xf) {
    // n' = M_f n / w_f, c' = c + n' . t_f / w_f, p' = (M_v p + t_v) / w_v.
    const Vec3<S> N = Xf.rotate(f.normal);
    const Vec3<S> X = Xv.apply(v);
    Fraction<S> r;
    r.num = Xf.w * dot(N, X) - (Xf.w * Xf.w * Xv.w) * f.offset - Xv.w * dot(N, Xf.t);
    r.den = Xf.w * Xf.w * Xv.w;
    return r;
  };
  switch (ref.type) {
    case PrimitiveType::A:
      return vertexFace(Q.vertices[ref.b], X_Q, P.faces[ref.a], X_P);
    case PrimitiveType::B:
      return vertexFace(P.vertices[ref.a], X_P, Q.faces[ref.b], X_Q);
    case PrimitiveType::C:
    default: {
      const geometry::Edge& eP = P.edges[ref.a];
      const geometry::Edge& eQ = Q.edges[ref.b];
      const Vec3<S> qP = X_P.apply(P.vertices[eP.v0]);
      const Vec3<S> qQ = X_Q.apply(Q.vertices[eQ.v0]);
      const Vec3<S> diff = scale(qQ, X_P.w) - scale(qP, X_Q.w);
      const Vec3<S> dP = X_P.rotate(eP.direction), dQ = X_Q.rotate(eQ.direction);
      Fraction<S> r;
      r.num = dot(diff, cross(dP, dQ));
      if (ref.sign < 0) r.num = r.num * -1.0;
      const S w2 = X_P.w * X_Q.w;
      r.den = w2 * w2;
      return r;
    }
  }
}

} // namespace canny::constraints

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

#include <algorithm>
#include <cmath>

#include "canny_planner/algebra/dual.h"
#include "canny_planner/algebra/interval.h"
#include "canny_planner/constraints/wedge_form.h"
#include "canny_planner/cspace/homogeneous_transform.h"
#include "canny_planner/geometry/polyhedron.h"

namespace canny::constraints {

template <class S>
struct Fraction {
  S num, den;
  S value() const { return num / den; }
};

/// The terms of a type C primitive: diff = w_P q_Q - w_Q q_P (the edges'
/// first vertices), cross = M_P d_P x M_Q d_Q (of length w_P w_Q |d_P x d_Q|
/// for unit directions d), w2 = w_P w_Q.
template <class S>
struct EdgePairTerms {
  cspace::Vec3<S> diff, cross;
  S w2;
};

template <class S>
EdgePairTerms<S> edgePairTerms(const PrimitiveRef& ref, const geometry::Polyhedron& P,
                               const cspace::HTransform<S>& X_P, const geometry::Polyhedron& Q,
                               const cspace::HTransform<S>& X_Q) {
  const geometry::Edge& eP = P.edges[ref.a];
  const geometry::Edge& eQ = Q.edges[ref.b];
  const cspace::Vec3<S> qP = X_P.apply(P.vertices[eP.v0]);
  const cspace::Vec3<S> qQ = X_Q.apply(Q.vertices[eQ.v0]);
  return {scale(qQ, X_P.w) - scale(qP, X_Q.w), cross(X_P.rotate(eP.direction), X_Q.rotate(eQ.direction)),
          X_P.w * X_Q.w};
}

/// num / den of a type C primitive from its terms, signed as `sign` says.
template <class S>
Fraction<S> typeCFraction(const EdgePairTerms<S>& t, int sign) {
  Fraction<S> r;
  r.num = dot(t.diff, t.cross);
  if (sign < 0) r.num = r.num * -1.0;
  r.den = t.w2 * t.w2;
  return r;
}

namespace detail {
inline bool surelyPositive(double x) { return x > 0.0; }
inline bool surelyPositive(const algebra::Interval& x) { return x.lo() > 0.0; }
template <class T, int N>
bool surelyPositive(const algebra::Dual<T, N>& x) { return surelyPositive(x.v); }
inline bool surelyZero(double x) { return x == 0.0; }
inline bool surelyZero(const algebra::Interval& x) { return x.lo() == 0.0 && x.hi() == 0.0; }
template <class T, int N>
bool surelyZero(const algebra::Dual<T, N>& x) { return surelyZero(x.v); }
inline void fillEntire(algebra::Interval& x) { x = algebra::Interval::entire(); }
inline void fillEntire(double&) {}
template <class T, int N>
void fillEntire(algebra::Dual<T, N>& x) {
  fillEntire(x.v);
  for (int i = 0; i < x.d.size(); ++i) fillEntire(x.d[i]);
}
} // namespace detail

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
    default:
      return typeCFraction(edgePairTerms(ref, P, X_P, Q, X_Q), ref.sign);
  }
}

/// \brief A type C value divided by |d_P x d_Q| (unit directions), the
/// sine of the angle of the two edges: then it is the signed distance of the
/// two edges' lines along their common normal, in metres, with a gradient
/// of length one in the translation of either body (thesis §5.1). `cross2`
/// is |M_P d_P x M_Q d_Q|^2, `w2` = w_P w_Q and `diff2` = |diff|^2 of
/// edgePairTerms(), in its homogeneous scale. The sign is kept everywhere,
/// so the set where a primitive is positive is the same. Where the edges are
/// parallel the factor is 0 and the value (then 0 as well) is returned as it
/// is. The distance of the lines is at most that of the two edges' first
/// vertices, |diff| / w2: values are held to it (which only removes rounding
/// where the edges are nearly parallel and the quotient is noise), and so
/// is an enclosure over a box where the factor may vanish but need not
/// ([c / h, d], [-d, c / h] or [-d, d]).
inline double normalizedTypeC(double value, double cross2, double w2, double diff2) {
  if (!(cross2 > 0.0)) return value;
  const double d = std::sqrt(diff2) / w2;
  return std::clamp(value / (std::sqrt(cross2) / w2), -d, d);
}

inline algebra::Interval normalizedTypeC(const algebra::Interval& value, const algebra::Interval& cross2,
                                         const algebra::Interval& w2, const algebra::Interval& diff2) {
  if (cross2.hi() <= 0.0) return value;  // parallel throughout: C is 0 there
  const double d = (sqrt(diff2) / w2).hi();
  const algebra::Interval q = value / (sqrt(cross2) / w2);
  const algebra::Interval held = algebra::intersect(q, algebra::Interval(-d, d));
  return held.isEmpty() ? q : held;
}

/// Derivatives (at a point, or over a box): the quotient where the factor is
/// away from 0; at a point of parallel edges the unnormalized value (0, its
/// derivatives those of C); over a box where the factor may vanish,
/// everything.
template <class T, int N>
algebra::Dual<T, N> normalizedTypeC(const algebra::Dual<T, N>& value, const algebra::Dual<T, N>& cross2,
                                    const algebra::Dual<T, N>& w2, const algebra::Dual<T, N>& /*diff2*/) {
  if (detail::surelyPositive(cross2)) return value / (sqrt(cross2) / w2);
  if (detail::surelyZero(cross2)) return value;
  algebra::Dual<T, N> all = value;
  detail::fillEntire(all);
  return all;
}

/// \brief The value of primitive `ref` (primitiveFraction().value()), with a
/// type C primitive normalized by normalizedTypeC() when `normalizeC`.
template <class S>
S primitiveValue(const PrimitiveRef& ref, const geometry::Polyhedron& P, const cspace::HTransform<S>& X_P,
                 const geometry::Polyhedron& Q, const cspace::HTransform<S>& X_Q, bool normalizeC) {
  if (!normalizeC || ref.type != PrimitiveType::C) return primitiveFraction(ref, P, X_P, Q, X_Q).value();
  const EdgePairTerms<S> t = edgePairTerms(ref, P, X_P, Q, X_Q);
  return normalizedTypeC(typeCFraction(t, ref.sign).value(), dot(t.cross, t.cross), t.w2, dot(t.diff, t.diff));
}

} // namespace canny::constraints

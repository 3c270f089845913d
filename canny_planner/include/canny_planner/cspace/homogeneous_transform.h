#pragma once
/// \file
/// \brief Rigid transforms with a common positive denominator, templated on the
/// scalar: the A-matrices of thesis §2.6, (2.38)-(2.42), with the (1 + u^2)
/// factors of the u = tan(theta/2) substitution kept as a denominator instead
/// of being divided out, so that polynomial scalars stay polynomial.
///
/// A transform X = (M, t, w) maps a point p to (M p + t) / w and a direction d
/// to M d / w. For a rotary joint fed with the homogeneous triple
/// (c~, s~, w) (cos = c~/w, sin = s~/w) the matrix M is homogeneous of degree
/// one in the triple; composition multiplies denominators (see compose()).
/// Only +, - and * of S (and S * double) are used, so S may be double,
/// algebra::Interval, a dual number or a univariate polynomial.

#include <array>

#include <Eigen/Geometry>

namespace canny::cspace {

/// \brief A vector of three scalars (no Eigen traits needed for exotic S).
template <class S>
struct Vec3 {
  S x, y, z;
  S& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  const S& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

template <class S>
Vec3<S> operator+(const Vec3<S>& a, const Vec3<S>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class S>
Vec3<S> operator-(const Vec3<S>& a, const Vec3<S>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class S, class T>
Vec3<S> scale(const Vec3<S>& a, const T& k) { return {a.x * k, a.y * k, a.z * k}; }
template <class S>
S dot(const Vec3<S>& a, const Vec3<S>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/// Dot product with a constant (double) vector.
template <class S>
S dot(const Vec3<S>& a, const Eigen::Vector3d& b) { return a.x * b.x() + a.y * b.y() + a.z * b.z(); }
template <class S>
Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// \brief X = (M, t, w): point p -> (M p + t) / w, direction d -> M d / w.
/// Invariant: w > 0 wherever it is evaluated (it is a product of 1 + u^2,
/// |q|^2 and 1 factors).
template <class S>
struct HTransform {
  std::array<S, 9> m; ///< row-major numerator of the rotation
  Vec3<S> t;          ///< numerator of the translation
  S w;                ///< common denominator

  static HTransform identity() {
    return {{S(1.0), S(0.0), S(0.0), S(0.0), S(1.0), S(0.0), S(0.0), S(0.0), S(1.0)},
            {S(0.0), S(0.0), S(0.0)},
            S(1.0)};
  }
  /// A constant rigid transform (w = 1).
  static HTransform fromIsometry(const Eigen::Isometry3d& X) {
    HTransform r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[3 * i + j] = S(X.linear()(i, j));
    r.t = {S(X.translation().x()), S(X.translation().y()), S(X.translation().z())};
    r.w = S(1.0);
    return r;
  }

  /// M p (numerator of the rotated constant vector p).
  Vec3<S> rotate(const Eigen::Vector3d& p) const {
    return {m[0] * p.x() + m[1] * p.y() + m[2] * p.z(), m[3] * p.x() + m[4] * p.y() + m[5] * p.z(),
            m[6] * p.x() + m[7] * p.y() + m[8] * p.z()};
  }
  /// M p + t (numerator of the transformed point; divide by w).
  Vec3<S> apply(const Eigen::Vector3d& p) const { return rotate(p) + t; }
};

/// \brief a o b: (M_a M_b, w_b t_a + M_a t_b, w_a w_b) -- (2.42) with denominators.
template <class S>
HTransform<S> compose(const HTransform<S>& a, const HTransform<S>& b) {
  HTransform<S> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r.m[3 * i + j] = a.m[3 * i] * b.m[j] + a.m[3 * i + 1] * b.m[3 + j] + a.m[3 * i + 2] * b.m[6 + j];
  Vec3<S> mt{a.m[0] * b.t.x + a.m[1] * b.t.y + a.m[2] * b.t.z,
             a.m[3] * b.t.x + a.m[4] * b.t.y + a.m[5] * b.t.z,
             a.m[6] * b.t.x + a.m[7] * b.t.y + a.m[8] * b.t.z};
  r.t = scale(a.t, b.w) + mt;
  r.w = a.w * b.w;
  return r;
}

/// \brief Rotation about the unit axis a by the angle with cos = c/w, sin = s/w:
/// M = c I + s [a]x + (w - c) a a^T (Rodrigues, homogeneous of degree one).
template <class S>
HTransform<S> revoluteMotion(const Eigen::Vector3d& a, const S& c, const S& s, const S& w) {
  HTransform<S> r;
  const S k = w - c;
  r.m = {c + k * (a.x() * a.x()), k * (a.x() * a.y()) - s * a.z(), k * (a.x() * a.z()) + s * a.y(),
         k * (a.y() * a.x()) + s * a.z(), c + k * (a.y() * a.y()), k * (a.y() * a.z()) - s * a.x(),
         k * (a.z() * a.x()) - s * a.y(), k * (a.z() * a.y()) + s * a.x(), c + k * (a.z() * a.z())};
  r.t = {S(0.0), S(0.0), S(0.0)};
  r.w = w;
  return r;
}

/// \brief Translation by d along the unit axis a (the sliding joint (2.41)).
template <class S>
HTransform<S> prismaticMotion(const Eigen::Vector3d& a, const S& d) {
  HTransform<S> r = HTransform<S>::identity();
  r.t = {d * a.x(), d * a.y(), d * a.z()};
  return r;
}

/// \brief Rotation by the unit-or-not quaternion (qw, qx, qy, qz) and
/// translation x: M = Q(.)Q* as a homogeneous quadric, w = |Q|^2, t = w x --
/// the free-polyhedron transform (2.21) with the Q Q* factor of (2.24).
template <class S>
HTransform<S> floatingMotion(const S& qw, const S& qx, const S& qy, const S& qz, const Vec3<S>& x) {
  HTransform<S> r;
  const S ww = qw * qw, xx = qx * qx, yy = qy * qy, zz = qz * qz;
  const S xy = qx * qy, xz = qx * qz, yz = qy * qz, wx = qw * qx, wy = qw * qy, wz = qw * qz;
  r.m = {ww + xx - yy - zz, (xy - wz) * 2.0, (xz + wy) * 2.0,
         (xy + wz) * 2.0, ww - xx + yy - zz, (yz - wx) * 2.0,
         (xz - wy) * 2.0, (yz + wx) * 2.0, ww - xx - yy + zz};
  r.w = ww + xx + yy + zz;
  r.t = scale(x, r.w);
  return r;
}

} // namespace canny::cspace

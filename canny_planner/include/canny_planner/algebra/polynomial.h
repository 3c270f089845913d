#pragma once
/// \file
/// \brief Dense univariate polynomials p(s) = sum_k c_k s^k (ascending powers).
///
/// UPoly<T> is itself a scalar for templated kinematics: substituting a path
/// x(s) (entries UPoly<double> or UPoly<Interval>) through the constraint
/// code yields the univariate constraint polynomials of seed §2.4, whose roots
/// in [0, 1] are the contacts along the path (see root_isolation.h). Works for
/// T = double and T = Interval (coefficient enclosures); Eigen matrices of
/// UPoly are supported (NumTraits below) for 3x3 products.

#include <algorithm>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/algebra/error.h"
#include "canny_planner/algebra/interval.h"

namespace canny::algebra {

namespace detail {
inline bool isExactZero(double c) { return c == 0.0; }
inline bool isExactZero(const Interval& c) { return c.lo() == 0.0 && c.hi() == 0.0; }
inline Interval toInterval(double c) { return Interval(c); }
inline Interval toInterval(const Interval& c) { return c; }
}  // namespace detail

template <class T>
class UPoly {
public:
  using Scalar = T;

  /// The zero polynomial (no coefficients).
  UPoly() = default;
  /// Constant polynomial (implicit: a scalar in templated code).
  UPoly(const T& c) : c_{c} {}  // NOLINT
  template <class S, std::enable_if_t<std::is_arithmetic_v<S> && !std::is_same_v<S, T>, int> = 0>
  UPoly(S c) : c_{T(static_cast<double>(c))} {}  // NOLINT
  /// Coefficients in ascending powers: coeffs[k] multiplies s^k.
  explicit UPoly(std::vector<T> coeffs) : c_(std::move(coeffs)) {}
  UPoly(std::initializer_list<T> coeffs) : c_(coeffs) {}

  /// c * s^k.
  static UPoly monomial(const T& c, int k) {
    if (k < 0) throw Error("UPoly::monomial: negative power " + std::to_string(k));
    std::vector<T> v(static_cast<size_t>(k) + 1, T(0.0));
    v[static_cast<size_t>(k)] = c;
    return UPoly(std::move(v));
  }
  /// The polynomial s.
  static UPoly identity() { return monomial(T(1.0), 1); }
  /// a + (b - a) s: the straight path from a to b for s in [0, 1].
  static UPoly line(const T& a, const T& b) { return UPoly({a, b - a}); }

  const std::vector<T>& coeffs() const { return c_; }
  std::vector<T>& coeffs() { return c_; }
  /// Number of stored coefficients (degree + 1 before trimming).
  int size() const { return static_cast<int>(c_.size()); }
  /// Coefficient of s^k; zero beyond the stored ones.
  T coeff(int k) const { return (k >= 0 && k < size()) ? c_[k] : T(0.0); }
  T& operator[](int k) { return c_[static_cast<size_t>(k)]; }
  const T& operator[](int k) const { return c_[static_cast<size_t>(k)]; }

  /// Degree ignoring trailing exact zeros; -1 for the zero polynomial. For
  /// T = Interval a trailing coefficient that merely contains 0 counts, so
  /// this is an upper bound of the true degree.
  int degree() const {
    int k = size() - 1;
    while (k >= 0 && detail::isExactZero(c_[k])) --k;
    return k;
  }
  bool isZero() const { return degree() < 0; }
  /// Drops trailing exact zeros.
  UPoly& trim() {
    c_.resize(static_cast<size_t>(degree() + 1));
    return *this;
  }

  /// Horner evaluation with the scalar type of the argument (double, Interval, Dual...).
  template <class S>
  S eval(const S& x) const {
    if (c_.empty()) return S(0.0);
    S r = S(c_.back());
    for (int k = size() - 2; k >= 0; --k) r = r * x + S(c_[k]);
    return r;
  }
  T operator()(const T& x) const { return eval<T>(x); }

  /// Certified enclosure of {p(x) : x in X}: the intersection of Horner's
  /// interval form and the centred (mean-value) form p(m) + p'(X)(X - m).
  Interval enclose(const Interval& X) const {
    UPoly<Interval> p = castTo<Interval>();
    Interval horner = p.template eval<Interval>(X);
    if (size() <= 1 || !X.isFinite()) return horner;
    double m = X.mid();
    Interval centred = p.template eval<Interval>(Interval(m)) +
                       p.derivative().template eval<Interval>(X) * (X - m);
    Interval both = intersect(horner, centred);
    return both.isEmpty() ? horner : both;  // cannot be empty in exact arithmetic
  }

  UPoly derivative() const {
    if (size() <= 1) return UPoly();
    std::vector<T> d(c_.size() - 1);
    for (size_t k = 1; k < c_.size(); ++k) d[k - 1] = c_[k] * T(static_cast<double>(k));
    return UPoly(std::move(d));
  }

  /// p(q(s)) by Horner over polynomials.
  UPoly compose(const UPoly& q) const {
    if (c_.empty()) return UPoly();
    UPoly r(c_.back());
    for (int k = size() - 2; k >= 0; --k) r = r * q + UPoly(c_[k]);
    return r;
  }

  /// Coefficient-wise conversion (double -> Interval is exact).
  template <class S>
  UPoly<S> castTo() const {
    std::vector<S> v;
    v.reserve(c_.size());
    for (const T& c : c_) v.push_back(S(c));
    return UPoly<S>(std::move(v));
  }

  UPoly operator-() const {
    UPoly r(*this);
    for (T& c : r.c_) c = -c;
    return r;
  }
  UPoly& operator+=(const UPoly& o) {
    if (o.c_.size() > c_.size()) c_.resize(o.c_.size(), T(0.0));
    for (size_t k = 0; k < o.c_.size(); ++k) c_[k] = c_[k] + o.c_[k];
    return *this;
  }
  UPoly& operator-=(const UPoly& o) {
    if (o.c_.size() > c_.size()) c_.resize(o.c_.size(), T(0.0));
    for (size_t k = 0; k < o.c_.size(); ++k) c_[k] = c_[k] - o.c_[k];
    return *this;
  }
  UPoly& operator*=(const UPoly& o) { return *this = *this * o; }
  UPoly& operator*=(const T& s) {
    for (T& c : c_) c = c * s;
    return *this;
  }

  friend UPoly operator+(UPoly a, const UPoly& b) { return a += b; }
  friend UPoly operator-(UPoly a, const UPoly& b) { return a -= b; }
  friend UPoly operator*(const UPoly& a, const UPoly& b) {
    if (a.c_.empty() || b.c_.empty()) return UPoly();
    std::vector<T> r(a.c_.size() + b.c_.size() - 1, T(0.0));
    for (size_t i = 0; i < a.c_.size(); ++i)
      for (size_t j = 0; j < b.c_.size(); ++j) r[i + j] = r[i + j] + a.c_[i] * b.c_[j];
    return UPoly(std::move(r));
  }
  friend UPoly operator+(UPoly a, const T& s) {
    if (a.c_.empty()) a.c_.push_back(T(0.0));
    a.c_[0] = a.c_[0] + s;
    return a;
  }
  friend UPoly operator+(const T& s, UPoly a) { return std::move(a) + s; }
  friend UPoly operator-(UPoly a, const T& s) { return std::move(a) + (-s); }
  friend UPoly operator-(const T& s, const UPoly& a) { return (-a) + s; }
  friend UPoly operator*(UPoly a, const T& s) { return a *= s; }
  friend UPoly operator*(const T& s, UPoly a) { return a *= s; }
  /// Division by a scalar (coefficient-wise).
  friend UPoly operator/(UPoly a, const T& s) {
    for (T& c : a.c_) c = c / s;
    return a;
  }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend UPoly operator+(UPoly a, S s) { return std::move(a) + T(static_cast<double>(s)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend UPoly operator+(S s, UPoly a) { return std::move(a) + T(static_cast<double>(s)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend UPoly operator-(UPoly a, S s) { return std::move(a) - T(static_cast<double>(s)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend UPoly operator-(S s, const UPoly& a) { return T(static_cast<double>(s)) - a; }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend UPoly operator*(UPoly a, S s) { return a *= T(static_cast<double>(s)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend UPoly operator*(S s, UPoly a) { return a *= T(static_cast<double>(s)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend UPoly operator/(UPoly a, S s) { return std::move(a) / T(static_cast<double>(s)); }

  /// Coefficient-wise equality after trimming (exact, not certified).
  friend bool operator==(const UPoly& a, const UPoly& b) {
    int da = a.degree();
    if (da != b.degree()) return false;
    for (int k = 0; k <= da; ++k)
      if (!(a.c_[k] == b.c_[k])) return false;
    return true;
  }

  friend std::ostream& operator<<(std::ostream& os, const UPoly& p) {
    os << "UPoly{";
    for (int k = 0; k < p.size(); ++k) os << (k ? ", " : "") << p.c_[k];
    return os << "}";
  }

private:
  std::vector<T> c_;
};

}  // namespace canny::algebra

namespace Eigen {

template <class T>
struct NumTraits<canny::algebra::UPoly<T>> : GenericNumTraits<canny::algebra::UPoly<T>> {
  using Self = canny::algebra::UPoly<T>;
  using Real = Self;
  using NonInteger = Self;
  using Literal = Self;
  using Nested = Self;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 4,
    AddCost = 16,
    MulCost = 64
  };
  static Self epsilon() { return Self(NumTraits<T>::epsilon()); }
  static Self dummy_precision() { return Self(NumTraits<T>::dummy_precision()); }
  static Self highest() { return Self(NumTraits<T>::highest()); }
  static Self lowest() { return Self(NumTraits<T>::lowest()); }
  static int digits10() { return NumTraits<T>::digits10(); }
};

template <class T, typename BinaryOp>
struct ScalarBinaryOpTraits<canny::algebra::UPoly<T>, T, BinaryOp> {
  using ReturnType = canny::algebra::UPoly<T>;
};
template <class T, typename BinaryOp>
struct ScalarBinaryOpTraits<T, canny::algebra::UPoly<T>, BinaryOp> {
  using ReturnType = canny::algebra::UPoly<T>;
};

}  // namespace Eigen

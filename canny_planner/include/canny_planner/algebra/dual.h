#pragma once
/// \file
/// \brief Forward-mode dual numbers: value plus N partial derivatives, the
/// scalar that turns templated constraint evaluation (DESIGN.md §4) into
/// gradients. Nesting Dual<Dual<double, N>, N> gives Hessians (see
/// seedHessianVariables); Dual<Interval, N> gives certified gradient
/// enclosures over a box (the Jacobian enclosures of Krawczyk's operator).
///
/// With N = Eigen::Dynamic a constant carries an empty derivative vector that
/// stands for zero, so constants cost nothing; sizes of non-empty derivative
/// vectors must agree (checked, canny::Error).

#include <cmath>
#include <new>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "canny_planner/algebra/error.h"
#include "canny_planner/algebra/interval.h"

namespace canny::algebra {

template <class T, int N>
struct Dual;

/// Largest derivative count of a Dual<T, Eigen::Dynamic>: its derivatives
/// live inside the object (no heap allocation per operation), sized at run
/// time up to this bound.
inline constexpr int kMaxDualVariables = 16;

namespace detail {

/// \brief A vector of at most Max elements stored inside the object, of
/// which only the first size() are constructed: a Dual of a Dual carries 16
/// inner duals, and constructing and copying all of them on every operation
/// would dominate the cost when there are two or three variables.
template <class T, int Max>
class SmallVec {
public:
  SmallVec() = default;
  SmallVec(const SmallVec& o) { copyFrom(o); }
  SmallVec& operator=(const SmallVec& o) {
    if (this != &o) {
      clear();
      copyFrom(o);
    }
    return *this;
  }
  ~SmallVec() { clear(); }

  static SmallVec Constant(int n, const T& value) {
    SmallVec r;
    for (int i = 0; i < n; ++i) new (r.ptr() + i) T(value);
    r.n_ = n;
    return r;
  }
  int size() const { return n_; }
  T& operator[](int i) { return ptr()[i]; }
  const T& operator[](int i) const { return ptr()[i]; }

  /// Elementwise f(a[i]) (a non-empty), and f(a[i], b[i]) (equal sizes).
  template <class F>
  static SmallVec map(const SmallVec& a, F f) {
    SmallVec r;
    for (int i = 0; i < a.n_; ++i) new (r.ptr() + i) T(f(a[i]));
    r.n_ = a.n_;
    return r;
  }
  template <class F>
  static SmallVec zip(const SmallVec& a, const SmallVec& b, F f) {
    SmallVec r;
    for (int i = 0; i < a.n_; ++i) new (r.ptr() + i) T(f(a[i], b[i]));
    r.n_ = a.n_;
    return r;
  }

private:
  T* ptr() { return reinterpret_cast<T*>(buf_); }
  const T* ptr() const { return reinterpret_cast<const T*>(buf_); }
  void copyFrom(const SmallVec& o) {
    for (int i = 0; i < o.n_; ++i) new (ptr() + i) T(o[i]);
    n_ = o.n_;
  }
  void clear() {
    if constexpr (!std::is_trivially_destructible_v<T>)
      for (int i = 0; i < n_; ++i) ptr()[i].~T();
    n_ = 0;
  }

  int n_ = 0;
  alignas(T) unsigned char buf_[sizeof(T) * Max];
};

inline double signOf(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }
inline Interval signOf(const Interval& x) { return signEnclosure(x); }
template <class T, int N>
Dual<T, N> signOf(const Dual<T, N>& x) {
  return Dual<T, N>(signOf(x.v));
}
}  // namespace detail

/// \brief a + sum_i d_i eps_i with eps_i eps_j = 0.
template <class T, int N>
struct Dual {
  using Scalar = T;
  using Vec = std::conditional_t<N == Eigen::Dynamic, detail::SmallVec<T, kMaxDualVariables>,
                                 Eigen::Matrix<T, N, 1>>;

  T v;    ///< value
  Vec d;  ///< partial derivatives (empty = zero when N is Dynamic)

  Dual() : v(T(0.0)), d(zeroVec()) {}
  Dual(const T& value) : v(value), d(zeroVec()) {}  // NOLINT: implicit constant
  template <class S, std::enable_if_t<std::is_arithmetic_v<S> && !std::is_same_v<S, T>, int> = 0>
  Dual(S value) : v(T(static_cast<double>(value))), d(zeroVec()) {}  // NOLINT
  Dual(const T& value, const Vec& grad) : v(value), d(grad) {}

  /// The independent variable number i of n: value x, derivative e_i.
  static Dual variable(const T& x, int i, int n = N) {
    int size = (N == Eigen::Dynamic) ? n : N;
    if (size > kMaxDualVariables && N == Eigen::Dynamic)
      throw Error("Dual::variable: " + std::to_string(size) + " variables, at most " +
                  std::to_string(kMaxDualVariables) + " supported");
    if (i < 0 || i >= size) throw Error("Dual::variable: index " + std::to_string(i) +
                                        " outside 0.." + std::to_string(size - 1));
    Vec g = Vec::Constant(size, T(0.0));
    g[i] = T(1.0);
    return Dual(x, g);
  }

  /// Derivative i (zero for an empty dynamic derivative vector).
  T grad(int i) const { return d.size() == 0 ? T(0.0) : d[i]; }

  Dual operator-() const { return Dual(-v, negated(d)); }
  Dual& operator+=(const Dual& o) { return *this = *this + o; }
  Dual& operator-=(const Dual& o) { return *this = *this - o; }
  Dual& operator*=(const Dual& o) { return *this = *this * o; }
  Dual& operator/=(const Dual& o) { return *this = *this / o; }

  friend Dual operator+(const Dual& a, const Dual& b) { return Dual(a.v + b.v, sum(a.d, b.d)); }
  friend Dual operator-(const Dual& a, const Dual& b) {
    return Dual(a.v - b.v, sum(a.d, negated(b.d)));
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    return Dual(a.v * b.v, sum(scaled(a.d, b.v), scaled(b.d, a.v)));
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    T inv = T(1.0) / b.v;
    T q = a.v * inv;
    // (a/b)' = (a' - q b') / b
    return Dual(q, scaled(sum(a.d, scaled(b.d, -q)), inv));
  }
  friend Dual operator+(const Dual& a, const T& b) { return Dual(a.v + b, a.d); }
  friend Dual operator+(const T& a, const Dual& b) { return Dual(a + b.v, b.d); }
  friend Dual operator-(const Dual& a, const T& b) { return Dual(a.v - b, a.d); }
  friend Dual operator-(const T& a, const Dual& b) { return Dual(a) - b; }
  friend Dual operator*(const Dual& a, const T& b) { return Dual(a.v * b, scaled(a.d, b)); }
  friend Dual operator*(const T& a, const Dual& b) { return Dual(a * b.v, scaled(b.d, a)); }
  friend Dual operator/(const Dual& a, const T& b) {
    T inv = T(1.0) / b;
    return Dual(a.v * inv, scaled(a.d, inv));
  }
  friend Dual operator/(const T& a, const Dual& b) { return Dual(a) / b; }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator+(const Dual& a, S b) { return a + T(static_cast<double>(b)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator+(S a, const Dual& b) { return T(static_cast<double>(a)) + b; }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator-(const Dual& a, S b) { return a - T(static_cast<double>(b)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator-(S a, const Dual& b) { return T(static_cast<double>(a)) - b; }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator*(const Dual& a, S b) { return a * T(static_cast<double>(b)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator*(S a, const Dual& b) { return T(static_cast<double>(a)) * b; }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator/(const Dual& a, S b) { return a / T(static_cast<double>(b)); }
  template <class S, std::enable_if_t<std::is_arithmetic_v<S>, int> = 0>
  friend Dual operator/(S a, const Dual& b) { return T(static_cast<double>(a)) / b; }

  // Comparisons look at values only (for branches in templated code; with
  // T = Interval they do not compile, which is intended).
  friend bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
  friend bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
  friend bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
  friend bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }

  /// Applies the chain rule for a unary function with value fv and derivative fd at v.
  Dual chain(const T& fv, const T& fd) const { return Dual(fv, scaled(d, fd)); }

private:
  static Vec zeroVec() {
    if constexpr (N == Eigen::Dynamic) return Vec();
    else return Vec::Constant(T(0.0));
  }
  static Vec negated(const Vec& g) {
    if (g.size() == 0) return g;
    if constexpr (N == Eigen::Dynamic) return Vec::map(g, [](const T& x) { return -x; });
    else return Vec(-g);
  }
  static Vec scaled(const Vec& g, const T& s) {
    if (g.size() == 0) return g;
    if constexpr (N == Eigen::Dynamic) return Vec::map(g, [&s](const T& x) { return x * s; });
    else return Vec(g * s);
  }
  static Vec sum(const Vec& a, const Vec& b) {
    if (a.size() == 0) return b;
    if (b.size() == 0) return a;
    if (a.size() != b.size())
      throw Error("Dual: derivative sizes differ (" + std::to_string(a.size()) + " vs " +
                  std::to_string(b.size()) + ")");
    if constexpr (N == Eigen::Dynamic) return Vec::zip(a, b, [](const T& x, const T& y) { return x + y; });
    else return Vec(a + b);
  }
};

template <class T, int N>
Dual<T, N> sqrt(const Dual<T, N>& a) {
  using std::sqrt;
  T s = sqrt(a.v);
  return a.chain(s, T(0.5) / s);
}
template <class T, int N>
Dual<T, N> sin(const Dual<T, N>& a) {
  using std::cos;
  using std::sin;
  return a.chain(sin(a.v), cos(a.v));
}
template <class T, int N>
Dual<T, N> cos(const Dual<T, N>& a) {
  using std::cos;
  using std::sin;
  return a.chain(cos(a.v), -sin(a.v));
}
template <class T, int N>
Dual<T, N> exp(const Dual<T, N>& a) {
  using std::exp;
  T e = exp(a.v);
  return a.chain(e, e);
}
template <class T, int N>
Dual<T, N> log(const Dual<T, N>& a) {
  using std::log;
  return a.chain(log(a.v), T(1.0) / a.v);
}
/// |a|; at a = 0 the derivative is 0 for double and [-1,1] for intervals.
template <class T, int N>
Dual<T, N> abs(const Dual<T, N>& a) {
  using std::abs;
  return a.chain(abs(a.v), detail::signOf(a.v));
}
template <class T, int N>
Dual<T, N> sqr(const Dual<T, N>& a) {
  return a * a;
}
template <class T, int N>
Dual<T, N> pow(const Dual<T, N>& a, int n) {
  using std::pow;
  if (n == 0) return Dual<T, N>(T(1.0));
  return a.chain(pow(a.v, n), T(static_cast<double>(n)) * pow(a.v, n - 1));
}

/// Seeds x (n values) as variables of a nested dual so that, for f evaluated
/// on the result, f.d[i].d[j] is the Hessian entry (i, j), f.d[i].v (and
/// f.v.d[i]) the gradient.
template <class T, int N>
void seedHessianVariables(const T* x, int n, Dual<Dual<T, N>, N>* out) {
  using Inner = Dual<T, N>;
  using Outer = Dual<Inner, N>;
  for (int i = 0; i < n; ++i) {
    Inner xi = Inner::variable(x[i], i, n);
    typename Outer::Vec g = Outer::Vec::Constant(n, Inner(T(0.0)));
    g[i] = Inner(T(1.0));
    out[i] = Outer(xi, g);
  }
}

}  // namespace canny::algebra

namespace Eigen {

template <class T, int N>
struct NumTraits<canny::algebra::Dual<T, N>> : GenericNumTraits<canny::algebra::Dual<T, N>> {
  using Self = canny::algebra::Dual<T, N>;
  using Real = Self;
  using NonInteger = Self;
  using Literal = Self;
  using Nested = Self;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 4,
    MulCost = 8
  };
  static Self epsilon() { return Self(NumTraits<T>::epsilon()); }
  static Self dummy_precision() { return Self(NumTraits<T>::dummy_precision()); }
  static Self highest() { return Self(NumTraits<T>::highest()); }
  static Self lowest() { return Self(NumTraits<T>::lowest()); }
  static int digits10() { return NumTraits<T>::digits10(); }
};

template <class T, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<canny::algebra::Dual<T, N>, T, BinaryOp> {
  using ReturnType = canny::algebra::Dual<T, N>;
};
template <class T, int N, typename BinaryOp>
struct ScalarBinaryOpTraits<T, canny::algebra::Dual<T, N>, BinaryOp> {
  using ReturnType = canny::algebra::Dual<T, N>;
};

}  // namespace Eigen

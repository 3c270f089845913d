#pragma once
/// \file
/// \brief (private) Midpoint-radius ("ball") arithmetic for the sweep's
/// forward kinematics at one path parameter: a value x is known to lie in
/// [m - r, m + r]. Round-to-nearest double arithmetic on the midpoints; the
/// radius collects the propagated radii and a bound on each operation's own
/// rounding error (|fl(x) - x| <= u |fl(x)| for u = 2^-53, plus an absolute
/// term for underflow), and is itself inflated by kRadiusSafety, which exceeds
/// the relative error of the few round-to-nearest operations that compute it.
/// About ten times cheaper than algebra::Interval (no error-free
/// transformations), which matters because the sweep evaluates the chain at
/// every node of its bisection.

#include <cmath>

#include "canny_planner/algebra/interval.h"

namespace canny::collision::detail {

namespace magic {
/// Unit roundoff of binary64.
inline constexpr double kUnitRoundoff = 1.1102230246251565e-16;  // 2^-53
/// Factor on every computed radius: 1 + 2^-46, far above the relative error
/// (a few units of 2^-53) of the sums and products that form it.
inline constexpr double kRadiusSafety = 1.0 + 1.4210854715202004e-14;
/// Absolute slack per operation for gradual underflow.
inline constexpr double kTinyRadius = 1e-290;
} // namespace magic

struct Ball {
  double m = 0.0, r = 0.0;
  Ball() = default;
  Ball(double v) : m(v) {}  // NOLINT: exact constants (templated chain code)
  Ball(double mid, double rad) : m(mid), r(rad) {}
  /// The smallest ball around the interval's midpoint that contains it.
  static Ball of(const algebra::Interval& x) {
    if (x.lo() == x.hi()) return {x.lo(), 0.0};
    const double mid = 0.5 * (x.lo() + x.hi());
    const double rad = std::max(mid - x.lo(), x.hi() - mid);
    return {mid, (rad * magic::kRadiusSafety + magic::kUnitRoundoff * std::fabs(mid)) + magic::kTinyRadius};
  }
  double lo() const { return m - r; }
  double hi() const { return m + r; }
};

inline double roundedRadius(double sum, double result) {
  return (sum + magic::kUnitRoundoff * std::fabs(result)) * magic::kRadiusSafety + magic::kTinyRadius;
}

inline Ball operator+(const Ball& a, const Ball& b) {
  const double s = a.m + b.m;
  return {s, roundedRadius(a.r + b.r, s)};
}
inline Ball operator-(const Ball& a, const Ball& b) {
  const double s = a.m - b.m;
  return {s, roundedRadius(a.r + b.r, s)};
}
inline Ball operator-(const Ball& a) { return {-a.m, a.r}; }
inline Ball operator*(const Ball& a, const Ball& b) {
  const double p = a.m * b.m;
  return {p, roundedRadius(std::fabs(a.m) * b.r + a.r * std::fabs(b.m) + a.r * b.r, p)};
}
inline Ball operator*(const Ball& a, double k) {
  const double p = a.m * k;
  return {p, roundedRadius(a.r * std::fabs(k), p)};
}
inline Ball operator*(double k, const Ball& a) { return a * k; }

} // namespace canny::collision::detail

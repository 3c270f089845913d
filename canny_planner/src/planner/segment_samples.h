// Clearance samples along a joint-linear segment (the planner's polish):
// internal to the planner library, shared with its tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace canny::planner::detail {

using Joints = std::vector<double>;

/// Clearance samples along a segment are at most this far apart (rad, m).
constexpr double kClearanceStep = 0.02;

inline double distance(const Joints& a, const Joints& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(d);
}

inline Joints lerp(const Joints& a, const Joints& b, double t) {
  Joints q(a.size());
  for (size_t j = 0; j < a.size(); ++j) q[j] = a[j] + t * (b[j] - a[j]);
  return q;
}

/// The least rho at the points t = k / n, k = 0 .. n - 1 (and n when
/// `withEnd`), of the joint-linear motion a-b, and the t where it is; n is at
/// least `samples` and makes steps of at most kClearanceStep.
struct LowPoint {
  double rho = std::numeric_limits<double>::infinity();
  double t = 0.0;
};
/// With `stopBelow`, it returns at the first sample below it, and visits the
/// samples coarse to fine (k = 0 and the multiples of the largest power of
/// two, then the odd multiples of half of it, ...): a shortcut through an
/// obstacle is turned down after a few samples. The samples are the same
/// either way, and of equal least values the smallest t is kept, so where
/// none is below stopBelow the answer is that of the plain order.
/// `rhoAt(q, cap)` maps joint values to a generalized distance (RhoProbe, or
/// the Voronoi diagram's), exact where it is below `cap`.
template <class Rho>
LowPoint lowestRho(Rho& rhoAt, const Joints& a, const Joints& b, int samples, bool withEnd,
                   double stopBelow = -std::numeric_limits<double>::infinity()) {
  LowPoint low;
  const int n = std::max(samples, static_cast<int>(std::ceil(distance(a, b) / kClearanceStep)));
  const int last = withEnd ? n : n - 1;
  auto visit = [&](int k, double cap) {
    const double t = static_cast<double>(k) / n;
    // Exact below the cap, which is all the search needs (a sample above the
    // least so far changes nothing, and the least is never below stopBelow).
    const double rho = rhoAt(lerp(a, b, t), cap);
    if (rho < low.rho || (rho == low.rho && t < low.t)) low = {rho, t};
    return rho < stopBelow;
  };
  if (!(stopBelow > -std::numeric_limits<double>::infinity())) {
    for (int k = 0; k <= last; ++k) visit(k, low.rho);
    return low;
  }
  int top = 1;
  while (top < last) top <<= 1;
  for (int step = top; step >= 1; step >>= 1)
    for (int k = step == top ? 0 : step; k <= last; k += step == top ? step : 2 * step)
      // Exact at the least so far too: an equal value at a smaller t is kept.
      if (visit(k, std::nextafter(low.rho, std::numeric_limits<double>::infinity()))) return low;
  return low;
}

} // namespace canny::planner::detail

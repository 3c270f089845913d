#pragma once
/// \file
/// \brief Bernstein form of a univariate polynomial over an interval, in
/// outward-rounded interval arithmetic: p(x) = sum_k b_k C(n,k) t^k (1-t)^(n-k),
/// t = (x - a)/(b - a). The b_k bound p on [a, b] (convex hull property) and
/// their sign variations bound the number of roots in (a, b) (Descartes' rule
/// after the Möbius map t -> 1/(1+y)); used by root_isolation.h.

#include <vector>

#include "canny_planner/algebra/interval.h"
#include "canny_planner/algebra/polynomial.h"

namespace canny::algebra {

/// Enclosures of the Bernstein coefficients of p (degree n = p.size() - 1)
/// on [a, b], a < b. O(n^2).
std::vector<Interval> bernsteinCoefficients(const UPoly<Interval>& p, double a, double b);

/// de Casteljau subdivision at fraction tau in (0, 1) (an enclosure of the
/// true fraction): coefficients of the left piece [a, a + tau (b - a)] and the
/// right piece. O(n^2).
void deCasteljauSplit(const std::vector<Interval>& coeffs, const Interval& tau,
                      std::vector<Interval>& left, std::vector<Interval>& right);

/// Range enclosure of p over [a, b] from its Bernstein coefficients.
Interval bernsteinRange(const std::vector<Interval>& coeffs);

/// Sign variations of a sequence of enclosures: the least and the largest
/// count over all sign choices consistent with the enclosures (exact zeros
/// are skipped, as in Descartes' rule).
void signVariations(const std::vector<Interval>& coeffs, int& vmin, int& vmax);

}  // namespace canny::algebra

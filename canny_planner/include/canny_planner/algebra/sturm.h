#pragma once
/// \file
/// \brief Exact real-root counting over the rationals (FLINT): the test
/// oracle for root isolation. A double coefficient is a dyadic rational, so
/// these answers are exact for the polynomial as given, no tolerance.

#include "canny_planner/algebra/polynomial.h"

namespace canny::algebra {

/// Exact sign (-1, 0, +1) of p(x).
int exactSign(const UPoly<double>& p, double x);

/// Number of distinct real roots of p in the closed interval [a, b], by a
/// Sturm sequence of the square-free part over Q (endpoint roots counted
/// exactly). \throws canny::Error if p is the zero polynomial or a > b.
int sturmCount(const UPoly<double>& p, double a, double b);

/// Multiplicity of x as a root of p (0 if p(x) != 0), exact.
int exactMultiplicity(const UPoly<double>& p, double x);

}  // namespace canny::algebra

#pragma once
/// \file
/// \brief Certified isolation of the real roots of a univariate polynomial in
/// [a, b]: the exact path check of seed §2.4 (roots of the constraint
/// polynomials along a segment) and the 1-D base case of the roadmap (§4.5).
///
/// Method: Descartes' rule of signs on the Bernstein coefficients over [a, b]
/// (equivalently on the Möbius-transformed polynomial), with de Casteljau
/// subdivision, all in outward-rounded interval arithmetic (interval.h). A
/// subinterval whose Bernstein coefficients show exactly one sign variation
/// holds exactly one root (proof Descartes); one whose endpoint values have
/// opposite certain signs and whose derivative's Bernstein coefficients have
/// one certain sign holds exactly one root (proof SignChangeMonotonic).
/// Refinement uses the interval Newton operator (proof IntervalNewton).
///
/// Double coefficients are treated as exact dyadic rationals: the polynomial
/// is factored square-free exactly (FLINT), so multiple roots are isolated
/// with their multiplicity, and roots exactly at a or b are found exactly
/// (proof ExactEndpoint). Interval coefficients (values known only as
/// enclosures, e.g. from the path checker's substitution) cannot separate a
/// multiple root from a cluster; such places come back undecided with a bound
/// on how many roots they may hold. Nothing is silently dropped.

#include <string>
#include <vector>

#include "canny_planner/algebra/certainty.h"
#include "canny_planner/algebra/interval.h"
#include "canny_planner/algebra/polynomial.h"

namespace canny::algebra {

enum class RootProof {
  ExactEndpoint,        ///< p(a) or p(b) is exactly zero
  Descartes,            ///< one sign variation of the Bernstein coefficients
  SignChangeMonotonic,  ///< p changes sign and p' has a certain sign
  IntervalNewton,       ///< N(X) ⊂ int X (after refinement)
};
const char* toString(RootProof p);

/// \brief Exactly one distinct root of p lies in `where` (in its interior,
/// unless `where` is a point).
struct IsolatedRoot {
  Interval where;
  RootProof proof;
  /// Multiplicity of the root (exact for double input; 1 = "odd or simple"
  /// is not claimed for interval input, where it is always reported as 1
  /// because only simple roots can be certified there).
  int multiplicity = 1;
  /// Index into RootIsolationResult::factors of the square-free factor that
  /// has this root as a simple root (used for refinement).
  int factor = 0;
};

/// \brief A piece of [a, b] that may hold roots but could not be resolved.
struct UndecidedRoots {
  Interval where;
  /// Upper bound on the number of roots (with multiplicity) inside.
  int maxRoots;
};

struct RootIsolationOptions {
  /// Subdivision depth [1, 200].
  int maxDepth = 60;
  /// Subdivision nodes per factor [1, 1e8]; pieces left when exhausted are undecided.
  long maxNodes = 200000;
  /// Pieces narrower than this are not split further [0, inf).
  double minWidth = 0.0;
};

struct RootIsolationResult {
  /// Sorted by position; pairwise disjoint where the precision allowed it.
  std::vector<IsolatedRoot> roots;
  /// Sorted, adjacent pieces merged.
  std::vector<UndecidedRoots> undecided;
  /// Square-free factors (interval coefficients, scaled) of which each root
  /// is a simple root; for interval input, the input itself.
  std::vector<UPoly<Interval>> factors;
  /// The input polynomial is (certainly) identically zero: every point is a root.
  bool identicallyZero = false;
  long nodes = 0;
  /// Proven when `roots` are all roots in [a, b].
  Certainty completeness() const {
    return (undecided.empty() && !identicallyZero) ? Certainty::Proven : Certainty::Undecided;
  }
  /// Number of distinct isolated roots.
  int count() const { return static_cast<int>(roots.size()); }
};

/// \brief Roots of p in [a, b] (exact coefficients).
/// \throws canny::Error if a > b, a bound or coefficient is not finite.
RootIsolationResult isolateRoots(const UPoly<double>& p, double a, double b,
                                 const RootIsolationOptions& options = {});

/// \brief Roots in [a, b] of every polynomial with coefficients in the given
/// enclosures: each isolated interval holds exactly one root of whichever
/// polynomial of the family is the true one. Point-interval coefficients take
/// the exact route.
RootIsolationResult isolateRoots(const UPoly<Interval>& p, double a, double b,
                                 const RootIsolationOptions& options = {});

/// \brief Narrows an isolating interval of a simple root of `factor` to width
/// <= `width` (or as far as double precision allows), by interval Newton
/// with bisection fallback. The result still holds the root.
IsolatedRoot refineRoot(const UPoly<Interval>& factor, const IsolatedRoot& root, double width);

/// Convenience: refines result.roots[i] with its own factor.
IsolatedRoot refineRoot(const RootIsolationResult& result, size_t i, double width);

}  // namespace canny::algebra

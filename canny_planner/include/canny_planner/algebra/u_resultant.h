#pragma once
/// \file
/// \brief All solutions of a 0-dimensional affine system through the
/// u-resultant (seed §3.2, Algorithm 3.2), each certified by Krawczyk.
///
/// The system f_1..f_n in x_1..x_n is homogenized with x_0 and joined by the
/// linear form l = t x_0 + c . x (random c from a recorded seed). With l last,
/// det A(t) of the Macaulay matrix (3.4)–(3.5) is the specialized u-resultant
/// R(t, c) = prod_k (t + c . xi_k) times an extraneous factor free of t, so its
/// roots t_k = -c . xi_k are the solutions' projections. Instead of expanding
/// det A(t) (ill-conditioned in doubles) the roots are computed as the
/// eigenvalues of the pencil left after eliminating the f-rows by a Schur
/// complement; each root's kernel vector is the monomial vector of its
/// solution, which gives the coordinates (this replaces the pairwise factor
/// matching of Algorithm 3.2, which needs the gap theorem's precision).
/// Every candidate is then polished by Newton's method and proven by the
/// Krawczyk test (box_solver.h); what cannot be proven is reported, never
/// returned as a solution.

#include <vector>

#include "canny_planner/algebra/box_solver.h"
#include "canny_planner/algebra/mpoly.h"

namespace canny::algebra {

struct UResultantOptions {
  /// Seed of the random linear form c (genericity, DESIGN.md §4).
  unsigned seed = 1;
  /// |Im t| <= this * (1 + |t|) counts as a real root candidate.
  double imagTolerance = 1e-6;
};

struct UResultantResult {
  /// Certified solutions inside the box (enclosure ⊂ box, unique in uniqueBox).
  std::vector<SolutionBox> solutions;
  /// Real candidates in (or near) the box that could not be certified.
  std::vector<std::vector<double>> uncertified;
  /// Bezout number prod d_i and the number of finite roots t found.
  int bezout = 0;
  int finiteRoots = 0;
  /// The f-rows of the Macaulay matrix are rank deficient (extraneous factor
  /// vanishes or the u-resultant is identically zero, e.g. a positive-
  /// dimensional solution set at infinity): no candidates could be computed.
  bool degenerate = false;
};

/// \param[in] f n polynomials in n variables (affine). \param[in] box n intervals.
/// \throws canny::Error on size mismatches.
UResultantResult solveByUResultant(const std::vector<MPoly>& f, const std::vector<Interval>& box,
                                   const UResultantOptions& options = {});

}  // namespace canny::algebra

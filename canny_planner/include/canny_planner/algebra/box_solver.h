#pragma once
/// \file
/// \brief Certified solver for square systems F(x) = 0 on a box: subdivision
/// plus the Krawczyk operator. This is the event solver of the roadmap
/// (DESIGN.md §5 step 2: vertices, critical points of silhouette curves
/// Σ(π12|U), crossings of strata, seed §4.3–4.5) and the numeric counterpart
/// of the u-resultant route of seed §3.4 (Algorithm 3.2).
///
/// Krawczyk operator on a box X with centre m and Y ≈ (mid F'(X))^-1:
///   K(X) = m - Y F(m) + (I - Y F'(X)) (X - m).
/// Every zero of F in X lies in K(X); K(X) ∩ X = ∅ proves X free of zeros;
/// K(X) ⊂ int X proves exactly one zero in X (existence and uniqueness).
///
/// Every box of the input is accounted for: it is excluded (F(X) ∌ 0,
/// K(X) ∩ X = ∅, or the caller's exclusion predicate), holds a certified
/// solution, or is returned as undecided with the reason. Nothing is dropped.

#include <functional>
#include <string>
#include <vector>

#include "canny_planner/algebra/certainty.h"
#include "canny_planner/algebra/interval.h"
#include "canny_planner/algebra/square_system.h"

namespace canny::algebra {

/// Tunable parameters (ranges in brackets).
struct BoxSolverOptions {
  /// Boxes processed before giving up [1, 1e8]; the rest come back undecided.
  long maxBoxes = 200000;
  /// Bisection depth per box [1, 200].
  int maxDepth = 80;
  /// A box narrower than this (in every coordinate, relative to the input
  /// box's widest side) is not split further but returned undecided [0, 1).
  double minRelativeWidth = 1e-13;
  /// Krawczyk refinement steps on a certified box [0, 100].
  int refineIterations = 40;
  /// Stop refining once every side is below this (absolute) [0, inf).
  double refineWidth = 0.0;
};

/// \brief A zero of F proven to exist and to be the only one in uniqueBox.
struct SolutionBox {
  std::vector<Interval> enclosure;   ///< small box containing the zero
  std::vector<Interval> uniqueBox;   ///< box in which the zero is unique
  std::vector<double> point;         ///< centre of enclosure
};

enum class UndecidedReason {
  MinWidth,       ///< too narrow to split, neither excluded nor certified (cluster / singular zero)
  DepthLimit,     ///< maxDepth reached
  BoxBudget,      ///< maxBoxes exhausted before this box was processed
  NearBoundary,   ///< a certified zero whose enclosure straddles the input box boundary
};

const char* toString(UndecidedReason r);

struct UndecidedBox {
  std::vector<Interval> box;
  UndecidedReason reason;
};

struct BoxSolveResult {
  std::vector<SolutionBox> solutions;
  std::vector<UndecidedBox> undecided;
  long boxesProcessed = 0;
  long boxesExcluded = 0;
  /// Proven: `solutions` are all zeros of F in the box; Undecided otherwise.
  Certainty completeness() const {
    return undecided.empty() ? Certainty::Proven : Certainty::Undecided;
  }
};

/// Returns true when a box may be discarded because the caller's extra
/// constraints certainly fail everywhere in it (n intervals).
using BoxExclusion = std::function<bool(const Interval* box)>;

/// \brief All zeros of F in `box` (n = F.dim() intervals, finite).
/// \param[in] exclude optional predicate (may be empty).
/// \throws canny::Error if box.size() != F.dim() or a side is empty/infinite.
/// Complexity: one F and one Jacobian enclosure per processed box, O(n^3)
/// for the preconditioner.
BoxSolveResult solveBox(const SquareSystem& F, const std::vector<Interval>& box,
                        const BoxSolverOptions& options = {},
                        const BoxExclusion& exclude = {});

/// \brief Krawczyk test on one box.
/// \return Proven (exactly one zero in X; *K receives K(X) ∩ X), Refuted
/// (no zero in X) or Undecided. K may be nullptr.
Certainty krawczykTest(const SquareSystem& F, const std::vector<Interval>& X,
                       std::vector<Interval>* K);

}  // namespace canny::algebra

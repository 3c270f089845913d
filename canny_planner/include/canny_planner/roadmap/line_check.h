#pragma once
/// \file
/// \brief The one-dimensional base case (§2.4, §4.5.1 case dim = 1): the exact
/// set S ∩ line along a segment p0 + t (p1 - p0), t in [0, 1]. The roots of each
/// leaf restricted to the segment are isolated with certified univariate
/// interval Newton (monotone pieces) and bisection; the true/false intervals of
/// the leaves are then combined through the min-max tree.

#include <vector>

#include <Eigen/Core>

#include "canny_planner/constraints/min_max_set.h"
#include "canny_planner/roadmap/certainty.h"

namespace canny::roadmap {

struct LineOptions {
  double minWidth = 1e-13;  ///< parameter width below which a piece stays undecided
  int maxPiecesPerLeaf = 4000;
};

/// A maximal parameter interval [t0, t1] certified inside S. Its ends lie
/// within minWidth of a root of leaf0 / leaf1 (invalid LeafId: the segment end).
struct FreeRun {
  double t0 = 0, t1 = 0;
  LeafId leaf0, leaf1;
};

struct LineResult {
  std::vector<FreeRun> free;
  /// Parameter intervals proven outside S.
  std::vector<std::pair<double, double>> blocked;
  /// Parameter intervals neither proven inside nor outside (root enclosures
  /// and tangencies), with an enclosure of rho over each.
  std::vector<std::pair<double, double>> undecided;
  std::vector<algebra::Interval> undecidedRho;
};

/// A parameter interval [t0, t1] of the segment already proven inside S
/// (sign +1) or outside it (-1), e.g. by the localization of a set that the
/// segment lies in. Runs are sorted and do not overlap.
struct KnownRun {
  double t0 = 0, t1 = 0;
  int sign = 0;
};

/// Decomposes the segment p0 -> p1 (dimension() entries each). No group is
/// analysed on the `known` runs; they enter the result with their signs.
LineResult analyzeLine(const constraints::MinMaxSet& set, const Eigen::VectorXd& p0,
                       const Eigen::VectorXd& p1, const LineOptions& opt = {},
                       const std::vector<KnownRun>& known = {});

/// Proven: the closed segment lies in S up to tolerance (rho >= -tol on every
/// undecided piece, proven rho >= 0 elsewhere); Refuted: some point is proven
/// to have rho < -tol; Undecided otherwise.
Certainty segmentInSet(const constraints::MinMaxSet& set, const Eigen::VectorXd& p0,
                       const Eigen::VectorXd& p1, double tol = 1e-9, const LineOptions& opt = {});

/// Certified value of rho over a box: min over groups of max over leaves.
algebra::Interval rhoBound(const constraints::MinMaxSet& set, const algebra::Interval* box);

} // namespace canny::roadmap

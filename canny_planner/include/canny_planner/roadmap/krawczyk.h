#pragma once
/// \file
/// \brief Certified solver for square systems F(x) = 0 over a box: subdivision
/// with interval exclusion plus the Krawczyk operator (unique-solution proofs).
/// Private to the roadmap until algebra/ ships its own solver of this shape.

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/algebra/interval.h"

namespace canny::roadmap {

/// \brief A square system of n equations in n unknowns.
struct SquareSystem {
  int n = 0;
  /// F(x) and its Jacobian (row-major n x n) at a point.
  std::function<void(const double* x, double* F, double* J)> point;
  /// Enclosures of F and of its Jacobian over a box; returns false when no
  /// Jacobian enclosure exists (then only exclusion is possible).
  std::function<bool(const algebra::Interval* X, algebra::Interval* F, algebra::Interval* J)> box;
  /// Enclosures of F alone over a box (optional): a cheaper first test, since
  /// most boxes are excluded by F before a Jacobian enclosure is needed.
  std::function<void(const algebra::Interval* X, algebra::Interval* F)> values;
  /// True when the enclosure of some equation over X excludes 0 (optional;
  /// the first test instead of `values` when given): it may stop at the
  /// first such equation and so skip the enclosures the others need.
  std::function<bool(const algebra::Interval* X)> excludes;
};

struct KrawczykOptions {
  double minWidth = 1e-9;  ///< boxes narrower than this are reported undecided
  int maxBoxes = 200000;   ///< subdivision budget; what is left is undecided
  /// A box without a Jacobian enclosure (no Hessian bounds, or a possible kink
  /// of a piecewise smooth leaf) can only be excluded; below this width it is
  /// reported undecided instead of being split on [0, inf).
  double noJacobianWidth = 0.0;
};

struct CertifiedRoot {
  Eigen::VectorXd x;                    ///< Newton-refined approximation, inside `box`
  std::vector<algebra::Interval> box;   ///< holds exactly one solution (Krawczyk)
};

struct KrawczykResult {
  std::vector<CertifiedRoot> roots;
  std::vector<std::vector<algebra::Interval>> undecided;  ///< boxes not excluded, not proven
  int boxesProcessed = 0;
};

/// Returns true for a box (n intervals) that the caller knows to hold no
/// solution of interest (e.g. outside every region where the stratum can lie).
using BoxExclusion = std::function<bool(const algebra::Interval* X)>;

/// Every solution of F = 0 in X that lies in no excluded box lies in a root
/// box or an undecided box.
KrawczykResult solveSquareSystem(const SquareSystem& sys, const std::vector<algebra::Interval>& X,
                                 const KrawczykOptions& opt = {}, const BoxExclusion& exclude = {});

/// Krawczyk test on one box: true with `root` filled when the box provably
/// holds exactly one solution.
bool krawczykProve(const SquareSystem& sys, const std::vector<algebra::Interval>& X, CertifiedRoot& root);

} // namespace canny::roadmap

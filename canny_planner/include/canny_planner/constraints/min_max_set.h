#pragma once
/// \file
/// \brief The interface between the constraint front end and the roadmap:
/// a closed semi-algebraic set given by smooth functions combined by a
/// depth-two min-max tree (the generalized distance of (5.3)).

#include <string>
#include <vector>

#include "canny_planner/algebra/interval.h"

namespace canny::constraints {

/// \brief S = { x in box : h_k(x) = 0 for all k, rho(x) >= 0 } with
/// rho(x) = min over groups i of ( max over leaves j of g_ij(x) ).
///
/// For a configuration space, a group is one robot/obstacle (or link/link)
/// pair and its leaves are the primitive predicates whose positivity
/// separates the pair: the pair is free iff some leaf is > 0 (max), and the
/// configuration is free iff every pair is free (min). The equalities h_k hold
/// the configuration manifold (c^2 + s^2 = 1 for circle coordinates, |q|^2 = 1
/// for quaternions); for a plain box there are none. Test sets of known
/// topology (balls, tori, shells) implement the same interface.
///
/// Implementations are immutable once built; all methods are const and
/// thread-safe.
class MinMaxSet {
public:
  virtual ~MinMaxSet() = default;

  /// Dimension n of the ambient coordinate space.
  virtual int dimension() const = 0;
  /// Coordinate box, n intervals; the set lies inside it.
  virtual const std::vector<algebra::Interval>& box() const = 0;

  /// Number of equality constraints h_k (manifold charts), always active.
  virtual int numEqualities() const { return 0; }
  virtual int numGroups() const = 0;
  virtual int numLeaves(int group) const = 0;

  /// Leaf value g_ij(x); x has dimension() entries.
  virtual double value(int group, int leaf, const double* x) const = 0;
  /// Gradient of g_ij at x into grad (dimension() entries).
  virtual void gradient(int group, int leaf, const double* x, double* grad) const = 0;
  /// Hessian of g_ij at x, row-major dimension() x dimension().
  virtual void hessian(int group, int leaf, const double* x, double* hess) const = 0;
  /// Certified enclosure of g_ij over a box (dimension() intervals).
  virtual algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const = 0;
  /// Certified enclosure of the gradient of g_ij over a box into grad.
  virtual void gradientBound(int group, int leaf, const algebra::Interval* box,
                             algebra::Interval* grad) const = 0;

  /// Enclosures of every leaf of a group over a box into out (numLeaves(group)
  /// intervals), each containing bound(group, j, box). Implementations share
  /// work between the leaves of a group; the default calls bound() per leaf.
  virtual void groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const;

  /// True when hessianBound() gives finite enclosures (somewhere).
  virtual bool providesHessianBounds() const { return false; }
  /// Certified enclosure of the Hessian of g_ij over a box, row-major
  /// dimension() x dimension(), valid where g_ij is C^2 on the whole box; a
  /// leaf that may have a kink in the box (piecewise smooth) must return
  /// entire intervals there. The default returns entire intervals.
  virtual void hessianBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* hess) const;

  /// \name Smooth pieces of piecewise smooth leaves
  /// A leaf built as a min/max combination of smooth functions equals one of
  /// them at every point. Those functions are the group's pieces (numbered
  /// per group; a function shared by several leaves is one piece). The
  /// roadmap stratifies by pieces, so every curve and event system it solves
  /// is smooth; corners of a leaf are points where two of its pieces tie.
  /// For a set of smooth leaves the pieces are the leaves themselves (the
  /// defaults below: piece j of a group is leaf j).
  ///@{
  virtual int numPieces(int group) const { return numLeaves(group); }
  /// Pieces that may equal the value of `leaf` somewhere in the box (sorted,
  /// unique; a superset is allowed, a missing piece is not). A piece whose
  /// enclosure over the box is exactly zero (a contact that holds on an open
  /// set, so it bounds no curve) is left out and sets *degenerate.
  virtual void candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                               bool* degenerate = nullptr) const;
  virtual double pieceValue(int group, int piece, const double* x) const { return value(group, piece, x); }
  virtual void pieceGradient(int group, int piece, const double* x, double* grad) const {
    gradient(group, piece, x, grad);
  }
  virtual void pieceHessian(int group, int piece, const double* x, double* hess) const {
    hessian(group, piece, x, hess);
  }
  virtual algebra::Interval pieceBound(int group, int piece, const algebra::Interval* box) const {
    return bound(group, piece, box);
  }
  virtual void pieceGradientBound(int group, int piece, const algebra::Interval* box, algebra::Interval* grad) const {
    gradientBound(group, piece, box, grad);
  }
  /// Hessian enclosure of a piece (finite wherever providesHessianBounds()).
  virtual void pieceHessianBound(int group, int piece, const algebra::Interval* box, algebra::Interval* hess) const {
    hessianBound(group, piece, box, hess);
  }
  virtual std::string pieceName(int group, int piece) const { return leafName(group, piece); }
  ///@}

  /// Equality k: value, gradient, enclosure (no-ops when numEqualities() == 0).
  virtual double equalityValue(int k, const double* x) const { return 0.0; }
  virtual void equalityGradient(int k, const double* x, double* grad) const {}
  virtual void equalityHessian(int k, const double* x, double* hess) const {}
  virtual algebra::Interval equalityBound(int k, const algebra::Interval* box) const;
  virtual void equalityGradientBound(int k, const algebra::Interval* box,
                                     algebra::Interval* grad) const {}

  /// Groups that can matter inside a box (broad phase): every group whose
  /// leaf maximum could be <= 0 somewhere in the box. The default returns all.
  virtual void candidateGroups(const algebra::Interval* box, std::vector<int>& out) const;

  /// Human-readable name of a leaf for reports ("link2/obstacle box_3: type A v4-f2").
  virtual std::string leafName(int group, int leaf) const;
};

} // namespace canny::constraints

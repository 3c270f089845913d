#pragma once
/// \file
/// \brief A set whose circle coordinates are charted by one angle coordinate
/// each: the (x, y, c, s) of a planar joint, with c^2 + s^2 = 1, becomes
/// (x, y, v), so that a 3-DOF SE(2) robot has the three coordinates the cell
/// decomposition works in.

#include <memory>
#include <utility>
#include <vector>

#include "canny_planner/constraints/min_max_set.h"

namespace canny::roadmap {

/// \brief The quarter-angle parametrization of the circle: v = tan(theta/4)
/// on [-1, 1] covers theta in [-pi, pi] once, with
///   c(v) = ((1 - v^2)^2 - 4 v^2) / (1 + v^2)^2 = cos theta,
///   s(v) = 4 v (1 - v^2) / (1 + v^2)^2       = sin theta,
/// rational with a denominator that never vanishes, and theta'(v) =
/// 4 / (1 + v^2) within a factor 2 of constant. The ends v = -1 and v = 1 are
/// the same point (c, s) = (-1, 0): the chart's seam.
struct CircleChart {
  static double c(double v);
  static double s(double v);
  /// First and second derivatives of c and s.
  static void derivatives(double v, double& dc, double& ds, double& ddc, double& dds);
  /// Certified ranges of c and s over v: the endpoint values (enclosed) and
  /// the interior extrema (c = 1 at v = 0, c = -1 at |v| = 1, s = +-1 at
  /// |v| = tan(pi/8)); [-1, 1] for v reaching beyond |v| = 1.5.
  static algebra::Interval c(const algebra::Interval& v);
  static algebra::Interval s(const algebra::Interval& v);
  /// Enclosures of c'(v) = -4 s / (1 + v^2) and s'(v) = 4 c / (1 + v^2) over v.
  static algebra::Interval dc(const algebra::Interval& v);
  static algebra::Interval ds(const algebra::Interval& v);
  /// v of the angle of (c, s) (atan2), in (-1, 1].
  static double fromCircle(double c, double s);
};

/// \brief S in coordinates where each listed circle (c, s) of the base, an
/// equality c^2 + s^2 = 1, is one coordinate v of CircleChart, at the place
/// of c (s is dropped; the other coordinates keep their order). The set has
/// no equalities: the base's must be exactly the listed circles. Values,
/// derivatives (chain rule) and enclosures (the base's over the image box,
/// CircleChart's ranges) are the base's composed with the chart; a mapped box
/// passes on as the base's mapped box whose map rows of c and s are the
/// enclosures of c' and s' over the hull times the row of v (a mean-value
/// form), so a base's centred forms apply where it has them (the Constraints
/// of a planar joint have none: they bound over the hull). Each v axis is
/// periodic().
class AngleChartSet final : public constraints::ChartedSet {
public:
  /// `circles`: base coordinate pairs (c, s).
  /// \throws canny::Error for a null base, pairs out of range or repeated,
  ///         or base equalities other than the circles (their count).
  AngleChartSet(std::shared_ptr<const constraints::MinMaxSet> base, std::vector<std::pair<int, int>> circles);

  const constraints::MinMaxSet& base() const { return *base_; }
  int baseDimension() const override { return nb_; }
  std::vector<double> toBase(const std::vector<double>& x) const override;
  std::vector<double> fromBase(const std::vector<double>& b) const override;
  bool periodic(int axis) const override { return circleOf_.at(axis) >= 0; }
  int baseAxis(int axis) const override { return circleOf_.at(axis) >= 0 ? -1 : baseOf_.at(axis); }

  int dimension() const override { return n_; }
  const std::vector<algebra::Interval>& box() const override { return box_; }
  int numGroups() const override { return base_->numGroups(); }
  int numLeaves(int group) const override { return base_->numLeaves(group); }
  double value(int group, int leaf, const double* x) const override;
  double rhoAt(const double* x) const override;
  void gradient(int group, int leaf, const double* x, double* grad) const override;
  void hessian(int group, int leaf, const double* x, double* hess) const override;
  algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const override;
  void gradientBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* grad) const override;
  void groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const override;
  int numPieces(int group) const override { return base_->numPieces(group); }
  void candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                       bool* degenerate = nullptr) const override;
  double pieceValue(int group, int piece, const double* x) const override;
  void pieceGradient(int group, int piece, const double* x, double* grad) const override;
  void pieceHessian(int group, int piece, const double* x, double* hess) const override;
  algebra::Interval pieceBound(int group, int piece, const algebra::Interval* box) const override;
  void pieceGradientBound(int group, int piece, const algebra::Interval* box, algebra::Interval* grad) const override;
  std::string pieceName(int group, int piece) const override { return base_->pieceName(group, piece); }
  bool pieceSigned(int group, int piece) const override { return base_->pieceSigned(group, piece); }
  void groupBoundsMapped(int group, const constraints::MappedBox& b, algebra::Interval* out) const override;
  algebra::Interval boundMapped(int group, int leaf, const constraints::MappedBox& b) const override;
  algebra::Interval pieceBoundMapped(int group, int piece, const constraints::MappedBox& b) const override;
  void maximalLeaves(int group, const algebra::Interval* box, std::vector<int>& leaves) const override;
  bool canVanishTogether(int group, int p, int q, const algebra::Interval* box) const override;
  void candidateGroups(const algebra::Interval* box, std::vector<int>& out) const override;
  bool provenOverlap(int group, const algebra::Interval* box) const override;
  std::string leafName(int group, int leaf) const override { return base_->leafName(group, leaf); }

private:
  std::vector<double> lift(const double* x) const;
  std::vector<algebra::Interval> lift(const algebra::Interval* box) const;
  /// A mapped box of this set's coordinates as the base's (vectors held here).
  using Mapped = constraints::HeldMappedBox;
  Mapped mapped(const constraints::MappedBox& b) const;
  /// Derivatives at x from the base's gradient gb (and Hessian hb, when
  /// hess is not null) at lift(x).
  void compose(const double* x, const double* gb, const double* hb, double* grad, double* hess) const;
  void composeBound(const algebra::Interval* box, const algebra::Interval* gb, algebra::Interval* grad) const;
  /// The chain rule over one of the base's derivatives of leaf or piece j
  /// (gradient / hessian, or their piece forms; gradient bounds).
  using PointDerivative = void (constraints::MinMaxSet::*)(int, int, const double*, double*) const;
  using BoxDerivative = void (constraints::MinMaxSet::*)(int, int, const algebra::Interval*, algebra::Interval*) const;
  void gradientVia(PointDerivative g, int group, int j, const double* x, double* grad) const;
  void hessianVia(PointDerivative g, PointDerivative h, int group, int j, const double* x, double* hess) const;
  void gradientBoundVia(BoxDerivative g, int group, int j, const algebra::Interval* box, algebra::Interval* grad) const;

  std::shared_ptr<const constraints::MinMaxSet> base_;
  std::vector<std::pair<int, int>> circles_;
  int n_ = 0, nb_ = 0;
  std::vector<int> baseOf_;    ///< per coordinate: its base coordinate (c for an angle)
  std::vector<int> circleOf_;  ///< per coordinate: its circle, -1 for a plain one
  std::vector<algebra::Interval> box_;
};

} // namespace canny::roadmap

#pragma once
/// \file
/// \brief Adapters that present a MinMaxSet in other coordinates: a generic
/// rotation (general position, §4.3-4.4: almost every linear map is one-generic)
/// and a slice x1 = c (the recursion of (4.19) and Algorithm 4.5).

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/constraints/min_max_set.h"

namespace canny::roadmap {

/// \brief Enclosure of M * X for a double matrix and an interval vector (outward rounded).
std::vector<algebra::Interval> multiplyEnclose(const Eigen::MatrixXd& M, const algebra::Interval* X);

/// \brief Orthogonal matrix drawn reproducibly from seed (QR of a Gaussian matrix).
Eigen::MatrixXd genericRotation(int n, std::uint64_t seed);

/// \brief y = Q x: the set { y : Q^T y in S } with the base box's faces added as
/// leaves (one group each, x_i - lo_i >= 0 and hi_i - x_i >= 0), so the rotated
/// set is S itself, closed and bounded, and its box is an enclosure of Q * box.
/// Q is any invertible matrix; the inverse map used is exactly Qinv = Q^T as
/// given, so what is decided for the rotated set holds for S.
class RotatedSet : public constraints::MinMaxSet {
public:
  RotatedSet(std::shared_ptr<const constraints::MinMaxSet> base, Eigen::MatrixXd Q);

  int dimension() const override { return n_; }
  const std::vector<algebra::Interval>& box() const override { return box_; }
  int numGroups() const override { return base_->numGroups() + 2 * n_; }
  int numLeaves(int group) const override;
  double value(int group, int leaf, const double* y) const override;
  void gradient(int group, int leaf, const double* y, double* grad) const override;
  void hessian(int group, int leaf, const double* y, double* hess) const override;
  algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const override;
  void gradientBound(int group, int leaf, const algebra::Interval* box,
                     algebra::Interval* grad) const override;
  void groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const override;
  bool providesHessianBounds() const override { return base_->providesHessianBounds(); }
  void hessianBound(int group, int leaf, const algebra::Interval* box,
                    algebra::Interval* hess) const override;
  void candidateGroups(const algebra::Interval* box, std::vector<int>& out) const override;
  void maximalLeaves(int group, const algebra::Interval* box, std::vector<int>& leaves) const override;
  bool canVanishTogether(int group, int p, int q, const algebra::Interval* box) const override;
  bool contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const override;
  std::string leafName(int group, int leaf) const override;
  int numPieces(int group) const override;
  void candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                       bool* degenerate = nullptr) const override;
  double pieceValue(int group, int piece, const double* x) const override;
  void pieceGradient(int group, int piece, const double* x, double* grad) const override;
  void pieceHessian(int group, int piece, const double* x, double* hess) const override;
  algebra::Interval pieceBound(int group, int piece, const algebra::Interval* box) const override;
  void pieceGradientBound(int group, int piece, const algebra::Interval* box, algebra::Interval* grad) const override;
  void pieceHessianBound(int group, int piece, const algebra::Interval* box, algebra::Interval* hess) const override;
  bool providesThirdBounds() const override { return base_->providesThirdBounds(); }
  bool pieceThirdBound(int group, int piece, const algebra::Interval* box, const algebra::Interval* dir,
                       algebra::Interval* out) const override;
  bool pieceThird(int group, int piece, const double* x, const double* dir, double* out) const override;
  /// In dimension 3, for a base direction along a coordinate k: the normal
  /// (Q e_i) x (Q e_j) of the image of the other two coordinates, which holds
  /// every gradient (y = Q x, gradients in y are Q times those in x).
  bool pieceFlatDirection(int group, int piece, algebra::Interval* dir) const override;
  std::string pieceName(int group, int piece) const override;
  /// The base's groups as they are; the added box faces are not signed.
  bool pieceSigned(int group, int piece) const override {
    return group < base_->numGroups() && base_->pieceSigned(group, piece);
  }

  /// True when the base set supplies Hessian enclosures.
  bool hasHessianBounds() const { return base_->providesHessianBounds(); }
  Eigen::VectorXd toBase(const Eigen::VectorXd& y) const { return Qt_ * y; }
  Eigen::VectorXd fromBase(const Eigen::VectorXd& x) const { return Q_ * x; }
  const Eigen::MatrixXd& rotation() const { return Q_; }

private:
  std::vector<algebra::Interval> baseBox(const algebra::Interval* box) const;
  /// A box of y as the base set's mapped box x = Q^T y (its hull and centre held here).
  struct Mapped {
    std::vector<algebra::Interval> hull, centre;
    std::vector<double> radius;
    constraints::MappedBox box;  ///< points into the vectors above (moves keep them)
    Mapped() = default;
    Mapped(Mapped&&) = default;
    Mapped(const Mapped&) = delete;
    Mapped& operator=(const Mapped&) = delete;
  };
  Mapped mapped(const algebra::Interval* box) const;
  bool isFace(int group) const { return group >= base_->numGroups(); }
  void faceGradient(int group, double* grad) const;
  void faceGradientBound(int group, algebra::Interval* grad) const;
  void rotateHessian(const double* Hx, double* hess) const;
  void rotateGradientBound(const algebra::Interval* gx, algebra::Interval* grad) const;
  void rotateHessianBound(const algebra::Interval* Hx, algebra::Interval* hess) const;

  std::shared_ptr<const constraints::MinMaxSet> base_;
  int n_;
  Eigen::MatrixXd Q_, Qt_;
  std::vector<algebra::Interval> qtRows_;  ///< Q^T row-major (MappedBox::map)
  std::vector<algebra::Interval> box_;
};

/// \brief The slice S ∩ {x1 = c} in coordinates (x2, ..., xn). Keeps its parent alive.
class SliceSet : public constraints::MinMaxSet {
public:
  SliceSet(std::shared_ptr<const constraints::MinMaxSet> parent, double c);

  int dimension() const override { return n_; }
  const std::vector<algebra::Interval>& box() const override { return box_; }
  int numEqualities() const override { return parent_->numEqualities(); }
  int numGroups() const override { return parent_->numGroups(); }
  int numLeaves(int group) const override { return parent_->numLeaves(group); }
  double value(int group, int leaf, const double* x) const override;
  void gradient(int group, int leaf, const double* x, double* grad) const override;
  void hessian(int group, int leaf, const double* x, double* hess) const override;
  algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const override;
  void gradientBound(int group, int leaf, const algebra::Interval* box,
                     algebra::Interval* grad) const override;
  void groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const override;
  bool providesHessianBounds() const override { return parent_->providesHessianBounds(); }
  void hessianBound(int group, int leaf, const algebra::Interval* box,
                    algebra::Interval* hess) const override;
  void maximalLeaves(int group, const algebra::Interval* box, std::vector<int>& leaves) const override;
  bool canVanishTogether(int group, int p, int q, const algebra::Interval* box) const override;
  bool contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const override;
  void candidateGroups(const algebra::Interval* box, std::vector<int>& out) const override;
  std::string leafName(int group, int leaf) const override { return parent_->leafName(group, leaf); }
  int numPieces(int group) const override { return parent_->numPieces(group); }
  void candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                       bool* degenerate = nullptr) const override;
  double pieceValue(int group, int piece, const double* x) const override;
  void pieceGradient(int group, int piece, const double* x, double* grad) const override;
  void pieceHessian(int group, int piece, const double* x, double* hess) const override;
  algebra::Interval pieceBound(int group, int piece, const algebra::Interval* box) const override;
  void pieceGradientBound(int group, int piece, const algebra::Interval* box, algebra::Interval* grad) const override;
  void pieceHessianBound(int group, int piece, const algebra::Interval* box, algebra::Interval* hess) const override;
  bool providesThirdBounds() const override { return parent_->providesThirdBounds(); }
  bool pieceThirdBound(int group, int piece, const algebra::Interval* box, const algebra::Interval* dir,
                       algebra::Interval* out) const override;
  bool pieceThird(int group, int piece, const double* x, const double* dir, double* out) const override;
  std::string pieceName(int group, int piece) const override { return parent_->pieceName(group, piece); }
  bool pieceSigned(int group, int piece) const override { return parent_->pieceSigned(group, piece); }

  double value() const { return c_; }
  bool hasHessianBounds() const { return parent_->providesHessianBounds(); }

private:
  std::vector<double> lift(const double* x) const;
  std::vector<algebra::Interval> lift(const algebra::Interval* box) const;
  template <class T>
  void restrictHessian(const T* h, T* hess) const;

  std::shared_ptr<const constraints::MinMaxSet> parent_;
  double c_;
  int n_;
  std::vector<algebra::Interval> box_;
};


/// \brief The chart u = 2 v / (1 - v^2) (the tangent's double-angle formula:
/// for u = tan(theta/2), v = tan(theta/4)) on [-k, k], continued beyond the
/// knot k < 1 by its second-order Taylor polynomial at +-k. The continuation
/// is C^2, increasing, and finite on the whole line, so bounds over boxes that
/// reach past the pole |v| = 1 stay finite (the roadmap's rotated boxes and
/// slice lines do; their parts outside the set's box are excluded by its
/// faces, whatever the chart gives there). Point values and certified
/// enclosures of u, u', u'' and u''' (value, slope, curvature, third).
class QuarterChart {
public:
  explicit QuarterChart(double knot = 0.99);
  double knot() const { return k_; }
  double value(double v) const;
  double slope(double v) const;
  double curvature(double v) const;
  /// The third derivative: 0 beyond the knot, where the continuation is
  /// quadratic; over an interval reaching the knot, both sides are enclosed.
  double third(double v) const;
  algebra::Interval value(const algebra::Interval& v) const;
  algebra::Interval slope(const algebra::Interval& v) const;
  algebra::Interval curvature(const algebra::Interval& v) const;
  algebra::Interval third(const algebra::Interval& v) const;
  /// v = u / (1 + sqrt(1 + u^2)), the inverse on (-1, 1) (|u| within the knot's image).
  static double inverse(double u) { return u / (1.0 + std::sqrt(1.0 + u * u)); }

private:
  /// Enclosures at one point (of the formula within the knot, of the continuation beyond).
  algebra::Interval valueAt(double x) const;
  algebra::Interval slopeAt(double x) const;
  algebra::Interval curvatureAt(double x) const;
  /// Enclosure number `what` (value, slope, curvature, third) over v, and the same remembered.
  algebra::Interval enclose(int what, const algebra::Interval& v) const;
  algebra::Interval remembered(int what, const algebra::Interval& v) const;
  double k_;
  double P_, D_, C_;                 ///< u, u', u'' at the knot (rounded)
  algebra::Interval Pi_, Di_, Ci_;   ///< their enclosures
};

/// \brief The set in a narrower chart: each selected coordinate u is replaced
/// by v through QuarterChart (u = 2 v / (1 - v^2) on the set's box). Over a
/// joint range of +-3 rad, u = tan(theta/2) spans [-14, 14] and its derivative
/// in theta varies by a factor of 200; v spans [-0.93, 0.93] and its
/// derivative varies by 1.9, so equal boxes of v are nearly equal in angle.
/// Values, derivatives and enclosures are those of the base set composed with
/// the chart (chain rule; boxes mapped by the chart's monotone enclosure). A
/// mapped box passes on as a mapped box whose map is the given map times the
/// enclosure of the chart's slope over the hull (a mean-value form), so the
/// base set's centred forms still apply.
///
/// The box of v is rounded outward: its image contains the base box, so the
/// set here contains the base set's image, and a "no path" proven here holds
/// for the base set. The knot lies halfway between the box and the pole.
/// toBase() and fromBase() convert points.
class QuarterAngleSet : public constraints::MinMaxSet {
public:
  /// \throws canny::Error for a size mismatch, equalities, or a selected
  ///         coordinate whose range is not chartable().
  QuarterAngleSet(std::shared_ptr<const constraints::MinMaxSet> base, std::vector<bool> charted);

  /// The widest |v| a charted coordinate may reach (a joint range within about
  /// +-3.1376 rad of the tan-half chart's centre): the knot lies halfway
  /// between it and the pole.
  static constexpr double kMaxEdge = 0.998;
  /// Whether a coordinate range (of u) can be charted: finite, with |v| <= kMaxEdge.
  static bool chartable(const algebra::Interval& range);

  const QuarterChart& chart() const { return chart_; }

  Eigen::VectorXd toBase(const Eigen::VectorXd& v) const;
  Eigen::VectorXd fromBase(const Eigen::VectorXd& u) const;
  const std::vector<bool>& charted() const { return charted_; }

  int dimension() const override { return n_; }
  const std::vector<algebra::Interval>& box() const override { return box_; }
  int numGroups() const override { return base_->numGroups(); }
  int numLeaves(int group) const override { return base_->numLeaves(group); }
  double value(int group, int leaf, const double* v) const override;
  void gradient(int group, int leaf, const double* v, double* grad) const override;
  void hessian(int group, int leaf, const double* v, double* hess) const override;
  algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const override;
  void gradientBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* grad) const override;
  void groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const override;
  bool providesHessianBounds() const override { return base_->providesHessianBounds(); }
  void hessianBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* hess) const override;
  int numPieces(int group) const override { return base_->numPieces(group); }
  void candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                       bool* degenerate = nullptr) const override;
  double pieceValue(int group, int piece, const double* v) const override;
  void pieceGradient(int group, int piece, const double* v, double* grad) const override;
  void pieceHessian(int group, int piece, const double* v, double* hess) const override;
  algebra::Interval pieceBound(int group, int piece, const algebra::Interval* box) const override;
  void pieceGradientBound(int group, int piece, const algebra::Interval* box, algebra::Interval* grad) const override;
  void pieceHessianBound(int group, int piece, const algebra::Interval* box, algebra::Interval* hess) const override;
  bool providesThirdBounds() const override { return base_->providesThirdBounds(); }
  bool pieceThirdBound(int group, int piece, const algebra::Interval* box, const algebra::Interval* dir,
                       algebra::Interval* out) const override;
  bool pieceThird(int group, int piece, const double* x, const double* dir, double* out) const override;
  /// The chart acts per coordinate: a coordinate direction stays one.
  bool pieceFlatDirection(int group, int piece, algebra::Interval* dir) const override;
  std::string pieceName(int group, int piece) const override { return base_->pieceName(group, piece); }
  bool pieceSigned(int group, int piece) const override { return base_->pieceSigned(group, piece); }
  void groupBoundsMapped(int group, const constraints::MappedBox& b, algebra::Interval* out) const override;
  algebra::Interval boundMapped(int group, int leaf, const constraints::MappedBox& b) const override;
  algebra::Interval pieceBoundMapped(int group, int piece, const constraints::MappedBox& b) const override;
  void candidatePiecesMapped(int group, int leaf, const constraints::MappedBox& b, std::vector<int>& out,
                             bool* degenerate = nullptr) const override;
  void maximalLeavesMapped(int group, const constraints::MappedBox& b, std::vector<int>& leaves) const override;
  bool canVanishTogetherMapped(int group, int p, int q, const constraints::MappedBox& b) const override;
  void maximalLeaves(int group, const algebra::Interval* box, std::vector<int>& leaves) const override;
  bool canVanishTogether(int group, int p, int q, const algebra::Interval* box) const override;
  bool contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const override {
    return base_->contactCurves(group, p, q, out);
  }
  void candidateGroups(const algebra::Interval* box, std::vector<int>& out) const override;
  std::string leafName(int group, int leaf) const override { return base_->leafName(group, leaf); }

private:
  std::vector<algebra::Interval> baseBox(const algebra::Interval* box) const;
  /// A mapped box of v as the base set's mapped box (vectors held here).
  using Mapped = constraints::HeldMappedBox;
  Mapped mapped(const constraints::MappedBox& b) const;
  /// Point derivatives: the base's at u(v), composed (grad only when hess is null).
  void compose(const double* v, const double* gu, const double* hu, double* grad, double* hess) const;
  void composeBound(const algebra::Interval* box, const algebra::Interval* gu, const algebra::Interval* hu,
                    algebra::Interval* grad, algebra::Interval* hess) const;

  std::shared_ptr<const constraints::MinMaxSet> base_;
  std::vector<bool> charted_;
  int n_;
  std::vector<algebra::Interval> box_;
  QuarterChart chart_;
};

} // namespace canny::roadmap

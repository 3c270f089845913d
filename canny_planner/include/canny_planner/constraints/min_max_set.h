#pragma once
/// \file
/// \brief The interface between the constraint front end and the roadmap:
/// a closed semi-algebraic set given by smooth functions combined by a
/// depth-two min-max tree (the generalized distance of (5.3)).

#include <cstdint>
#include <string>
#include <vector>

#include "canny_planner/algebra/interval.h"

namespace canny::constraints {

/// \brief The image of a box Y of other coordinates under a map into a set's
/// coordinates, in mean-value form: every image point is x = c + M (y - mid Y)
/// for some matrix M in the enclosure `map`. `hull` (n intervals) encloses
/// the image, `centre` (n intervals) encloses c, the image of mid Y; `map`
/// (n x k intervals, row-major) encloses M, and `radius` holds the k
/// half-widths of Y, rounded up. For an affine map (a rotation) M is a point
/// matrix; for a non-linear one (a chart composed with a rotation) it encloses
/// the map's Jacobian over Y. A set can bound a smooth function f over the
/// image by the centred form f(c) + sum_k (grad f . M)_k [-r_k, r_k] with the
/// gradient enclosed over the hull; unlike an enclosure over the hull, it does
/// not grow with the wrapping of a rotated box (a box of y maps to a tilted
/// box of x, up to sqrt(n) times wider per coordinate when enclosed
/// axis-aligned).
struct MappedBox {
  const algebra::Interval* hull = nullptr;
  const algebra::Interval* centre = nullptr;
  const algebra::Interval* map = nullptr;
  const double* radius = nullptr;
  int k = 0;
  /// The box as a cache key (n = the set's dimension): hull and centre
  /// endpoints, and with `withMap` the map and the half-widths too.
  void key(int n, bool withMap, std::vector<double>& out) const;
};

/// The half-width of x about c (a point interval inside x), rounded up.
double radiusAbout(const algebra::Interval& x, const algebra::Interval& c);

/// A box of a set's own coordinates as a mapped box: the identity map about
/// its midpoint, so that a set's centred forms (and the dominance tests they
/// allow) apply to plain boxes. Holds the storage `box` points into.
struct OwnMappedBox {
  std::vector<algebra::Interval> centre, map;
  std::vector<double> radius;
  MappedBox box;
  OwnMappedBox(const algebra::Interval* x, int n);
  OwnMappedBox(const OwnMappedBox&) = delete;
  OwnMappedBox& operator=(const OwnMappedBox&) = delete;
};

/// A mapped box with the vectors it points into, for adapters that pass a
/// mapped box on in their base set's coordinates (a chart, QuarterAngleSet,
/// AngleChartSet). Moves keep the pointers valid; copies are not allowed.
struct HeldMappedBox {
  std::vector<algebra::Interval> hull, centre, map;
  MappedBox box;
  HeldMappedBox() = default;
  HeldMappedBox(HeldMappedBox&&) = default;
  HeldMappedBox(const HeldMappedBox&) = delete;
  HeldMappedBox& operator=(const HeldMappedBox&) = delete;
  /// Points `box` at hull, centre and map, with the given half-widths.
  void bind(const double* radius, int k) {
    box.hull = hull.data();
    box.centre = centre.data();
    box.map = map.data();
    box.radius = radius;
    box.k = k;
  }
};

/// Enclosures of every piece of one group over one mapped box, with each
/// piece's value at the centre and its slopes along the box's k directions:
/// the per-thread table a set keeps for the group and box it was last asked
/// about (PrismForm, Constraints).
struct MappedPieceTable {
  std::uint64_t owner = 0;  ///< the set's instance number
  int group = -1;
  std::vector<double> key;  ///< MappedBox::key with the map
  std::vector<algebra::Interval> bounds, centres, slopes;  ///< per piece; slopes: k per piece
  std::vector<double> radius;
  int k = 0;
  /// Whether it is the table of `group` of set `owner` over `b` (n: the
  /// set's dimension); if not and `claim`, it is made ready to become that
  /// table: `pieces` entries to be filled (centres and slopes entire), and
  /// no owner until the caller, once it has filled them, sets `owner` (so a
  /// fill that throws leaves no table behind).
  bool holds(std::uint64_t owner, int group, const MappedBox& b, int n, bool claim, int pieces);
  /// Piece p exceeds piece q throughout the box (their bounds, or the
  /// centred form of p - q).
  bool above(int p, int q) const;
};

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
  /// rho(x) in floating point (min over groups of max over leaves of
  /// value(), over the groups candidateGroups() keeps at the point; +inf
  /// when it keeps none); sets that evaluate every group at once override it.
  virtual double rhoAt(const double* x) const;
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
  /// Whether the group's leaves may take this piece with either sign (a leaf's
  /// value then is +pieceValue or -pieceValue at a point: the type-C edge
  /// pairs of Constraints). Sets whose leaves take their pieces as they are:
  /// false.
  virtual bool pieceSigned(int group, int piece) const { return false; }
  /// True when pieceThirdBound() gives enclosures (the Jacobians of the
  /// roadmap's fold systems, whose equations hold second derivatives).
  virtual bool providesThirdBounds() const { return false; }
  /// Enclosure over the box of the gradient of the piece's second derivative
  /// along d, out[i] = sum_ab d^3 p / (dx_a dx_b dx_i) d_a d_b, valid for every
  /// direction d in the interval vector dir. False (out untouched) when the
  /// set gives none.
  virtual bool pieceThirdBound(int group, int piece, const algebra::Interval* box, const algebra::Interval* dir,
                               algebra::Interval* out) const {
    return false;
  }
  /// The same at a point and a direction (for Newton steps). False when the set gives none.
  virtual bool pieceThird(int group, int piece, const double* x, const double* dir, double* out) const {
    return false;
  }
  /// An enclosure (dimension() intervals) of a nonzero multiple of a
  /// direction along which the piece is constant everywhere (so every
  /// gradient of the piece and of its derivatives is orthogonal to it), or
  /// false when none is known.
  virtual bool pieceFlatDirection(int group, int piece, algebra::Interval* dir) const { return false; }
  ///@}

  /// \name Bounds over a mapped box (MappedBox)
  /// The same contracts as groupBounds(), bound(), pieceBound() and
  /// candidatePieces(), over the image of the mapped box. The defaults use its
  /// hull; sets with centred forms (cheap gradient enclosures) override them.
  ///@{
  virtual void groupBoundsMapped(int group, const MappedBox& b, algebra::Interval* out) const {
    groupBounds(group, b.hull, out);
  }
  virtual algebra::Interval boundMapped(int group, int leaf, const MappedBox& b) const {
    return bound(group, leaf, b.hull);
  }
  virtual algebra::Interval pieceBoundMapped(int group, int piece, const MappedBox& b) const {
    return pieceBound(group, piece, b.hull);
  }
  virtual void candidatePiecesMapped(int group, int leaf, const MappedBox& b, std::vector<int>& out,
                                     bool* degenerate = nullptr) const {
    candidatePieces(group, leaf, b.hull, out, degenerate);
  }
  virtual void maximalLeavesMapped(int group, const MappedBox& b, std::vector<int>& leaves) const {
    maximalLeaves(group, b.hull, leaves);
  }
  virtual bool canVanishTogetherMapped(int group, int p, int q, const MappedBox& b) const {
    return canVanishTogether(group, p, q, b.hull);
  }
  ///@}

  /// Removes from `leaves` (leaves of a group) those that lie below another
  /// leaf of the list throughout the box, so never are the group's maximum
  /// there; what is left keeps its order and still has the group's value as
  /// its maximum. A refinement beyond comparing the leaves' bounds, which the
  /// caller does; the default removes nothing.
  virtual void maximalLeaves(int group, const algebra::Interval* box, std::vector<int>& leaves) const {}
  /// False only when pieces p and q of a group cannot both vanish anywhere in
  /// the box (p - q keeps a sign there). The default does not decide (true).
  virtual bool canVanishTogether(int group, int p, int q, const algebra::Interval* box) const { return true; }

  /// \brief A curve along which several pieces of a group vanish together
  /// (for polygons: a vertex on a vertex, or an edge along an edge).
  struct ContactCurve {
    int p = -1, q = -1;       ///< two pieces whose common zero set is exactly the curve
    std::vector<int> pieces;  ///< every piece that vanishes at every point of it (p and q among them)
  };
  /// The common zero set of pieces p and q of a group as a union of contact
  /// curves, where the set knows it exactly (in real arithmetic on its own
  /// data, not up to rounding); false when it knows nothing (the default).
  virtual bool contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const { return false; }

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

  /// True only when every point of the box makes the group's pair overlap
  /// (its leaves all below 0 there), proven otherwise than by the leaves'
  /// bounds (a witness point of one piece inside the other): a box can then
  /// be blocked where the leaves' enclosures, which lose the dependence
  /// between a leaf's pieces, decide nothing. The default proves nothing.
  virtual bool provenOverlap(int group, const algebra::Interval* box) const { return false; }

  /// Whether the box's two faces normal to `axis` hold the same points (the
  /// seam of an angle chart, ChartedSet): a path may leave through one and
  /// come back through the other, so a slice normal to it separates nothing
  /// and cells on its two faces are neighbours. False by default.
  virtual bool periodic(int axis) const { return false; }
};

/// \brief A set presented in a chart of another set's coordinates (its base):
/// the same points, in coordinates that suit a planner better (an angle as one
/// coordinate instead of a circle's two with their equality). Points map both
/// ways; toBase(fromBase(b)) is b up to rounding, and the two faces of a
/// periodic() axis map to the same base points.
class ChartedSet : public MinMaxSet {
public:
  /// Dimension of the base's coordinates.
  virtual int baseDimension() const = 0;
  /// The base point of a point of this set's coordinates (dimension() entries).
  virtual std::vector<double> toBase(const std::vector<double>& x) const = 0;
  /// This set's coordinates of a base point (baseDimension() entries).
  virtual std::vector<double> fromBase(const std::vector<double>& base) const = 0;
  /// The base coordinate this coordinate equals, or -1 when it is charted.
  virtual int baseAxis(int axis) const = 0;
};

} // namespace canny::constraints

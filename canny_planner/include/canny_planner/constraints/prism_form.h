#pragma once
/// \file
/// \brief The exact planar form of a configuration space whose robot moves in
/// the horizontal plane among vertical prisms (the polygonal case of thesis
/// §2.1 and figure 1.1, written over the 3-D pieces of constraints::Constraints).
///
/// When every movable body turns only about the vertical axis and translates
/// only horizontally, and every piece involved is a prism along z (faces
/// vertical or horizontal, the top cap straight above the bottom one), two
/// pieces overlap exactly when their height ranges overlap (a constant) and
/// their horizontal cross-sections overlap. Two convex polygons are apart iff
/// some edge of one has every vertex of the other strictly outside its line
/// (separating axes of the polygons' edges). So per pair:
///
///   pair value = max over vertical faces f of either piece of
///                min over the bottom-cap vertices v of the other piece of
///                A(f, v)    (type A / B primitive of (2.3))
///
/// and pairs whose height ranges are apart are always free and left out.
/// This is the same set as the wedge form of Constraints (same sign
/// everywhere), with one smooth piece per contact of a polygon vertex with a
/// polygon edge (2 x 4 x 4 pieces for two boxes instead of 240): no type C
/// primitive (they vanish identically or repeat a face's separating axis for
/// parallel prisms) and no pair of primitives equal up to the height of the
/// vertex, so the roadmap needs no perturbation on these spaces.
///
/// Parallel edges are the exception: where the two bodies of a pair keep their
/// relative orientation (only prismatic joints move them, as for a translating
/// robot) every piece is affine in the coordinates, and an edge of one polygon
/// parallel to an edge of the other gives up to four pieces that are the same
/// function (the two vertices of one edge against the other's face, and the
/// reverse). Their vertex systems would vanish along a whole line. Such pieces
/// are merged into one when their difference is at most 1e-12 over the whole
/// box, certified (value difference at the box centre plus the gradient
/// difference times the box radius, in interval arithmetic). Every piece is
/// then lifted by the largest such bound (lift()), so the set here contains
/// the exact one: a "no path" proven here holds for the exact set, and paths
/// are certified on the exact set by their callers.
///
/// The reduction is decided exactly from the kinematic tree and the piece
/// geometry (structural zeros, exact equality of cap coordinates; face
/// normals, rounded from the vertices, within 1e-12 of horizontal); heights
/// within 1e-9 m of touching are refused, as are non-prism pieces: build()
/// then returns null with the reason, and callers use the wedge form.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "canny_planner/constraints/constraints.h"
#include "canny_planner/constraints/min_max_set.h"

namespace canny::constraints {

struct PrismFormOptions {
  /// Exact contacts (for the roadmap): every prism is moved inward by about
  /// 4 um onto a grid of 2^-20 m, with unnormalized side normals (b - a) x z
  /// and offsets that are exact in double arithmetic, so every side plane
  /// passes exactly through its two vertices. Then a vertex on a vertex and an
  /// edge along an edge are curves on which four pieces vanish exactly
  /// (contactCurves()). The prisms lie inside the given ones, so the free
  /// space contains the exact one: a "no path" proven here holds for the
  /// scene. Only where no pair keeps a constant relative orientation (those
  /// need the merge of parallel-edge pieces, which compares unit-normal
  /// values); elsewhere, or where a prism does not fit the grid (beyond 32 m,
  /// sides shorter than the move), the form is built as without the option
  /// and exactContacts() says so.
  bool exactContacts = false;
};

class PrismForm final : public MinMaxSet {
public:
  /// \brief The planar form of `c`, or null when it does not apply (reason in *why).
  static std::shared_ptr<const PrismForm> build(std::shared_ptr<const Constraints> c, std::string* why = nullptr,
                                                const PrismFormOptions& options = {});
  /// Whether the exact contacts of PrismFormOptions are in place.
  bool exactContacts() const { return exact_; }
  /// Whether build() would succeed.
  static bool applies(const Constraints& c, std::string* why = nullptr);

  const Constraints& constraints() const { return *c_; }
  std::shared_ptr<const Constraints> constraintsPtr() const { return c_; }
  /// The Constraints group of a group of this form.
  int sourceGroup(int group) const { return pairs_.at(group).group; }
  /// Constraints pairs left out because their height ranges are apart.
  int numDroppedPairs() const { return dropped_; }
  /// The primitive of a piece (a type A or B primitive of the Constraints pair).
  PrimitiveRef pieceRef(int group, int piece) const;
  /// The piece that stands for `piece` (itself unless it was merged into another).
  int representative(int group, int piece) const { return alias_.at(group).at(piece); }
  /// First piece of a leaf and their number (a leaf's pieces are
  /// consecutive, one per vertex of the other cap).
  int pieceOffset(int group, int leaf) const;
  int leafSize(int group, int leaf) const;
  /// Pieces merged into another one (all groups).
  int numMergedPieces() const { return merged_; }
  /// What every piece value is raised by (0 without merges): a certified bound
  /// on the difference between a merged piece and its representative.
  double lift() const { return lift_; }

  int dimension() const override { return c_->dimension(); }
  const std::vector<algebra::Interval>& box() const override { return c_->box(); }
  int numEqualities() const override { return c_->numEqualities(); }
  int numGroups() const override { return static_cast<int>(pairs_.size()); }
  int numLeaves(int group) const override;
  double value(int group, int leaf, const double* x) const override;
  void gradient(int group, int leaf, const double* x, double* grad) const override;
  void hessian(int group, int leaf, const double* x, double* hess) const override;
  algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const override;
  void gradientBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* grad) const override;
  /// Every leaf of a pair at once: the chain once, each face and cap vertex
  /// placed once (Constraints::vertexFaceBounds); the bits of bound() per leaf.
  void groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const override;
  bool providesHessianBounds() const override { return true; }
  void hessianBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* hess) const override;

  int numPieces(int group) const override;
  void candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                       bool* degenerate = nullptr) const override;
  double pieceValue(int group, int piece, const double* x) const override;
  void pieceGradient(int group, int piece, const double* x, double* grad) const override;
  void pieceHessian(int group, int piece, const double* x, double* hess) const override;
  algebra::Interval pieceBound(int group, int piece, const algebra::Interval* box) const override;
  void pieceGradientBound(int group, int piece, const algebra::Interval* box, algebra::Interval* grad) const override;
  void pieceHessianBound(int group, int piece, const algebra::Interval* box, algebra::Interval* hess) const override;
  bool providesThirdBounds() const override { return c_->providesThirdBounds(); }
  bool pieceThirdBound(int group, int piece, const algebra::Interval* box, const algebra::Interval* dir,
                       algebra::Interval* out) const override;
  bool pieceThird(int group, int piece, const double* x, const double* dir, double* out) const override;
  bool pieceFlatDirection(int group, int piece, algebra::Interval* dir) const override {
    return c_->pieceFlatDirection(pairs_.at(group).group, sourceIndex(group, piece), dir);
  }
  std::string pieceName(int group, int piece) const override;

  double equalityValue(int k, const double* x) const override { return c_->equalityValue(k, x); }
  void equalityGradient(int k, const double* x, double* grad) const override { c_->equalityGradient(k, x, grad); }
  void equalityHessian(int k, const double* x, double* hess) const override { c_->equalityHessian(k, x, hess); }
  algebra::Interval equalityBound(int k, const algebra::Interval* box) const override {
    return c_->equalityBound(k, box);
  }
  void equalityGradientBound(int k, const algebra::Interval* box, algebra::Interval* grad) const override {
    c_->equalityGradientBound(k, box, grad);
  }
  /// Over a mapped box every piece has the centred form of
  /// Constraints::centredPieceBounds (where the constraints have them).
  void groupBoundsMapped(int group, const MappedBox& b, algebra::Interval* out) const override;
  algebra::Interval boundMapped(int group, int leaf, const MappedBox& b) const override;
  algebra::Interval pieceBoundMapped(int group, int piece, const MappedBox& b) const override;
  void candidatePiecesMapped(int group, int leaf, const MappedBox& b, std::vector<int>& out,
                             bool* degenerate = nullptr) const override;
  /// Leaf a lies below leaf b throughout the box when one of a's pieces lies
  /// below every candidate piece of b (centred differences).
  void maximalLeavesMapped(int group, const MappedBox& b, std::vector<int>& leaves) const override;
  /// By the centred difference of the two pieces.
  bool canVanishTogetherMapped(int group, int p, int q, const MappedBox& b) const override;
  /// With exact contacts: a vertex of one polygon on a vertex of the other
  /// (two sides at one vertex against the same vertex, or the reverse) and an
  /// edge along an edge (both ends of one side against the same side); a
  /// side's piece with a piece of one of its vertices against a side at the
  /// first vertex gives both curves.
  bool contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const override;
  void candidateGroups(const algebra::Interval* box, std::vector<int>& out) const override;
  /// The pair's witness in the given pieces (Constraints::provenOverlap).
  bool provenOverlap(int group, const algebra::Interval* box) const override {
    return c_->provenOverlap(sourceGroup(group), box);
  }
  std::string leafName(int group, int leaf) const override;

private:
  /// One Constraints pair in the planar form.
  struct Pair {
    int group = -1;              ///< Constraints group
    std::vector<int> facesP;     ///< vertical faces of the robot piece
    std::vector<int> facesQ;     ///< vertical faces of the other piece
    std::vector<int> capP, capQ; ///< bottom-cap vertices (one per vertical edge)
    /// With exact contacts: per face (position in facesP / facesQ) the
    /// positions of its two cap vertices, and per cap vertex the positions of
    /// its two faces.
    std::vector<std::array<int, 2>> endsP, endsQ, atP, atQ;
  };
  /// Replaces c_ by its exact-contact copy and fills the incidences; false
  /// (nothing changed) where the option does not apply.
  bool makeContactsExact();
  /// The pieces of a vertex-vertex and of an edge-edge contact (positions as in Pair).
  ContactCurve vertexOnVertex(int group, int a, int b) const;
  ContactCurve edgeAlongEdge(int group, int e, int f) const;
  /// The contact with own pair A(e[0], b[0]), A(e[1], b[1]) (sides of P
  /// against vertices of Q) and the pieces B(a[k], f[k]) besides.
  ContactCurve contact(int group, std::array<int, 2> e, std::array<int, 2> b, std::array<int, 2> a,
                       std::array<int, 2> f) const;
  PrismForm() = default;
  /// Fills pairs_, fromSource_, dropped_ from c; false with the reason when the form does not apply.
  bool analyse(const Constraints& c, std::string& why);
  /// Fills alias_, merged_ and lift_ (pieces of pairs in constant relative orientation).
  void mergeAffineDuplicates();
  /// A piece value or enclosure with the lift added.
  double lifted(double v) const { return lift_ > 0.0 ? v + lift_ : v; }
  algebra::Interval lifted(const algebra::Interval& v) const { return lift_ > 0.0 ? v + algebra::Interval(lift_) : v; }
  /// Constraints piece index of a piece here.
  int sourceIndex(int group, int piece) const;
  /// Constraints piece index of piece k of leaf `leaf` (k-th vertex of the other cap).
  int sourcePiece(int group, int leaf, int k) const;
  /// Vertex of the other cap minimizing the leaf at x.
  int argMin(int group, int leaf, const double* x) const;
  /// Piece enclosures of a leaf and the leaf enclosure (their min).
  algebra::Interval leafEnclosure(int group, int leaf, const algebra::Interval* box,
                                  std::vector<algebra::Interval>& pieces) const;
  /// Every piece of a group over a mapped box: enclosures (lifted), values
  /// at the centre and slopes along the box's directions.
  struct MappedPieces : MappedPieceTable {
    std::vector<int> source;  ///< the Constraints piece of each piece
  };
  /// The pieces of a group over a mapped box, kept per thread for the last
  /// group and box asked about. With `compute` false, null unless kept.
  const MappedPieces* mappedPieces(int group, const MappedBox& b, bool compute = true) const;
  /// Enclosures of `count` consecutive pieces from `first` over a mapped box (lifted).
  void mappedRange(int group, int first, int count, const MappedBox& b, algebra::Interval* out) const;
  /// The minimum of a leaf's pieces among `pieces` (all pieces of the group).
  algebra::Interval leafOf(int group, int leaf, const std::vector<algebra::Interval>& pieces) const;
  /// Pieces that may be a leaf's value, from the enclosures of its pieces
  /// (`pieces` holds the leaf's own, in order) and the leaf's enclosure m;
  /// with `mp`, also without those that exceed another piece of the leaf
  /// throughout the box.
  void candidatesFrom(int group, int leaf, const algebra::Interval* pieces, const algebra::Interval& m,
                      std::vector<int>& out, bool* degenerate, const MappedPieces* mp = nullptr) const;

  std::shared_ptr<const Constraints> c_;
  std::vector<Pair> pairs_;
  std::vector<int> fromSource_; ///< Constraints group -> group here, -1 if dropped
  int dropped_ = 0;
  std::vector<std::vector<int>> alias_;  ///< per group and piece: its representative
  int merged_ = 0;
  double lift_ = 0.0;
  std::uint64_t instance_ = 0;  ///< unique per built object (the per-thread cache of mappedPieces)
  bool exact_ = false;          ///< exact contacts in place
};

} // namespace canny::constraints

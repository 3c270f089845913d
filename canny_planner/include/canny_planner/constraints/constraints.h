#pragma once
/// \file
/// \brief Configuration-space constraints of a robot group among obstacles:
/// the min-max tree of the generalized distance rho (5.3) built from the
/// wedge form (2.9)-(2.13) of every (link piece, obstacle piece) and
/// (link piece, link piece) pair, exposed as a MinMaxSet.
///
/// Tree and MinMaxSet mapping. rho = min over pairs (groups) of max over
/// wedges (leaves) of [min over edges of the other piece and the four
/// clauses of (2.12) of max over primitives]. A MinMaxSet leaf is thus one
/// wedge: its value is continuous and piecewise smooth (smooth away from
/// ties of its inner min-max); value() is exact, gradient() and hessian()
/// are those of the leaf's critical primitive at x ((5.4) inside the leaf),
/// bound() is the interval min-max over the box (certified), and
/// gradientBound() is the hull of the gradient enclosures of every primitive
/// that can be critical somewhere in the box (certified; it contains the
/// Clarke generalized gradient). criticalPrimitive() names that primitive.
///
/// Pairs: every robot piece against every obstacle piece, and every two
/// pieces on bodies that are neither the same nor adjacent (joined by a
/// movable joint) nor allowed to touch by GroupSpec::allowedCollisions.
/// Pieces on the root body against obstacles do not depend on the
/// configuration; they are checked once (staticCollisions()) and left out.
/// A non-convex piece enters as the convex parts of its exact convex
/// decomposition (geometry::convexDecomposition: their union is its solid),
/// one robot or obstacle piece per part; a convex hull is used only where the
/// URDF or the scene asks for one (then flagged conservative at load time).
///
/// Immutable after build(); every method is const and thread-safe. Scratch
/// space for the fast path lives in EvaluationWorkspace.

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "canny_planner/algebra/certainty.h"
#include "canny_planner/constraints/broad_phase.h"
#include "canny_planner/constraints/min_max_set.h"
#include "canny_planner/constraints/wedge_form.h"
#include "canny_planner/cspace/configuration_space.h"
#include "canny_planner/geometry/scene.h"

namespace canny::constraints {

/// Named tolerances of the constraint layer.
namespace magic {
/// Leaves whose values differ by at most this (m) from the decisive value are
/// all reported as critical (5.4); floating point makes exact ties rare.
inline constexpr double kCriticalTie = 1e-12;
} // namespace magic

/// \brief A collision piece of the robot.
struct RobotPiece {
  int body = -1;
  std::string link;
  geometry::Polyhedron shape;        ///< convex (a part of the source's convex decomposition), body frame
  geometry::Polyhedron source;       ///< as loaded (maybe non-convex; shared by its parts)
  Eigen::Vector3d center;            ///< bounding sphere, body frame
  double radius = 0.0;
};

/// \brief An obstacle piece in the robot's root frame.
struct ObstaclePiece {
  std::string obstacle;
  geometry::Polyhedron shape;  ///< convex, root frame
  geometry::Polyhedron source;
  Box3 box;
};

/// \brief A group of the tree: a robot piece against an obstacle piece or
/// against another robot piece.
struct PairSpec {
  int robotPiece = -1;
  bool self = false;
  int other = -1; ///< obstacle piece, or robot piece when self
};

/// \brief A critical primitive at a configuration (5.4).
struct CriticalLeaf {
  int group = -1, leaf = -1;
  PrimitiveRef primitive;
  std::string link;     ///< link of the first piece
  std::string other;    ///< obstacle id, or the second link
  std::string name;     ///< "link2/collision0 x table/box: leaf 3, type A face 2 / vertex 5"
  double value = 0.0;
};

/// \brief Result of Constraints::evaluate().
struct Evaluation {
  bool free = false;
  double rho = 0.0;
  /// Certified by an interval evaluation at the configuration: Proven = free,
  /// Refuted = in collision, Undecided = |rho| below rounding.
  Certainty certainty = Certainty::Undecided;
  std::vector<CriticalLeaf> critical;
};

/// \brief Scratch space of the fast path (one per thread).
struct EvaluationWorkspace {
  std::vector<cspace::HTransform<double>> X;
  std::vector<PlacedPiece> placed;
  std::vector<char> isPlaced;
  std::vector<Eigen::Vector3d> centers; ///< bounding-sphere centres of the robot pieces, root frame
  std::vector<int> near;
  WedgeWorkspace wedge;
  /// Per group: the separating face or wedge found last (pairSeparated()'s hint).
  std::vector<int> hints;
  int lastHit = -1; ///< group found in collision last, tried first
  /// Per group: the wedge at the group's maximum found last (rhoValue()).
  std::vector<int> leafHints;
  int lowest = -1; ///< rhoValue(): the group at the minimum last, taken first
  /// rhoValue(): each group's value, or its remembered wedge's (a lower
  /// bound) where exact[g] is 0.
  std::vector<double> values;
  std::vector<char> exact;
  /// groupValues(): the obstacle pieces placed, once per constraint set
  /// (its instance number: an address could be reused by a later set).
  std::vector<PlacedPiece> obstacles;
  std::uint64_t obstaclesOf = 0;
};

struct ConstraintsOptions {
  /// Skip pairs whose bounding volumes are apart in isFree() (broad phase).
  bool broadPhase = true;
  /// General position for the roadmap (thesis §4.3): when > 0, every convex
  /// piece (robot and obstacle) is turned by this angle (rad) about a seeded
  /// random axis through its centroid and shrunk so that it stays inside the
  /// original (geometry::insetTurned). Parallel features of real scenes (a
  /// planar arm's vertical edges against upright boxes) then stop giving
  /// identical or identically-zero primitives. The perturbed free space
  /// contains the true one, so "no path" proven for it holds for the true
  /// scene; paths must be certified against unperturbed constraints.
  double perturbation = 0.0;
  std::uint64_t perturbationSeed = 1;
  /// Type C primitives divided by the sine of their edges' angle (thesis
  /// §5.1, normalizedTypeC()): every primitive is then a signed distance in
  /// metres with a gradient of length one in the translation of either body,
  /// as the completeness proof of the simplified Voronoi diagram assumes.
  /// The sign of every primitive, and so the free space, is the same; the
  /// values of rho and its critical constraints change. For bodies that turn
  /// against each other the factor is the square root of a polynomial in the
  /// coordinates (the thesis' degree ten), and where two edges become
  /// parallel it vanishes: enclosures over such boxes are held only by the
  /// distance of the edges' first vertices, and derivative enclosures are
  /// everything. Off by default, as the thesis suggests.
  bool normalizeTypeC = false;
};

class Constraints final : public MinMaxSet {
public:
  /// \throws canny::Error naming the element: unknown link in the allowed
  ///         collision list, scene frame not fixed to the robot's root,
  ///         empty obstacle piece.
  static std::shared_ptr<const Constraints> build(std::shared_ptr<const cspace::ConfigurationSpace> space,
                                                  const geometry::Scene& scene,
                                                  const ConstraintsOptions& options = {});

  /// \brief A copy whose type C primitives are normalized or not
  /// (ConstraintsOptions::normalizeTypeC); the same pieces and free space, a
  /// content hash of its own (its rho differs).
  std::shared_ptr<const Constraints> withNormalizedTypeC(bool normalize) const;
  bool typeCNormalized() const { return options_.normalizeTypeC; }

  /// \brief A copy whose convex pieces have the given shapes instead (same
  /// order, the same vertex and face lists; every vertex of a new shape inside
  /// the shape it replaces, so the free space can only grow and the broad
  /// phase of this object stays valid). A new object for the workspace caches.
  /// \throws canny::Error naming the piece whose new shape differs in its
  /// features or has a vertex not certified inside the old shape's faces.
  std::shared_ptr<const Constraints> withInnerShapes(const std::vector<geometry::Polyhedron>& robot,
                                                     const std::vector<geometry::Polyhedron>& obstacles) const;

  const cspace::ConfigurationSpace& space() const { return *space_; }
  const std::vector<RobotPiece>& robotPieces() const { return robot_; }
  const std::vector<ObstaclePiece>& obstaclePieces() const { return obstacles_; }
  const std::vector<PairSpec>& pairs() const { return pairs_; }
  /// Root-body pieces overlapping obstacles ("link x obstacle"), constant in the configuration.
  const std::vector<std::string>& staticCollisions() const { return staticCollisions_; }
  /// Number of distinct primitive predicates over all pairs (A + B + C).
  long long numPrimitives() const { return numPrimitives_; }
  /// Digest of robot + group + scene (for roadmap caches).
  std::string contentHash() const { return hash_; }

  /// \brief Exact rho over all pairs with its critical leaves and a certified sign.
  /// With `certify` false the interval evaluation of the sign is skipped
  /// (certainty Undecided): rho and the critical leaves alone, for the
  /// floating-point searches that only steer (gradient pushes). There a
  /// workspace carried over nearby points (`carried`) lets the groups whose
  /// remembered wedge is above rho + kCriticalTie go without their maximum:
  /// rho and the critical leaves are the same.
  /// \throws canny::Error for a wrong size or a NaN coordinate (naming it).
  Evaluation evaluate(const std::vector<double>& coords, bool certify = true,
                      EvaluationWorkspace* carried = nullptr) const;
  /// \brief True only when coords are proven free: the groups the broad
  /// phase keeps there each have their largest leaf certainly above 0 in
  /// interval arithmetic, as evaluate() certifies, without rho over every
  /// group and the critical leaves. False proves nothing (evaluate() tells
  /// what is there). \throws canny::Error as evaluate().
  bool provenFree(const std::vector<double>& coords) const;
  /// \brief Fast sign test (broad phase, early exits): true iff rho > 0.
  bool isFree(const double* coords, EvaluationWorkspace& ws) const;
  /// Same predicate through the disjunctive form (2.1)-(2.8), three-valued: Proven = free.
  Certainty freeDisjunctive(const std::vector<double>& coords) const;
  /// Pair value (group value) at a configuration.
  double groupValue(int group, const double* x) const;
  /// \brief Every group's value at x (rho is their minimum), the chain
  /// evaluated and each piece placed once; `bestLeaf` (optional) receives the
  /// leaf at each group's maximum.
  void groupValues(const double* x, std::vector<double>& values, EvaluationWorkspace& ws,
                   std::vector<int>* bestLeaf = nullptr) const;
  /// \brief rho at x in floating point: the minimum of groupValues(), the
  /// same number, without the maximum over the wedges of a group whose
  /// remembered best wedge (`ws.leafHints`) is already at or above the least
  /// value found so far.
  double rhoValue(const double* x, EvaluationWorkspace& ws) const;
  /// \brief rhoValue() where it is below `cap` (the same number), and a
  /// value at or above `cap` where rho is: a group whose remembered wedge is
  /// at or above `cap` is not evaluated further. For searches of a least
  /// value, which need no sample above the least found so far.
  double rhoValueBelow(const double* x, EvaluationWorkspace& ws, double cap) const;
  /// \brief rho at x, and in ws.values every group's value where it is at
  /// most rho + max(floor, relative |rho|) or the group is listed in
  /// `exact`; elsewhere a lower bound above that (the remembered wedge's
  /// value, as rhoValue() takes it; ws.exact[g] says which). The exact ones
  /// are the bits groupValues() gives: what searches that follow the groups
  /// near the minimum need, without the maximum over every far group.
  double groupValuesNear(const double* x, EvaluationWorkspace& ws, double floor, double relative,
                         const std::vector<int>* exact = nullptr) const;
  /// The critical primitive of a leaf at x.
  PrimitiveRef criticalPrimitive(int group, int leaf, const double* x) const;
  /// Placed pieces of a pair at x (for tests and oracles): first robot piece, then the other.
  void placePair(int group, const double* x, PlacedPiece& P, PlacedPiece& Q) const;

  // MinMaxSet
  int dimension() const override { return space_->dimension(); }
  const std::vector<algebra::Interval>& box() const override { return space_->box(); }
  int numEqualities() const override { return space_->numEqualities(); }
  int numGroups() const override { return static_cast<int>(pairs_.size()); }
  int numLeaves(int group) const override;
  double value(int group, int leaf, const double* x) const override;
  /// rhoValue() with a workspace of the calling thread.
  double rhoAt(const double* x) const override;
  void gradient(int group, int leaf, const double* x, double* grad) const override;
  void hessian(int group, int leaf, const double* x, double* hess) const override;
  algebra::Interval bound(int group, int leaf, const algebra::Interval* box) const override;
  void gradientBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* grad) const override;
  /// All wedges of a pair at once (one chain evaluation, each primitive once).
  void groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const override;
  bool providesHessianBounds() const override { return true; }
  /// Hessian enclosure of the leaf's only possible critical primitive when
  /// exactly one primitive can be critical in the box (the leaf equals it
  /// there, so it is smooth); entire intervals when the box may hold a kink.
  void hessianBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* hess) const override;
  /// Pieces: the distinct primitives of a pair, numbered A (face of the
  /// first piece x vertex of the other), then B, then C (the +C form; -C of
  /// the tree is the same function up to sign, so the same piece).
  int numPieces(int group) const override;
  void candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                       bool* degenerate = nullptr) const override;
  double pieceValue(int group, int piece, const double* x) const override;
  void pieceGradient(int group, int piece, const double* x, double* grad) const override;
  void pieceHessian(int group, int piece, const double* x, double* hess) const override;
  algebra::Interval pieceBound(int group, int piece, const algebra::Interval* box) const override;
  void pieceGradientBound(int group, int piece, const algebra::Interval* box, algebra::Interval* grad) const override;
  void pieceHessianBound(int group, int piece, const algebra::Interval* box, algebra::Interval* hess) const override;
  /// Third derivatives along a direction, by forward differentiation of the
  /// chain nested three times (two levels carry the direction, one the gradient).
  bool providesThirdBounds() const override { return true; }
  bool pieceThirdBound(int group, int piece, const algebra::Interval* box, const algebra::Interval* dir,
                       algebra::Interval* out) const override;
  bool pieceThird(int group, int piece, const double* x, const double* dir, double* out) const override;
  /// A coordinate that moves both bodies of the pair or neither: every
  /// primitive of the pair depends on their relative placement only. None
  /// with mimic joints or charts other than tan-half and linear.
  bool pieceFlatDirection(int group, int piece, algebra::Interval* dir) const override;
  std::string pieceName(int group, int piece) const override;
  /// \name Bounds over a mapped box
  /// Every piece of the group over the box at once (its chain once, each face,
  /// vertex and edge direction placed once), intersected with the centred
  /// forms of the type A and B pieces (centredPieceBounds), and kept per
  /// thread for that group and box: the leaves, candidates and pieces the
  /// roadmap asks for next over the same box are read from it. A leaf or a
  /// piece asked for alone over another box is bounded alone.
  ///@{
  void groupBoundsMapped(int group, const MappedBox& b, algebra::Interval* out) const override;
  algebra::Interval boundMapped(int group, int leaf, const MappedBox& b) const override;
  algebra::Interval pieceBoundMapped(int group, int piece, const MappedBox& b) const override;
  void candidatePiecesMapped(int group, int leaf, const MappedBox& b, std::vector<int>& out,
                             bool* degenerate = nullptr) const override;
  bool canVanishTogetherMapped(int group, int p, int q, const MappedBox& b) const override;
  ///@}
  /// Natural enclosures over a box of the type A pieces of faces facesP[i]
  /// of the group's robot piece against vertices verticesQ[j] of the other,
  /// at out[i |verticesQ| + j], then of the type B pieces of vertices
  /// verticesP[j] against faces facesQ[k], at
  /// out[|facesP| |verticesQ| + k |verticesP| + j]. The chain is evaluated
  /// once and each face and vertex placed once (for a form over part of the
  /// pieces, as the prism form is); each enclosure is bit for bit that of
  /// pieceBound(). Throws on an index out of range.
  void vertexFaceBounds(int group, const std::vector<int>& facesP, const std::vector<int>& verticesQ,
                        const std::vector<int>& verticesP, const std::vector<int>& facesQ,
                        const algebra::Interval* box, algebra::Interval* out) const;
  /// The primitive of a piece and the piece of a primitive (sign ignored).
  PrimitiveRef pieceRef(int group, int piece) const;
  /// Type C: the leaf formula takes the edge pair with both signs.
  bool pieceSigned(int group, int piece) const override { return pieceRef(group, piece).type == PrimitiveType::C; }
  int pieceIndex(int group, const PrimitiveRef& r) const;
  double equalityValue(int k, const double* x) const override;
  void equalityGradient(int k, const double* x, double* grad) const override;
  void equalityHessian(int k, const double* x, double* hess) const override;
  algebra::Interval equalityBound(int k, const algebra::Interval* box) const override;
  void equalityGradientBound(int k, const algebra::Interval* box, algebra::Interval* grad) const override;
  void candidateGroups(const algebra::Interval* box, std::vector<int>& out) const override;
  /// A witness of overlap, in interval arithmetic over the whole box: a
  /// point fixed in the robot piece (its vertex centroid, the point of its
  /// body's joint axis nearest that, the point halfway between, a vertex)
  /// strictly inside the obstacle piece (below every face's plane); or a
  /// chord, two such points on either side of a pair of opposite faces and
  /// strictly below all the others, which then crosses the obstacle (a
  /// robot straddling a wall). Robot/obstacle pairs of convex pieces; false
  /// for self pairs.
  bool provenOverlap(int group, const algebra::Interval* box) const override;
  std::string leafName(int group, int leaf) const override;
  /// Name of a primitive of a group ("type A face 2 of link1/collision0, vertex 5 of table/box").
  std::string primitiveName(int group, const PrimitiveRef& p) const;

  /// Whether centredPieceBounds() has centred forms: every coordinate is a
  /// tan-half angle or a prismatic displacement and no joint is a mimic.
  bool hasCentredForms() const { return centred_; }
  /// Enclosures of `count` pieces of a group over a mapped box: the natural
  /// enclosure over the hull intersected, for type A and B pieces, with the
  /// centred form (MappedBox). The gradient is enclosed from the joint twists
  /// over the hull: a face normal N and a vertex X (world frame) on bodies F
  /// and V give d(piece)/d(theta_i) = (s_V - s_F) (X - J_i) . (N x w_i) for a
  /// revolute joint at J_i about w_i, and (s_V - s_F) N . e_i for a prismatic
  /// joint along e_i, where s_B = 1 when the joint moves body B; times
  /// d theta / du = 2 / (1 + u^2) in the tan-half chart. Without centred
  /// forms every piece gets its natural enclosure over the hull.
  /// When `centres` and `slopes` are given, they receive per piece the
  /// enclosure of its value at the centre and of its derivatives along the
  /// mapped box's k directions over the box (row j of slopes, k entries; a
  /// piece without a centred form gets entire slopes), from which callers
  /// form centred differences of pieces.
  void centredPieceBounds(int group, const int* pieces, int count, const MappedBox& b, algebra::Interval* out,
                          algebra::Interval* centres = nullptr, algebra::Interval* slopes = nullptr) const;

private:
  Constraints() = default;
  const geometry::Polyhedron& otherShape(const PairSpec& p) const;
  /// Every robot piece placed at x and the obstacles
  /// once per constraint set, into ws.placed and ws.obstacles.
  void placeAll(const double* x, EvaluationWorkspace& ws) const;
  /// Every group's value at x into ws.values, except that a group whose
  /// remembered wedge is at or above the least value so far plus `margin`
  /// keeps that wedge's value (ws.exact[g] = 0); the least value, which is
  /// rho. rhoValue() with margin 0, the uncertified evaluate() with the tie.
  /// With a finite `cap`, that bound is at most `cap` (rhoValueBelow()).
  double boundedGroupValues(const double* x, EvaluationWorkspace& ws, double margin,
                            double cap = std::numeric_limits<double>::infinity()) const;
  /// The two pieces of a group and their bodies (-1 for an obstacle: the fixed world).
  struct PairShapes {
    const geometry::Polyhedron& P;
    const geometry::Polyhedron& Q;
    int bodyP, bodyQ;
    /// Per face of P and of Q: its opposite face (the first whose outward
    /// normal is exactly its negation), or the face itself.
    const std::vector<int>& oppositeP;
    const std::vector<int>& oppositeQ;
  };
  PairShapes pairShapes(int group) const;
  std::string otherName(const PairSpec& p) const;
  void checkCoordinates(const double* x) const;
  /// checkCoordinates() after the size (evaluate() and provenFree()).
  void checkPoint(const std::vector<double>& coords) const;
  /// The placed second piece of a pair: a robot piece of ws.placed, or an obstacle of ws.obstacles.
  const PlacedPiece& otherPlaced(const PairSpec& p, const EvaluationWorkspace& ws) const;
  /// Wedge value over a box with primitive enclosures; `prims` (optional)
  /// receives every primitive of the leaf with its enclosure.
  algebra::Interval leafBound(int group, int leaf, const std::vector<cspace::HTransform<algebra::Interval>>& X,
                              std::vector<std::pair<PrimitiveRef, algebra::Interval>>* prims) const;
  /// Natural enclosures of every piece of a group (numPieces() order) given
  /// the body transforms over a box.
  void pieceTable(int group, const std::vector<cspace::HTransform<algebra::Interval>>& X,
                  algebra::Interval* out) const;
  /// A leaf's wedge value from enclosures of its group's pieces (numPieces()
  /// order), as leafBound() forms it; `candidates` (optional, sorted)
  /// receives the pieces that may be the leaf's value, `degenerate` whether
  /// one of them is identically zero over the box (then left out).
  /// The pieces a leaf is formed from (numPieces() order, with repeats).
  void leafPieces(int group, int leaf, std::vector<int>& out) const;
  algebra::Interval leafFromPieces(int group, int leaf, const algebra::Interval* pieces,
                                   std::vector<int>* candidates = nullptr, bool* degenerate = nullptr) const;
  using MappedPieces = MappedPieceTable;
  /// The thread's pieces of `group` over `b`: computed when `compute`, else
  /// null unless they are the ones kept.
  const MappedPieces* mappedPieces(int group, const MappedBox& b, bool compute) const;

  /// Primitive r of a pair, given the body transforms (double, duals or intervals).
  template <class S>
  S primitiveAt(int group, const PrimitiveRef& r, const std::vector<cspace::HTransform<S>>& X) const;
  /// pieceThird / pieceThirdBound for double or interval scalars, by nested duals.
  template <class T>
  void pieceThirdAt(int group, int piece, const T* at, const T* dir, T* out) const;
  /// Gradient (and Hessian, if hess) of a type A or B piece from the joint
  /// twists (twist_derivatives.h) at a point or over a box whose transforms
  /// are X; with `third`, instead the third derivatives along `dir`
  /// (twistThird). False where they do not apply (no centred forms, type C, w != 1).
  template <class S>
  bool twistPieceDerivatives(int group, int piece, const std::vector<cspace::HTransform<S>>& X, const S* x, S* grad,
                             S* hess, const S* dir = nullptr, S* third = nullptr) const;

  std::shared_ptr<const cspace::ConfigurationSpace> space_;
  std::vector<RobotPiece> robot_;
  std::vector<ObstaclePiece> obstacles_;
  /// Opposite faces of every robot and obstacle piece (PairShapes), found
  /// once for the shapes by indexOppositeFaces().
  std::vector<std::vector<int>> robotOpposite_, obstacleOpposite_;
  void indexOppositeFaces();
  /// Per robot piece: the points provenOverlap() tries (body frame): those
  /// strictly inside, then the vertices (none when nothing is inside).
  std::vector<std::vector<Eigen::Vector3d>> witnesses_;
  void indexWitnesses();
  std::vector<PairSpec> pairs_;
  std::vector<int> obstacleGroupBase_; ///< per robot piece: group of obstacle 0, or -1 (root body)
  AabbTree tree_;
  std::vector<std::string> staticCollisions_;
  long long numPrimitives_ = 0;
  std::string hash_;
  std::string baseHash_;  ///< of robot, group and scene, before the options that change rho
  std::string hashWithOptions() const;
  /// A pair workspace whose values follow options_ (normalizeTypeC).
  WedgeWorkspace wedgeWorkspace() const;
  std::uint64_t instance_ = 0;  ///< unique per built object (workspace caches)
  bool centred_ = false;        ///< see hasCentredForms()
  /// Per body: the coordinates whose joint moves it (row-major bodies x dimension).
  std::vector<char> moves_;
  ConstraintsOptions options_;
};

} // namespace canny::constraints

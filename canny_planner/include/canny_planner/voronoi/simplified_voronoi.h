#pragma once
/// \file
/// \brief The simplified Voronoi diagram of thesis ch. 5 for configuration
/// spaces of two or three coordinates, its certified graph and
/// maximum-clearance queries on it.
///
/// With rho = min over groups of max over leaves (constraints::MinMaxSet), a
/// piece (a smooth constraint C of a leaf) is *critical* at x when it equals
/// its leaf's value, that leaf is the maximum of its group and that group
/// attains rho (5.4). The diagram V is the set of free points (rho > 0) where
/// two distinct pieces are critical. The faces of the coordinate box are
/// added as constraints ("walls", one group each: x_i - lo_i and hi_i - x_i),
/// as §5.1.2 assumes, so that V is connected inside every component of free
/// space.
///
/// Construction (certified, no sampling): a quadtree over the box. On a box B
/// interval enclosures of every piece give the pieces that may be critical
/// somewhere in B. Fewer than two: no point of V in B (proven). A box is
/// *resolved* when exactly two pieces a, b may be critical and each level of
/// the tree is decided by them (then V in B is exactly {C_a = C_b}), rho > 0
/// on all of B, the gradient of C_a - C_b has a component bounded away from
/// zero (no closed loop, no singular point), and each box side either has no
/// zero of C_a - C_b or is crossed monotonically: then V in B is one arc
/// between two side crossings, or empty. Boxes that stay unresolved at the
/// finest level (near vertices of V, where three pieces tie, and near the
/// boundary of free space) become *junctions* when rho > 0 on them (the
/// crossings on their sides are joined through their centre, inside a free
/// box); those where rho's enclosure holds 0 are split VoronoiOptions::
/// boundaryDepth levels further, and what still holds 0 there is dropped
/// (spike ends at convex vertices of the configuration obstacle).
///
/// Three coordinates (an octree): V is a surface. A box is resolved when one
/// pair a, b may be critical, rho > 0 on it, and every component of the
/// gradient of C_a - C_b has a certified sign or is zero throughout the box;
/// then {C_a = C_b} in the box is one disc met by each edge at most once and
/// by each face in at most one arc, and the graph holds the disc's boundary:
/// a chord per face between its crossings with the box's edges. A path on V
/// passes from box to box through faces, so these boundaries (with the
/// junctions' centres, and the chords of a coarser neighbour located on a
/// smaller neighbour's face edges) are connected wherever V is.
///
/// Every edge of the graph is a chord inside a box proven free, so the graph
/// lies in free space. It is not used to certify "no path": unresolved boxes
/// next to the boundary of free space can cut V where a passage is narrower
/// than the finest box.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include "canny_planner/constraints/min_max_set.h"

namespace canny::voronoi {

/// Tunable parameters (ranges in brackets).
struct VoronoiOptions {
  /// Resolution: boxes are split until each side measures at most the box's
  /// measure / 2^maxDepth [1, 24]; 0: by dimension, 8 in two coordinates
  /// and 6 in three (a surface holds 4^depth boxes where a curve holds
  /// 2^depth) ...
  int maxDepth = 0;
  /// ... or after this many levels [maxDepth, 26].
  int maxLevels = 20;
  /// Boxes of that size that touch the boundary of free space (rho's
  /// enclosure holds 0) are split this many levels further before they are
  /// dropped, so that V is not cut in passages narrower than a box [0, 6];
  /// -1: by dimension, 2 in two coordinates and 0 in three (the boundary is
  /// a surface there: each level multiplies its boxes by four).
  int boundaryDepth = -1;
  /// Length of [lo, hi] along coordinate `axis` of the set the diagram is
  /// built on, in the units the resolution is set in (the planner measures
  /// tan-half and quarter-angle coordinates in radians, so boxes are alike in
  /// joint space); empty = hi - lo.
  std::function<double(int axis, double lo, double hi)> measure;
  /// Boxes classified at most; beyond it the build stops, reported [1000, 1e8].
  long maxBoxes = 400000;
  /// Add the faces of the coordinate box as constraints (§5.1.2) [on/off].
  bool walls = true;
  const std::atomic<bool>* cancel = nullptr;
};

/// A constraint of the diagram: a piece of a group of the set, or a wall
/// (group >= set.numGroups(): wall k = group - numGroups, coordinate k / 2,
/// lower face when k is even).
struct PieceId {
  int group = -1;
  int piece = -1;
  /// The piece taken with the opposite sign (a piece the set's leaves take
  /// with either sign, MinMaxSet::pieceSigned: the constraint is -C).
  bool negated = false;
  /// One integer per signed piece, for keys.
  int code() const { return 2 * piece + (negated ? 1 : 0); }
  bool operator==(const PieceId& o) const { return group == o.group && piece == o.piece && negated == o.negated; }
  bool operator<(const PieceId& o) const { return group != o.group ? group < o.group : code() < o.code(); }
};

struct VoronoiNode {
  enum Kind { Crossing, Junction };
  double x[3] = {0.0, 0.0, 0.0};  ///< the diagram's dimension() entries used
  Kind kind = Crossing;
  double rho = 0.0;   ///< generalized distance at the node (with walls)
};

struct VoronoiEdge {
  int a = -1, b = -1;        ///< node indices
  PieceId c1, c2;            ///< the bisector C_c1 = C_c2 (junction edges: both -1)
  bool convex = false;       ///< c1 and c2 of one group (lowest common ancestor a max-node)
  double clearance = 0.0;    ///< min of rho at the chord's ends and middle
  double certifiedClearance = 0.0;  ///< proven lower bound of rho over the edge's box
};

struct VoronoiStats {
  long boxes = 0;             ///< boxes classified
  long resolvedArcs = 0;      ///< boxes holding one certified arc (three coordinates: disc) of V
  long emptyBoxes = 0;        ///< boxes proven to hold no point of V
  long junctions = 0;         ///< finest free boxes left unresolved (joined through their centre)
  long undecided = 0;         ///< boxes at the boundary's finest level still touching the boundary of free space, dropped
  int nodes = 0, edges = 0, components = 0;
  int maxDepthReached = 0;
  bool budgetSpent = false;
  bool cancelled = false;
  double seconds = 0.0;
};

enum class VoronoiQueryStatus { PathFound, NotConnected, LinkFailed };

struct VoronoiQueryResult {
  VoronoiQueryStatus status = VoronoiQueryStatus::LinkFailed;
  /// Coordinates from start to goal: start, retraction onto V, the diagram's
  /// chords, retraction of the goal, goal.
  std::vector<std::vector<double>> path;
  /// The largest bottleneck of any path on V between the two links (min of
  /// the edges' sampled clearance); the path is the shortest among those
  /// that attain it.
  double bottleneck = 0.0;
  std::string reason;
};

/// \brief Decides whether the coordinate segment a -> b may be used (the
/// planner passes the exact checker: certified free as executed).
using SegmentTest = std::function<bool(const std::vector<double>& a, const std::vector<double>& b)>;

/// \brief The simplified Voronoi diagram of a set of two or three
/// coordinates (no equality constraints). Immutable after build(); queries
/// are const and thread-safe.
class VoronoiDiagram {
public:
  /// \throws canny::Error when the set has other than two or three
  /// coordinates or has charts.
  static std::shared_ptr<const VoronoiDiagram> build(std::shared_ptr<const constraints::MinMaxSet> set,
                                                     const VoronoiOptions& options = {});
  const constraints::MinMaxSet& set() const { return *set_; }
  int dimension() const { return set_->dimension(); }
  const std::vector<VoronoiNode>& nodes() const { return nodes_; }
  const std::vector<VoronoiEdge>& edges() const { return edges_; }
  const VoronoiStats& stats() const { return stats_; }
  const VoronoiOptions& options() const { return options_; }
  /// Connected component of every node.
  const std::vector<int>& component() const { return component_; }
  int numConstraintGroups() const;  ///< set groups plus walls
  /// Value of piece `id` at x (walls included).
  double pieceValue(const PieceId& id, const double* x) const;
  /// rho at x with the walls.
  double rho(const double* x) const;
  /// The pieces critical at x (those within `tol` of every ancestor's value).
  std::vector<PieceId> criticalPieces(const double* x, double tol = 0.0) const;
  std::string pieceName(const PieceId& id) const;

  /// \brief Retracts start and goal onto V (pushed along the gradient of
  /// their critical constraint, (5.8), to the chords of the graph the ray
  /// meets, nearest first; in three coordinates to the first point of V on
  /// the ray and from there to the nearest nodes; else to the nearest nodes
  /// directly; each link segment must
  /// pass `linkTest`; the first pair of links in one component is used) and
  /// searches the graph for the path of largest bottleneck clearance,
  /// shortest among those.
  VoronoiQueryResult query(const std::vector<double>& start, const std::vector<double>& goal,
                           const SegmentTest& linkTest) const;

private:
  VoronoiDiagram() = default;
  struct Link;
  /// Retractions of p onto V that pass `test`, at most one per component
  /// and `wanted` in all, nearest first.
  std::vector<Link> links(const std::vector<double>& p, const SegmentTest& test, size_t wanted) const;
  /// Three coordinates: the first point of the ray p + t d (d the unit
  /// gradient of the critical constraint c) where c stops being critical.
  bool pushOnto(const double* p, const double* d, const PieceId& c, double& t, double* v) const;
  /// The k nodes with edges nearest to x, nearest first.
  std::vector<int> nearestNodes(const double* x, size_t k) const;

  std::shared_ptr<const constraints::MinMaxSet> set_;
  VoronoiOptions options_;
  std::vector<VoronoiNode> nodes_;
  std::vector<VoronoiEdge> edges_;
  std::vector<int> component_;
  std::vector<std::vector<int>> incident_;  ///< per node: its edges
  VoronoiStats stats_;
};

}  // namespace canny::voronoi

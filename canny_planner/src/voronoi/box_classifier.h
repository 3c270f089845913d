#pragma once
// Internal to voronoi/: what the quadtree (two coordinates) and the octree
// (three) builders of the simplified Voronoi diagram share. Over a box of the
// configuration space: the pieces that may be critical (candidates), the
// pairs of them that may tie (livePairs), certified enclosures of their
// differences, the graph's nodes and edges.
#include <functional>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "canny_planner/voronoi/simplified_voronoi.h"

namespace canny::voronoi::detail {

/// Coordinate of grid line k of n over [lo, hi] (the same formula for every
/// box, so neighbours agree on their shared side bit for bit).
double gridLine(const algebra::Interval& range, long k, long n);

/// Sign of an enclosure: +1, -1, or 0 when it contains zero (undecided).
int sign(const algebra::Interval& v);

/// Arcs become chords: resolved only in boxes of at most 1/16 of the box
/// (a curved bisector's chord then stays near it).
constexpr int kMinResolveDepth = 4;

struct GroupCandidates {
  int group = -1;
  std::vector<int> leaves;                   ///< leaves that may be the group's maximum
  std::vector<std::vector<PieceId>> pieces;  ///< per such leaf: pieces that may equal it (representatives)
};

class BoxClassifier {
public:
  BoxClassifier(const VoronoiDiagram& d, const constraints::MinMaxSet& s, const VoronoiOptions& o,
                std::vector<VoronoiNode>& nodes, std::vector<VoronoiEdge>& edges, VoronoiStats& st);

protected:
  /// rho's enclosure over b and the candidates for criticality: the groups
  /// that may attain rho, their leaves that may be the maximum, the pieces
  /// that may equal those leaves.
  algebra::Interval candidates(const algebra::Interval* b, const std::vector<int>& groups,
                               std::vector<GroupCandidates>& out) const;
  /// The two pieces that decide every level of the tree in b, when there are
  /// exactly two such (then V in b is exactly {C_a = C_b} with rho > 0).
  static bool decidedPair(const std::vector<GroupCandidates>& gc, PieceId& a, PieceId& b, bool& convex);
  static std::vector<PieceId> distinctPieces(const std::vector<GroupCandidates>& gc);
  /// Pairs of candidate pieces that may tie somewhere in b.
  std::vector<std::pair<PieceId, PieceId>> livePairs(const std::vector<PieceId>& pieces,
                                                     const algebra::Interval* b) const;
  /// Enclosure of C_a - C_c over b (natural and mean-value forms intersected).
  algebra::Interval difference(const PieceId& a, const PieceId& c, const algebra::Interval* b) const;
  /// The zero of C_a - C_c on the segment of axis `along` from t0 to t1
  /// through `point` (its other coordinates), where the signs at its ends
  /// differ (s0 at t0), by bisection with certified signs: a bracket.
  algebra::Interval locate(const PieceId& a, const PieceId& c, const double* point, int along, double t0, double t1,
                           int s0) const;
  algebra::Interval pieceBound(const PieceId& p, const algebra::Interval* b) const;
  void pieceGradientBound(const PieceId& p, const algebra::Interval* b, algebra::Interval* g) const;
  /// Whether a and c are the deciding pair at the (certified) point or small
  /// box `at`: 1 yes (convex set), 0 not both critical there, -1 undecided.
  int criticalAt(const PieceId& a, const PieceId& c, const algebra::Interval* at, const std::vector<int>& groups,
                 bool& convex) const;

  /// What became of a box in classify().
  enum class Step { Done, Junction, Split };
  /// The classification every builder applies to a box: no live pair (no V
  /// in it, proven) or resolved by `resolve` (called with the one live pair
  /// and rho's lower bound when rho > 0 on the box and it is small enough;
  /// >= 0 when it decided the box): Done; a finest box with rho > 0: a
  /// Junction (*rhoLo); one at the boundary's finest level: dropped (Done);
  /// otherwise Split, with the groups its sub-boxes need in `sub`.
  Step classify(const algebra::Interval* box, int depth, const std::vector<int>& groups,
                const std::function<int(const std::pair<PieceId, PieceId>&, double)>& resolve, double* rhoLo,
                std::vector<int>& sub);

  double measure(int axis, const algebra::Interval& range) const;
  /// Whether a box of these sides is at the finest level (sizes per axis).
  bool finest(const algebra::Interval* box, int depth, const double* size) const;
  int addNode(const double* x, VoronoiNode::Kind kind);
  void addEdge(int a, int b, PieceId c1, PieceId c2, bool convex, double certified);
  /// Whether the budget or a cancel stops the build (counts the box).
  bool stop(int depth);
  /// Every group of the set and the walls.
  std::vector<int> allGroups() const;

  const VoronoiDiagram& diagram_;
  const constraints::MinMaxSet& set_;
  const VoronoiOptions& opt_;
  std::vector<VoronoiNode>& nodes_;
  std::vector<VoronoiEdge>& edges_;
  VoronoiStats& stats_;
  const int dim_;
  std::vector<algebra::Interval> box_;
  const long n_;  ///< grid lines per axis: 2^maxLevels
  const int numSetGroups_, numWalls_;
  double finest_[3] = {0.0, 0.0, 0.0};
  double finestAtBoundary_[3] = {0.0, 0.0, 0.0};  ///< the same for boxes where rho's enclosure holds 0

private:
  void findDuplicates();
  void leafBounds(int g, const constraints::MappedBox& b, std::vector<algebra::Interval>& out) const;
  algebra::Interval wallBound(int k, const algebra::Interval* b) const;

  std::set<std::pair<int, int>> edgeSet_;
  /// The first constraint equal to each (itself if none): per group and
  /// piece code (PieceId::code: the piece, and minus it where signed).
  std::vector<std::vector<PieceId>> rep_;
};

/// The builders (simplified_voronoi.cpp, voronoi_octree.cpp).
void buildQuadtree(const VoronoiDiagram& d, const constraints::MinMaxSet& s, const VoronoiOptions& o,
                   std::vector<VoronoiNode>& nodes, std::vector<VoronoiEdge>& edges, VoronoiStats& st);
void buildOctree(const VoronoiDiagram& d, const constraints::MinMaxSet& s, const VoronoiOptions& o,
                 std::vector<VoronoiNode>& nodes, std::vector<VoronoiEdge>& edges, VoronoiStats& st);

}  // namespace canny::voronoi::detail

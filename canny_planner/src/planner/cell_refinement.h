#pragma once
/// \file
/// \brief Private to the planner layer: the box classification shared by the
/// cell decomposition's build and its query-time refinement, and the
/// refinement search itself (cell_decomposition.h, "Queries").

#include <chrono>
#include <string>
#include <vector>

#include "canny_planner/planner/cell_decomposition.h"

namespace canny::planner::detail {

/// Coordinate of grid face k (units of 2^-depth of the interval b): one
/// monotone formula, so a face k at depth d lies at k << s at depth d + s
/// bit for bit, and neighbouring cells share their faces exactly.
double gridCoord(const algebra::Interval& b, int depth, long k);
/// Grid cell k (0 <= k < 2^depth) with gridCoord(k) <= x <= gridCoord(k + 1).
int gridIndex(const algebra::Interval& b, int depth, double x);

/// The groups candidateGroups() keeps over the box, sorted, each once.
void candidateGroupSet(const constraints::MinMaxSet& P, const algebra::Interval* box, std::vector<int>& out);

/// Scratch space of classifyBox() (reused across calls).
struct BoxScratch {
  std::vector<int> candidates;
  std::vector<algebra::Interval> bounds, centred;
};

/// \brief Kind of the closed box for P: Blocked when an equality enclosure
/// excludes 0 or some group has every leaf < 0 (or a witness of overlap,
/// MinMaxSet::provenOverlap), Free when every group has a
/// leaf > 0, else Undecided. Only groups[0, n) are examined; with `filter`
/// those the broad phase rules out over the box are skipped (proven free).
/// `kept` receives the groups still undecided.
CellDecomposition::Kind classifyBox(const constraints::MinMaxSet& P, const algebra::Interval* box,
                                    const int* groups, int n, bool filter, std::vector<int>& kept,
                                    BoxScratch& scratch);

/// \brief One query's refinement of a built decomposition: a lazily
/// materialized copy of the built tree whose undecided leaves may be bisected
/// refineLevels more times. Lives for one query; the decomposition is not
/// changed.
class CellRefiner {
public:
  CellRefiner(const CellDecomposition& cd, const CellQueryOptions& options);

  /// Start and goal are free points of the box (checked by the caller). The
  /// budget of `options` (default: the constructor's) counts from this call;
  /// cells refined by earlier calls are kept.
  CellQueryResult search(const std::vector<double>& start, const std::vector<double>& goal,
                         const collision::PathChecker& checker, const CellQueryOptions* options = nullptr);
  CellQueryResult search(const std::vector<double>& start, const std::vector<double>& goal,
                         const collision::PathChecker& checker, const CellQueryOptions& options) {
    return search(start, goal, checker, &options);
  }
  long cells() const { return static_cast<long>(cells_.size()); }
  /// Self-check for tests: every kept neighbour list against a fresh walk of
  /// the tree; empty when all agree, else the first difference.
  std::string checkNeighbourLists();
  /// Leaves that have a kept neighbour list.
  long listedLeaves() const;
  /// Whether a refiner made with `options` would refine to the same depth.
  bool sameOptions(const CellQueryOptions& options) const;

private:
  struct Cell {
    int lo[3] = {0, 0, 0};  ///< lower corner in units of 2^-depth_ of the box
    int size = 0;           ///< edge length in the same units
    int built = -1;         ///< the built node it mirrors, -1 when made by refinement
    int firstChild = -1;    ///< first of 2^d materialized children
    CellDecomposition::Kind kind = CellDecomposition::Undecided;
    int groupsBegin = 0, groupsEnd = 0;  ///< undecided groups (into pool_)
    bool groupsKnown = false;
    double mid[3] = {0, 0, 0};  ///< centre (algebraic coordinates)
    bool midBlocked = false;    ///< undecided, with rho <= 0 at the centre (floating point: steers only)
  };

  bool isLeaf(int c) const;
  /// Corner and size of child k of parent (no kind, no groups).
  Cell child(const Cell& parent, int k) const;
  /// Children of a cell that mirrors a built internal node.
  void materialize(int c);
  /// Bisects an undecided leaf and classifies the children; false when the
  /// budget is spent.
  bool split(int c);
  bool splittable(int c) const;
  int leafAt(const std::vector<double>& x);
  /// Non-blocked leaves whose closed boxes meet that of c (c excluded), by a
  /// walk down the tree.
  void touching(int c, std::vector<int>& out);
  /// The same list, kept per leaf once walked and updated as cells split
  /// (the search visits a cell once per round, the walk costs a descent).
  const std::vector<int>& neighbours(int c);
  bool meets(int a, int b) const;
  void ensureSlots();
  void forget(int c);
  void setCentre(Cell& x) const;
  double coord(int axis, long k) const;
  std::vector<algebra::Interval> box(int c) const;
  std::vector<double> centre(int c) const;
  /// A point of the intersection of two touching cells, as a point of a;
  /// with inB, the same point as a point of b (the other face of a seam they
  /// meet across, else the same coordinates).
  std::vector<double> meeting(int a, int b, std::vector<double>* inB = nullptr) const;
  /// Distance between two points, the short way round periodic axes.
  double gap(const double* a, const double* b) const;
  /// A* over free and splittable cells; the channel from s to g, or empty.
  std::vector<int> channel(int s, int g, const std::vector<double>& goal);
  /// Whether g is reachable from s through non-blocked cells (true when
  /// cancelled: only a false is a proof).
  bool connected(int s, int g);
  /// A free cell near the point of cell c reached by a certified segment, or -1.
  int link(const std::vector<double>& x, int c, const collision::PathChecker& checker);
  bool overBudget() const;
  /// rho at the centre over the given groups (the others are proven positive there), floating point.
  double centreValue(const Cell& x, const int* groups, int count) const;
  /// Cost per unit length of crossing an undecided cell (deeper costs more).
  double undecidedCost(int c) const;

  const CellDecomposition& cd_;
  const constraints::MinMaxSet& set_;
  CellQueryOptions opt_;
  int dim_;
  int depth_;   ///< built depth + refineLevels
  int shift_;   ///< refineLevels: built units to refined units
  std::vector<Cell> cells_;
  std::vector<int> pool_;
  /// Neighbour lists of leaves (exact where adjKnown_ is set; cleared when
  /// a cell is split or proven blocked).
  std::vector<std::vector<int>> adj_;
  std::vector<char> adjKnown_;
  BoxScratch scratch_;
  long classified_ = 0;
  double boxSeconds_ = 0.0;  ///< classification time per box in the last round's splits
  std::chrono::steady_clock::time_point t0_;
};

} // namespace canny::planner::detail

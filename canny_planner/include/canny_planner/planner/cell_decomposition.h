#pragma once
/// \file
/// \brief Certified cell decomposition of a 1-3 dimensional configuration box
/// (DESIGN.md §5 step 1, "Localize"), and queries answered from it.
///
/// The coordinate box is bisected adaptively (2^d children per split). Each
/// box is classified by interval evaluation of rho (5.3): min over the
/// candidate groups (broad phase) of max over the group's leaves of the
/// certified enclosures of groupBounds() (of the Constraints, or of an
/// equivalent form passed to build()). A box is
///  - free when every group has a leaf whose lower bound is > 0 (so rho > 0
///    on the whole closed box),
///  - blocked when some group has every leaf's upper bound < 0 (rho < 0 on the
///    closed box) or a witness of overlap over the box (MinMaxSet::
///    provenOverlap: a point of the robot piece inside the obstacle, or a
///    chord of the piece crossing it, which decides the inside of a long
///    wall that a turning robot crosses, where the leaves' enclosures stay
///    wide), or when an equality enclosure
///    excludes 0 (no manifold point),
///  - undecided otherwise, at maxDepth or when the leaf budget is spent.
/// Groups proven free over a box are dropped for its children, so the work
/// shrinks towards the C-obstacle boundary.
///
/// Queries refine the decomposition where the query needs it (hierarchical
/// search in the manner of Zhu and Latombe's channel refinement), without
/// changing the built cells: an A* search looks for a channel of touching
/// cells, free or undecided, from the cell of the start to that of the goal;
/// the undecided cells of the channel are bisected and their children
/// classified, and the search repeats, until the channel is all free, no
/// channel exists, or the query's budget is spent (CellQueryOptions). The
/// path runs start, a point of the intersection of the first two cells, of
/// the next two, ..., goal: consecutive points lie in one closed convex free
/// cell, so every segment is certified free in the algebraic coordinates. A
/// query point in an undecided cell at the finest resolution is linked to a
/// nearby free cell centre by an exact segment check
/// (collision::PathChecker::checkCoordinates, accepted only when
/// !colliding && certified).
/// "No path" is proven when start and goal lie in different connected
/// components of the union of the non-blocked closed cells (built or refined),
/// where two cells are adjacent when they intersect at all (faces, edges,
/// corners): every free configuration lies in that union, so a path would
/// stay inside one component.
///
/// Charts: the decomposition may be built in the coordinates of a
/// constraints::ChartedSet over the problem's (an SE(2) robot's (x, y, v) of
/// roadmap::AngleChartSet instead of (x, y, c, s) with c^2 + s^2 = 1). Its
/// box is the chart's; the two faces of a periodic axis (the angle's seam)
/// are one, so cells on them are neighbours (for the components, the
/// neighbour lists and the channels: a "no path" accounts for paths across
/// the seam). Queries still take and return problem coordinates; a path that
/// crosses the seam lists the crossing point twice, once from each face
/// (the same configuration). Every chart coordinate of AngleChartSet is
/// monotone in its joint value, so the joint-linear motion between two
/// points of one box stays in the box: the path's segments are free as
/// executed too (the planner certifies them again).
///
/// This is NOT the silhouette roadmap of §4.5: it is complete only up to
/// the resolution of the decomposition (an answer can be "not found" when
/// the passages are narrower than the undecided band), but every PathFound
/// and ProvenNoPath answer is certified.
///
/// Immutable once built; query() is const and thread-safe.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/constraints.h"

namespace canny::planner {

namespace detail {
class CellRefiner;
} // namespace detail

/// Tunable parameters with their ranges.
struct CellOptions {
  int maxDepth = 7;            ///< bisections of every axis at most [1, 12]
  long maxCells = 4000000;     ///< leaf budget; beyond it cells stay undecided [1e3, 1e8]
  int linkAttempts = 24;       ///< exact segment checks to link a query point in an undecided cell [0, 1000]
  std::function<void(double, const std::string&)> progress;  ///< fraction, stage
  const std::atomic<bool>* cancel = nullptr;
};

/// Query-time refinement (see the file comment) [ranges].
struct CellQueryOptions {
  int refineLevels = 8;         ///< bisections below the built depth, at most [0, 12]
  long maxRefineCells = 20000;  ///< boxes classified per query at most [0, 1e7]
  double maxSeconds = 0.5;      ///< wall-clock cap of the refinement (s) [0, 3600]
  const std::atomic<bool>* cancel = nullptr;
};

struct CellStats {
  long freeCells = 0, blockedCells = 0, undecidedCells = 0;
  int freeComponents = 0;      ///< components of the face-adjacent free cells
  int openComponents = 0;      ///< components of the non-blocked cells (intersection adjacency)
  double seconds = 0.0;
  bool cancelled = false;
};

enum class CellQueryStatus { PathFound, ProvenNoPath, NotFound };
const char* toString(CellQueryStatus s);

struct CellQueryResult {
  CellQueryStatus status = CellQueryStatus::NotFound;
  std::string reason;
  std::vector<std::vector<double>> path;   ///< algebraic coordinates, start to goal
};

class CellDecomposition;

/// \brief The refinement of one decomposition kept from query to query, so
/// that later queries start from the cells earlier ones refined (the
/// decomposition itself stays immutable). Queries through one workspace are
/// serialized by its mutex; at most maxCells refined cells are kept (beyond
/// them the refinement starts over).
class CellQueryWorkspace {
public:
  explicit CellQueryWorkspace(long maxCells = 2000000);
  ~CellQueryWorkspace();
  CellQueryWorkspace(const CellQueryWorkspace&) = delete;
  CellQueryWorkspace& operator=(const CellQueryWorkspace&) = delete;
  /// Refined cells held now (0 before the first query).
  long cells() const;

private:
  friend class CellDecomposition;
  mutable std::mutex mutex_;
  long maxCells_;
  std::uint64_t owner_ = 0;  ///< CellDecomposition::id_ of the refinement held
  std::unique_ptr<detail::CellRefiner> refiner_;
};

class CellDecomposition {
public:
  /// \brief Subdivides problem->box() and classifies the leaves (see file comment).
  /// \throws canny::Error for dimension > 3 (naming it), a null problem or
  ///         options out of range.
  /// Complexity: O(leaves * candidate groups * leaves per group) bound
  /// evaluations, O(leaves * 3^d * maxDepth) for adjacency.
  /// `set` is the set whose bounds classify the boxes: the problem itself when
  /// null, an equivalent form of it (the same free set over the same
  /// coordinates, e.g. constraints::PrismForm, whose bounds are tighter), or
  /// a constraints::ChartedSet whose base has the problem's coordinates (the
  /// decomposition is then in the chart's; see the file comment). Its
  /// dimension (1 to 3) is the decomposition's.
  static std::shared_ptr<const CellDecomposition> build(std::shared_ptr<const constraints::Constraints> problem,
                                                        const CellOptions& options = {},
                                                        std::shared_ptr<const constraints::MinMaxSet> set = nullptr);

  /// \brief The same subdivision of a set alone, without a problem: its
  /// cells and their components, asked through openComponent() (query()
  /// and serialize() need a problem and throw canny::Error). Used for sets
  /// other than a configuration space's (WorkspaceSeparation's obstacle
  /// complement). \throws canny::Error as build() (a null set).
  static std::shared_ptr<const CellDecomposition> buildSet(std::shared_ptr<const constraints::MinMaxSet> set,
                                                           const CellOptions& options = {});
  /// Open component (non-blocked cells, intersection adjacency) of a leaf
  /// whose closed box holds x (the decomposition's coordinates), -1 when
  /// that leaf is blocked or x lies outside the box. Two points of different
  /// components: no path in the set joins them (the proof of query()).
  int openComponent(const std::vector<double>& x) const;
  /// \brief The narrowest place on the widest way from x0 to x1: of all
  /// chains of touching non-blocked leaves between the leaves that hold them,
  /// one whose least `score` (at a leaf's centre) is largest, and the centre
  /// of the leaf where it attains that least value. The ends' own leaves, and
  /// the leaves whose centre lies within `endRadius` of x0 or x1 (the ends'
  /// own surroundings), count as infinitely wide and are never the answer.
  /// Nothing when either point is in no non-blocked leaf, both are in one
  /// leaf, the ends' leaves touch, or they lie in different components. A
  /// guide, no proof: the chain may hold undecided leaves. O(P log P) for the
  /// P touching pairs of the decomposition, one `score` per leaf.
  std::optional<std::vector<double>> widestPassage(const std::vector<double>& x0, const std::vector<double>& x1,
                                                   const std::function<double(const std::vector<double>&)>& score,
                                                   double endRadius = 0.0) const;
  /// The touching pairs of non-blocked leaves sorted by the narrower leaf's
  /// width, widest first, with each leaf's width (`score` at its centre):
  /// what widestPassage() needs beside the two ends, kept for many queries.
  struct WidthOrder {
    std::uint64_t owner = 0;                 ///< the decomposition's id
    std::vector<double> width;               ///< per leaf (-inf for blocked ones and NaN scores)
    std::vector<std::array<int, 2>> pairs;   ///< leaf pairs, widest first
  };
  std::shared_ptr<const WidthOrder> widthOrder(const std::function<double(const std::vector<double>&)>& score) const;
  /// widestPassage() with a kept order (O(pairs) per call: no score, no sort).
  /// \throws canny::Error for an order of another decomposition.
  std::optional<std::vector<double>> widestPassage(const std::vector<double>& x0, const std::vector<double>& x1,
                                                   const WidthOrder& order, double endRadius = 0.0) const;

  const CellStats& stats() const { return stats_; }
  int maxDepth() const { return depth_; }
  /// Unique in the process (never an address): what a WidthOrder was made for.
  std::uint64_t id() const { return id_; }

  /// \brief start/goal in algebraic coordinates (problem->space().toCoordinates(jointValues)).
  /// \throws canny::Error for a wrong size or a non-finite entry.
  /// `workspace`: refinement kept from earlier queries of this decomposition
  /// (null: this query refines on its own and forgets).
  CellQueryResult query(const std::vector<double>& start, const std::vector<double>& goal,
                        const collision::PathChecker& checker, const CellQueryOptions& options = {},
                        CellQueryWorkspace* workspace = nullptr) const;

  /// Text with a trailing checksum line; deserialize() throws canny::Error on a bad checksum or
  /// a problem hash mismatch (Constraints::contentHash()).
  std::string serialize() const;
  /// `set` as in build() (the set the file was built on; null: the problem).
  static std::shared_ptr<const CellDecomposition> deserialize(const std::string& text,
      std::shared_ptr<const constraints::Constraints> problem,
      std::shared_ptr<const constraints::MinMaxSet> set = nullptr);

  /// Leaves for plotting: lower and upper corners (the decomposition's
  /// coordinates, toProblem()) and kind (0 free, 1 blocked, 2 undecided).
  void forEachCell(const std::function<void(const std::vector<double>&, const std::vector<double>&, int)>& f) const;

  /// The decomposition's coordinates of problem coordinates, and back (the
  /// same without a chart).
  std::vector<double> fromProblem(const std::vector<double>& q) const;
  std::vector<double> toProblem(const std::vector<double>& x) const;
  /// The box it subdivides (the set's).
  const std::vector<algebra::Interval>& box() const { return set_->box(); }

  /// Kind of leaf (0 free, 1 blocked, 2 undecided).
  enum Kind : std::uint8_t { Free = 0, Blocked = 1, Undecided = 2 };

private:
  friend class detail::CellRefiner;
  struct Node {
    int firstChild = -1;  ///< first of 2^d consecutive children, -1 for a leaf
    int leaf = -1;        ///< index into leaves_ for a leaf
  };
  struct Leaf {
    int lo[3] = {0, 0, 0};  ///< lower corner in units of 2^-maxDepth of the box
    int size = 0;           ///< edge length in the same units
    Kind kind = Undecided;
  };

  CellDecomposition();
  /// build() and buildSet(): problem null for a set alone.
  static std::shared_ptr<const CellDecomposition> construct(std::shared_ptr<const constraints::Constraints> problem,
                                                            const CellOptions& options,
                                                            std::shared_ptr<const constraints::MinMaxSet> set);
  /// Takes the set (null: the problem), checks its coordinates against the problem's.
  void adopt(std::shared_ptr<const constraints::Constraints> problem,
             std::shared_ptr<const constraints::MinMaxSet> set, const char* who);
  /// query() in the decomposition's coordinates (start, goal; startQ, goalQ:
  /// the same in the problem's); paths in the decomposition's.
  CellQueryResult queryCells(const std::vector<double>& startQ, const std::vector<double>& goalQ,
                             const std::vector<double>& start, const std::vector<double>& goal,
                             const collision::PathChecker& checker, const CellQueryOptions& options,
                             CellQueryWorkspace* workspace) const;
  /// Leaves, adjacency and components from nodes_ (after build or deserialize).
  void finish();
  /// f(a, b, sharesFace) once or twice for every pair of non-blocked leaves
  /// whose closed boxes intersect (from the smaller, or from both when equal).
  void forEachTouchingPair(const std::function<void(int, int, bool)>& f) const;
  double coord(int axis, long k) const;
  std::vector<double> centre(int leaf) const;
  /// Leaf containing the fine unit cell p (each in [0, 2^maxDepth)).
  int locateFine(const int* p) const;
  /// A leaf whose closed box contains x, or -1 outside the box.
  int locate(const std::vector<double>& x) const;

  std::shared_ptr<const constraints::Constraints> problem_;
  std::shared_ptr<const constraints::MinMaxSet> set_;  ///< classifies boxes (build's `set`, never null)
  const constraints::ChartedSet* chart_ = nullptr;     ///< set_ as a chart of the problem's coordinates
  std::vector<char> periodic_;                          ///< per axis: set_->periodic()
  std::uint64_t id_;  ///< unique in the process (a workspace's owner, never an address)
  int dim_ = 0;
  int depth_ = 0;
  int linkAttempts_ = 24;
  std::vector<Node> nodes_;      ///< breadth-first order, root first
  std::vector<Leaf> leaves_;
  std::vector<int> freeComp_;    ///< per leaf: free component, -1 unless free
  std::vector<int> openComp_;    ///< per leaf: open component, -1 for blocked
  CellStats stats_;
};

} // namespace canny::planner

#pragma once
/// \file
/// \brief A certificate that no path joins two configurations, from the
/// workspace: a point fixed inside a robot piece that the obstacles keep
/// apart.
///
/// Let p be a point strictly inside a convex piece of the robot (its vertex
/// centroid). At every free configuration p lies outside every obstacle's
/// closure: were it on or in an obstacle, the piece's interior near p would
/// meet the obstacle's interior (touching counts as collision). A path of
/// free configurations therefore moves p along a path in W = B \ (union of
/// the obstacles), where the box B encloses every position of p (interval
/// forward kinematics over the whole configuration box). If p at the start
/// and p at the goal lie in different components of W, no path exists.
///
/// W is a min-max set in three coordinates (a group per convex obstacle
/// piece, a leaf per face: n . p - c, positive outside; rho > 0 outside
/// every obstacle), so the certified cell decomposition decides it
/// (CellDecomposition::buildSet): the two points in different components of
/// the non-blocked cells. Decompositions are built one level deeper at a
/// time, until one separates the points, none is left undecided, or the
/// budget is spent.
///
/// This holds on every configuration space, free bodies (quaternions) and
/// arms included, where a separating slice does not apply: a robot in a
/// closed cage or room is cut off in the workspace, whatever it turns. It
/// proves nothing when the obstacles leave a way round in the workspace that
/// the robot cannot take (then the configuration space's own certificates
/// are needed); non-convex obstacle pieces are left out, which keeps it
/// sound (less obstacle, more W).

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/constraints/constraints.h"

namespace canny::planner {

struct WorkspaceSeparationOptions {
  int minDepth = 4;          ///< first decomposition's depth [1, 12]
  int maxDepth = 9;          ///< deepest decomposition [minDepth, 12]
  /// Wall-clock budget of one search (s), looked at between decompositions
  /// (one may run past it); only whether a proof is found depends on it.
  double maxSeconds = 0.1;
  const std::atomic<bool>* cancel = nullptr;
};

struct WorkspaceSeparation {
  std::string link;         ///< the robot piece's link
  Eigen::Vector3d point;    ///< the point, in the frame of the body that carries the link
  Eigen::Vector3d atStart, atGoal;  ///< where it is at the start and at the goal (root frame)
  int depth = 0;            ///< depth of the decomposition that separates
  long cells = 0;           ///< its leaves
};

/// Where a robot point must squeeze through on its way (a guide for the
/// planners that search, no proof).
struct WorkspacePassage {
  int body = -1;            ///< the body that carries the point
  std::string link;         ///< the robot piece's link
  Eigen::Vector3d point;    ///< the point, in the body's frame
  Eigen::Vector3d at;       ///< root frame: the centre of the narrowest cell of the widest way
  double clearance = 0.0;   ///< W's rho there (the obstacles' faces pushed out by the growth)
  bool straightBlocked = false;  ///< the straight segment between the point's ends meets the grown obstacles
  int depth = 0;            ///< depth of the decomposition it was found in
};

/// \brief The decompositions of one problem's workspace, kept from query to
/// query: W and its box depend on the robot piece, not on the query, so a
/// decomposition once built answers every later query in two point
/// locations, and a deeper one is built only when a query needs it.
/// Thread-safe (one mutex).
class WorkspaceSeparator {
public:
  explicit WorkspaceSeparator(std::shared_ptr<const constraints::Constraints> problem);
  ~WorkspaceSeparator();
  /// \brief A robot point that the obstacles keep apart between start and
  /// goal (coordinates of the problem), or nothing. Pieces are tried in the
  /// order of how far their point moves between start and goal, farthest
  /// first; each from its deepest kept decomposition on.
  /// \throws canny::Error for coordinates of the wrong size.
  std::optional<WorkspaceSeparation> separate(const std::vector<double>& start, const std::vector<double>& goal,
                                              const WorkspaceSeparationOptions& opt = {}) const;

  /// \brief The narrowest place of the widest way of a point between start
  /// and goal (coordinates of the problem): of the pieces on a body that a
  /// floating joint moves from the root (floatingRootJoint()), the one whose
  /// point moves farthest; CellDecomposition::widestPassage through W's
  /// decomposition, built down to `depth` as far as opt.maxSeconds allows
  /// (checked between decompositions; otherwise the deepest kept), with the
  /// distance to the nearest grown obstacle as the width, and the places
  /// within twice the piece's reach (its farthest vertex from the point) of
  /// an end left out. The widths are ordered once per decomposition (the first
  /// search pays it, about 0.1-0.4 s at depth 7 of the bench's scenes,
  /// outside opt.maxSeconds) and kept. Nothing when the narrowest place is
  /// as wide as the piece's reach (it turns freely there), when no
  /// such piece has an inner point, its point does not move, or the
  /// decomposition holds no passage (it separates the ends, or they share a
  /// leaf or touching leaves).
  std::optional<WorkspacePassage> passage(const std::vector<double>& start, const std::vector<double>& goal,
                                          int depth = 7, const WorkspaceSeparationOptions& opt = {}) const;

private:
  struct Piece;
  /// A piece's point at the start and at the goal (root frame).
  struct Moving {
    int piece;
    double moved;  ///< |b - a|
    Eigen::Vector3d a, b;
  };
  /// The pieces whose point moves between start and goal (coordinates of the
  /// problem), farthest first. \throws canny::Error for a wrong size, naming `who`.
  std::vector<Moving> movingPoints(const std::vector<double>& start, const std::vector<double>& goal,
                                   const char* who) const;
  /// The piece's next deeper decomposition, when the budget allows one.
  /// False when none was built (exhausted, spent, or too large for it).
  bool deepen(Piece& k, const WorkspaceSeparationOptions& opt, double secondsLeft) const;
  std::shared_ptr<const constraints::Constraints> problem_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<Piece>> pieces_;  ///< per robot piece (null: no inner point)
};

/// The group joint of a floating joint that moves `body` from the root, or
/// null when the body moves otherwise (its position coordinates are then not
/// its position).
const cspace::GroupJoint* floatingRootJoint(const cspace::ConfigurationSpace& space, int body);

/// \brief WorkspaceSeparator(problem).separate(start, goal, opt), nothing kept.
std::optional<WorkspaceSeparation> findWorkspaceSeparation(std::shared_ptr<const constraints::Constraints> problem,
                                                           const std::vector<double>& start,
                                                           const std::vector<double>& goal,
                                                           const WorkspaceSeparationOptions& opt = {});

} // namespace canny::planner

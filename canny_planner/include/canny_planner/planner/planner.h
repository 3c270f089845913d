#pragma once
/// \file
/// \brief The planner facade: validates a request, asks the roadmap (ch. 4) for
/// a path, turns it into joint-space waypoints that are certified collision-free
/// *as executed* (linear in joint values, DESIGN.md §6), shortens it with
/// shortcuts the exact checker proves free, and keeps the three answers apart:
/// a path, a certified "no path exists", or "not found" with the reason.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/roadmap/roadmap.h"

namespace canny::planner {

enum class PlanStatus {
  Success,          ///< waypoints certified free as executed
  NoPathExists,     ///< start and goal in different components, every decision certified
  NotFound,         ///< no path, and no certificate that none exists (see message)
  InvalidState,     ///< wrong size, NaN, outside the joint limits
  StartInCollision,
  GoalInCollision,
  Cancelled
};
const char* toString(PlanStatus s);

/// Tunable parameters (ranges in brackets).
struct PlanOptions {
  bool shorten = true;            ///< greedy shortcuts proven free [on/off]
  int maxShortcutChecks = 200;    ///< segment checks spent on shortcuts [0, 10000]
  int maxSubdivisionDepth = 12;   ///< bisections of a roadmap segment that does not
                                  ///< certify as executed [0, 30]
  /// rho samples per returned segment, at least one per 0.02 rad or m of
  /// its length [1, 1000]
  int clearanceSamples = 16;
  /// Roadmap curves of the free-space roadmap run along obstacle boundaries
  /// (rho = 0); their points are pushed up the gradient of rho to at least
  /// this generalized distance (m) before segments are certified [0, 0.05].
  double boundaryOffset = 2e-3;
  /// The returned path's clearance is raised towards this generalized
  /// distance (m): inner waypoints, and the lowest points of segments, are
  /// pushed up the gradient of rho, and shortcuts may not lower the clearance
  /// below min(target, the clearance of what they replace). Every kept
  /// segment is certified as executed, so this trades checks for margin,
  /// never safety; 0 turns it off [0, 0.2].
  double clearanceTarget = 0.02;
  int maxClearanceChecks = 60;    ///< segment checks spent on raising the clearance [0, 10000]
  /// Look for a point of the robot that the obstacles keep apart between
  /// start and goal (workspace_separation.h; any space, free bodies
  /// included): before the structure with 40 % of the time below (the
  /// handle keeps the decompositions, so later queries are answered from
  /// them), and after it when neither a path nor a certified "none" came.
  /// The same decompositions guide the freeway tracer of a free body through
  /// the workspace's narrowest passage (passage_guide.h) [on/off].
  bool workspaceSeparation = true;
  /// Its wall-clock cap after the structure (s), looked at between
  /// decompositions [0.001, 3600].
  double workspaceSeparationSeconds = 0.25;
  /// When neither a path nor a certified "none" comes from the structure, look
  /// for a coordinate slice of C-obstacle between start and goal
  /// (separating_slice.h) [on/off].
  bool sliceSearch = true;
  /// Its wall-clock cap (s): cheap on the prism form, where a blocking slice
  /// is usually proven by a handful of boxes; the wedge form's bounds make
  /// each box costly, so the cap keeps failing queries fast [0.001, 3600].
  double sliceSearchSeconds = 0.25;
  /// Query-time refinement of a cell decomposition (its cancel flag is this
  /// struct's `cancel`).
  CellQueryOptions cellQuery;
  /// When that refinement stops on its budget and no separating slice is
  /// found, the refinement resumes for this long (s; 0 = not), its box cap
  /// scaled with the time. Services give it most of a request's remaining
  /// allowed time, so cheap certificates come first [0, 3600].
  double cellQueryExtraSeconds = 0.0;
  /// The freeway tracer's time cap (s; 0 = the planner's own option),
  /// counted from the start of plan(): alone on high-DOF spaces, and beside
  /// every cell decomposition (RoadmapHandle::freeways). There, with a cap
  /// above 0, the cells' first refinement stops after 0.1 s, and the rest of
  /// cellQuery.maxSeconds goes half to the tracer and half to the further
  /// refinement; the tracer runs with the cap less the time a full first
  /// refinement and the slice search would take and less half of
  /// cellQueryExtraSeconds (the further refinement keeps the other half),
  /// plus that half, so the request takes what it took with the whole first
  /// refinement. With 0 here the first refinement is as asked and the
  /// tracer runs as long as it [0, 3600].
  double freewaySeconds = 0.0;
  const std::atomic<bool>* cancel = nullptr;
};

struct PlanResult {
  PlanStatus status = PlanStatus::NotFound;
  /// Success: every segment certified free as executed; NoPathExists: certified.
  bool certified = false;
  std::string message;
  /// Joint values (group order), start to goal.
  std::vector<std::vector<double>> waypoints;
  /// Sum of Euclidean segment lengths in joint space (rad, m).
  double length = 0.0;
  /// Minimum of rho over the waypoints and the clearance samples of each segment
  /// (a sampled figure for the report; safety comes from the exact checks).
  double clearance = 0.0;
  double seconds = 0.0;
  int roadmapSegments = 0;   ///< segments of the roadmap path before conversion
  int certifiedChecks = 0;   ///< joint-linear segment checks run
};

/// \brief Plans on a built roadmap or cell decomposition (whichever the handle
/// holds). Thread-safe (all inputs immutable).
/// \param[in] start, goal joint values in the group's order (radians, metres).
PlanResult plan(const constraints::Constraints& constraints, const RoadmapHandle& structure,
                const collision::PathChecker& checker, const std::vector<double>& start,
                const std::vector<double>& goal, const PlanOptions& options = {});

/// \brief Validates a state: Success, InvalidState or (when `requireFree`)
/// StartInCollision with a message naming the link and obstacle. `role` is
/// "start", "goal" or "state" (used in the message and to pick the status).
PlanStatus validateState(const constraints::Constraints& constraints,
                         const std::vector<double>& jointValues, const std::string& role,
                         std::string& message);

/// \brief Times for waypoints: each segment lasts max_j |dq_j| / v_j (v_j the
/// URDF velocity limit of joint value j, `defaultVelocity` where none), at
/// least `minSegment` seconds, so times strictly increase from 0.
std::vector<double> timeParametrize(const constraints::Constraints& constraints,
                                    const std::vector<std::vector<double>>& waypoints,
                                    double velocityScale = 1.0, double defaultVelocity = 1.0,
                                    double minSegment = 1e-3);

} // namespace canny::planner

#pragma once
/// \file
/// \brief The freeway planner guided through the workspace's narrowest
/// passage.
///
/// A free body that must pass a hole in a wall is a narrow passage of the
/// configuration space that the freeways, swept from start and goal, rarely
/// meet: the hole is a small part of the slices through the wall. The
/// workspace knows where it is. The certified decomposition of W (the
/// positions a point of the body can take, workspace_separation.h) holds the
/// widest way of that point from its start to its goal position, and the
/// narrowest cell of that way is the passage
/// (CellDecomposition::widestPassage). A body whose position is its own
/// coordinates (a floating joint from the root; arms are not searched) is put there, turned to the
/// orientation of most clearance, and the freeways run from the start to that
/// configuration and from it to the goal: two queries inside open space.
///
/// Nothing here certifies anything or replaces a search: the passage only
/// chooses an intermediate goal, and every returned segment is one the
/// freeway planner's exact checks proved free.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/planner/freeway_planner.h"
#include "canny_planner/planner/workspace_separation.h"

namespace canny::planner {

/// \brief Joint values that put the passage's point at `p.at`, for a body on
/// a floating joint from the root (floatingRootJoint()): of the start's
/// orientation, the goal's and the 24 turns that map the coordinate axes
/// onto each other, the one of largest rho there, then refined by turns about
/// the joint frame's axes (0.3 rad, halved while at least 0.01) while rho grows;
/// the quaternion on the start's side. The other joints keep the start's
/// values. Nothing when the body moves otherwise, the position leaves the
/// joint's coordinate box, or the configuration found is not proven free
/// (validateState()).
std::optional<std::vector<double>> passageConfiguration(const constraints::Constraints& c, const WorkspacePassage& p,
                                                        const std::vector<double>& start,
                                                        const std::vector<double>& goal);

/// What guidedFreewayQuery did beside the result.
struct GuidedFreeway {
  FreewayResult result;   ///< the path or the last reason; stats summed over every query run
  std::vector<WorkspacePassage> passages;  ///< the passages the path goes through, in order
};

/// \brief FreewayPlanner::query(start, goal) with the passage as an
/// intermediate goal: first through it when the straight segment of the
/// point meets the obstacles (the plain query otherwise), then the other way
/// with the time left. Each side of a passage is guided the same way, two
/// levels deep (up to three passages in a row). `seconds` > 0 caps the whole
/// (the planner's own cap otherwise); each passage search gets a tenth of
/// its leg's time, looked at between its decompositions (one may run past
/// it; the first search of a decomposition also orders its leaves, outside
/// that share). The tracer's caps of checks and events hold per tracer call,
/// of which a guided query makes at most seven. Joint values.
GuidedFreeway guidedFreewayQuery(const FreewayPlanner& freeways, const WorkspaceSeparator* separator,
                                 const constraints::Constraints& c, const std::vector<double>& start,
                                 const std::vector<double>& goal, const collision::PathChecker& checker,
                                 const std::atomic<bool>* cancel = nullptr, double seconds = 0.0);

} // namespace canny::planner

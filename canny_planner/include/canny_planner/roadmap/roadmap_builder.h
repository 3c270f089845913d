#pragma once
/// \file
/// \brief The basic roadmap R0 (4.19) of a MinMaxSet of dimension 1..3, one
/// level of the recursion at a time: events by the certified box solver,
/// silhouette curves traced between them, slices near every critical value
/// built recursively (the base case dim = 1 is the exact line computation),
/// and the slice roadmaps joined to the silhouette where its curves cross.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/constraints/min_max_set.h"
#include "canny_planner/roadmap/curve_tracer.h"
#include "canny_planner/roadmap/krawczyk.h"
#include "canny_planner/roadmap/roadmap_graph.h"

namespace canny::roadmap {

/// The machine's hardware threads (at least 1): BuildOptions' default.
int defaultThreads();

/// Tunable parameters (ranges in brackets).
struct BuildOptions {
  std::uint64_t seed = 1;       ///< generic rotation seed [any]
  double sliceOffset = 1e-3;    ///< slices below the first and above the last critical value, at this * box scale [1e-6, 1e-2]
  int localizeDepth = 4;        ///< bisections per coordinate when localizing [1, 8]
  /// Threads of the top level's localization, events and slices (and of a
  /// query's two slices); the graph does not depend on them [1, 256].
  int threads = defaultThreads();
  /// Coordinates the roadmap is built in through the quarter-angle chart
  /// (QuarterAngleSet, for tan-half joint coordinates): one flag per
  /// coordinate of the set, or empty for none. Used by Roadmap::build and
  /// Roadmap::restore (which must be given the same flags).
  std::vector<bool> quarterAngle;
  /// Localization keeps its boundary boxes (on a two-dimensional level also
  /// its free and blocked boxes, which the level's lines take as decided)
  /// and, per box, every combination of the box's possibly decisive pieces. Beyond this estimate of their
  /// memory the recursion stops and the build is not certified (a noted
  /// undecided decision). Per level of the recursion, so a build holds at most
  /// a few times this [1 KiB, 16 GiB].
  long maxLocalizeBytes = 512L << 20;
  TraceOptions trace;
  /// Event solver; boxes where a piecewise smooth leaf may have a kink (no
  /// Jacobian enclosure) stop splitting at 1e-4 x box scale (undecided).
  KrawczykOptions solver{1e-9, 200000, 1e-4};
  /// Progress: fraction in [0, 1] and stage name. Called from the building thread.
  std::function<void(double, const std::string&)> progress;
  /// Set to true (from any thread) to stop; the build returns with stats.cancelled.
  const std::atomic<bool>* cancel = nullptr;
};

struct BuildStats {
  int strata = 0;             ///< leaf combinations that may carry a stratum (after localizing)
  int silhouetteCurves = 0;   ///< traced curve pieces inside S
  int criticalPoints = 0;     ///< events and critical points whose x1 are critical values (all levels)
  int joins = 0;              ///< events whose x1 is no critical value (NodeKind::Join; all levels)
  int slices = 0;             ///< slice roadmaps built (all levels)
  int undecided = 0;          ///< decisions not certified
  int flatSystems = 0;        ///< critical and fold systems of flat pieces decided in one slice (all levels)
  int freeBoxes = 0, blockedBoxes = 0, boundaryBoxes = 0;
  bool cancelled = false;
  std::vector<std::string> notes;  ///< why something is undecided (and remarks, kRemarkPrefix)
  void merge(const BuildStats& o);
  /// The first note of a decision that keeps the build from being certified ("" if none).
  std::string firstUndecided() const;
  /// Notes of decisions left open that cannot change the components start with this.
  static constexpr const char* kRemarkPrefix = "(kept, does not affect certification) ";
};

struct LevelResult {
  RoadmapGraph graph;             ///< in the level's coordinates
  std::vector<int> queryNodes;    ///< one per query point (-1 if it could not be linked)
  BuildStats stats;
};

/// body(k, main) for k = 0 .. count-1, taken in order by `threads` threads
/// (main: the calling thread, the one that may report progress). A cancel
/// stops taking work; an exception on one thread stops the others from
/// taking more and is rethrown here (the calling thread's first).
void parallelFor(size_t count, int threads, const std::atomic<bool>* cancel,
                 const std::function<void(size_t, bool)>& body);

/// Builds the roadmap of `set` and links `queries` (points of the set, in its
/// coordinates) by Algorithm 4.5 (the roadmap of the slice through each point).
/// depth is the recursion level (0 at the top), used for threading and progress.
LevelResult buildLevel(std::shared_ptr<const constraints::MinMaxSet> set, const std::vector<Eigen::VectorXd>& queries,
                       const BuildOptions& opt, int depth = 0);

/// Adds the roadmap `child` of the slice x1 = c to `parent` (a level of set
/// `set`): lifts it, splits the parent's silhouette edges where they cross the
/// slice, and links each crossing to the child node with the same vanishing
/// leaves. Returns the parent ids of the child's query nodes.
std::vector<int> mergeSlice(const constraints::MinMaxSet& set, RoadmapGraph& parent, double c,
                            const LevelResult& child, BuildStats& stats);

} // namespace canny::roadmap

#pragma once
/// \file
/// \brief Getting a roadmap for a problem: from the on-disk cache keyed by the
/// content hash of robot, planning group and scene (shared by the CLI and the
/// node), or by building it and storing it atomically (temporary file, then
/// rename; a checksum guards every load, so a torn or corrupted file is
/// rebuilt, never used).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "canny_planner/constraints/constraints.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/freeway_planner.h"
#include "canny_planner/roadmap/roadmap.h"
#include "canny_planner/voronoi/simplified_voronoi.h"

namespace canny::planner {

struct RoadmapServiceOptions {
  /// Cache folder; empty = no cache. Default: $CANNY_CACHE_DIR, else
  /// $XDG_CACHE_HOME/canny_planner, else $HOME/.cache/canny_planner.
  std::string cacheDir = defaultCacheDir();
  /// "roadmap": the silhouette roadmap (ch. 4); "cells": the certified cell
  /// decomposition (the localization step of the roadmap construction, a
  /// complete-within-its-resolution method of its own); "voronoi": the
  /// simplified Voronoi diagram (ch. 5, two-dimensional spaces), for paths of
  /// maximum clearance; "freeways": the opportunistic freeway tracing of
  /// freeway_planner.h, which "roadmap" and "cells" become where the set has
  /// more than three dimensions (6-7 joints, free bodies) and charting its
  /// circles does not bring it to three (an SE(2) robot gets "cells",
  /// effectivePlanner()). Joins the key.
  std::string planner = "roadmap";
  roadmap::BuildOptions build;
  /// Cell decomposition defaults for services: a bounded build (about 1 ms per
  /// cell on robot spaces), cells beyond the budget stay undecided.
  CellOptions cells = defaultCellOptions();
  voronoi::VoronoiOptions voronoi;
  /// Planner "voronoi": the diagram of the constraints with type C primitives
  /// normalized (constraints::ConstraintsOptions::normalizeTypeC, thesis §5.1:
  /// the thesis' completeness proof assumes unit gradients; left unnormalized
  /// by default, as it suggests). Planar robots among upright prisms (the
  /// prism form) have no type C primitives. Joins the key. Other planners
  /// decide signs only and ignore it.
  bool normalizeTypeC = false;
  FreewayOptions freeways;

  static CellOptions defaultCellOptions() {
    CellOptions c;
    c.maxDepth = 6;
    c.maxCells = 5000;
    return c;
  }

  static std::string defaultCacheDir();
};

/// \brief What a planner name builds: one of the four structures; with
/// `cells`, `freeways` as well, for what the cells leave undecided.
class WorkspaceSeparator;  // workspace_separation.h

struct RoadmapHandle {
  std::shared_ptr<const roadmap::Roadmap> roadmap;
  std::shared_ptr<const CellDecomposition> cells;
  /// Built, never cached: the diagram of a 2-D space takes seconds.
  std::shared_ptr<const voronoi::VoronoiDiagram> voronoi;
  /// With `voronoi`: the chart it was built in, null when it is built in the
  /// space's coordinates. Wide revolute ranges are charted by quarter angles
  /// (roadmap::QuarterAngleSet), as the roadmap charts them: equal boxes are
  /// then nearly equal in angle.
  std::shared_ptr<const roadmap::QuarterAngleSet> voronoiChart;
  /// Nothing built: traced per query (high-DOF spaces), never certified.
  /// Beside `cells`: traced within what is left of a request's time when the
  /// cells' first refinement stops on its budget (the cells decide the
  /// certified answers, the tracer adds paths the refinement did not reach in
  /// time; plan()).
  std::shared_ptr<const FreewayPlanner> freeways;
  /// The set it was built on (roadmapSet() of the problem; the diagram is
  /// built on voronoiChart over it when that is set); planning uses its
  /// bounds for certificates too. Null in handles made by hand: the problem.
  std::shared_ptr<const constraints::MinMaxSet> set;
  /// With `cells`: the refinement its queries share (CellQueryWorkspace).
  std::shared_ptr<CellQueryWorkspace> cellWorkspace;
  /// The workspace certificate's decompositions, kept for every query
  /// (workspace_separation.h); set by obtainRoadmap() and the loaders, null
  /// in handles made by hand (plan() then makes one per query).
  std::shared_ptr<const WorkspaceSeparator> workspaceSeparator;
  bool fromCache = false;
  std::string key;          ///< cache key (hash of problem, planner and build seed)
  std::string cacheNote;    ///< why a cached file was not used, if one was rejected

  explicit operator bool() const { return roadmap || cells || voronoi || freeways; }
  /// Space coordinates to the diagram's, and back (the same without a chart).
  std::vector<double> toDiagram(const std::vector<double>& coordinates) const;
  std::vector<double> fromDiagram(const std::vector<double>& diagram) const;
  /// With `voronoi`: space coordinates of pieces + 1 points along an edge's
  /// chord (straight in the diagram's coordinates), for drawing it.
  std::vector<std::vector<double>> chordPoints(const voronoi::VoronoiEdge& edge, int pieces) const;
  bool certified() const;
  bool cancelled() const;
  double buildSeconds() const;
};

/// Planner names accepted by obtainRoadmap(): "roadmap", "cells", "voronoi", "freeways".
bool knownPlanner(const std::string& name);

/// The cache key of a problem for a planner and build options.
std::string roadmapKey(const constraints::Constraints& problem, const RoadmapServiceOptions& opt);

/// The set a planner works on: the exact planar (prism) form of the problem
/// where it applies (constraints::PrismForm; with exact contacts for the
/// roadmap, PrismFormOptions), else the problem itself.
std::shared_ptr<const constraints::MinMaxSet> roadmapSet(std::shared_ptr<const constraints::Constraints> problem,
                                                         const std::string& planner = "cells");

/// The roadmap's build options for a problem: `base` with every tan-half
/// joint coordinate whose range passes |u| = 1 (more than pi/2 from the
/// chart's centre) in the quarter-angle chart (BuildOptions::quarterAngle,
/// roadmap::QuarterAngleSet), where boxes of equal width are nearly equal in
/// angle over the whole joint range. Used to build and to restore.
roadmap::BuildOptions roadmapBuildOptions(const constraints::Constraints& problem, const roadmap::BuildOptions& base);

/// The planner a name resolves to for a problem: for "roadmap" and "cells"
/// where the problem has more than three coordinates (both are built for
/// dimension <= 3 only), "cells" where charting its circles leaves three or
/// fewer (an SE(2) robot: cellSet()), else "freeways"; otherwise the name
/// itself.
std::string effectivePlanner(const constraints::Constraints& problem, const std::string& name);

/// The coordinate pairs (c, s) of the problem's circles (continuous joints,
/// planar rotations); empty where it has a quaternion (a floating joint).
std::vector<std::pair<int, int>> circlePairs(const constraints::Constraints& problem);

/// The set the cell decomposition is built on: roadmapSet(problem, "cells"),
/// in roadmap::AngleChartSet's chart where the problem has circles (each one
/// angle coordinate v = tan(theta/4), periodic), else as it is.
std::shared_ptr<const constraints::MinMaxSet> cellSet(std::shared_ptr<const constraints::Constraints> problem);

/// Loads the cached roadmap or builds (and caches) it.
/// \throws canny::Error if the cache folder cannot be created or written.
RoadmapHandle obtainRoadmap(std::shared_ptr<const constraints::Constraints> problem,
                            const RoadmapServiceOptions& opt);

/// Cached roadmap only (nullptr roadmap when absent or rejected; see cacheNote).
RoadmapHandle loadCachedRoadmap(std::shared_ptr<const constraints::Constraints> problem,
                                const RoadmapServiceOptions& opt);

/// Writes a roadmap file atomically (temporary file + rename).
void saveRoadmapFile(const RoadmapHandle& handle, const std::string& path);

/// Reads a roadmap file written for this problem.
/// \throws canny::Error when the file is missing, corrupted (checksum) or for another problem (key).
RoadmapHandle loadRoadmapFile(std::shared_ptr<const constraints::Constraints> problem,
                              const std::string& path, const RoadmapServiceOptions& opt);

} // namespace canny::planner

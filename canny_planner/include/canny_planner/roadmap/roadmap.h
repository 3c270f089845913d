#pragma once
/// \file
/// \brief The built roadmap of a MinMaxSet (immutable, shared) and its queries:
/// start and goal linked by Algorithm 4.5, then A* over the graph.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "canny_planner/roadmap/roadmap_builder.h"
#include "canny_planner/roadmap/transformed_set.h"

namespace canny::roadmap {

enum class QueryStatus { PathFound, ProvenNoPath, NotFound, StartInvalid, GoalInvalid };
const char* toString(QueryStatus s);

struct QueryResult {
  QueryStatus status = QueryStatus::NotFound;
  std::string reason;
  std::vector<Eigen::VectorXd> path;   ///< original coordinates, start to goal
  int uncertifiedSegments = 0;         ///< path segments the line check could not prove in S (-1: not checked)
  double length = 0;
};

class Roadmap {
public:
  /// Builds R0 of `set` in coordinates rotated by genericRotation(n, opt.seed),
  /// after the quarter-angle chart of the coordinates opt.quarterAngle names.
  static std::shared_ptr<const Roadmap> build(std::shared_ptr<const constraints::MinMaxSet> set,
                                              const BuildOptions& opt = {});

  /// \brief Rebuilds a roadmap from a graph in rotated coordinates (as
  /// rotatedGraph() returned it) and its statistics, e.g. from a cache file.
  /// The set and options must be those of the original build (same seed).
  static std::shared_ptr<const Roadmap> restore(std::shared_ptr<const constraints::MinMaxSet> set,
                                                const BuildOptions& opt, RoadmapGraph rotatedGraph,
                                                BuildStats stats, double buildSeconds);

  /// Graph in the set's original coordinates (mapped on the first call;
  /// thread-safe).
  const RoadmapGraph& graph() const;
  const BuildStats& stats() const { return stats_; }
  /// Graph in the generic (rotated, charted) coordinates the roadmap was built in.
  const RoadmapGraph& rotatedGraph() const { return graphRotated_; }
  double buildSeconds() const { return buildSeconds_; }
  /// Every decision certified (no undecided event, trace, slice or merge).
  bool certified() const { return stats_.undecided == 0 && !stats_.cancelled; }
  /// Components of the graph among nodes on an edge (and query nodes).
  int numComponents() const;
  const RotatedSet& rotatedSet() const { return *rotated_; }

  /// Plans from start to goal (original coordinates). Each point is linked to
  /// the roadmap by a straight segment proven inside S to a nearby node, else
  /// by the roadmap of its slice (Algorithm 4.5). ProvenNoPath only when the
  /// roadmap and the link slices built are certified. With checkSegments, every
  /// segment of the path, straight in the coordinates the roadmap was built in
  /// (a curve of the original ones where a quarter-angle chart is used), is
  /// analysed by the line check (uncertifiedSegments); callers that certify
  /// segments their own way (the planner checks the executed, joint-linear
  /// motion) pass false.
  QueryResult query(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, bool checkSegments = true) const;

private:
  /// The set's coordinates from the built ones and back.
  Eigen::VectorXd toOriginal(const Eigen::VectorXd& y) const;
  Eigen::VectorXd fromOriginal(const Eigen::VectorXd& x) const;
  /// Builds chart_ (where opt_ asks for it) and rotated_ over `set`.
  void wrap(std::shared_ptr<const constraints::MinMaxSet> set);
  /// Fills graphOriginal_ from graphRotated_.
  void mapToOriginal() const;

  std::shared_ptr<const QuarterAngleSet> chart_;  ///< null without a quarter-angle chart
  std::shared_ptr<const RotatedSet> rotated_;
  BuildOptions opt_;
  RoadmapGraph graphRotated_;
  /// graphRotated_ in original coordinates: queries need only the rotated
  /// graph (a roadmap loaded to answer one query does not map 60,000 edges).
  mutable RoadmapGraph graphOriginal_;
  mutable std::once_flag mapped_;
  BuildStats stats_;
  double buildSeconds_ = 0;
};

} // namespace canny::roadmap

#pragma once
/// \file
/// \brief The roadmap machinery used opportunistically, for spaces where the
/// complete roadmap does not build (6–7 joints, free bodies): freeways and
/// bridges traced from start and goal only, events resolved when a trace meets
/// them, stopped once the two sides connect (the opportunistic planner Canny and
/// Lin built on this roadmap, 1990).
///
/// Slices are the hyperplanes d . q = c of the joint values (what the robot
/// executes linearly), d the unit direction from start to goal. A *freeway* is a silhouette of the graph
/// of the clearance rho (the min-max function of ch. 5, Constraints): the locus
/// of local maxima of rho within the slices, followed as c moves by predictor
/// (a step along d) and corrector (ascent of rho inside the slice, a bounded
/// distance per step). Where it cannot go on (rho falls to 0, a joint limit, a
/// step that the exact checker does not prove free) it has met an event. The
/// event is resolved by *bridges*: inside that slice, the same tracing along
/// a few seeded directions orthogonal to d (ascent in the slice minus that
/// direction), trying at every point to leave the slice along d again; the
/// first exit starts a new freeway. Every accepted step, on freeways, bridges
/// and the final link between the two sides, is a joint-linear segment the
/// exact path checker certified free, so the path holds as executed. Nothing
/// is sampled. The search is not complete: "not found" never means "none".

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/constraints.h"

namespace canny::planner {

/// Tunable parameters (ranges in brackets).
struct FreewayOptions {
  double step = 0.15;          ///< predictor step along d, in rad and m [1e-3, 1]
  double minStep = 4e-3;       ///< steps halve down to this before an event is declared [1e-5, step]
  double leash = 2.0;          ///< corrector travel per step, in steps [0.5, 10]
  int ascentIterations = 6;    ///< corrector iterations per step [1, 100]
  int bridgeDirections = 3;    ///< seeded directions per event, each traced both ways [1, 8]
  int bridgeSteps = 40;        ///< steps per bridge direction [1, 1000]
  int bridgeDepth = 2;         ///< levels of bridges from bridges' own events [1, 4]
  int maxEvents = 60;          ///< events resolved per query [1, 10000]
  int sweeps = 4;              ///< sweep directions tried: start to goal, then joint axes [1, 16]
  long maxChecks = 6000;       ///< exact segment checks per query [10, 1e7]
  double maxSeconds = 30.0;    ///< wall clock per query [0.01, 3600]
  std::uint64_t seed = 1;      ///< bridge directions (reproducible)
  const std::atomic<bool>* cancel = nullptr;
};

struct FreewayStats {
  int nodes = 0;          ///< accepted points (both sides)
  int sweeps = 0;         ///< sweep directions tried
  int freeways = 0;       ///< freeway traces started
  int events = 0;         ///< dead ends met and bridged
  int links = 0;          ///< slices where both sides met, linked inside the slice
  int bridgeSteps = 0;
  long checks = 0;        ///< exact joint-linear segment checks
  double seconds = 0.0;
};

struct FreewayResult {
  bool found = false;
  /// Joint values (group order), from exactly the start to exactly the goal;
  /// consecutive points are joined by joint-linear segments certified free.
  std::vector<std::vector<double>> path;
  std::string reason;     ///< why not found (budget, cancelled, no exit)
  FreewayStats stats;
};

/// \brief Traces freeways between two free configurations. Immutable; each
/// query allocates its own workspace (thread-safe).
class FreewayPlanner {
public:
  FreewayPlanner(std::shared_ptr<const constraints::Constraints> constraints, const FreewayOptions& options = {});

  /// \param[in] start, goal joint values (group order), free.
  /// \param[in] cancel, maxSeconds  this query's own stop flag and time cap
  ///            (used when set / positive, besides the options').
  FreewayResult query(const std::vector<double>& start, const std::vector<double>& goal,
                      const collision::PathChecker& checker, const std::atomic<bool>* cancel = nullptr,
                      double maxSeconds = 0.0) const;

  const FreewayOptions& options() const { return opt_; }

private:
  std::shared_ptr<const constraints::Constraints> constraints_;
  FreewayOptions opt_;
};

} // namespace canny::planner

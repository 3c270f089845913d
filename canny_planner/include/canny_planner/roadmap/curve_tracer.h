#pragma once
/// \file
/// \brief Predictor-corrector continuation along a curve F = 0 (m - 1 equations
/// in m unknowns): silhouette curves between events (§4.6, Algorithm 4.3's
/// curve segments). Step control refuses a step on any doubt: slow Newton
/// contraction, a corrected point far from the prediction, a tangent turning
/// too fast, or a chord midpoint far from the curve; it then halves the step.
/// This is a checked, not a certified, tube.

#include <vector>

#include <Eigen/Core>

#include "canny_planner/roadmap/stratum_system.h"

namespace canny::roadmap {

struct TraceOptions {
  double initialStep = 0.02;
  double maxStep = 0.05;
  double minStep = 1e-9;
  int maxSteps = 20000;
};

struct TraceResult {
  enum Status { ReachedEvent, LeftBox, MaxSteps, Failed } status = Failed;
  std::vector<Eigen::VectorXd> polyline;
  int endEvent = -1;            ///< index into the event list when ReachedEvent
  std::vector<int> criticalAt;  ///< polyline indices where the x1-tangent changed sign (inserted points)
};

/// Traces from events[start] in direction sign * tangent until another event
/// on the curve (events: points known to lie on it; start may be reached again on a loop).
TraceResult traceCurve(const AtomEvaluator& eval, const CurveSpec& curve, const std::vector<algebra::Interval>& box,
                       const std::vector<Eigen::VectorXd>& events, int start, double sign,
                       const TraceOptions& opt);

/// Newton onto the curve within the hyperplane through x orthogonal to
/// `normal` (m - 1 free directions); false if it does not converge.
bool correctInHyperplane(const AtomEvaluator& eval, const CurveSpec& curve, const Eigen::VectorXd& normal,
                         Eigen::VectorXd& x);

/// Newton onto the curve with the first coordinate held fixed (where a traced
/// curve crosses a slice), patient with slow contraction near a fold of the
/// curve (two close roots) but false if x would move by more than maxMove.
bool correctAtFixedX1(const AtomEvaluator& eval, const CurveSpec& curve, Eigen::VectorXd& x, double maxMove);

} // namespace canny::roadmap

// Joint-linear segments (what a controller executes, DESIGN.md §6): the
// certified sweep of sweep.h down to jointLinearMinWidth, then the interval
// wedge predicate over each finest subinterval; see path_checker.h.

#include <functional>

#include "canny_planner/collision/path_checker.h"
#include "pair_exact.h"
#include "sweep.h"

namespace canny::collision {

namespace detail {
void addStatic(const constraints::Constraints& c, TruthSet& total, std::vector<std::string>& names);
void fillReport(const constraints::Constraints& c, const std::vector<PairGeometry>& pairs, const TruthSet& total,
                const std::vector<std::string>& staticNames,
                const std::function<bool(std::int64_t, double, Contact&)>& name, SegmentReport& rep);
bool nameByEvaluation(const constraints::Constraints& c, const SegmentMotion& motion, const TruthSet& total,
                      std::int64_t tag, double s, Contact& ct);
void stoppedReport(const constraints::Constraints& c, const std::vector<PairGeometry>& pairs, const SweepResult& sr,
                   const SegmentMotion& motion, SegmentReport& rep);
bool staticOnly(const constraints::Constraints& c, const std::vector<PairGeometry>& pairs, SegmentReport& rep);

namespace {

/// The finest subinterval [a, b] of one pair: interval poses over it, the
/// bounding tests and the three-valued wedge predicate (2.13).
TruthSet leafTest(const PairGeometry& g, int k, const SegmentMotion& motion, double a, double b) {
  std::vector<HTI> XI;
  motion.transformsOver(a, b, XI);
  IntervalPiece P, Q;
  P.place(*g.P, XI[g.bodyP]);
  Q.place(*g.Q, g.bodyQ >= 0 ? XI[g.bodyQ] : HTI::identity());
  const bool apart = g.bodyQ < 0 ? sphereBoxApart(g.centerP, g.radiusP, XI[g.bodyP], g.boxQ)
                                 : spheresApart(g.centerP, g.radiusP, XI[g.bodyP], g.centerQ, g.radiusQ, XI[g.bodyQ]);
  TruthSet t;
  if (apart || separatedByFace(P, Q)) return t;
  const Truth o = wedgeOverlap(P, Q);
  const std::int64_t tag = makeTag(k, kSweepTag);
  const Span sp{a, b, tag, tag};
  if (o == kFalse) return t;
  appendSpan(t.outer, sp);
  if (o == kTrue) appendSpan(t.inner, sp);
  else appendSpan(t.unresolved, sp);
  return t;
}

} // namespace
} // namespace detail

using namespace detail;  // NOLINT

SegmentReport PathChecker::checkJointLinear(const std::vector<double>& q0, const std::vector<double>& q1,
                                            const PathCheckOptions& options) const {
  const cspace::ConfigurationSpace& space = constraints_->space();
  const JointLinearMotion motion(space, q0, q1);
  const std::vector<PairGeometry>& pairs = model_->geometry;
  SegmentReport rep;
  if (options.stopAtFirstCollision && staticOnly(*constraints_, pairs, rep)) return rep;
  const LeafTest leaf = [&](int k, double a, double b) { return leafTest(pairs[k], k, motion, a, b); };
  SweepOptions so;
  so.leafWidth = options.jointLinearMinWidth;
  so.maxNodes = options.jointLinearMaxNodes;
  so.stopAtFirstCollision = options.stopAtFirstCollision;
  SweepResult sr = sweep(*model_, motion, so, leaf, rep.stats);
  if (sr.stopped) {
    stoppedReport(*constraints_, pairs, sr, motion, rep);
    return rep;
  }
  std::vector<TruthSet> parts;
  for (TruthSet& t : sr.perPair) {
    if (t.outer.empty()) continue;
    // Undecided slivers next to a proven collision only blur its boundary (by
    // at most jointLinearMinWidth); elsewhere they stay undecided.
    IntervalList keep;
    for (const Span& u : t.unresolved)
      if (!intersects(t.inner, u.lo, u.hi)) keep.push_back(u);
    t.unresolved = keep;
    parts.push_back(std::move(t));
  }
  TruthSet total = orAll(std::move(parts));
  std::vector<std::string> staticNames;
  addStatic(*constraints_, total, staticNames);
  fillReport(*constraints_, pairs, total, staticNames,
             [&](std::int64_t tag, double s, Contact& ct) {
               return nameByEvaluation(*constraints_, motion, total, tag, s, ct);
             },
             rep);
  return rep;
}

} // namespace canny::collision

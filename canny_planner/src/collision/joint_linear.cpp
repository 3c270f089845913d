// Joint-linear segments (what a controller executes, DESIGN.md §6): certified
// interval evaluation with adaptive bisection over s; see path_checker.h.

#include <functional>

#include "canny_planner/collision/path_checker.h"
#include "pair_exact.h"

namespace canny::collision {

namespace detail {
void broadPhase(const std::vector<PairGeometry>& pairs, const std::function<void(double, double, std::vector<HTI>&)>& poses,
                int maxDepth, PathCheckStats& stats,
                const std::function<void(double, double, const std::vector<int>&, const std::vector<HTI>&)>& leaf);
void addStatic(const constraints::Constraints& c, TruthSet& total, std::vector<std::string>& names);
void fillReport(const constraints::Constraints& c, const std::vector<PairGeometry>& pairs, const TruthSet& total,
                const std::vector<std::string>& staticNames,
                const std::function<bool(std::int64_t, double, Contact&)>& name, SegmentReport& rep);
} // namespace detail

using namespace detail;  // NOLINT

SegmentReport PathChecker::checkJointLinear(const std::vector<double>& q0, const std::vector<double>& q1) const {
  const cspace::ConfigurationSpace& space = constraints_->space();
  const JointLinearMotion motion(space, q0, q1);
  const std::vector<PairGeometry> pairs = pairGeometries(*constraints_);
  SegmentReport rep;
  std::vector<TruthSet> perPair(pairs.size());
  long budget = options_.jointLinearMaxNodes;
  auto poses = [&](double a, double b, std::vector<HTI>& XI) { motion.transformsOver(a, b, XI); };

  std::function<void(int, double, double, const std::vector<HTI>&, bool)> refine =
      [&](int k, double a, double b, const std::vector<HTI>& XI, bool tested) {
        const PairGeometry& g = pairs[k];
        TruthSet& ts = perPair[k];
        --budget;
        ++rep.stats.nodes;
        IntervalPiece P, Q;
        P.place(*g.P, XI[g.bodyP]);
        Q.place(*g.Q, g.bodyQ >= 0 ? XI[g.bodyQ] : HTI::identity());
        if (!tested) {
          const bool apart = g.bodyQ < 0
                                 ? sphereBoxApart(g.centerP, g.radiusP, XI[g.bodyP], g.boxQ)
                                 : spheresApart(g.centerP, g.radiusP, XI[g.bodyP], g.centerQ, g.radiusQ, XI[g.bodyQ]);
          if (apart || separatedByFace(P, Q)) return;
        }
        const Truth o = wedgeOverlap(P, Q);
        const std::int64_t tag = makeTag(k, 0);
        const Span sp{a, b, tag, tag};
        if (o == kFalse) return;
        if (o == kTrue) {
          appendSpan(ts.outer, sp);
          appendSpan(ts.inner, sp);
          return;
        }
        if (b - a <= options_.jointLinearMinWidth || budget <= 0) {
          appendSpan(ts.outer, sp);
          appendSpan(ts.unresolved, sp);
          return;
        }
        const double m = 0.5 * (a + b);
        std::vector<HTI> XL, XR;
        poses(a, m, XL);
        refine(k, a, m, XL, false);
        poses(m, b, XR);
        refine(k, m, b, XR, false);
      };

  broadPhase(pairs, poses, options_.broadPhaseDepth, rep.stats,
             [&](double a, double b, const std::vector<int>& active, const std::vector<HTI>& XI) {
               for (int k : active) refine(k, a, b, XI, true);
             });
  std::vector<TruthSet> parts;
  for (TruthSet& t : perPair) {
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
  // Contacts are named by the critical primitive of the pair at a proven colliding point.
  auto name = [&](std::int64_t tag, double s, Contact& ct) {
    const int k = tagPair(tag);
    double at = s;
    for (const Span& in : total.inner)
      if (in.hi >= s) {
        at = std::max(s, in.lo);
        break;
      }
    const constraints::Evaluation ev = constraints_->evaluate(motion.coordinatesAt(at));
    const auto& spec = constraints_->pairs()[k];
    ct.link = constraints_->robotPieces()[spec.robotPiece].link;
    ct.selfCollision = spec.self;
    ct.obstacle = spec.self ? constraints_->robotPieces()[spec.other].link
                            : constraints_->obstaclePieces()[spec.other].obstacle;
    ct.type = ContactType::A;
    for (const auto& cl : ev.critical) {
      if (cl.group != k) continue;
      ct.type = cl.primitive.type == constraints::PrimitiveType::A   ? ContactType::A
                : cl.primitive.type == constraints::PrimitiveType::B ? ContactType::B
                                                                     : ContactType::C;
      ct.featureRobot = cl.primitive.a;
      ct.featureOther = cl.primitive.b;
      ct.features = constraints_->primitiveName(k, cl.primitive);
      break;
    }
    return true;
  };
  fillReport(*constraints_, pairs, total, staticNames, name, rep);
  return rep;
}

} // namespace canny::collision

#include "canny_planner/collision/path_checker.h"

#include <cmath>
#include <functional>
#include <string>

#include "canny_planner/algebra/error.h"
#include "pair_exact.h"

namespace canny::collision {

using namespace detail;  // NOLINT: private helpers of this layer

const char* contactTypeName(ContactType t) {
  switch (t) {
    case ContactType::A: return "A";
    case ContactType::B: return "B";
    case ContactType::C: return "C";
    default: return "static";
  }
}

PathChecker::PathChecker(std::shared_ptr<const constraints::Constraints> constraints, const PathCheckOptions& options)
    : constraints_(std::move(constraints)), options_(options) {
  if (!constraints_) throw Error("PathChecker: null constraints");
  if (options_.broadPhaseDepth < 0 || options_.broadPhaseDepth > 20)
    throw Error("PathChecker: broadPhaseDepth " + std::to_string(options_.broadPhaseDepth) + " outside [0, 20]");
  if (!(options_.rootWidth >= 1e-15 && options_.rootWidth <= 1e-3))
    throw Error("PathChecker: rootWidth outside [1e-15, 1e-3]");
  if (!(options_.jointLinearMinWidth >= 1e-14 && options_.jointLinearMinWidth <= 1e-2))
    throw Error("PathChecker: jointLinearMinWidth outside [1e-14, 1e-2]");
}

namespace detail {

/// Broad phase shared by both interpolations: bisects [0, 1] over the pairs
/// that are not proven apart; `leaf` receives the survivors at full depth.
void broadPhase(const std::vector<PairGeometry>& pairs, const std::function<void(double, double, std::vector<HTI>&)>& poses,
                int maxDepth, PathCheckStats& stats,
                const std::function<void(double, double, const std::vector<int>&, const std::vector<HTI>&)>& leaf) {
  std::vector<int> all(pairs.size());
  for (size_t k = 0; k < pairs.size(); ++k) all[k] = static_cast<int>(k);
  std::function<void(double, double, int, const std::vector<int>&)> rec = [&](double a, double b, int depth,
                                                                              const std::vector<int>& active) {
    ++stats.nodes;
    std::vector<HTI> XI;
    poses(a, b, XI);
    std::vector<int> next;
    std::vector<IntervalPiece> placedP(pairs.size()), placedQ(pairs.size());
    for (int k : active) {
      ++stats.pairsConsidered;
      const PairGeometry& g = pairs[k];
      const bool apart = g.bodyQ < 0
                             ? sphereBoxApart(g.centerP, g.radiusP, XI[g.bodyP], g.boxQ)
                             : spheresApart(g.centerP, g.radiusP, XI[g.bodyP], g.centerQ, g.radiusQ, XI[g.bodyQ]);
      if (apart) continue;
      IntervalPiece P, Q;
      P.place(*g.P, XI[g.bodyP]);
      Q.place(*g.Q, g.bodyQ >= 0 ? XI[g.bodyQ] : HTI::identity());
      if (separatedByFace(P, Q)) continue;
      next.push_back(k);
    }
    if (next.empty()) return;
    if (depth >= maxDepth) {
      leaf(a, b, next, XI);
      return;
    }
    const double m = 0.5 * (a + b);
    rec(a, m, depth + 1, next);
    rec(m, b, depth + 1, next);
  };
  rec(0.0, 1.0, 0, all);
}

/// Static collisions of the root body ("link x obstacle"): colliding on all of [0, 1].
void addStatic(const constraints::Constraints& c, TruthSet& total, std::vector<std::string>& names) {
  for (const std::string& s : c.staticCollisions()) {
    names.push_back(s);
    total = orSets(total, TruthSet::full(0.0, 1.0, -1 - static_cast<std::int64_t>(names.size() - 1)));
  }
}

/// Fills the report from the final truth set.
void fillReport(const constraints::Constraints& c, const std::vector<PairGeometry>& pairs, const TruthSet& total,
                const std::vector<std::string>& staticNames,
                const std::function<bool(std::int64_t, double, Contact&)>& name, SegmentReport& rep) {
  rep.colliding = !total.outer.empty();
  rep.certified = total.unresolved.empty();
  for (const Span& s : total.outer) {
    rep.intervals.push_back({s.lo, s.hi});
    if (!intersects(total.inner, s.lo, s.hi)) rep.certified = false;
    Contact ct;
    ct.s = s.lo;
    if (s.tagLo < 0) {
      ct.type = ContactType::Static;
      const std::string& n = staticNames[static_cast<size_t>(-1 - s.tagLo)];
      const size_t x = n.find(" x ");
      ct.link = n.substr(0, x);
      ct.obstacle = x == std::string::npos ? "" : n.substr(x + 3);
      ct.features = "root body piece overlaps the obstacle";
    } else if (!name(s.tagLo, s.lo, ct)) {
      const int p = tagPair(s.tagLo);
      const constraints::PrimitiveRef ref = primitiveOf(pairs[p], tagPrimitive(s.tagLo));
      const auto& spec = c.pairs()[p];
      ct.type = ref.type == constraints::PrimitiveType::A   ? ContactType::A
                : ref.type == constraints::PrimitiveType::B ? ContactType::B
                                                            : ContactType::C;
      ct.link = c.robotPieces()[spec.robotPiece].link;
      ct.selfCollision = spec.self;
      ct.obstacle = spec.self ? c.robotPieces()[spec.other].link : c.obstaclePieces()[spec.other].obstacle;
      ct.featureRobot = ref.a;
      ct.featureOther = ref.b;
      ct.features = c.primitiveName(p, ref);
    }
    rep.contacts.push_back(ct);
  }
  for (const Span& s : total.unresolved) rep.undecided.push_back({s.lo, s.hi});
  if (!rep.intervals.empty()) rep.firstContact = rep.intervals.front().first;
}

} // namespace detail

SegmentReport PathChecker::checkCoordinates(const std::vector<double>& c0, const std::vector<double>& c1) const {
  const cspace::ConfigurationSpace& space = constraints_->space();
  const size_t n = static_cast<size_t>(space.dimension());
  for (const auto* c : {&c0, &c1}) {
    const char* which = c == &c0 ? "start" : "end";
    if (c->size() != n)
      throw Error(std::string("PathChecker: ") + which + " has " + std::to_string(c->size()) +
                  " coordinates, the group has " + std::to_string(n));
    for (size_t k = 0; k < n; ++k)
      if (!std::isfinite((*c)[k]))
        throw Error(std::string("PathChecker: ") + which + " coordinate " + space.coordinates()[k].name +
                    " is not finite");
  }
  SegmentReport rep;
  const std::vector<HTP> X = algebraicBodyTransforms(space, c0, c1);
  const std::vector<PairGeometry> pairs = pairGeometries(*constraints_);
  // Suspect s-ranges per pair (adjacent broad-phase leaves merged into runs).
  std::vector<std::vector<std::pair<double, double>>> runs(pairs.size());
  broadPhase(
      pairs, [&](double a, double b, std::vector<HTI>& XI) { encloseTransforms(X, a, b, XI); },
      options_.broadPhaseDepth, rep.stats,
      [&](double a, double b, const std::vector<int>& active, const std::vector<HTI>&) {
        for (int k : active) {
          auto& r = runs[k];
          if (!r.empty() && r.back().second == a) r.back().second = b;
          else r.push_back({a, b});
        }
      });
  std::vector<TruthSet> parts;
  for (size_t k = 0; k < pairs.size(); ++k)
    for (const auto& r : runs[k]) {
      TruthSet t = exactPairOverlap(static_cast<int>(k), pairs[k], X, r.first, r.second, options_, rep.stats);
      if (!t.certainlyEmpty()) parts.push_back(std::move(t));
    }
  TruthSet total = orAll(std::move(parts));
  for (Span& sp : total.outer) {
    if (sp.tagLo >= 0 && sp.lo > 0.0)
      sp.lo = refineEndpoint(pairs[tagPair(sp.tagLo)], X, tagPrimitive(sp.tagLo), sp.lo, true, options_);
    if (sp.tagHi >= 0 && sp.hi < 1.0)
      sp.hi = refineEndpoint(pairs[tagPair(sp.tagHi)], X, tagPrimitive(sp.tagHi), sp.hi, false, options_);
  }
  std::vector<std::string> staticNames;
  addStatic(*constraints_, total, staticNames);
  fillReport(*constraints_, pairs, total, staticNames, [](std::int64_t, double, Contact&) { return false; }, rep);
  return rep;
}

SegmentReport PathChecker::checkJointValues(const std::vector<double>& q0, const std::vector<double>& q1,
                                            Interpolation interpolation) const {
  const cspace::ConfigurationSpace& space = constraints_->space();
  if (interpolation == Interpolation::JointLinear) return checkJointLinear(q0, q1);
  return checkCoordinates(space.toCoordinates(q0), space.toCoordinates(q1));
}

std::vector<SegmentReport> PathChecker::checkPolyline(const std::vector<std::vector<double>>& waypoints,
                                                      Interpolation interpolation) const {
  if (waypoints.size() < 2)
    throw Error("PathChecker::checkPolyline: " + std::to_string(waypoints.size()) + " waypoints, need at least 2");
  std::vector<SegmentReport> out;
  for (size_t k = 0; k + 1 < waypoints.size(); ++k)
    out.push_back(checkJointValues(waypoints[k], waypoints[k + 1], interpolation));
  return out;
}

std::vector<SegmentReport> PathChecker::checkCoordinatePolyline(const std::vector<std::vector<double>>& waypoints) const {
  if (waypoints.size() < 2)
    throw Error("PathChecker::checkCoordinatePolyline: " + std::to_string(waypoints.size()) +
                " waypoints, need at least 2");
  std::vector<SegmentReport> out;
  for (size_t k = 0; k + 1 < waypoints.size(); ++k) out.push_back(checkCoordinates(waypoints[k], waypoints[k + 1]));
  return out;
}

} // namespace canny::collision

#include "canny_planner/collision/path_checker.h"

#include <cmath>
#include <functional>
#include <string>

#include "canny_planner/algebra/error.h"
#include "pair_exact.h"
#include "sweep.h"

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
  if (!(options_.jointLinearMaxNodes >= 100 && options_.jointLinearMaxNodes <= 100000000))
    throw Error("PathChecker: jointLinearMaxNodes outside [100, 1e8]");
  model_ = std::make_shared<const SweepModel>(*constraints_);
}

namespace detail {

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


/// Names a contact proven by the sweep (or by the joint-linear leaf test):
/// the critical primitive of the pair at the first proven colliding point at
/// or after s.
bool nameByEvaluation(const constraints::Constraints& c, const SegmentMotion& motion, const TruthSet& total,
                      std::int64_t tag, double s, Contact& ct) {
  const int k = tagPair(tag);
  double at = s;
  for (const Span& in : total.inner)
    if (in.hi >= s) {
      at = std::max(s, in.lo);
      break;
    }
  const std::vector<double> x = motion.coordinatesAt(at);
  const auto& spec = c.pairs()[k];
  ct.link = c.robotPieces()[spec.robotPiece].link;
  ct.selfCollision = spec.self;
  ct.obstacle = spec.self ? c.robotPieces()[spec.other].link : c.obstaclePieces()[spec.other].obstacle;
  // The pair's own critical primitive (5.4) at that point: the decisive
  // primitive of its largest wedge (only this pair is evaluated).
  constraints::PlacedPiece P, Q;
  c.placePair(k, x.data(), P, Q);
  constraints::WedgeWorkspace ws;
  int leaf = 0;
  constraints::pairValue(P, Q, ws, &leaf);
  constraints::PrimitiveRef pr;
  constraints::wedgeValue(P, Q, ws, leaf, &pr);
  ct.type = pr.type == constraints::PrimitiveType::A   ? ContactType::A
            : pr.type == constraints::PrimitiveType::B ? ContactType::B
                                                       : ContactType::C;
  ct.featureRobot = pr.a;
  ct.featureOther = pr.b;
  ct.features = c.primitiveName(k, pr);
  return true;
}

/// Report of a sweep stopped at its first proven collision (stopAtFirstCollision).
void stoppedReport(const constraints::Constraints& c, const std::vector<PairGeometry>& pairs, const SweepResult& sr,
                   const SegmentMotion& motion, SegmentReport& rep) {
  TruthSet total;
  const std::int64_t tag = makeTag(sr.provenPair, kSweepTag);
  total.outer.push_back({sr.freeUntil, 1.0, tag, tag});
  total.inner.push_back({sr.provenAt, sr.provenAt, tag, tag});
  std::vector<std::string> none;
  fillReport(c, pairs, total, none,
             [&](std::int64_t t, double s, Contact& ct) { return nameByEvaluation(c, motion, total, t, s, ct); }, rep);
  rep.contacts.front().s = sr.provenAt;  // the proven colliding point, not the lower bound
}

/// stopAtFirstCollision with a root-body piece overlapping an obstacle: colliding throughout.
bool staticOnly(const constraints::Constraints& c, const std::vector<PairGeometry>& pairs, SegmentReport& rep) {
  if (c.staticCollisions().empty()) return false;
  TruthSet total;
  std::vector<std::string> names;
  addStatic(c, total, names);
  fillReport(c, pairs, total, names, [](std::int64_t, double, Contact&) { return false; }, rep);
  return true;
}

} // namespace detail

SegmentReport PathChecker::checkCoordinates(const std::vector<double>& c0, const std::vector<double>& c1) const {
  return checkCoordinates(c0, c1, options_);
}

SegmentReport PathChecker::checkCoordinates(const std::vector<double>& c0, const std::vector<double>& c1,
                                            const PathCheckOptions& options) const {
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
  const std::vector<PairGeometry>& pairs = model_->geometry;
  if (options.stopAtFirstCollision && staticOnly(*constraints_, pairs, rep)) return rep;
  const AlgebraicMotion motion(space, c0, c1);
  // The polynomial poses are only built when some pair reaches the exact step.
  std::vector<HTP> X;
  auto poly = [&]() -> const std::vector<HTP>& {
    if (X.empty()) X = motion.polynomialTransforms();
    return X;
  };
  // Full reports solve adjacent finest ranges of a pair as one run, after the sweep.
  std::vector<std::vector<std::pair<double, double>>> runs(pairs.size());
  const LeafTest leaf = [&](int k, double a, double b) -> TruthSet {
    if (options.stopAtFirstCollision) return exactPairOverlap(k, pairs[k], poly(), a, b, options, rep.stats);
    auto& r = runs[k];
    if (!r.empty() && r.back().second == a) r.back().second = b;
    else r.push_back({a, b});
    return TruthSet::none();
  };
  SweepOptions so;
  so.leafWidth = std::ldexp(1.0, -options.broadPhaseDepth);
  so.maxNodes = options.jointLinearMaxNodes;
  so.stopAtFirstCollision = options.stopAtFirstCollision;
  SweepResult sr = sweep(*model_, motion, so, leaf, rep.stats);
  if (sr.stopped) {
    stoppedReport(*constraints_, pairs, sr, motion, rep);
    return rep;
  }
  std::vector<TruthSet> parts;
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (!sr.perPair[k].certainlyEmpty()) parts.push_back(std::move(sr.perPair[k]));
    for (const auto& r : runs[k]) {
      TruthSet t = exactPairOverlap(static_cast<int>(k), pairs[k], poly(), r.first, r.second, options, rep.stats);
      if (!t.certainlyEmpty()) parts.push_back(std::move(t));
    }
  }
  TruthSet total = orAll(std::move(parts));
  for (Span& sp : total.outer) {
    if (sp.tagLo >= 0 && tagPrimitive(sp.tagLo) != kSweepTag && sp.lo > 0.0)
      sp.lo = refineEndpoint(pairs[tagPair(sp.tagLo)], poly(), tagPrimitive(sp.tagLo), sp.lo, true, options);
    if (sp.tagHi >= 0 && tagPrimitive(sp.tagHi) != kSweepTag && sp.hi < 1.0)
      sp.hi = refineEndpoint(pairs[tagPair(sp.tagHi)], poly(), tagPrimitive(sp.tagHi), sp.hi, false, options);
  }
  std::vector<std::string> staticNames;
  addStatic(*constraints_, total, staticNames);
  fillReport(*constraints_, pairs, total, staticNames,
             [&](std::int64_t tag, double s, Contact& ct) {
               if (tagPrimitive(tag) != kSweepTag) return false;
               return nameByEvaluation(*constraints_, motion, total, tag, s, ct);
             },
             rep);
  return rep;
}

SegmentReport PathChecker::checkJointValues(const std::vector<double>& q0, const std::vector<double>& q1,
                                            Interpolation interpolation) const {
  return checkJointValues(q0, q1, interpolation, options_);
}

SegmentReport PathChecker::checkJointValues(const std::vector<double>& q0, const std::vector<double>& q1,
                                            Interpolation interpolation, const PathCheckOptions& options) const {
  const cspace::ConfigurationSpace& space = constraints_->space();
  if (interpolation == Interpolation::JointLinear) return checkJointLinear(q0, q1, options);
  return checkCoordinates(space.toCoordinates(q0), space.toCoordinates(q1), options);
}

namespace {
PathCheckOptions deciding(PathCheckOptions o) {
  o.stopAtFirstCollision = true;
  return o;
}
bool provenFree(const SegmentReport& r) { return !r.colliding && r.certified; }
}  // namespace

bool PathChecker::certifiedFree(const std::vector<double>& q0, const std::vector<double>& q1,
                                Interpolation interpolation) const {
  return provenFree(checkJointValues(q0, q1, interpolation, deciding(options_)));
}

bool PathChecker::certifiedFreeCoordinates(const std::vector<double>& c0, const std::vector<double>& c1) const {
  return provenFree(checkCoordinates(c0, c1, deciding(options_)));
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

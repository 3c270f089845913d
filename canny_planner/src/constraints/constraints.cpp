#include "canny_planner/constraints/constraints.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "canny_planner/algebra/dual.h"
#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/disjunctive_form.h"
#include "canny_planner/constraints/primitive_forms.h"
#include "canny_planner/cspace/content_hash.h"
#include "canny_planner/geometry/convex_decomposition.h"
#include "canny_planner/geometry/polyhedron_ops.h"

namespace canny::constraints {
namespace {

using algebra::Interval;
using cspace::HTransform;

/// The convex pieces of a collision piece: itself when convex, else its exact
/// convex decomposition (a hull would fill its cavities; it is taken only
/// where the URDF or scene asks for one, at load time).
std::vector<geometry::Polyhedron> convexParts(const geometry::Polyhedron& p) {
  return geometry::convexDecomposition(p);
}

void toRt(const HTransform<double>& X, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = X.m[3 * i + j];
  t = Eigen::Vector3d(X.t.x, X.t.y, X.t.z);
}

/// Unique per built object (keys of the per-thread workspace caches).
std::uint64_t nextInstance() {
  static std::atomic<std::uint64_t> instances{0};
  return ++instances;
}

/// Every vertex of `inner` certified inside (or on) every face plane of `outer`.
bool insideFaces(const geometry::Polyhedron& inner, const geometry::Polyhedron& outer) {
  for (const auto& v : inner.vertices)
    for (const auto& f : outer.faces) {
      algebra::Interval d = algebra::Interval(-f.offset);
      for (int k = 0; k < 3; ++k) d = d + algebra::Interval(f.normal[k]) * algebra::Interval(v[k]);
      if (!(d.hi() <= 0.0)) return false;
    }
  return true;
}

/// Same vertex count and the same faces (vertex loops).
bool sameFeatures(const geometry::Polyhedron& a, const geometry::Polyhedron& b) {
  if (a.vertices.size() != b.vertices.size() || a.faces.size() != b.faces.size()) return false;
  for (size_t f = 0; f < a.faces.size(); ++f)
    if (a.faces[f].vertices != b.faces[f].vertices) return false;
  return true;
}

} // namespace

std::shared_ptr<const Constraints> Constraints::withInnerShapes(const std::vector<geometry::Polyhedron>& robot,
                                                                const std::vector<geometry::Polyhedron>& obstacles) const {
  if (robot.size() != robot_.size() || obstacles.size() != obstacles_.size())
    throw canny::Error("Constraints::withInnerShapes: " + std::to_string(robot.size()) + " robot and " +
                       std::to_string(obstacles.size()) + " obstacle shapes for " + std::to_string(robot_.size()) +
                       " and " + std::to_string(obstacles_.size()) + " pieces");
  std::shared_ptr<Constraints> c(new Constraints(*this));
  c->instance_ = nextInstance();
  auto replace = [](const geometry::Polyhedron& old, const geometry::Polyhedron& next) {
    if (!sameFeatures(old, next))
      throw canny::Error("Constraints::withInnerShapes: piece '" + old.name + "' changes its features");
    if (!insideFaces(next, old))
      throw canny::Error("Constraints::withInnerShapes: piece '" + old.name + "' has a vertex not inside its old faces");
    return next;
  };
  for (size_t i = 0; i < robot.size(); ++i) c->robot_[i].shape = replace(robot_[i].shape, robot[i]);
  for (size_t j = 0; j < obstacles.size(); ++j) c->obstacles_[j].shape = replace(obstacles_[j].shape, obstacles[j]);
  c->indexOppositeFaces();  // the moved vertices may turn the faces
  c->indexWitnesses();
  // The hash names the scene (paths are certified on it), not this copy.
  return c;
}

namespace {
constexpr const char* kNormalizedTypeCHash = "type C normalized";
}

std::shared_ptr<const Constraints> Constraints::withNormalizedTypeC(bool normalize) const {
  std::shared_ptr<Constraints> c(new Constraints(*this));
  // Per-thread tables and placed pieces belong to one object (they point
  // into its pieces), even where the two are the same function.
  c->instance_ = nextInstance();
  c->options_.normalizeTypeC = normalize;
  c->hash_ = c->hashWithOptions();
  return c;
}

std::string Constraints::hashWithOptions() const {
  if (!options_.normalizeTypeC) return baseHash_;
  cspace::ContentHash h;
  h.add(baseHash_);
  h.add(std::string(kNormalizedTypeCHash));
  return h.hex();
}

WedgeWorkspace Constraints::wedgeWorkspace() const {
  WedgeWorkspace ws;
  ws.normalizeC = options_.normalizeTypeC;
  return ws;
}

std::shared_ptr<const Constraints> Constraints::build(std::shared_ptr<const cspace::ConfigurationSpace> space,
                                                      const geometry::Scene& scene,
                                                      const ConstraintsOptions& options) {
  if (!space) throw canny::Error("Constraints: null configuration space");
  std::shared_ptr<Constraints> c(new Constraints());
  c->instance_ = nextInstance();
  c->space_ = space;
  c->options_ = options;
  const cspace::RobotModel& robot = space->robot();
  const auto& bodies = robot.bodies();
  std::mt19937_64 rng(options.perturbationSeed);
  auto axis = [](std::mt19937_64& g) {
    std::normal_distribution<double> n(0.0, 1.0);
    Eigen::Vector3d a(n(g), n(g), n(g));
    return Eigen::Vector3d(a.normalized());
  };

  for (size_t b = 0; b < bodies.size(); ++b) {
    for (size_t k = 0; k < bodies[b].pieces.size(); ++k) {
      const geometry::Polyhedron& src = bodies[b].pieces[k];
      if (src.vertices.size() < 4 || src.faces.size() < 4)
        throw canny::Error("link '" + bodies[b].pieceLinks[k] + "': degenerate collision piece '" + src.name + "'");
      for (geometry::Polyhedron& part : convexParts(src)) {
        RobotPiece rp;
        rp.body = static_cast<int>(b);
        rp.link = bodies[b].pieceLinks[k];
        rp.source = src;
        rp.shape = std::move(part);
        if (options.perturbation > 0.0) rp.shape = geometry::insetTurned(rp.shape, options.perturbation, axis(rng));
        const geometry::BoundingSphere s = geometry::boundingSphere(rp.shape);
        rp.center = s.center;
        rp.radius = s.radius;
        c->robot_.push_back(std::move(rp));
      }
    }
  }

  // Scene frame: the root ("world") or a link fixed to the root body.
  Eigen::Isometry3d X_RS = Eigen::Isometry3d::Identity();
  if (scene.frame != "world" && !scene.frame.empty()) {
    const int b = robot.bodyOfLink(scene.frame);
    if (b < 0) throw canny::Error("scene frame '" + scene.frame + "' is not a link of robot '" + robot.name() + "'");
    if (b != 0)
      throw canny::Error("scene frame '" + scene.frame + "' moves with joint '" +
                         robot.joints()[bodies[b].joint].name + "'; it must be fixed to the root link");
    X_RS = robot.linkInBody(scene.frame);
  }
  std::vector<Box3> boxes;
  for (const auto& ob : scene.obstacles) {
    for (const auto& piece : ob.pieces) {
      if (piece.vertices.size() < 4 || piece.faces.size() < 4)
        throw canny::Error("obstacle '" + ob.id + "': degenerate piece '" + piece.name + "'");
      for (const auto& v : piece.vertices)
        if (!v.allFinite()) throw canny::Error("obstacle '" + ob.id + "': non-finite vertex in '" + piece.name + "'");
      const geometry::Polyhedron placed = geometry::transformed(piece, X_RS);
      for (geometry::Polyhedron& part : convexParts(placed)) {
        ObstaclePiece op;
        op.obstacle = ob.id;
        op.source = placed;
        op.shape = std::move(part);
        if (options.perturbation > 0.0) op.shape = geometry::insetTurned(op.shape, options.perturbation, axis(rng));
        const geometry::Aabb a = geometry::boundingBox(op.shape);
        op.box = {a.min, a.max};
        boxes.push_back(op.box);
        c->obstacles_.push_back(std::move(op));
      }
    }
  }
  c->tree_ = AabbTree(boxes);
  c->indexOppositeFaces();
  c->indexWitnesses();

  // Allowed collisions: both names must be links.
  std::set<std::pair<std::string, std::string>> allowed;
  for (const auto& p : space->groupSpec().allowedCollisions) {
    for (const auto& l : {p.first, p.second})
      if (robot.bodyOfLink(l) < 0)
        throw canny::Error("allowed_collisions: unknown link '" + l + "' (robot '" + robot.name() + "')");
    allowed.insert({p.first, p.second});
    allowed.insert({p.second, p.first});
  }

  // Groups: robot x obstacle (moving bodies only), then self pairs.
  const int nO = static_cast<int>(c->obstacles_.size());
  for (size_t i = 0; i < c->robot_.size(); ++i) {
    const RobotPiece& rp = c->robot_[i];
    c->obstacleGroupBase_.push_back(rp.body == 0 ? -1 : static_cast<int>(c->pairs_.size()));
    if (rp.body == 0) continue;
    for (int j = 0; j < nO; ++j) c->pairs_.push_back({static_cast<int>(i), false, j});
  }
  for (size_t i = 0; i < c->robot_.size(); ++i) {
    for (size_t j = i + 1; j < c->robot_.size(); ++j) {
      const RobotPiece &a = c->robot_[i], &b = c->robot_[j];
      if (a.body == b.body) continue;
      if (bodies[a.body].parent == b.body || bodies[b.body].parent == a.body) continue;
      if (allowed.count({a.link, b.link})) continue;
      c->pairs_.push_back({static_cast<int>(i), true, static_cast<int>(j)});
    }
  }
  for (const auto& p : c->pairs_) {
    const geometry::Polyhedron& P = c->robot_[p.robotPiece].shape;
    const geometry::Polyhedron& Q = c->otherShape(p);
    c->numPrimitives_ += static_cast<long long>(P.faces.size() * Q.vertices.size() + P.vertices.size() * Q.faces.size() +
                                                P.edges.size() * Q.edges.size());
  }
  // Root-body pieces against obstacles: constant; record overlaps once.
  for (const auto& rp : c->robot_) {
    if (rp.body != 0) continue;
    PlacedPiece P, Q;
    P.place(rp.shape, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
    WedgeWorkspace ws;
    for (const auto& op : c->obstacles_) {
      Q.place(op.shape, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
      if (!pairSeparated(P, Q, ws)) c->staticCollisions_.push_back(rp.link + " x " + op.obstacle);
    }
  }

  cspace::ContentHash h;
  h.add(space->contentHash());
  h.add(scene.frame);
  for (const auto& op : c->obstacles_) {
    h.add(op.obstacle);
    for (const auto& v : op.shape.vertices) h.add(v);
  }
  if (options.perturbation > 0.0) {
    h.add("perturbation " + std::to_string(options.perturbation) + " " + std::to_string(options.perturbationSeed));
    for (const auto& rp : c->robot_)
      for (const auto& v : rp.shape.vertices) h.add(v);
  }
  c->baseHash_ = h.hex();
  c->hash_ = c->hashWithOptions();
  // Centred forms: coordinates of revolute (tan-half) and prismatic joints, no mimics.
  const int n = space->dimension();
  c->centred_ = std::none_of(robot.joints().begin(), robot.joints().end(),
                             [](const cspace::JointModel& j) { return !j.mimicOf.empty(); });
  c->moves_.assign(bodies.size() * static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    const cspace::Coordinate& co = space->coordinates()[i];
    if (co.kind != cspace::CoordinateKind::TanHalfAngle && co.kind != cspace::CoordinateKind::Linear) c->centred_ = false;
    const int moved = robot.joints()[space->groupJoints()[co.groupJoint].joint].body;
    for (size_t b = 0; b < bodies.size(); ++b)
      for (int a = static_cast<int>(b); a >= 0; a = bodies[a].parent)
        if (a == moved) c->moves_[b * n + i] = 1;
  }
  return c;
}

Constraints::PairShapes Constraints::pairShapes(int group) const {
  const PairSpec& p = pairs_.at(group);
  const RobotPiece& rp = robot_[p.robotPiece];
  return {rp.shape,           otherShape(p),
          rp.body,            p.self ? robot_[p.other].body : -1,
          robotOpposite_[p.robotPiece], p.self ? robotOpposite_[p.other] : obstacleOpposite_[p.other]};
}

void Constraints::indexOppositeFaces() {
  auto opposites = [](const geometry::Polyhedron& X) {
    std::vector<int> o(X.faces.size());
    for (size_t f = 0; f < X.faces.size(); ++f) {
      o[f] = static_cast<int>(f);
      for (size_t h = 0; h < f; ++h)
        if (X.faces[h].normal == -X.faces[f].normal) {
          o[f] = static_cast<int>(h);
          break;
        }
    }
    return o;
  };
  robotOpposite_.clear();
  obstacleOpposite_.clear();
  for (const RobotPiece& rp : robot_) robotOpposite_.push_back(opposites(rp.shape));
  for (const ObstaclePiece& op : obstacles_) obstacleOpposite_.push_back(opposites(op.shape));
}

void Constraints::indexWitnesses() {
  // Strictly inside a convex piece: below every face's plane by a margin.
  auto inside = [](const geometry::Polyhedron& X, const Eigen::Vector3d& p) {
    for (const geometry::Face& f : X.faces)
      if (!(f.normal.dot(p) - f.offset < -1e-9)) return false;
    return true;
  };
  witnesses_.assign(robot_.size(), {});
  for (size_t i = 0; i < robot_.size(); ++i) {
    const geometry::Polyhedron& X = robot_[i].shape;
    if (!X.convex || X.vertices.empty()) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& v : X.vertices) c += v;
    c /= static_cast<double>(X.vertices.size());
    std::vector<Eigen::Vector3d> candidates{c};
    // A point of the rotation axis moves least when its joint turns.
    const int joint = space_->robot().bodies()[robot_[i].body].joint;
    if (joint >= 0) {
      const cspace::JointModel& jm = space_->robot().joints()[joint];
      if (jm.kind != cspace::JointKind::Prismatic && jm.kind != cspace::JointKind::Floating) {
        const Eigen::Vector3d a = jm.axis * jm.axis.dot(c);
        candidates.push_back(a);
        candidates.push_back(0.5 * (a + c));
      }
    }
    for (const auto& p : candidates)
      if (inside(X, p)) witnesses_[i].push_back(p);
    // The vertices, ends of chords (a vertex inside an obstacle means the
    // piece's interior near it is inside too).
    if (!witnesses_[i].empty())
      for (const auto& v : X.vertices) witnesses_[i].push_back(v);
  }
}

const geometry::Polyhedron& Constraints::otherShape(const PairSpec& p) const {
  return p.self ? robot_[p.other].shape : obstacles_[p.other].shape;
}

std::string Constraints::otherName(const PairSpec& p) const {
  return p.self ? robot_[p.other].link : obstacles_[p.other].obstacle;
}

void Constraints::checkPoint(const std::vector<double>& coords) const {
  if (static_cast<int>(coords.size()) != dimension())
    throw canny::Error("expected " + std::to_string(dimension()) + " coordinates, got " +
                       std::to_string(coords.size()));
  checkCoordinates(coords.data());
}

const PlacedPiece& Constraints::otherPlaced(const PairSpec& p, const EvaluationWorkspace& ws) const {
  return p.self ? ws.placed[p.other] : ws.obstacles[p.other];
}

void Constraints::checkCoordinates(const double* x) const {
  for (int i = 0; i < dimension(); ++i)
    if (!std::isfinite(x[i]))
      throw canny::Error("coordinate " + space_->coordinates()[i].name + " is not finite");
}

int Constraints::numLeaves(int group) const {
  const PairSpec& p = pairs_.at(group);
  return numWedges(robot_[p.robotPiece].shape, otherShape(p));
}

void Constraints::placePair(int group, const double* x, PlacedPiece& P, PlacedPiece& Q) const {
  std::vector<HTransform<double>> X;
  space_->bodyTransformsAt(x, X);
  const PairSpec& p = pairs_.at(group);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  const RobotPiece& a = robot_[p.robotPiece];
  toRt(X[a.body], R, t);
  P.place(a.shape, R, t);
  if (p.self) {
    const RobotPiece& b = robot_[p.other];
    toRt(X[b.body], R, t);
    Q.place(b.shape, R, t);
  } else {
    Q.place(obstacles_[p.other].shape, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  }
}

double Constraints::groupValue(int group, const double* x) const {
  PlacedPiece P, Q;
  placePair(group, x, P, Q);
  WedgeWorkspace ws = wedgeWorkspace();
  return pairValue(P, Q, ws);
}

void Constraints::placeAll(const double* x, EvaluationWorkspace& ws) const {
  ws.wedge.normalizeC = options_.normalizeTypeC;
  space_->bodyTransformsAt(x, ws.X);
  const int nR = static_cast<int>(robot_.size());
  ws.placed.resize(nR);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int i = 0; i < nR; ++i) {
    toRt(ws.X[robot_[i].body], R, t);
    ws.placed[i].place(robot_[i].shape, R, t);
  }
  if (ws.obstaclesOf != instance_) {
    ws.obstacles.resize(obstacles_.size());
    for (size_t j = 0; j < obstacles_.size(); ++j)
      ws.obstacles[j].place(obstacles_[j].shape, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
    ws.obstaclesOf = instance_;
  }
}

void Constraints::groupValues(const double* x, std::vector<double>& values, EvaluationWorkspace& ws,
                              std::vector<int>* bestLeaf) const {
  placeAll(x, ws);
  values.resize(pairs_.size());
  if (bestLeaf) bestLeaf->resize(pairs_.size());
  for (size_t g = 0; g < pairs_.size(); ++g) {
    const PairSpec& p = pairs_[g];
    const PlacedPiece& Q = otherPlaced(p, ws);
    values[g] = pairValue(ws.placed[p.robotPiece], Q, ws.wedge, bestLeaf ? &(*bestLeaf)[g] : nullptr);
  }
}

double Constraints::boundedGroupValues(const double* x, EvaluationWorkspace& ws, double margin, double cap) const {
  placeAll(x, ws);
  const int nG = static_cast<int>(pairs_.size());
  if (static_cast<int>(ws.leafHints.size()) != nG) ws.leafHints.assign(nG, -1);
  ws.values.resize(nG);
  ws.exact.assign(nG, 0);
  double least = std::numeric_limits<double>::infinity();
  const int first = ws.lowest >= 0 && ws.lowest < nG ? ws.lowest : 0;
  for (int k = 0; k < nG; ++k) {
    const int g = (first + k) % nG;
    const PairSpec& p = pairs_[g];
    const PlacedPiece& Q = otherPlaced(p, ws);
    const bool hinted = ws.leafHints[g] >= 0;
    // Below rho + margin (and the cap): exact; at or above it, possibly the
    // remembered wedge alone (a lower bound of the group's value). Where rho
    // is below the cap its group is below too, so it comes out exact.
    const double ceiling = std::min(least + margin, cap);
    const double v = pairValueBelow(ws.placed[p.robotPiece], Q, ws.wedge, ceiling, &ws.leafHints[g]);
    ws.values[g] = v;
    ws.exact[g] = !hinted || v < ceiling;
    if (v < least) {
      least = v;
      ws.lowest = g;
    }
  }
  return least;
}

double Constraints::rhoAt(const double* x) const {
  // The workspace's hints (wedges, the lowest group) belong to one set.
  thread_local std::uint64_t owner = 0;
  thread_local EvaluationWorkspace ws;
  if (owner != instance_) {
    ws = EvaluationWorkspace();
    owner = instance_;
  }
  return rhoValue(x, ws);
}

double Constraints::rhoValue(const double* x, EvaluationWorkspace& ws) const {
  return boundedGroupValues(x, ws, 0.0);
}

double Constraints::rhoValueBelow(const double* x, EvaluationWorkspace& ws, double cap) const {
  return boundedGroupValues(x, ws, 0.0, cap);
}

double Constraints::groupValuesNear(const double* x, EvaluationWorkspace& ws, double floor, double relative,
                                    const std::vector<int>* exact) const {
  const double least = boundedGroupValues(x, ws, 0.0);
  const double top = least + std::max(floor, relative * std::fabs(least));
  auto settle = [&](int g) {
    if (ws.exact[g]) return;
    const PairSpec& p = pairs_[g];
    const PlacedPiece& Q = otherPlaced(p, ws);
    ws.values[g] = pairValue(ws.placed[p.robotPiece], Q, ws.wedge, &ws.leafHints[g]);
    ws.exact[g] = 1;
  };
  for (size_t g = 0; g < pairs_.size(); ++g)
    if (ws.values[g] <= top) settle(static_cast<int>(g));
  if (exact)
    for (int g : *exact) settle(g);
  return least;
}

double Constraints::value(int group, int leaf, const double* x) const {
  PlacedPiece P, Q;
  placePair(group, x, P, Q);
  WedgeWorkspace ws = wedgeWorkspace();
  fillVertexFaceTables(P, Q, ws);
  return wedgeValue(P, Q, ws, leaf);
}

PrimitiveRef Constraints::criticalPrimitive(int group, int leaf, const double* x) const {
  PlacedPiece P, Q;
  placePair(group, x, P, Q);
  WedgeWorkspace ws = wedgeWorkspace();
  fillVertexFaceTables(P, Q, ws);
  PrimitiveRef r;
  wedgeValue(P, Q, ws, leaf, &r);
  return r;
}

Evaluation Constraints::evaluate(const std::vector<double>& coords, bool certify, EvaluationWorkspace* carried) const {
  checkPoint(coords);
  Evaluation ev;
  ev.rho = std::numeric_limits<double>::infinity();
  std::vector<double> values;
  std::vector<int> best;
  EvaluationWorkspace local;
  EvaluationWorkspace& ews = carried ? *carried : local;  // its placed pieces serve the critical leaves below
  if (certify || !carried) {
    groupValues(coords.data(), values, ews, &best);
  } else {
    // Uncertified, with remembered wedges: a group whose remembered wedge is
    // above rho + kCriticalTie is neither the minimum nor critical; those
    // within the tie are taken in full.
    groupValuesNear(coords.data(), ews, magic::kCriticalTie, 0.0);
    values = ews.values;
    best = ews.leafHints;
  }
  for (double v : values) ev.rho = std::min(ev.rho, v);
  WedgeWorkspace ws = wedgeWorkspace();
  ev.free = ev.rho > 0;
  // Certified sign from interval evaluation at the point.
  std::vector<Interval> xi(coords.begin(), coords.end());
  std::vector<HTransform<Interval>> XI;
  if (certify) space_->bodyTransformsAt(xi.data(), XI);
  // A group the broad phase leaves out at the point has every leaf maximum
  // above 0 there (candidateGroups(), from interval placements of the
  // pieces' bounding spheres): it needs no interval evaluation of its own.
  thread_local std::vector<int> near;
  thread_local std::vector<char> isNear;
  if (certify) {
    candidateGroups(xi.data(), near);
    isNear.assign(pairs_.size(), 0);
    for (int g : near) isNear[g] = 1;
  }
  bool allPositive = certify, someNegative = false;
  for (size_t g = 0; certify && g < pairs_.size(); ++g) {
    if (!isNear[g] && values[g] > 0) continue;
    const Interval b = leafBound(static_cast<int>(g), best[g], XI, nullptr);
    if (!b.certainlyPositive()) allPositive = false;
    if (values[g] <= 0 && !someNegative) {
      bool allLeavesNegative = true;
      for (int l = 0; l < numLeaves(static_cast<int>(g)) && allLeavesNegative; ++l)
        allLeavesNegative = leafBound(static_cast<int>(g), l, XI, nullptr).certainlyNegative();
      someNegative = allLeavesNegative;
    }
  }
  ev.certainty = allPositive ? Certainty::Proven : (someNegative ? Certainty::Refuted : Certainty::Undecided);
  if (pairs_.empty()) {
    ev.free = true;
    ev.certainty = Certainty::Proven;
    return ev;
  }
  // Critical leaves (5.4): groups at the minimum, leaves at their maximum.
  for (size_t g = 0; g < pairs_.size(); ++g) {
    if (values[g] > ev.rho + magic::kCriticalTie) continue;
    const PairSpec& pg = pairs_[g];
    const PlacedPiece& P = ews.placed[pg.robotPiece];
    const PlacedPiece& Q = otherPlaced(pg, ews);
    fillVertexFaceTables(P, Q, ws);
    for (int l = 0; l < numLeaves(static_cast<int>(g)); ++l) {
      PrimitiveRef r;
      const double v = wedgeValue(P, Q, ws, l, &r);
      if (v < values[g] - magic::kCriticalTie) continue;
      CriticalLeaf cl;
      cl.group = static_cast<int>(g);
      cl.leaf = l;
      cl.primitive = r;
      cl.value = v;
      cl.link = robot_[pairs_[g].robotPiece].link;
      cl.other = otherName(pairs_[g]);
      cl.name = leafName(cl.group, l) + ", " + primitiveName(cl.group, r);
      ev.critical.push_back(cl);
    }
  }
  return ev;
}

bool Constraints::provenFree(const std::vector<double>& coords) const {
  checkPoint(coords);
  const std::vector<Interval> xi(coords.begin(), coords.end());
  std::vector<int> near;
  candidateGroups(xi.data(), near);
  if (near.empty()) return true;
  thread_local EvaluationWorkspace ws;  // its obstacles are placed once per constraint set
  placeAll(coords.data(), ws);
  std::vector<HTransform<Interval>> XI;
  space_->bodyTransformsAt(xi.data(), XI);
  for (int g : near) {
    const PairSpec& p = pairs_[g];
    const PlacedPiece& Q = otherPlaced(p, ws);
    int best = -1;
    if (!(pairValue(ws.placed[p.robotPiece], Q, ws.wedge, &best) > 0) || best < 0) return false;
    if (!leafBound(g, best, XI, nullptr).certainlyPositive()) return false;
  }
  return true;
}

bool Constraints::isFree(const double* x, EvaluationWorkspace& ws) const {
  space_->bodyTransformsAt(x, ws.X);
  const int nR = static_cast<int>(robot_.size()), nG = static_cast<int>(pairs_.size());
  ws.placed.resize(nR);
  ws.isPlaced.assign(nR, 0);
  ws.centers.resize(nR);
  for (int i = 0; i < nR; ++i) {
    const cspace::Vec3<double> c = ws.X[robot_[i].body].apply(robot_[i].center);
    ws.centers[i] = Eigen::Vector3d(c.x, c.y, c.z);
  }
  // Hints survive a workspace passed between constraint sets; they are only tried first.
  if (static_cast<int>(ws.hints.size()) < nG) ws.hints.resize(nG, -1);
  auto placed = [&](int i) -> const PlacedPiece& {
    if (!ws.isPlaced[i]) {
      Eigen::Matrix3d R;
      Eigen::Vector3d t;
      toRt(ws.X[robot_[i].body], R, t);
      ws.placed[i].place(robot_[i].shape, R, t);
      ws.isPlaced[i] = 1;
    }
    return ws.placed[i];
  };
  auto boxesOverlap = [](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& lo2,
                         const Eigen::Vector3d& hi2) {
    return (lo.array() <= hi2.array()).all() && (lo2.array() <= hi.array()).all();
  };
  const bool broad = options_.broadPhase;
  // Cheapest test first: bounding sphere against the obstacle's box, then the
  // placed piece's box, then the wedge form.
  auto obstacleApart = [&](int i, int j, int g) {
    const Box3& b = obstacles_[j].box;
    if (broad) {
      const Eigen::Vector3d& c = ws.centers[i];
      const double r = robot_[i].radius;
      if ((b.lo - c).cwiseMax(c - b.hi).cwiseMax(0.0).squaredNorm() > r * r) return true;
    }
    const PlacedPiece& P = placed(i);
    if (broad && !boxesOverlap(P.lo, P.hi, b.lo, b.hi)) return true;
    return pairSeparated(P, obstacles_[j].shape, ws.wedge, &ws.hints[g]);
  };
  auto selfApart = [&](int a, int b, int g) {
    if (broad) {
      const double r = robot_[a].radius + robot_[b].radius;
      if ((ws.centers[a] - ws.centers[b]).squaredNorm() > r * r) return true;
    }
    const PlacedPiece &P = placed(a), &Q = placed(b);
    if (broad && !boxesOverlap(P.lo, P.hi, Q.lo, Q.hi)) return true;
    return pairSeparated(P, Q, ws.wedge, &ws.hints[g]);
  };
  auto apart = [&](int g) {
    const PairSpec& p = pairs_[g];
    return p.self ? selfApart(p.robotPiece, p.other, g) : obstacleApart(p.robotPiece, p.other, g);
  };
  // The pair found in collision last time is the likeliest to collide again.
  const int last = ws.lastHit >= 0 && ws.lastHit < nG ? ws.lastHit : -1;
  if (last >= 0 && !apart(last)) return false;
  // Robot against obstacles.
  for (int i = 0; i < nR; ++i) {
    if (robot_[i].body == 0) continue;
    ws.near.clear();
    if (broad) {
      const Eigen::Vector3d r = Eigen::Vector3d::Constant(robot_[i].radius);
      tree_.query(Box3{ws.centers[i] - r, ws.centers[i] + r}, ws.near);
    } else {
      for (int j = 0; j < static_cast<int>(obstacles_.size()); ++j) ws.near.push_back(j);
    }
    for (int j : ws.near) {
      const int g = obstacleGroupBase_[i] + j;
      if (g == last || obstacleApart(i, j, g)) continue;
      ws.lastHit = g;
      return false;
    }
  }
  for (int g = 0; g < nG; ++g) {
    const PairSpec& p = pairs_[g];
    if (!p.self || g == last || selfApart(p.robotPiece, p.other, g)) continue;
    ws.lastHit = g;
    return false;
  }
  return true;
}

Certainty Constraints::freeDisjunctive(const std::vector<double>& coords) const {
  checkCoordinates(coords.data());
  bool undecided = false;
  PlacedPiece P, Q;
  for (size_t g = 0; g < pairs_.size(); ++g) {
    placePair(static_cast<int>(g), coords.data(), P, Q);
    const Certainty c = overlapDisjunctive(P, Q);
    if (c == Certainty::Proven) return Certainty::Refuted;
    if (c == Certainty::Undecided) undecided = true;
  }
  return undecided ? Certainty::Undecided : Certainty::Proven;
}

std::string Constraints::leafName(int group, int leaf) const {
  const PairSpec& p = pairs_.at(group);
  const RobotPiece& a = robot_[p.robotPiece];
  const int eP = static_cast<int>(a.shape.edges.size());
  const std::string on = leaf < eP ? a.shape.name : otherShape(p).name;
  return a.shape.name + " x " + otherShape(p).name + ": wedge of edge " +
         std::to_string(leaf < eP ? leaf : leaf - eP) + " of " + on;
}

std::string Constraints::primitiveName(int group, const PrimitiveRef& r) const {
  const PairSpec& p = pairs_.at(group);
  const std::string a = robot_[p.robotPiece].shape.name, b = otherShape(p).name;
  switch (r.type) {
    case PrimitiveType::A:
      return "type A: face " + std::to_string(r.a) + " of " + a + ", vertex " + std::to_string(r.b) + " of " + b;
    case PrimitiveType::B:
      return "type B: vertex " + std::to_string(r.a) + " of " + a + ", face " + std::to_string(r.b) + " of " + b;
    case PrimitiveType::C:
    default:
      return std::string("type C") + (r.sign < 0 ? " (negated)" : "") + ": edge " + std::to_string(r.a) + " of " +
             a + ", edge " + std::to_string(r.b) + " of " + b;
  }
}

} // namespace canny::constraints

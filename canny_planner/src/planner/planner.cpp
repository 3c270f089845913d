#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/passage_guide.h"
#include "canny_planner/planner/separating_slice.h"
#include "canny_planner/planner/workspace_separation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "canny_planner/algebra/error.h"
#include "segment_samples.h"

namespace canny::planner {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::Success: return "success";
    case PlanStatus::NoPathExists: return "no_path_exists";
    case PlanStatus::NotFound: return "not_found";
    case PlanStatus::InvalidState: return "invalid";
    case PlanStatus::StartInCollision: return "start_in_collision";
    case PlanStatus::GoalInCollision: return "goal_in_collision";
    case PlanStatus::Cancelled: return "cancelled";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
using Joints = std::vector<double>;
using detail::distance;
using detail::kClearanceStep;
using detail::lerp;
using detail::LowPoint;
using detail::lowestRho;

Eigen::VectorXd toEigen(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::vector<double> toStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

bool cancelled(const PlanOptions& o) { return o.cancel && o.cancel->load(); }

/// The straight segment replaces a Voronoi path only when it is clearer by this much.
constexpr double kClearerBy = 1e-6;
/// Beside a tracer, within a request's time, the cells' first refinement
/// stops after this long (s); the rest of its time goes half to the tracer
/// and half to the further refinement. Measured with
/// the bench's cell rows (docs/cell_decomposition.md): 0.05 and 0.1 s gave
/// planar_3r_infeasible 37 of 37 feasible queries within 0.5 s (35-36
/// without the tracer), and its 13 certified "no path" within 0.5 s (none
/// before); 0.2 s gave 36; the other rows moved within their noise.
constexpr double kFirstRefinementSeconds = 0.1;

/// rho at joint values through the fast path (Constraints::rhoValue: the
/// chain evaluated once, groups above the least value so far skipped by their
/// remembered wedge): the same number as Constraints::evaluate's, without its
/// certification and critical leaves. One per thread.
class RhoProbe {
public:
  explicit RhoProbe(const constraints::Constraints& c) : c_(c) {}
  /// rho at q where it is below `cap`, a value at or above `cap` elsewhere.
  double operator()(const Joints& q, double cap = std::numeric_limits<double>::infinity()) {
    const std::vector<double> x = c_.space().toCoordinates(q);
    return c_.rhoValueBelow(x.data(), ws_, cap);
  }

private:
  const constraints::Constraints& c_;
  constraints::EvaluationWorkspace ws_;
};

/// The Voronoi diagram's generalized distance (its walls included: what its
/// paths maximize) at the lowest sample of the joint-linear segments of w,
/// sampled as lowestRho samples. Chooses between answers; it certifies nothing.
double diagramClearance(const constraints::Constraints& c, const RoadmapHandle& h, const std::vector<Joints>& w) {
  auto rhoAt = [&](const Joints& q, double /*cap*/) {
    const std::vector<double> x = h.toDiagram(c.space().toCoordinates(q));
    return h.voronoi->rho(x.data());
  };
  double low = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < w.size(); ++i) low = std::min(low, lowestRho(rhoAt, w[i], w[i + 1], 1, true).rho);
  return low;
}

/// Turns planned configurations into executed ones: a segment whose
/// joint-linear motion is not certified free is bisected in the algebraic
/// coordinates (the roadmap's own straight segment), which makes the
/// joint-linear chord converge to it.
class ExecutedPath {
public:
  ExecutedPath(const constraints::Constraints& c, const collision::PathChecker& checker,
               const PlanOptions& o, PlanResult& r)
      : constraints_(c), space_(c.space()), checker_(checker), opt_(o), result_(r) {}

  bool certified(const Joints& a, const Joints& b) {
    ++result_.certifiedChecks;
    return checker_.certifiedFree(a, b, collision::Interpolation::JointLinear);
  }

  /// \brief x moved up the generalized gradient of rho until rho >= target
  /// (a few Newton steps on the critical pairs, inside the box, charts kept on
  /// their circles); x itself when it already clears or the push fails.
  Eigen::VectorXd pushInside(const Eigen::VectorXd& x0, double target) const {
    const int n = static_cast<int>(x0.size());
    const auto& box = space_.box();
    Eigen::VectorXd x = x0;
    std::vector<double> g(n);
    for (int it = 0; it < 20; ++it) {
      const constraints::Evaluation ev = constraints_.evaluate(toStd(x), false, &pushWs_);
      if (ev.rho >= target) return x;
      // One ascent direction per critical pair (its largest leaf), normalized, summed.
      Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
      std::vector<Eigen::VectorXd> grads;
      int lastGroup = -1;
      for (const auto& cl : ev.critical) {
        if (cl.group == lastGroup) continue;
        lastGroup = cl.group;
        constraints_.gradient(cl.group, cl.leaf, x.data(), g.data());
        Eigen::VectorXd gv = Eigen::Map<Eigen::VectorXd>(g.data(), n);
        if (gv.norm() == 0.0) return x0;
        grads.push_back(gv);
        d += gv.normalized();
      }
      if (grads.empty() || d.norm() == 0.0) return x0;
      double slope = std::numeric_limits<double>::infinity();
      for (const auto& gv : grads) slope = std::min(slope, gv.dot(d));
      if (!(slope > 0.0)) return x0;
      x += d * (1.2 * (target - ev.rho) / slope);
      for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], box[i].lo(), box[i].hi());
      for (int k = 0; k < space_.numEqualities(); ++k) {
        double r = 0.0;
        for (int i : space_.equalityCoordinates(k)) r += x[i] * x[i];
        r = std::sqrt(r);
        for (int i : space_.equalityCoordinates(k)) x[i] /= r;
      }
    }
    return constraints_.evaluate(toStd(x), false, &pushWs_).rho > 0.0 ? x : x0;
  }

  /// The roadmap path with its inner points pushed off the boundary.
  std::vector<Eigen::VectorXd> offBoundary(const std::vector<Eigen::VectorXd>& path) const {
    std::vector<Eigen::VectorXd> out = path;
    if (opt_.boundaryOffset <= 0.0) return out;
    for (size_t i = 1; i + 1 < out.size(); ++i) out[i] = pushInside(out[i], opt_.boundaryOffset);
    return out;
  }

  /// Appends the waypoints after `a` up to and including `b`; out.back(),
  /// when there is one, is `a` as reached (its winding kept: circles' angles
  /// go on the short way from it, across +-pi too).
  bool append(const Eigen::VectorXd& ca, const Eigen::VectorXd& cb, int depth, std::vector<Joints>& out) {
    if (cancelled(opt_)) return false;
    const Joints qa = out.empty() ? space_.toJointValues(toStd(ca)) : out.back();
    const Joints qb = space_.toJointValuesNear(toStd(cb), qa);
    if (certified(qa, qb)) {
      out.push_back(qb);
      return true;
    }
    if (depth >= opt_.maxSubdivisionDepth) return false;
    Eigen::VectorXd mid = 0.5 * (ca + cb);
    if (opt_.boundaryOffset > 0.0) mid = pushInside(mid, opt_.boundaryOffset);
    return append(ca, mid, depth + 1, out) && append(mid, cb, depth + 1, out);
  }

  /// \brief Executed waypoints after path.front() covering the whole path:
  /// from each reached point, the farthest later point whose joint-linear
  /// segment is certified (tried at halving distances: O(log n) checks per
  /// jump, so paths of many short pieces, such as chains of small cells, stay
  /// cheap), else the next piece through append().
  bool cover(const std::vector<Eigen::VectorXd>& path, std::vector<Joints>& out) {
    const size_t n = path.size();
    size_t i = 0;
    while (i + 1 < n) {
      if (cancelled(opt_)) return false;
      // The reached point as reached (out.back(): its winding), wound on from there.
      const Joints qi = out.empty() ? space_.toJointValues(toStd(path[i])) : out.back();
      size_t reached = 0;
      for (size_t j = n - 1; j > i + 1; j = i + (j - i) / 2) {
        if (cancelled(opt_)) return false;
        const Joints qj = space_.toJointValuesNear(toStd(path[j]), qi);
        if (certified(qi, qj)) {
          out.push_back(qj);
          reached = j;
          break;
        }
      }
      if (reached) {
        i = reached;
        continue;
      }
      if (!append(path[i], path[i + 1], 0, out)) return false;
      ++i;
    }
    return true;
  }

  /// Greedy shortcuts: from each kept waypoint, jump to the farthest later one
  /// whose joint-linear segment is certified free and, with a clearance
  /// target, keeps at least min(target, the least sampled rho of the
  /// segments it replaces).
  std::vector<Joints> shorten(const std::vector<Joints>& w) {
    if (w.size() <= 2) return w;
    const double target = opt_.clearanceTarget;
    std::vector<double> low(w.size() - 1, std::numeric_limits<double>::infinity());
    if (target > 0.0)
      for (size_t k = 0; k + 1 < w.size(); ++k) low[k] = segmentLow(w[k], w[k + 1]).rho;
    std::vector<Joints> out{w.front()};
    size_t i = 0;
    int budget = opt_.maxShortcutChecks;
    int rhoTests = opt_.maxShortcutChecks;  // sampled clearances of candidate shortcuts
    while (i + 1 < w.size()) {
      // floor[j]: what a shortcut i -> j must keep.
      std::vector<double> floor(w.size(), target);
      for (size_t j = i + 1, k = i; j < w.size(); ++j, ++k) floor[j] = std::min(k > i ? floor[j - 1] : target, low[k]);
      size_t next = i + 1;
      for (size_t j = w.size() - 1; j > i + 1 && budget > 0 && rhoTests > 0; --j) {
        if (cancelled(opt_)) break;
        if (target > 0.0) {
          --rhoTests;
          if (segmentLow(w[i], w[j], floor[j]).rho < floor[j]) continue;
        }
        --budget;
        if (certified(w[i], w[j])) {
          next = j;
          break;
        }
      }
      out.push_back(w[next]);
      i = next;
    }
    return out;
  }

  /// \brief The path with its clearance raised towards opt_.clearanceTarget.
  /// Each segment's lowest sampled point is pushed up the gradient of rho:
  /// the inner waypoint it sits on is moved, or a new waypoint is put there.
  /// A change is kept only when the two segments it makes are certified as
  /// executed and their least sampled rho is higher than before. Endpoints
  /// stay; two rounds, bounded by opt_.maxClearanceChecks.
  std::vector<Joints> raise(std::vector<Joints> w) {
    const double target = opt_.clearanceTarget;
    if (target <= 0.0 || w.size() < 2) return w;
    int budget = opt_.maxClearanceChecks;
    const size_t maxPoints = 4 * w.size() + 16;
    for (int round = 0; round < 2 && budget >= 3; ++round) {
      bool changed = false;
      for (size_t i = 0; i + 1 < w.size() && budget >= 3; ++i) {
        if (cancelled(opt_)) return w;
        const LowPoint m = segmentLow(w[i], w[i + 1]);
        if (m.rho >= target) continue;
        const bool atStart = m.t == 0.0, atEnd = m.t == 1.0;
        if ((atStart && i == 0) || (atEnd && i + 2 == w.size())) continue;  // an endpoint of the path
        if (atStart || atEnd) {
          // Move the inner waypoint k between segments k - 1 and k.
          const size_t k = atStart ? i : i + 1;
          --budget;  // the push and the sampled clearances count as one check
          Joints q;
          if (!pushed(w[k], q)) continue;
          const double before = std::min(segmentLow(w[k - 1], w[k]).rho, segmentLow(w[k], w[k + 1]).rho);
          if (std::min(segmentLow(w[k - 1], q).rho, segmentLow(q, w[k + 1]).rho) <= before) continue;
          if (!certified(w[k - 1], q) || !certified(q, w[k + 1])) {
            --budget;
            continue;
          }
          budget -= 2;
          w[k] = q;
          changed = true;
        } else if (w.size() < maxPoints) {
          // A new waypoint at the lowest point inside segment i.
          --budget;
          Joints q;
          if (!pushed(lerp(w[i], w[i + 1], m.t), q)) continue;
          if (std::min(segmentLow(w[i], q).rho, segmentLow(q, w[i + 1]).rho) <= m.rho) continue;
          budget -= 2;
          if (!certified(w[i], q) || !certified(q, w[i + 1])) continue;
          w.insert(w.begin() + static_cast<long>(i) + 1, q);
          ++i;
          changed = true;
        }
      }
      if (!changed) break;
    }
    return w;
  }

  /// Shortened (when asked) and raised towards the clearance target, then
  /// shortened again over the points the raising added.
  std::vector<Joints> polish(std::vector<Joints> w) {
    if (opt_.shorten) w = shorten(w);
    if (opt_.clearanceTarget > 0.0) {
      w = raise(std::move(w));
      if (opt_.shorten) w = shorten(w);
    }
    return w;
  }

  /// The least rho over the samples of every segment of w (its waypoints
  /// included), or over its one waypoint.
  double clearance(const std::vector<Joints>& w) {
    if (w.size() == 1) return rhoAt_(w[0]);
    double low = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i + 1 < w.size(); ++i) low = std::min(low, segmentLow(w[i], w[i + 1]).rho);
    return low;
  }

private:
  /// lowestRho of the segment a-b, remembered: shorten() and the raising's
  /// rounds ask again for the segments they keep. A search stopped below
  /// `stopBelow` is not remembered; a remembered one answers any later
  /// question (its rho is below `stopBelow` exactly when a stopped one is).
  LowPoint segmentLow(const Joints& a, const Joints& b,
                      double stopBelow = -std::numeric_limits<double>::infinity()) {
    auto key = std::make_pair(a, b);
    auto it = lows_.find(key);
    if (it != lows_.end()) return it->second;
    const LowPoint low = lowestRho(rhoAt_, a, b, std::max(2, opt_.clearanceSamples), true, stopBelow);
    if (!(low.rho < stopBelow)) lows_.emplace(std::move(key), low);
    return low;
  }

  /// \brief p: joint values q pushed up the gradient of rho towards the
  /// clearance target, the angles of circle charts kept on the winding of q.
  /// False when the push does not move q or leaves the joint limits.
  bool pushed(const Joints& q, Joints& p) const {
    const Eigen::VectorXd x = toEigen(space_.toCoordinates(q));
    const Eigen::VectorXd y = pushInside(x, opt_.clearanceTarget);
    if (y == x) return false;
    p = space_.toJointValuesNear(toStd(y), q);
    try {
      space_.toCoordinates(p);  // within the joint limits
    } catch (const Error&) {
      return false;
    }
    return true;
  }

  const constraints::Constraints& constraints_;
  RhoProbe rhoAt_{constraints_};
  /// The pushes' scratch: remembered wedges carried along each push.
  mutable constraints::EvaluationWorkspace pushWs_;
  std::map<std::pair<Joints, Joints>, LowPoint> lows_;
  const cspace::ConfigurationSpace& space_;
  const collision::PathChecker& checker_;
  const PlanOptions& opt_;
  PlanResult& result_;
};

/// Length and clearance of the result's waypoints; the clearance is the
/// least rho over each segment's samples (ExecutedPath's, remembered from the
/// polishing) and the waypoints.
void summarize(ExecutedPath& exec, PlanResult& r) {
  r.length = 0.0;
  for (size_t i = 0; i + 1 < r.waypoints.size(); ++i) r.length += distance(r.waypoints[i], r.waypoints[i + 1]);
  const double minRho = exec.clearance(r.waypoints);
  r.clearance = std::isfinite(minRho) ? minRho : 0.0;
}

/// "(x, y, z)" in metres, millimetre precision.
std::string formatPoint(const Eigen::Vector3d& p) {
  char buf[96];
  auto v = [](double x) { return std::abs(x) < 5e-4 ? 0.0 : x; };  // no "-0.000"
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f)", v(p.x()), v(p.y()), v(p.z()));
  return buf;
}

/// "joint1 = 0.012 rad": the joint value of the slice's coordinate (the
/// set's: a chart's coordinates name the base's they equal), the other
/// coordinates taken from x (the set's coordinates, on the slice), for messages.
std::string describeSlice(const constraints::Constraints& c, const constraints::MinMaxSet& set,
                          const SeparatingSlice& cut, const std::vector<double>& x) {
  const auto& space = c.space();
  const auto* chart = dynamic_cast<const constraints::ChartedSet*>(&set);
  const int axis = chart ? chart->baseAxis(cut.axis) : cut.axis;
  const std::vector<double> q = space.toJointValues(chart ? chart->toBase(x) : x);
  const std::vector<std::string> names = space.valueNames();
  std::string name = "coordinate " + std::to_string(cut.axis), unit;
  double v = cut.value;
  for (const auto& gj : space.groupJoints()) {
    int value = -1;  // the joint value equal to the coordinate, if any
    if (gj.numValues == 1 && gj.numCoordinates == 1 && gj.firstCoordinate == axis) value = gj.firstValue;
    const bool positions = gj.chart == cspace::Chart::Planar || gj.chart == cspace::Chart::Floating;
    const int nPositions = gj.chart == cspace::Chart::Planar ? 2 : 3;
    if (positions && axis >= gj.firstCoordinate && axis < gj.firstCoordinate + nPositions)
      value = gj.firstValue + (axis - gj.firstCoordinate);
    if (value < 0) continue;
    name = names.at(value);
    v = q.at(value);
    const auto kind = space.robot().joints()[gj.joint].kind;
    unit = kind == cspace::JointKind::Prismatic || positions ? " m" : " rad";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return "the slice " + name + " = " + buf + unit + " lies in the configuration obstacle (" + std::to_string(cut.boxes) +
         (cut.boxes == 1 ? " box" : " boxes") + " proven blocked) and separates start and goal";
}

} // namespace

PlanStatus validateState(const constraints::Constraints& c, const std::vector<double>& q,
                         const std::string& role, std::string& message) {
  std::vector<double> coords;
  try {
    coords = c.space().toCoordinates(q);
  } catch (const Error& e) {
    message = role + " state invalid: " + e.what();
    return PlanStatus::InvalidState;
  }
  if (c.provenFree(coords)) return PlanStatus::Success;
  constraints::Evaluation ev = c.evaluate(coords);
  if (ev.free && ev.certainty == Certainty::Proven) return PlanStatus::Success;
  const PlanStatus bad = role == "goal" ? PlanStatus::GoalInCollision : PlanStatus::StartInCollision;
  message = role + " state in collision";
  if (!ev.free && !ev.critical.empty()) {
    const auto& k = ev.critical.front();
    message += ": " + k.link + " against " + k.other + " (" + k.name + ")";
  } else if (ev.free) {
    message += ": it touches an obstacle (rho = " + std::to_string(ev.rho) +
               " is within rounding of 0, contact cannot be excluded)";
  }
  if (!c.staticCollisions().empty()) message += "; fixed base overlaps " + c.staticCollisions().front();
  return bad;
}

PlanResult plan(const constraints::Constraints& c, const RoadmapHandle& structure,
                const collision::PathChecker& checker, const std::vector<double>& start,
                const std::vector<double>& goal, const PlanOptions& opt) {
  const auto t0 = Clock::now();
  PlanResult r;
  auto finish = [&](PlanResult& res) -> PlanResult {
    res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return res;
  };
  std::string msg;
  PlanStatus s = validateState(c, start, "start", msg);
  if (s == PlanStatus::Success) s = validateState(c, goal, "goal", msg);
  if (s != PlanStatus::Success) {
    r.status = s;
    r.message = msg;
    return finish(r);
  }
  if (!structure) {
    r.status = PlanStatus::NotFound;
    r.message = "no roadmap or cell decomposition to plan on";
    return finish(r);
  }
  const auto& space = c.space();
  const std::vector<double> csv = space.toCoordinates(start), cgv = space.toCoordinates(goal);
  const Eigen::VectorXd cs = toEigen(csv), cg = toEigen(cgv);

  ExecutedPath exec(c, checker, opt, r);
  // Every success: waypoints whose joint-linear segments are certified.
  auto succeed = [&](std::vector<Joints> w, const std::string& message) {
    r.waypoints = std::move(w);
    r.status = PlanStatus::Success;
    r.certified = true;
    r.message = message;
    summarize(exec, r);
  };
  // A straight segment certified free answers at once: the structures' paths
  // would come to it (cover() takes the farthest certified jump first), and a
  // colliding one is refuted at its first proven collision. Not first on the
  // Voronoi diagram, whose paths are chosen for their clearance: there it is
  // compared with the diagram's path below.
  const bool directFirst = !structure.voronoi;
  if (directFirst && !cancelled(opt) && exec.certified(start, goal)) {
    succeed(exec.polish({start, goal}), "direct segment certified collision-free as executed (joint-linear)");
    return finish(r);
  }
  // A robot point the obstacles keep apart (workspace_separation.h): cheap
  // once the handle's decompositions are built, so tried before the
  // structure with 40 % of its time, and after it with all of it.
  std::shared_ptr<const WorkspaceSeparator> separator = structure.workspaceSeparator;
  if (!separator && opt.workspaceSeparation)  // a handle made by hand: for this call (c outlives it)
    separator = std::make_shared<const WorkspaceSeparator>(std::shared_ptr<const constraints::Constraints>(
        std::shared_ptr<const constraints::Constraints>(), &c));
  auto workspaceCut = [&](double seconds) {
    if (!opt.workspaceSeparation || cancelled(opt)) return false;
    WorkspaceSeparationOptions wo;
    wo.maxSeconds = seconds;
    wo.cancel = opt.cancel;
    const auto cut = separator->separate(csv, cgv, wo);
    if (!cut) return false;
    r.status = PlanStatus::NoPathExists;
    r.certified = true;
    r.message = "no path exists (certified in the workspace): a point inside " + cut->link + " is at " +
                formatPoint(cut->atStart) + " at the start and at " + formatPoint(cut->atGoal) +
                " at the goal, and the obstacles separate those positions (a certified decomposition of "
                "every position the point can take, depth " + std::to_string(cut->depth) + ", " +
                std::to_string(cut->cells) + " cells)";
    return true;
  };
  if (workspaceCut(0.4 * opt.workspaceSeparationSeconds)) return finish(r);
  // Ask the structure: a coordinate path, a certified "none", or a reason.
  std::vector<Eigen::VectorXd> coordPath;
  bool provenNone = false;
  // Voronoi paths are followed chord by chord and not shortened: shortcuts
  // would trade the clearance they were chosen for.
  bool followDiagram = false;
  bool cellsUnfinished = false;  // the refinement stopped on its budget
  double tracingLeft = 0.0, traced = 0.0;  // beside cells: the tracer's allowance and its time
  std::string freewayStats;
  std::string method, why;
  // The first refinement's time left to the tracer and the further
  // refinement, half each.
  double movedRefinement = 0.0;
  if (structure.cells) {
    method = "certified cell decomposition";
    CellQueryOptions qo = opt.cellQuery;
    qo.cancel = opt.cancel;
    // Beside the tracer, within a request's time, the first refinement is
    // short: a query it does not answer soon is often one the tracer answers
    // in tens of milliseconds, and one with no path reaches the separating
    // slice sooner. The rest of its time goes half to the tracer and half to
    // the further refinement, so the request's time is what it was. Without
    // a request's time (freewaySeconds 0) the refinement is as asked.
    if (structure.freeways && opt.freewaySeconds > 0.0 && qo.maxSeconds > kFirstRefinementSeconds) {
      movedRefinement = qo.maxSeconds - kFirstRefinementSeconds;
      qo.maxRefineCells = static_cast<long>(qo.maxRefineCells * kFirstRefinementSeconds / qo.maxSeconds);
      qo.maxSeconds = kFirstRefinementSeconds;
    }
    CellQueryResult cq = structure.cells->query(csv, cgv, checker, qo, structure.cellWorkspace.get());
    if (cq.status == CellQueryStatus::ProvenNoPath) {
      provenNone = true;
      why = cq.reason.empty() ? "blocked cells separate start and goal" : cq.reason;
    } else if (cq.status == CellQueryStatus::PathFound) {
      for (const auto& p : cq.path) coordPath.push_back(toEigen(p));
    } else {
      why = cq.reason;
      cellsUnfinished = true;
    }
    // The tracer beside the cells (RoadmapHandle::freeways) with the rest of
    // the request's tracing time had the first refinement taken all its
    // time, less the separating slice's and half the further refinement's
    // (which keeps the other half, below), plus half the time the first
    // refinement left; without a tracing time, as long as the first
    // refinement. A path it finds is certified as executed like any; it
    // proves nothing when it finds none.
    if (cellsUnfinished && structure.freeways && !cancelled(opt)) {
      const auto tTrace = Clock::now();
      tracingLeft = std::max(0.0, opt.freewaySeconds - movedRefinement -
                                      std::chrono::duration<double>(tTrace - t0).count());
      const double slice = opt.sliceSearch ? opt.sliceSearchSeconds : 0.0;
      const double seconds =
          opt.freewaySeconds > 0.0
              ? std::max(0.01, tracingLeft - slice - 0.5 * opt.cellQueryExtraSeconds) + 0.5 * movedRefinement
              : std::max(0.01, opt.cellQuery.maxSeconds);
      const FreewayResult fr = structure.freeways->query(start, goal, checker, opt.cancel, seconds);
      traced = std::chrono::duration<double>(Clock::now() - tTrace).count();
      if (fr.found) {
        r.roadmapSegments = static_cast<int>(fr.path.size()) - 1;
        succeed(exec.polish(fr.path),
                "path found by the opportunistic freeway roadmap after the certified cell decomposition (" + why +
                    "); every segment certified collision-free as executed (joint-linear)");
        return finish(r);
      }
      why += "; freeway tracing: " + fr.reason;
    }
  } else if (structure.voronoi) {
    method = "simplified Voronoi diagram";
    // Links onto the diagram are taken only when certified free as executed.
    // The diagram's coordinates may be charted (RoadmapHandle::voronoiChart).
    auto linkTest = [&](const std::vector<double>& a, const std::vector<double>& b) {
      return exec.certified(space.toJointValues(structure.fromDiagram(a)),
                            space.toJointValues(structure.fromDiagram(b)));
    };
    const voronoi::VoronoiQueryResult vq =
        structure.voronoi->query(structure.toDiagram(csv), structure.toDiagram(cgv), linkTest);
    if (vq.status == voronoi::VoronoiQueryStatus::PathFound) {
      for (const auto& p : vq.path) coordPath.push_back(toEigen(structure.fromDiagram(p)));
      followDiagram = true;
    } else {
      why = vq.reason;
    }
  } else if (structure.freeways) {
    method = "opportunistic freeway roadmap (high-DOF mode: not complete, a failure proves nothing)";
    const GuidedFreeway guided = guidedFreewayQuery(*structure.freeways, opt.workspaceSeparation ? separator.get() : nullptr,
                                                    c, start, goal, checker, opt.cancel, opt.freewaySeconds);
    const FreewayResult& fr = guided.result;
    freewayStats = "; " + std::to_string(fr.stats.sweeps) + (fr.stats.sweeps == 1 ? " sweep, " : " sweeps, ") +
                   std::to_string(fr.stats.freeways) +
                   " freeways, " + std::to_string(fr.stats.events) + " events, " + std::to_string(fr.stats.nodes) +
                   " points, " + std::to_string(fr.stats.checks) + " exact segment checks, traced in " +
                   std::to_string(fr.stats.seconds).substr(0, 5) + " s";
    if (!guided.passages.empty()) {
      freewayStats += guided.passages.size() == 1 ? "; through the workspace's narrowest passage: "
                                                  : "; through the workspace's narrowest passages on the way: ";
      for (size_t i = 0; i < guided.passages.size(); ++i)
        freewayStats += (i == 0 ? "" : i + 1 == guided.passages.size() ? " and " : ", ") + guided.passages[i].link +
                        " at " + formatPoint(guided.passages[i].at);
    }
    if (fr.found) {
      // Its waypoints are joint values whose joint-linear segments were
      // certified as they were traced: kept as they are, then shortened.
      r.roadmapSegments = static_cast<int>(fr.path.size()) - 1;
      succeed(exec.polish(fr.path),
              "path found by the " + method + "; every segment certified collision-free as executed (joint-linear)" +
                  freewayStats);
      return finish(r);
    }
    why = fr.reason;
  } else {
    method = "silhouette roadmap";
    // Segments are certified below as executed (joint-linear), not as roadmap chords.
    roadmap::QueryResult q = structure.roadmap->query(cs, cg, false);
    if (q.status == roadmap::QueryStatus::ProvenNoPath) {
      provenNone = true;
      why = "start and goal lie in different components of the certified roadmap (" +
            std::to_string(structure.roadmap->numComponents()) + " components)";
    } else if (q.status == roadmap::QueryStatus::PathFound) {
      coordPath = q.path;
    } else {
      why = std::string(roadmap::toString(q.status)) + (q.reason.empty() ? "" : " (" + q.reason + ")");
    }
  }
  if (cancelled(opt)) {
    r.status = PlanStatus::Cancelled;
    r.message = "cancelled";
    return finish(r);
  }
  if (provenNone) {
    r.status = PlanStatus::NoPathExists;
    r.certified = true;
    r.message = "no path exists (certified by the " + method + "): " + why;
    return finish(r);
  }
  // A coordinate path of the structure as certified executed waypoints (r filled on success).
  auto certifyPath = [&](std::vector<Eigen::VectorXd> path) {
    r.roadmapSegments = static_cast<int>(path.size()) - 1;
    std::vector<Joints> w{start};
    bool ok = true;
    if (followDiagram) {
      for (size_t i = 0; ok && i + 1 < path.size(); ++i) ok = exec.append(path[i], path[i + 1], 0, w);
    } else {
      path = exec.offBoundary(path);
      ok = exec.cover(path, w);
    }
    if (ok) {
      // End exactly at the requested goal (the toJointValues round trip of
      // its coordinates may differ in the last bits); the start is exact
      // already (cover() and append() go on from w[0] = start as requested).
      // A path across a circle's seam ends at the goal's configuration whole
      // turns from the requested angle (the same pose: going back to that
      // angle would turn the long way).
      w.back() = space.windNear(goal, w.back());
      if (w.size() >= 2 && !exec.certified(w[w.size() - 2], w.back())) ok = false;
    }
    if (!ok) return false;
    if (followDiagram && !cancelled(opt) && exec.certified(start, goal)) {
      // The diagram's path may dip below its ends (a link chord, a junction
      // chord). Where the straight segment is clearer than it (sampled
      // alike), the straight segment is the answer. On a tie, typically both
      // held by the start or goal, the diagram's path stays: it keeps away
      // from the obstacles elsewhere, where the straight one may graze them.
      const double along = diagramClearance(c, structure, w), direct = diagramClearance(c, structure, {start, goal});
      if (direct > along + kClearerBy) {
        r.roadmapSegments = 0;
        char buf[96];
        std::snprintf(buf, sizeof buf, " (%.4f against %.4f, the diagram's walls included)", direct, along);
        succeed({start, goal}, "direct segment certified collision-free as executed (joint-linear), clearer than "
                               "the path on the " + method + buf);
        return true;
      }
    }
    succeed(followDiagram ? w : exec.polish(w),
            "path found by the " + method + "; every segment certified collision-free as executed (joint-linear)");
    return true;
  };
  if (coordPath.size() >= 2) {
    if (certifyPath(coordPath)) return finish(r);
    if (cancelled(opt)) {
      r.status = PlanStatus::Cancelled;
      r.message = "cancelled";
      return finish(r);
    }
    why = "the " + method + " path could not be certified as executed within " +
          std::to_string(opt.maxSubdivisionDepth) + " bisections";
  } else {
    why = method + ": " + why;
  }
  // The straight joint-linear segment is always a valid answer when it is certified.
  if (!directFirst && exec.certified(start, goal)) {
    r.roadmapSegments = 0;
    succeed({start, goal}, "direct segment certified collision-free as executed; " + why);
    return finish(r);
  }
  if (workspaceCut(opt.workspaceSeparationSeconds)) return finish(r);
  // A hyperplane of C-obstacle between start and goal proves that none exists.
  if (!cancelled(opt) && opt.sliceSearch) {
    SliceSearchOptions so;
    so.cancel = opt.cancel;
    so.maxSeconds = opt.sliceSearchSeconds;
    // In the set's coordinates: a chart's (its periodic axes are not tried).
    const constraints::MinMaxSet& set = structure.set ? *structure.set : static_cast<const constraints::MinMaxSet&>(c);
    const auto* chart = dynamic_cast<const constraints::ChartedSet*>(&set);
    const std::vector<double> ss = chart ? chart->fromBase(csv) : csv, sg = chart ? chart->fromBase(cgv) : cgv;
    if (auto cut = findSeparatingSlice(set, ss, sg, so)) {
      r.status = PlanStatus::NoPathExists;
      r.certified = true;
      std::vector<double> at = ss;
      at[cut->axis] = cut->value;
      r.message = "no path exists (certified by a separating slice): " + describeSlice(c, set, *cut, at);
      return finish(r);
    }
  }
  // The refinement goes on with the rest of the request's time (it resumes
  // where the first query stopped: the workspace keeps the refined cells).
  // After a tracer beside the cells, what it took beyond its share of the
  // time comes off. Half the time the first refinement left comes on.
  const double extraSeconds =
      opt.cellQueryExtraSeconds + 0.5 * movedRefinement -
      std::max(0.0, traced - std::max(0.0, tracingLeft - opt.cellQueryExtraSeconds) - 0.5 * movedRefinement);
  if (cellsUnfinished && extraSeconds > 0.0 && !cancelled(opt)) {
    CellQueryOptions qo = opt.cellQuery;
    qo.cancel = opt.cancel;
    qo.maxSeconds = extraSeconds;
    // The box cap grows with the time, from the default cap per default budget.
    const CellQueryOptions defaults;
    const double perSecond = std::max(qo.maxRefineCells, defaults.maxRefineCells) / defaults.maxSeconds;
    qo.maxRefineCells = static_cast<long>(std::min(1e7, perSecond * qo.maxSeconds));
    const CellQueryResult cq = structure.cells->query(csv, cgv, checker, qo, structure.cellWorkspace.get());
    if (cq.status == CellQueryStatus::ProvenNoPath) {
      r.status = PlanStatus::NoPathExists;
      r.certified = true;
      r.message = "no path exists (certified by the " + method + "): " + cq.reason;
      return finish(r);
    }
    if (cq.status == CellQueryStatus::PathFound) {
      std::vector<Eigen::VectorXd> path;
      for (const auto& p : cq.path) path.push_back(toEigen(p));
      if (certifyPath(path)) return finish(r);
    }
    why += "; refined further for " + std::to_string(extraSeconds).substr(0, 5) + " s: " +
           (cq.reason.empty() ? "no certified path" : cq.reason);
  }
  r.status = PlanStatus::NotFound;
  r.message = "no path found (not certified): " + why + freewayStats;
  return finish(r);
}

std::vector<double> timeParametrize(const constraints::Constraints& c,
                                    const std::vector<std::vector<double>>& w, double scale,
                                    double defaultVelocity, double minSegment) {
  const auto& space = c.space();
  std::vector<double> vmax(space.numJointValues(), defaultVelocity);
  for (const auto& gj : space.groupJoints()) {
    const double v = space.robot().joints()[gj.joint].velocity;
    if (gj.numValues == 1 && v > 0.0) vmax[gj.firstValue] = v;
  }
  if (!(scale > 0.0)) throw Error("timeParametrize: velocity scale must be positive, got " + std::to_string(scale));
  std::vector<double> t(w.size(), 0.0);
  for (size_t i = 1; i < w.size(); ++i) {
    double dt = minSegment;
    for (size_t j = 0; j < w[i].size() && j < vmax.size(); ++j)
      dt = std::max(dt, std::abs(w[i][j] - w[i - 1][j]) / (vmax[j] * scale));
    t[i] = t[i - 1] + dt;
  }
  return t;
}

} // namespace canny::planner

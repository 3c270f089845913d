#include "canny_planner/planner/freeway_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <random>

#include <Eigen/Core>

#include "canny_planner/algebra/error.h"

namespace canny::planner {

namespace {

namespace magic {
/// Groups whose value is within this much of rho take part in the ascent
/// direction (rho is a minimum: at a ridge several groups are the minimum).
constexpr double kActiveBandRelative = 0.25;
constexpr double kActiveBandFloor = 2e-3;
// Tracer::clearance() relies on r + band(r) growing with r (a relative band
// below 1), so that the band around the least group value covers the band
// around the clearance, which the joint margins may lower.
static_assert(kActiveBandRelative < 1.0, "the active band's top must grow with the clearance");
/// Forward-difference step of group gradients, relative to max(1, |x_i|).
constexpr double kDifferenceStep = 1e-7;
/// An ascent direction shorter than this: a local maximum in the slice.
constexpr double kStationary = 1e-9;
/// A step must advance at least this fraction of its length along its direction.
constexpr double kMinProgress = 0.25;
/// A new point this close (in steps) to an earlier point of its side ends the
/// trace: it has joined ground already explored.
constexpr double kMergeRadius = 0.35;
/// The two sides are joined by one segment check when this close (in steps).
constexpr double kConnectRadius = 6.0;
/// Joint limits bound the free space like obstacles: an angle's margin to its
/// limit counts as this many metres of clearance per radian.
constexpr double kMetresPerRadian = 0.1;
} // namespace magic

using Clock = std::chrono::steady_clock;
using Vec = Eigen::VectorXd;

std::vector<double> toStd(const Vec& v) { return {v.data(), v.data() + v.size()}; }

class Tracer {
public:
  Tracer(const constraints::Constraints& c, const collision::PathChecker& checker, const FreewayOptions& o)
      : c_(c), space_(c.space()), checker_(checker), opt_(o), n_(c.space().numJointValues()), rng_(o.seed),
        t0_(Clock::now()) {
    // Joint values whose limits bound the free space; quaternion blocks.
    const auto& coords = space_.coordinates();
    for (const auto& gj : space_.groupJoints()) {
      const auto& jm = space_.robot().joints()[gj.joint];
      const int v = gj.firstValue, k = gj.firstCoordinate;
      switch (gj.chart) {
        case cspace::Chart::TanHalf: limits_.push_back({v, jm.lower, jm.upper, magic::kMetresPerRadian}); break;
        case cspace::Chart::Linear: limits_.push_back({v, jm.lower, jm.upper, 1.0}); break;
        case cspace::Chart::Circle:
          if (jm.hasLimits) limits_.push_back({v, jm.lower, jm.upper, magic::kMetresPerRadian});
          break;
        case cspace::Chart::Planar:
        case cspace::Chart::Floating:
          for (int i = 0; i < (gj.chart == cspace::Chart::Planar ? 2 : 3); ++i)
            limits_.push_back({v + i, coords[k + i].lo, coords[k + i].hi, 1.0});
          if (gj.chart == cspace::Chart::Floating) quaternions_.push_back(v + 3);
          break;
      }
    }
    terms_ = c_.numGroups() + 2 * static_cast<int>(limits_.size());
  }

  FreewayResult run(const Vec& start, const Vec& goal) {
    const Vec diff = goal - start;
    add(0, start, -1);
    if (diff.norm() == 0.0) {
      res_.found = true;
      res_.path = {toStd(start), toStd(goal)};
      return finish();
    }
    add(1, goal, -1);
    if (certified(side_[0][0], goal)) {
      joined(0, 0, 0);
      return finish();
    }
    // Sweep directions: start to goal, then the joint values' own axes (the
    // thesis sweeps x1), those the query moves most first; each sweep gets
    // an equal share of what is left of the budget.
    std::vector<Vec> sweeps{diff.normalized()};
    std::vector<int> order;
    for (int i = 0; i < n_; ++i)
      if (!inQuaternion(i) && std::fabs(diff[i]) > 1e-9) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return std::fabs(diff[a]) > std::fabs(diff[b]); });
    for (int i : order) {
      if (static_cast<int>(sweeps.size()) >= opt_.sweeps) break;
      Vec e = Vec::Zero(n_);
      e[i] = diff[i] > 0 ? 1.0 : -1.0;
      sweeps.push_back(e);
    }
    std::string last;
    for (size_t k = 0; k < sweeps.size(); ++k) {
      const double left = static_cast<double>(sweeps.size() - k);
      checkCap_ = res_.stats.checks + static_cast<long>((opt_.maxChecks - res_.stats.checks) / left);
      timeCap_ = elapsed() + (opt_.maxSeconds - elapsed()) / left;
      eventCap_ = res_.stats.events + (opt_.maxEvents - res_.stats.events) / static_cast<int>(left);
      ++res_.stats.sweeps;
      last = sweep(sweeps[k], start, goal);
      if (res_.found || stopped()) break;
    }
    if (!res_.found)
      res_.reason = std::to_string(res_.stats.sweeps) + (res_.stats.sweeps == 1 ? " sweep" : " sweeps") +
                    " without meeting the other side (last: " + last + ")";
    return finish();
  }

private:
  /// One sweep along d from both ends, on fresh trees; why it stopped.
  std::string sweep(const Vec& d, const Vec& start, const Vec& goal) {
    d_ = d;
    for (auto& side : side_) side.clear();
    add(0, start, -1);
    add(1, goal, -1);
    res_.stats.nodes -= 2;  // start and goal count once per query
    std::deque<int> frontier[2] = {{0}, {0}};
    while (!out()) {
      bool any = false;
      for (int s = 0; s < 2 && !out(); ++s) {
        if (frontier[s].empty()) continue;
        any = true;
        const int from = frontier[s].front();
        frontier[s].pop_front();
        const int end = trace(s, from, frontier[s]);
        if (res_.found) return {};
        if (end >= 0 && res_.stats.events < eventCap_) bridge(s, end, {d_}, 0, frontier[s]);
        if (res_.found) return {};
      }
      if (!any) return "every freeway and bridge ended, " + std::to_string(res_.stats.events) + " events resolved";
    }
    return budgetReason();
  }

  bool inQuaternion(int i) const {
    for (int v : quaternions_)
      if (i >= v && i < v + 4) return true;
    return false;
  }

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  struct Node {
    Vec x;                  ///< joint values (group order)
    int parent = -1;
    bool linked = false;    ///< a slice link has aimed at it
  };

  FreewayResult finish() {
    res_.stats.seconds = elapsed();
    if (res_.found) res_.reason.clear();
    return std::move(res_);
  }

  /// Cancelled, or the whole query's budget spent.
  bool stopped() const {
    if (opt_.cancel && opt_.cancel->load()) return true;
    return res_.stats.checks >= opt_.maxChecks || elapsed() >= opt_.maxSeconds;
  }

  std::string budgetReason() const {
    if (opt_.cancel && opt_.cancel->load()) return "cancelled";
    if (res_.stats.checks >= checkCap_) return "its share of the segment checks spent";
    return "its share of the time spent";
  }

  /// Found, or this sweep's share of the budget spent.
  bool out() const {
    if (res_.found || stopped()) return true;
    return res_.stats.checks >= checkCap_ || elapsed() >= timeCap_;
  }

  /// Inside the limits, quaternions of unit length.
  void toSpace(Vec& x) const {
    for (const Limit& l : limits_) x[l.value] = std::clamp(x[l.value], l.lo, l.hi);
    for (int v : quaternions_) {
      const double r = x.segment<4>(v).norm();
      if (r > 0.0) x.segment<4>(v) /= r;
    }
  }

  /// The clearance the freeways maximize: the least of its terms, the groups
  /// of rho (Constraints) and each limited value's margin to its two limits.
  /// A group's value is exact where it may be within the active band of the
  /// least (ascend()) or where `exact` lists it, a lower bound above the band
  /// elsewhere (Constraints::groupValuesNear): the band's top grows with the
  /// least, and the limits only lower it, so the active terms and their
  /// values are those of every group evaluated in full.
  double clearance(const Vec& x, std::vector<double>& values, const std::vector<int>* exact = nullptr) {
    const std::vector<double> coords = space_.toCoordinates(toStd(x));
    c_.groupValuesNear(coords.data(), ws_, magic::kActiveBandFloor, magic::kActiveBandRelative, exact);
    values.assign(ws_.values.begin(), ws_.values.end());
    values.resize(terms_);
    double r = std::numeric_limits<double>::infinity();
    for (int g = 0; g < c_.numGroups(); ++g) r = std::min(r, values[g]);
    for (size_t i = 0; i < limits_.size(); ++i) {
      const Limit& l = limits_[i];
      values[c_.numGroups() + 2 * i] = l.scale * (x[l.value] - l.lo);
      values[c_.numGroups() + 2 * i + 1] = l.scale * (l.hi - x[l.value]);
      r = std::min({r, values[c_.numGroups() + 2 * i], values[c_.numGroups() + 2 * i + 1]});
    }
    return r;
  }
  double clearance(const Vec& x) { return clearance(x, scratch_); }

  /// rho (free iff > 0).
  double rho(const Vec& x) {
    const std::vector<double> coords = space_.toCoordinates(toStd(x));
    return c_.rhoValue(coords.data(), ws_);
  }

  /// An orthonormal basis of the directions the ascent must not move along:
  /// `fixed` and the radial directions of the quaternions at x.
  std::vector<Vec> frozen(const Vec& x, const std::vector<Vec>& fixed) const {
    std::vector<Vec> raw = fixed;
    for (int v : quaternions_) {
      Vec e = Vec::Zero(n_);
      e.segment<4>(v) = x.segment<4>(v);
      raw.push_back(e);
    }
    std::vector<Vec> basis;
    for (Vec v : raw) {
      for (const Vec& b : basis) v -= v.dot(b) * b;
      if (v.norm() > 1e-12) basis.push_back(v.normalized());
    }
    return basis;
  }

  static Vec project(Vec v, const std::vector<Vec>& basis) {
    for (const Vec& b : basis) v -= v.dot(b) * b;
    return v;
  }

  /// The point of least norm in the convex hull of `g` (Frank-Wolfe with
  /// exact line search; the hull has a few points).
  static Vec minNorm(const std::vector<Vec>& g) {
    Vec w = g.front();
    for (const Vec& v : g)
      if (v.squaredNorm() < w.squaredNorm()) w = v;
    for (int it = 0; it < 60 && g.size() > 1; ++it) {
      const Vec* s = &g.front();
      for (const Vec& v : g)
        if (v.dot(w) < s->dot(w)) s = &v;
      const Vec dir = *s - w;
      const double dd = dir.squaredNorm();
      if (dd == 0.0 || w.dot(w) - s->dot(w) <= 1e-15 * w.squaredNorm()) break;
      w += std::clamp(-w.dot(dir) / dd, 0.0, 1.0) * dir;
    }
    return w;
  }

  /// Corrector: ascent of rho from x with `fixed` frozen, travelling at most
  /// `leash` from where it began.
  Vec ascend(Vec x, const std::vector<Vec>& fixed, double leash) {
    const Vec x0 = x;
    std::vector<double> values, moved;
    double t = 0.25 * opt_.step;
    for (int it = 0; it < opt_.ascentIterations; ++it) {
      const double r = clearance(x, values);
      const std::vector<Vec> basis = frozen(x, fixed);
      // The band clearance() evaluated exactly (the same constants).
      const double band = std::max(magic::kActiveBandFloor, magic::kActiveBandRelative * std::fabs(r));
      std::vector<int> active, activeGroups;
      for (int k = 0; k < terms_; ++k)
        if (values[k] <= r + band) {
          active.push_back(k);
          if (k < c_.numGroups()) activeGroups.push_back(k);
        }
      // Forward differences, every term from one evaluation per value,
      // stepping inward at a limit.
      std::vector<Vec> grads(active.size(), Vec::Zero(n_));
      for (int i = 0; i < n_; ++i) {
        double h = magic::kDifferenceStep * std::max(1.0, std::fabs(x[i]));
        for (const Limit& l : limits_)
          if (l.value == i && x[i] + h > l.hi) h = -h;
        Vec y = x;
        y[i] += h;
        clearance(y, moved, &activeGroups);
        for (size_t a = 0; a < active.size(); ++a) grads[a][i] = (moved[active[a]] - values[active[a]]) / h;
      }
      for (Vec& g : grads) g = project(g, basis);
      if (grads.empty()) break;
      const Vec w = minNorm(grads);
      if (!(w.norm() > magic::kStationary)) break;
      const Vec dir = w.normalized();
      bool accepted = false;
      for (int tries = 0; tries < 8 && !accepted; ++tries, t *= 0.5) {
        Vec y = x + t * dir;
        toSpace(y);
        if ((y - x0).norm() > leash) continue;
        if (clearance(y) > r) {
          x = y;
          accepted = true;
        }
      }
      if (!accepted) break;
      t = std::min(4.0 * t, opt_.step);
    }
    return x;
  }

  /// The segment checked exact; false without a check once the budget is spent.
  bool certified(const Node& a, const Vec& x) {
    if (res_.stats.checks >= opt_.maxChecks || (opt_.cancel && opt_.cancel->load())) return false;
    ++res_.stats.checks;
    return checker_.certifiedFree(toStd(a.x), toStd(x), collision::Interpolation::JointLinear);
  }

  int add(int s, const Vec& x, int parent) {
    Node nd;
    nd.x = x;
    nd.parent = parent;
    side_[s].push_back(std::move(nd));
    ++res_.stats.nodes;
    return static_cast<int>(side_[s].size()) - 1;
  }

  /// Nearest point of side s to x, skipping `skip` and its parent; -1 if none.
  int nearest(int s, const Vec& x, int skip, double& dist) const {
    int best = -1;
    dist = std::numeric_limits<double>::infinity();
    const int parent = skip >= 0 ? side_[s][skip].parent : -1;
    for (int i = 0; i < static_cast<int>(side_[s].size()); ++i) {
      if (i == skip || i == parent) continue;
      const double e = (side_[s][i].x - x).norm();
      if (e < dist) dist = e, best = i;
    }
    return best;
  }

  /// The nearest point of the other side in the slice of node k of side s
  /// (within half a step along d) not linked to before; -1 if none.
  int slicePartner(int s, int k) {
    const Vec& x = side_[s][k].x;
    const double c = d_.dot(x);
    int best = -1;
    double dist = std::numeric_limits<double>::infinity();
    for (int j = 0; j < static_cast<int>(side_[1 - s].size()); ++j) {
      const Vec& y = side_[1 - s][j].x;
      if (std::fabs(d_.dot(y) - c) > 0.5 * opt_.step || side_[1 - s][j].linked) continue;
      const double e = (y - x).norm();
      if (e < dist) dist = e, best = j;
    }
    if (best >= 0) side_[1 - s][best].linked = true;
    return best;
  }

  /// Tries the segment from node i of side s to the nearest point of the other side.
  bool connect(int s, int i) {
    double dist;
    const int j = nearest(1 - s, side_[s][i].x, -1, dist);
    if (j < 0 || dist > magic::kConnectRadius * opt_.step) return false;
    if (!certified(side_[s][i], side_[1 - s][j].x)) return false;
    joined(s, i, j);
    return true;
  }

  /// The path through node i of side s and node j of the other side.
  void joined(int s, int i, int j) {
    const int a = s == 0 ? i : j, b = s == 0 ? j : i;
    std::vector<std::vector<double>> path;
    for (int k = a; k >= 0; k = side_[0][k].parent) path.push_back(toStd(side_[0][k].x));
    std::reverse(path.begin(), path.end());
    for (int k = b; k >= 0; k = side_[1][k].parent) path.push_back(toStd(side_[1][k].x));
    res_.found = true;
    res_.path = std::move(path);
  }

  /// Accepts x as a step from node `from` of side s; -1 when the sides
  /// joined, -2 when x joins ground this side explored already (within a
  /// fraction of a step of an earlier point), else the new node.
  int accept(int s, int from, const Vec& x) {
    double dist;
    const int near = nearest(s, x, from, dist);
    const int k = add(s, x, from);
    if (connect(s, k)) return -1;
    // Its own trace's points count too: a trace that stalls in small steps
    // stops here rather than spend bridges (measured: more holes found).
    if (near >= 0 && dist < magic::kMergeRadius * opt_.step) return -2;
    return k;
  }

  /// Predictor along `dir` from node `from`, corrector with `fixed` frozen; the
  /// new point when rho > 0 there, it advanced, and the segment is certified.
  bool stepFrom(int s, int from, const Vec& dir, double h, const std::vector<Vec>& fixed, Vec& out) {
    const Vec& x = side_[s][from].x;
    Vec y = x + h * dir;
    toSpace(y);
    y = ascend(y, fixed, opt_.leash * h);
    if (!(rho(y) > 0.0) || !(dir.dot(y - x) > magic::kMinProgress * h)) return false;
    if (!certified(side_[s][from], y)) return false;
    out = y;
    return true;
  }

  /// Follows the freeway through node `from` (side 0 toward +d, side 1 toward
  /// -d). Returns the node where an event stopped it, or -1 when the sides
  /// joined or the trace merged into explored ground.
  int trace(int s, int from, std::deque<int>& frontier) {
    ++res_.stats.freeways;
    const Vec dir = s == 0 ? d_ : Vec(-d_);
    const double far = dir.dot(side_[1 - s][0].x);
    int cur = from;
    double h = opt_.step;
    while (!out()) {
      // Past the other end's slice nothing is left to meet along d.
      if (dir.dot(side_[s][cur].x) - far > opt_.step) return cur;
      Vec y;
      if (stepFrom(s, cur, dir, h, {d_}, y)) {
        const int k = accept(s, cur, y);
        if (k < 0) return -1;
        cur = k;
        h = std::min(opt_.step, 2.0 * h);
        // Both sides in one slice: a link inside it (their components of the
        // slice may meet there, an event no freeway runs into).
        if (const int j = slicePartner(s, k); j >= 0) {
          ++res_.stats.links;
          bridge(s, k, {d_}, 0, frontier, j);
          if (res_.found) return -1;
        }
      } else if ((h *= 0.5) < opt_.minStep) {
        return cur;
      }
    }
    return -1;
  }

  /// Resolves the event at node `at` in the slice through it normal to
  /// `fixed` (d, then the directions of the bridges above): traces the slice's
  /// own freeways along directions orthogonal to `fixed`, first toward the
  /// nearest point of the other side, then seeded ones, each both ways. The
  /// first point of each from which a step along the side's direction is
  /// certified starts a freeway (queued); a bridge's own event opens bridges
  /// one level down, to bridgeDepth levels.
  /// With link >= 0: only toward node `link` of the other side, one way.
  void bridge(int s, int at, const std::vector<Vec>& fixed, int depth, std::deque<int>& frontier, int link = -1) {
    if (depth == 0 && link < 0) ++res_.stats.events;
    const Vec dir = s == 0 ? d_ : Vec(-d_);
    std::normal_distribution<double> N(0.0, 1.0);
    std::vector<Vec> used = frozen(side_[s][at].x, fixed);
    double dist;
    const int target = link >= 0 ? link : nearest(1 - s, side_[s][at].x, -1, dist);
    const int directions = link >= 0 ? 1 : opt_.bridgeDirections;
    for (int k = 0; k < directions && !out(); ++k) {
      Vec e(n_);
      if (k == 0 && target >= 0) {
        e = side_[1 - s][target].x - side_[s][at].x;
      } else {
        for (int i = 0; i < n_; ++i) e[i] = N(rng_);
      }
      e = project(e, used);
      if (!(e.norm() > 1e-9)) continue;
      e.normalize();
      used.push_back(e);
      std::vector<Vec> sub = fixed;
      sub.push_back(e);
      for (const double sign : {1.0, -1.0}) {
        if (link >= 0 && sign < 0) break;
        const Vec along = sign * e;
        int cur = at;
        double h = opt_.step;
        bool exited = false, merged = false;
        for (int j = 0; j < opt_.bridgeSteps && !out(); ++j) {
          Vec y;
          if (!stepFrom(s, cur, along, h, sub, y)) {
            if ((h *= 0.5) < opt_.minStep) break;
            continue;
          }
          ++res_.stats.bridgeSteps;
          const int b = accept(s, cur, y);
          if (b == -1) return;
          if (b == -2) {
            merged = true;
            break;
          }
          cur = b;
          h = std::min(opt_.step, 2.0 * h);
          Vec z;
          if (link < 0 && stepFrom(s, cur, dir, opt_.step, {d_}, z)) {
            const int x = accept(s, cur, z);
            if (x == -1) return;
            // -2: explored ground, no new freeway.
            if (x >= 0) frontier.push_back(x);
            exited = true;
            break;
          }
        }
        if (link < 0 && !exited && !merged && cur != at && depth + 1 < opt_.bridgeDepth && !out()) {
          bridge(s, cur, sub, depth + 1, frontier);
          if (res_.found) return;
        }
      }
    }
  }

  const constraints::Constraints& c_;
  const cspace::ConfigurationSpace& space_;
  const collision::PathChecker& checker_;
  const FreewayOptions opt_;
  const int n_;
  struct Limit {
    int value;
    double lo, hi, scale;  ///< scale: metres of clearance per unit of the value
  };
  std::vector<Limit> limits_;
  std::vector<int> quaternions_;  ///< first value of each floating joint's quaternion
  int terms_ = 0;
  constraints::EvaluationWorkspace ws_;
  std::vector<double> scratch_;
  std::mt19937_64 rng_;
  Clock::time_point t0_;
  Vec d_;                       ///< unit direction from start to goal: slices d . x = c
  std::vector<Node> side_[2];   ///< points traced from the start (0) and from the goal (1)
  long checkCap_ = 0;           ///< this sweep's share of the budget
  double timeCap_ = 0.0;
  int eventCap_ = 0;
  FreewayResult res_;
};

} // namespace

FreewayPlanner::FreewayPlanner(std::shared_ptr<const constraints::Constraints> constraints,
                               const FreewayOptions& options)
    : constraints_(std::move(constraints)), opt_(options) {
  if (!constraints_) throw Error("FreewayPlanner: no constraints");
  auto bad = [](const std::string& what) { throw Error("FreewayPlanner: " + what); };
  if (!(opt_.step >= 1e-3 && opt_.step <= 1.0)) bad("step must lie in [1e-3, 1]");
  if (!(opt_.minStep >= 1e-5 && opt_.minStep <= opt_.step)) bad("minStep must lie in [1e-5, step]");
  if (!(opt_.leash >= 0.5 && opt_.leash <= 10.0)) bad("leash must lie in [0.5, 10]");
  if (opt_.ascentIterations < 1 || opt_.ascentIterations > 100) bad("ascentIterations must lie in [1, 100]");
  if (opt_.bridgeDirections < 1 || opt_.bridgeDirections > 8) bad("bridgeDirections must lie in [1, 8]");
  if (opt_.bridgeSteps < 1 || opt_.bridgeSteps > 1000) bad("bridgeSteps must lie in [1, 1000]");
  if (opt_.bridgeDepth < 1 || opt_.bridgeDepth > 4) bad("bridgeDepth must lie in [1, 4]");
  if (opt_.maxEvents < 1 || opt_.maxEvents > 10000) bad("maxEvents must lie in [1, 10000]");
  if (opt_.sweeps < 1 || opt_.sweeps > 16) bad("sweeps must lie in [1, 16]");
  if (opt_.maxChecks < 10 || opt_.maxChecks > 10000000) bad("maxChecks must lie in [10, 1e7]");
  if (!(opt_.maxSeconds >= 0.01 && opt_.maxSeconds <= 3600.0)) bad("maxSeconds must lie in [0.01, 3600]");
}

FreewayResult FreewayPlanner::query(const std::vector<double>& start, const std::vector<double>& goal,
                                    const collision::PathChecker& checker, const std::atomic<bool>* cancel,
                                    double maxSeconds) const {
  const int n = constraints_->space().numJointValues();
  if (static_cast<int>(start.size()) != n || static_cast<int>(goal.size()) != n)
    throw Error("FreewayPlanner::query: expected " + std::to_string(n) + " joint values, got " +
                std::to_string(start.size()) + " and " + std::to_string(goal.size()));
  FreewayOptions o = opt_;
  if (cancel) o.cancel = cancel;
  if (maxSeconds > 0.0) o.maxSeconds = std::min(o.maxSeconds, maxSeconds);
  Tracer t(*constraints_, checker, o);
  return t.run(Eigen::Map<const Vec>(start.data(), n), Eigen::Map<const Vec>(goal.data(), n));
}

} // namespace canny::planner

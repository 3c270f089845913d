#include "canny_planner/planner/passage_guide.h"

#include <chrono>
#include <cmath>

#include <Eigen/Geometry>

#include "canny_planner/algebra/error.h"

namespace canny::planner {

namespace {

namespace magic {
/// Depth of W's decomposition the passage is looked for in: 2^-7 of the
/// workspace box per axis (2.3 cm of the bench's 3 m), enough to hold a
/// hole a body passes with some cells across.
constexpr int kPassageDepth = 7;
/// Turns of the refinement (rad), halved down to the last.
constexpr double kFirstTurn = 0.3, kLastTurn = 0.01;
} // namespace magic

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The 24 rotations that map the coordinate axes onto each other.
std::vector<Eigen::Quaterniond> axisTurns() {
  std::vector<Eigen::Quaterniond> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) R(i, p[i]) = (signs >> i) & 1 ? -1.0 : 1.0;
      if (R.determinant() > 0) out.emplace_back(R);
    }
  return out;
}

void addStats(FreewayStats& to, const FreewayStats& s) {
  to.nodes += s.nodes;
  to.sweeps += s.sweeps;
  to.freeways += s.freeways;
  to.events += s.events;
  to.links += s.links;
  to.checks += s.checks;
  to.seconds += s.seconds;
}

} // namespace

std::optional<std::vector<double>> passageConfiguration(const constraints::Constraints& c, const WorkspacePassage& p,
                                                        const std::vector<double>& start,
                                                        const std::vector<double>& goal) {
  const cspace::ConfigurationSpace& space = c.space();
  const auto& bodies = space.robot().bodies();
  if (p.body < 0 || p.body >= static_cast<int>(bodies.size())) return std::nullopt;
  const auto& b = bodies[p.body];
  if (b.joint < 0 || space.robot().joints()[b.joint].kind != cspace::JointKind::Floating) return std::nullopt;
  if (b.parent < 0 || bodies[b.parent].parent >= 0) return std::nullopt;  // not from the root
  const cspace::GroupJoint* gj = nullptr;
  for (const cspace::GroupJoint& g : space.groupJoints())
    if (g.joint == b.joint && g.chart == cspace::Chart::Floating) gj = &g;
  if (!gj) return std::nullopt;
  const int v = gj->firstValue;  // x, y, z, qx, qy, qz, qw
  const Eigen::Matrix3d J = b.X_PJ.linear();
  std::vector<cspace::HTransform<double>> X;
  // The joint values with orientation Q and the point at p.at, or nothing
  // outside the limits; rho there.
  auto place = [&](const Eigen::Quaterniond& Q, std::vector<double>& q) -> std::optional<double> {
    q = start;
    q[v] = q[v + 1] = q[v + 2] = 0.0;
    q[v + 3] = Q.x();
    q[v + 4] = Q.y();
    q[v + 5] = Q.z();
    q[v + 6] = Q.w();
    std::vector<double> x;
    try {
      x = space.toCoordinates(q);
    } catch (const Error&) {
      return std::nullopt;
    }
    space.bodyTransformsAt(x.data(), X);
    const cspace::Vec3<double> y = X[p.body].apply(p.point);
    const Eigen::Vector3d at0(y.x / X[p.body].w, y.y / X[p.body].w, y.z / X[p.body].w);
    const Eigen::Vector3d t = J.transpose() * (p.at - at0);
    for (int i = 0; i < 3; ++i) q[v + i] = t[i];
    try {
      x = space.toCoordinates(q);
    } catch (const Error&) {
      return std::nullopt;  // the position is beyond the joint's limits
    }
    return c.rhoAt(x.data());
  };
  auto quat = [&](const std::vector<double>& q) {
    return Eigen::Quaterniond(q[v + 6], q[v + 3], q[v + 4], q[v + 5]).normalized();
  };
  std::vector<Eigen::Quaterniond> tries{quat(start), quat(goal)};
  for (const auto& Q : axisTurns()) tries.push_back(Q);
  std::vector<double> q, bestQ;
  Eigen::Quaterniond best = Eigen::Quaterniond::Identity();
  double bestRho = -HUGE_VAL;
  for (const auto& Q : tries) {
    const auto rho = place(Q, q);
    if (rho && *rho > bestRho) {
      bestRho = *rho;
      best = Q;
      bestQ = q;
    }
  }
  if (bestQ.empty()) return std::nullopt;
  for (double turn = magic::kFirstTurn; turn >= magic::kLastTurn; turn *= 0.5) {
    for (bool better = true; better;) {
      better = false;
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {-1.0, 1.0}) {
          const Eigen::Quaterniond Q =
              (Eigen::AngleAxisd(sign * turn, Eigen::Vector3d::Unit(axis)) * best).normalized();
          const auto rho = place(Q, q);
          if (rho && *rho > bestRho) {
            bestRho = *rho;
            best = Q;
            bestQ = q;
            better = true;
          }
        }
    }
  }
  if (!(bestRho > 0.0) || !c.evaluate(space.toCoordinates(bestQ)).free) return std::nullopt;
  return bestQ;
}

GuidedFreeway guidedFreewayQuery(const FreewayPlanner& freeways, const WorkspaceSeparator* separator,
                                 const constraints::Constraints& c, const std::vector<double>& start,
                                 const std::vector<double>& goal, const collision::PathChecker& checker,
                                 const std::atomic<bool>* cancel, double seconds) {
  const auto t0 = Clock::now();
  const double total = seconds > 0.0 ? std::min(seconds, freeways.options().maxSeconds) : freeways.options().maxSeconds;
  GuidedFreeway out;
  FreewayStats stats;
  auto left = [&] { return std::max(0.0, total - since(t0)); };
  auto stopped = [&] { return (cancel && cancel->load()) || left() <= 0.0; };
  if (separator) {
    WorkspaceSeparationOptions wo;
    wo.maxSeconds = 0.1 * total;
    wo.cancel = cancel;
    out.passage = separator->passage(c.space().toCoordinates(start), c.space().toCoordinates(goal),
                                     magic::kPassageDepth, wo);
    if (out.passage) out.via = passageConfiguration(c, *out.passage, start, goal);
  }
  auto plain = [&](double secs) {
    FreewayResult r = freeways.query(start, goal, checker, cancel, secs);
    addStats(stats, r.stats);
    return r;
  };
  auto through = [&](double secs) {
    const auto t1 = Clock::now();
    FreewayResult a = freeways.query(start, *out.via, checker, cancel, 0.5 * secs);
    addStats(stats, a.stats);
    if (!a.found) {
      a.reason = "to the passage: " + a.reason;
      return a;
    }
    FreewayResult b = freeways.query(*out.via, goal, checker, cancel, std::max(1e-3, secs - since(t1)));
    addStats(stats, b.stats);
    if (!b.found) {
      b.reason = "from the passage: " + b.reason;
      return b;
    }
    a.path.insert(a.path.end(), b.path.begin() + 1, b.path.end());
    return a;
  };
  const bool viaFirst = out.via && out.passage->straightBlocked;
  FreewayResult r = viaFirst ? through(0.5 * left()) : plain(out.via ? 0.5 * left() : left());
  out.throughPassage = viaFirst && r.found;
  if (!r.found && out.via && !stopped()) {
    const std::string firstReason = r.reason;
    r = viaFirst ? plain(left()) : through(left());
    out.throughPassage = !viaFirst && r.found;
    if (!r.found) r.reason = firstReason + "; then " + r.reason;
  }
  r.stats = stats;
  out.result = std::move(r);
  return out;
}

} // namespace canny::planner

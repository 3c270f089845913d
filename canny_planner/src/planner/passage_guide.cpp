#include "canny_planner/planner/passage_guide.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Geometry>

#include "canny_planner/algebra/error.h"
#include "canny_planner/planner/planner.h"

namespace canny::planner {

namespace {

namespace magic {
// Depth of W's decomposition the passage is looked for in: 2^-7 of the
// workspace box per axis (2.3 cm of the bench's 3 m), enough to hold a hole
// a body passes with some cells across.
constexpr int kPassageDepth = 7;
// The passage search's share of the query's time.
constexpr double kSearchShare = 0.1;
// Turns of the refinement (rad): the first, halved while at least the last;
// at most this many improvements per turn.
constexpr double kFirstTurn = 0.3, kLastTurn = 0.01;
constexpr int kImprovementsPerTurn = 20;
// The share of the time left that the first way tried gets when the other
// way may follow.
constexpr double kFirstWayShare = 0.5;
// The share of a way through the passage that its first half (to it) gets.
constexpr double kToPassageShare = 0.5;
// Less time than this (s) is no time: the tracer reads 0 as its own cap.
constexpr double kNoTime = 1e-3;
// Levels of passages: the way through one is guided again on each side, so
// up to 2^kLevels - 1 passages in a row (two walls with holes, a maze).
constexpr int kLevels = 2;
} // namespace magic

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The 24 rotations that map the coordinate axes onto each other.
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
  to.bridgeSteps += s.bridgeSteps;
  to.checks += s.checks;
  to.seconds += s.seconds;
}

} // namespace

std::optional<std::vector<double>> passageConfiguration(const constraints::Constraints& c, const WorkspacePassage& p,
                                                        const std::vector<double>& start,
                                                        const std::vector<double>& goal) {
  const cspace::ConfigurationSpace& space = c.space();
  const cspace::GroupJoint* gj = floatingRootJoint(space, p.body);
  if (!gj) return std::nullopt;
  const int v = gj->firstValue;          // joint values x, y, z, qx, qy, qz, qw
  const int xc = gj->firstCoordinate;    // coordinates x, y, z, qw, qx, qy, qz
  const Eigen::Matrix3d R_PJ = space.robot().bodies()[p.body].X_PJ.linear();
  const Eigen::Quaterniond Qs = Eigen::Quaterniond(start[v + 6], start[v + 3], start[v + 4], start[v + 5]).normalized();
  const Eigen::Quaterniond Qg = Eigen::Quaterniond(goal[v + 6], goal[v + 3], goal[v + 4], goal[v + 5]).normalized();
  std::vector<cspace::HTransform<double>> X_WB;
  // The joint values with orientation Q and the point at p.at, and rho
  // there; nothing where the position leaves the joint's box. The
  // quaternion is taken on the start's side (Q and -Q are one turn), so the
  // joint-linear motion from the start turns the short way.
  auto place = [&](Eigen::Quaterniond Q, std::vector<double>& q) -> std::optional<double> {
    if (Q.dot(Qs) < 0.0) Q.coeffs() = -Q.coeffs();
    q = start;
    q[v] = q[v + 1] = q[v + 2] = 0.0;
    q[v + 3] = Q.x();
    q[v + 4] = Q.y();
    q[v + 5] = Q.z();
    q[v + 6] = Q.w();
    std::vector<double> x = space.toCoordinates(q);
    space.bodyTransformsAt(x.data(), X_WB);
    const cspace::Vec3<double> y = X_WB[p.body].apply(p.point);
    const double w = X_WB[p.body].w;
    // At t = 0 the point is at R_PJ R p + t_PJ; a position t adds R_PJ t.
    const Eigen::Vector3d t = R_PJ.transpose() * (p.at - Eigen::Vector3d(y.x / w, y.y / w, y.z / w));
    for (int i = 0; i < 3; ++i) {
      if (!space.box()[xc + i].contains(t[i])) return std::nullopt;
      q[v + i] = t[i];
    }
    x = space.toCoordinates(q);
    return c.rhoAt(x.data());
  };
  std::vector<Eigen::Quaterniond> tries{Qs, Qg};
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
  // Turns about the joint frame's axes while rho grows.
  for (double turn = magic::kFirstTurn; turn >= magic::kLastTurn; turn *= 0.5) {
    bool better = true;
    for (int round = 0; better && round < magic::kImprovementsPerTurn; ++round) {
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
  std::string why;
  if (validateState(c, bestQ, "passage", why) != PlanStatus::Success) return std::nullopt;  // proven free only
  return bestQ;
}

namespace {

// The guided query of one leg, from `from` to `to`, within `seconds`; with
// levels left, a leg through a passage is itself guided on each side.
class Guide {
public:
  Guide(const FreewayPlanner& freeways, const WorkspaceSeparator* separator, const constraints::Constraints& c,
        const collision::PathChecker& checker, const std::atomic<bool>* cancel)
      : freeways_(freeways), separator_(separator), c_(c), checker_(checker), cancel_(cancel) {}

  // The path (or the last reason) and the passages it goes through, in order.
  FreewayResult leg(const std::vector<double>& from, const std::vector<double>& to, int levels, double seconds,
                    std::vector<WorkspacePassage>& through) {
    const auto t0 = Clock::now();
    auto left = [&] { return seconds - since(t0); };
    auto stopped = [&] { return (cancel_ && cancel_->load()) || left() < magic::kNoTime; };
    FreewayResult none;
    none.reason = "no time left";
    if (stopped()) return none;
    std::optional<WorkspacePassage> passage;
    std::optional<std::vector<double>> via;
    if (separator_ && levels > 0) {
      WorkspaceSeparationOptions wo;
      wo.maxSeconds = magic::kSearchShare * seconds;
      wo.cancel = cancel_;
      passage = separator_->passage(c_.space().toCoordinates(from), c_.space().toCoordinates(to),
                                    magic::kPassageDepth, wo);
      if (passage) via = passageConfiguration(c_, *passage, from, to);
    }
    // Through the passage: each side a leg of its own, one level down.
    auto viaPassage = [&](double secs) {
      const auto t1 = Clock::now();
      std::vector<WorkspacePassage> before, after;
      FreewayResult a = leg(from, *via, levels - 1, magic::kToPassageShare * secs, before);
      if (!a.found) {
        a.reason = "to the passage: " + a.reason;
        return a;
      }
      FreewayResult b = leg(*via, to, levels - 1, secs - since(t1), after);
      if (!b.found) {
        b.reason = "from the passage: " + b.reason;
        return b;
      }
      a.path.insert(a.path.end(), b.path.begin() + 1, b.path.end());
      through.insert(through.end(), before.begin(), before.end());
      through.push_back(*passage);
      through.insert(through.end(), after.begin(), after.end());
      return a;
    };
    if (stopped()) return none;
    const bool viaFirst = via && passage->straightBlocked;
    FreewayResult r = viaFirst ? viaPassage(magic::kFirstWayShare * left())
                               : plain(from, to, via ? magic::kFirstWayShare * left() : left());
    if (!r.found && via && !stopped()) {
      const std::string firstReason = r.reason;
      r = viaFirst ? plain(from, to, left()) : viaPassage(left());
      if (!r.found) r.reason = firstReason + "; then " + r.reason;
    }
    return r;
  }

  const FreewayStats& stats() const { return stats_; }

private:
  // The tracer alone; it gets at least kNoTime (it reads 0 as its own cap).
  FreewayResult plain(const std::vector<double>& from, const std::vector<double>& to, double secs) {
    FreewayResult r = freeways_.query(from, to, checker_, cancel_, std::max(magic::kNoTime, secs));
    addStats(stats_, r.stats);
    return r;
  }

  const FreewayPlanner& freeways_;
  const WorkspaceSeparator* separator_;
  const constraints::Constraints& c_;
  const collision::PathChecker& checker_;
  const std::atomic<bool>* cancel_;
  FreewayStats stats_;
};

} // namespace

GuidedFreeway guidedFreewayQuery(const FreewayPlanner& freeways, const WorkspaceSeparator* separator,
                                 const constraints::Constraints& c, const std::vector<double>& start,
                                 const std::vector<double>& goal, const collision::PathChecker& checker,
                                 const std::atomic<bool>* cancel, double seconds) {
  const double total = seconds > 0.0 ? std::min(seconds, freeways.options().maxSeconds) : freeways.options().maxSeconds;
  Guide guide(freeways, separator, c, checker, cancel);
  GuidedFreeway out;
  out.result = guide.leg(start, goal, magic::kLevels, total, out.passages);
  out.result.stats = guide.stats();
  return out;
}

} // namespace canny::planner

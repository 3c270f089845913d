#include "canny_planner/roadmap/curve_tracer.h"

#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace canny::roadmap {

namespace {

constexpr double kResidual = 1e-12;

/// How long Newton may take: the tracer's corrector gives up on slow
/// contraction (a sign that the step may reach for another branch); a point
/// between two close branches (a slice just past a fold of the curve, where
/// two roots are close and Newton contracts by about half per step) needs
/// more patience, bounded by how far the point may move instead.
struct Patience {
  int iterations = 8;
  double contraction = 0.5;
  double maxMove = std::numeric_limits<double>::infinity();
};

// Newton on [F(y); t.(y - x) - h] (the augmented square system). Returns
// false on slow contraction, divergence or a move beyond the limit.
bool correct(const AtomEvaluator& ev, const CurveSpec& c, const Eigen::VectorXd& x, const Eigen::VectorXd& t,
             double h, Eigen::VectorXd& y, const Patience& pat = {}) {
  const int m = static_cast<int>(x.size());
  const Eigen::VectorXd y0 = y;
  double prev = -1;
  for (int it = 0; it < pat.iterations; ++it) {
    Eigen::VectorXd F;
    Eigen::MatrixXd J;
    ev.curve(c, y.data(), F, J);
    Eigen::VectorXd G(m);
    Eigen::MatrixXd A(m, m);
    G.head(m - 1) = F;
    A.topRows(m - 1) = J;
    G[m - 1] = t.dot(y - x) - h;
    A.row(m - 1) = t.transpose();
    Eigen::VectorXd d = A.fullPivLu().solve(G);
    if (!std::isfinite(d.norm())) return false;
    double dn = d.norm();
    if (prev >= 0 && dn > pat.contraction * prev && dn > 1e-13) {
      // Steps that stop shrinking at the rounding noise of a point already on
      // the curve (a curve nearly parallel to the fixed direction, where the
      // noise of F is divided by a small derivative): converged, not slow.
      return dn < 1e-10 * (1 + y.norm()) && std::fabs(G[m - 1]) < 1e-10 * (1 + y.norm()) &&
             F.norm() < kResidual * (1 + J.norm()) && (y - y0).norm() <= pat.maxMove;
    }
    y -= d;
    if ((y - y0).norm() > pat.maxMove) return false;
    prev = dn;
    if (dn < 1e-14 * (1 + y.norm())) {
      ev.curve(c, y.data(), F, J);
      return F.norm() < kResidual * (1 + J.norm());
    }
  }
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  ev.curve(c, y.data(), F, J);
  return F.norm() < kResidual * (1 + J.norm());
}

Eigen::VectorXd tangentAt(const AtomEvaluator& ev, const CurveSpec& c, const Eigen::VectorXd& x) {
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  ev.curve(c, x.data(), F, J);
  return curveTangent(J);
}

bool inBox(const std::vector<algebra::Interval>& box, const Eigen::VectorXd& x) {
  for (int i = 0; i < x.size(); ++i)
    if (!box[i].contains(x[i])) return false;
  return true;
}

}  // namespace

bool correctInHyperplane(const AtomEvaluator& ev, const CurveSpec& c, const Eigen::VectorXd& normal,
                         Eigen::VectorXd& x) {
  const Eigen::VectorXd x0 = x;
  return correct(ev, c, x0, normal, 0.0, x);
}

bool correctAtFixedX1(const AtomEvaluator& ev, const CurveSpec& c, Eigen::VectorXd& x, double maxMove) {
  const Eigen::VectorXd x0 = x;
  Patience pat;
  pat.iterations = 80;
  pat.contraction = 0.9;
  pat.maxMove = maxMove;
  return correct(ev, c, x0, Eigen::VectorXd::Unit(x.size(), 0), 0.0, x, pat);
}

TraceResult traceCurve(const AtomEvaluator& ev, const CurveSpec& c, const std::vector<algebra::Interval>& box,
                       const std::vector<Eigen::VectorXd>& events, int start, double sign, const TraceOptions& opt) {
  TraceResult res;
  Eigen::VectorXd x = events[start];
  Eigen::VectorXd t = sign * tangentAt(ev, c, x);
  if (t.norm() == 0) return res;
  res.polyline.push_back(x);
  double h = opt.initialStep;
  double travelled = 0;
  for (int step = 0; step < opt.maxSteps; ++step) {
    Eigen::VectorXd y = x + h * t;
    bool ok = correct(ev, c, x, t, h, y);
    Eigen::VectorXd tn;
    if (ok) {
      tn = tangentAt(ev, c, y);
      if (tn.dot(t) < 0) tn = -tn;
      ok = tn.dot(t) > std::cos(0.35) && (y - (x + h * t)).norm() < 0.2 * h;
    }
    if (ok) {  // the chord midpoint must correct to a point near it (no branch in between)
      Eigen::VectorXd mid = 0.5 * (x + y);
      Eigen::VectorXd q = mid;
      ok = correct(ev, c, x, t, 0.5 * t.dot(y - x), q) && (q - mid).norm() < 0.1 * h;
    }
    if (!ok) {
      h *= 0.5;
      if (h < opt.minStep) {
        res.status = TraceResult::Failed;
        return res;
      }
      continue;
    }
    // Events passed by this step.
    int hit = -1;
    double bestTau = 2;
    Eigen::VectorXd seg = y - x;
    for (size_t e = 0; e < events.size(); ++e) {
      // Events at the start point (the same point solved by another system,
      // e.g. a polygon vertex touching a vertex) are the start itself.
      if (travelled == 0 && (events[e] - events[start]).norm() <= 1e-9 * (1.0 + events[start].norm())) continue;
      double tau = (events[e] - x).dot(seg) / seg.squaredNorm();
      if (tau < -0.05 || tau > 1.05) continue;
      double dist = (events[e] - (x + std::clamp(tau, 0.0, 1.0) * seg)).norm();
      if (dist < 0.25 * seg.norm() + 1e-10 && tau < bestTau) {
        bestTau = tau;
        hit = static_cast<int>(e);
      }
    }
    if (hit >= 0) {
      if ((events[hit] - x).norm() > 1e-12) res.polyline.push_back(events[hit]);
      res.endEvent = hit;
      res.status = TraceResult::ReachedEvent;
      return res;
    }
    if (t[0] * tn[0] < 0 && std::abs(t[0]) > 1e-14 && std::abs(tn[0]) > 1e-14) {
      // x1-tangent changed sign: a critical point of π1 on the curve lies between; bisect.
      double lo = 0, hi = h;
      Eigen::VectorXd best = y;
      for (int it = 0; it < 50; ++it) {
        double s = 0.5 * (lo + hi);
        Eigen::VectorXd q = x + s * t;
        if (!correct(ev, c, x, t, s, q)) break;
        best = q;
        Eigen::VectorXd tq = tangentAt(ev, c, q);
        if (tq.dot(t) < 0) tq = -tq;
        if (tq[0] * t[0] > 0) lo = s;
        else hi = s;
      }
      res.polyline.push_back(best);
      res.criticalAt.push_back(static_cast<int>(res.polyline.size()) - 1);
    }
    res.polyline.push_back(y);
    travelled += (y - x).norm();
    x = y;
    t = tn;
    if (!inBox(box, x)) {
      res.status = TraceResult::LeftBox;
      return res;
    }
    h = std::min(1.4 * h, opt.maxStep);
  }
  res.status = TraceResult::MaxSteps;
  return res;
}

} // namespace canny::roadmap

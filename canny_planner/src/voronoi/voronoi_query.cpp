// Queries on the simplified Voronoi diagram: retraction of start and goal onto
// V (the push of (5.8)) and the path of largest bottleneck clearance.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

#include "canny_planner/algebra/error.h"
#include "canny_planner/voronoi/simplified_voronoi.h"

namespace canny::voronoi {

struct VoronoiDiagram::Link {
  double h[3] = {0.0, 0.0, 0.0};  ///< where the retraction meets the graph
  int edge = -1;                  ///< on this edge's chord, or
  int node = -1;                  ///< at this node
  /// Three coordinates: the retraction's point on V, from which the link
  /// goes on to the node (a surface is not met by the graph's chords).
  bool pushed = false;
  double v[3] = {0.0, 0.0, 0.0};
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double dist(const double* a, const double* b, int n) {
  return n == 2 ? std::hypot(a[0] - b[0], a[1] - b[1]) : std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

std::vector<double> vec(const double* x, int n) { return {x, x + n}; }

/// Ray p + t d against the chord [a, b]: t >= 0 and the hit, or false.
bool rayHit(const double* p, const double* d, const double* a, const double* b, double& t, double* hit) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double den = d[0] * (-ey) - d[1] * (-ex);
  if (den == 0.0) return false;
  const double rx = a[0] - p[0], ry = a[1] - p[1];
  t = (rx * (-ey) - ry * (-ex)) / den;
  const double s = (d[0] * ry - d[1] * rx) / den;
  if (!(t >= 0.0) || s < 0.0 || s > 1.0) return false;  // t = 0: the point is on the chord
  hit[0] = a[0] + s * ex;
  hit[1] = a[1] + s * ey;
  return true;
}

struct Arc {
  int to;
  double length, clearance;
};

}  // namespace

std::vector<int> VoronoiDiagram::nearestNodes(const double* x, size_t k) const {
  std::vector<std::pair<double, int>> near;
  for (size_t v = 0; v < nodes_.size(); ++v)
    if (!incident_[v].empty()) near.emplace_back(dist(x, nodes_[v].x, dimension()), static_cast<int>(v));
  k = std::min(near.size(), k);
  std::partial_sort(near.begin(), near.begin() + k, near.end());
  std::vector<int> out(k);
  for (size_t i = 0; i < k; ++i) out[i] = near[i].second;
  return out;
}

bool VoronoiDiagram::pushOnto(const double* p, const double* d, const PieceId& c, double& t, double* v) const {
  const int n = dimension();
  const auto& box = set_->box();
  double extent = kInf;
  for (int k = 0; k < n; ++k) extent = std::min(extent, box[k].hi() - box[k].lo());
  // Steps of 1/512 of the box's shortest side, then bisection on whether c
  // is still critical: the first point where another constraint ties with
  // it, to rounding.
  const double step = extent / 512.0;
  // Where the ray leaves the box.
  double exit = kInf;
  for (int k = 0; k < n; ++k) {
    if (d[k] > 0.0) exit = std::min(exit, (box[k].hi() - p[k]) / d[k]);
    if (d[k] < 0.0) exit = std::min(exit, (box[k].lo() - p[k]) / d[k]);
  }
  auto at = [&](double s, double* x) {
    for (int k = 0; k < n; ++k) x[k] = std::clamp(p[k] + s * d[k], box[k].lo(), box[k].hi());
  };
  auto critical = [&](const double* x) {
    const std::vector<PieceId> cs = criticalPieces(x, 1e-12);
    return std::find(cs.begin(), cs.end(), c) != cs.end();
  };
  double x[3];
  double lo = 0.0;
  for (long it = 1; lo < exit && it <= 1000000; ++it) {
    const double hi = std::min(exit, it * step);
    at(hi, x);
    // Past the boundary of free space: V is not on this ray (rho grows along
    // it until another constraint ties, so a drop means an obstacle first).
    if (!(rho(x) > 0.0)) return false;
    if (critical(x)) {
      lo = hi;
      continue;
    }
    double a = lo, b = hi;
    for (int bis = 0; bis < 50; ++bis) {
      const double m = 0.5 * (a + b);
      at(m, x);
      (critical(x) ? a : b) = m;
    }
    t = a;
    at(a, v);
    return true;
  }
  return false;
}

std::vector<VoronoiDiagram::Link> VoronoiDiagram::links(const std::vector<double>& p, const SegmentTest& test,
                                                        size_t wanted) const {
  std::vector<Link> out;
  if (nodes_.empty()) return out;
  // The push of (5.8): along the gradient of a critical constraint, which
  // grows until another constraint becomes critical, i.e. until V. Every
  // chord the ray meets is a candidate, nearest first.
  const int n = dimension();
  std::vector<char> seen(stats_.components, 0);
  auto take = [&](const Link& l, int comp) {
    if (seen[comp]) return;  // one link per component: the nearest
    seen[comp] = 1;
    out.push_back(l);
  };
  const int ng = set_->numGroups();
  std::vector<std::pair<double, std::array<double, 3>>> pushed;  // three coordinates: t, the point on V
  std::vector<std::tuple<double, double, double, int>> hits;      // two: t, hit, edge
  for (const PieceId& c : criticalPieces(p.data(), 1e-12)) {
    double g[3] = {0.0, 0.0, 0.0};
    if (c.group < ng) {
      set_->pieceGradient(c.group, c.piece, p.data(), g);
      if (c.negated)
        for (double& v : g) v = -v;
    } else {
      const int k = c.group - ng;
      g[k / 2] = k % 2 == 0 ? 1.0 : -1.0;
    }
    const double norm = dist(g, std::array<double, 3>{}.data(), n);
    if (!(norm > 0.0)) continue;
    double d[3];
    for (int k = 0; k < n; ++k) d[k] = g[k] / norm;
    if (n == 3) {
      double t;
      std::array<double, 3> v{};
      if (pushOnto(p.data(), d, c, t, v.data())) pushed.emplace_back(t, v);
      continue;
    }
    for (size_t e = 0; e < edges_.size(); ++e) {
      double t, h[2];
      if (rayHit(p.data(), d, nodes_[edges_[e].a].x, nodes_[edges_[e].b].x, t, h))
        hits.emplace_back(t, h[0], h[1], static_cast<int>(e));
    }
  }
  std::sort(hits.begin(), hits.end());
  for (const auto& [t, hx, hy, e] : hits) {
    if (out.size() >= wanted) break;
    const int comp = component_[edges_[e].a];
    if (seen[comp] || !test(p, {hx, hy})) continue;
    Link l;
    l.h[0] = hx;
    l.h[1] = hy;
    l.edge = e;
    take(l, comp);
  }
  // Three coordinates: from the point on V to the nearest nodes.
  std::sort(pushed.begin(), pushed.end());
  for (const auto& [t, v] : pushed) {
    // A start on V already (within rounding of a tie) links from itself.
    const bool moved = t > 1e-9 * (1.0 + dist(p.data(), std::array<double, 3>{}.data(), n));
    if (out.size() >= wanted || (moved && !test(p, vec(v.data(), n)))) continue;
    const std::vector<double> from = moved ? vec(v.data(), n) : p;  // the segment the path will hold
    for (const int node : nearestNodes(v.data(), 16)) {
      if (out.size() >= wanted) break;
      const int comp = component_[node];
      if (seen[comp] || !test(from, vec(nodes_[node].x, n))) continue;
      Link l;
      std::copy(nodes_[node].x, nodes_[node].x + 3, l.h);
      l.node = node;
      l.pushed = moved;
      std::copy(v.begin(), v.end(), l.v);
      take(l, comp);
    }
  }
  // Then the nearest nodes with edges the test accepts a straight link to.
  for (const int node : nearestNodes(p.data(), 16)) {
    if (out.size() >= wanted) break;
    const auto& nd = nodes_[node];
    const int comp = component_[node];
    if (seen[comp] || !test(p, vec(nd.x, n))) continue;
    Link l;
    std::copy(nd.x, nd.x + 3, l.h);
    l.node = node;
    take(l, comp);
  }
  return out;
}

VoronoiQueryResult VoronoiDiagram::query(const std::vector<double>& start, const std::vector<double>& goal,
                                         const SegmentTest& linkTest) const {
  const int dim = dimension();
  if (start.size() != static_cast<size_t>(dim) || goal.size() != static_cast<size_t>(dim))
    throw Error("VoronoiDiagram::query: start and goal need " + std::to_string(dim) + " coordinates");
  VoronoiQueryResult r;
  // Links into up to four components each; the first pair in one component wins.
  const std::vector<Link> fromStart = links(start, linkTest, 4);
  if (fromStart.empty()) {
    r.reason = "the start could not be retracted onto the Voronoi diagram";
    return r;
  }
  const std::vector<Link> fromGoal = links(goal, linkTest, 4);
  if (fromGoal.empty()) {
    r.reason = "the goal could not be retracted onto the Voronoi diagram";
    return r;
  }
  auto componentOf = [&](const Link& l) { return component_[l.edge >= 0 ? edges_[l.edge].a : l.node]; };
  const Link* ps = nullptr;
  const Link* pg = nullptr;
  for (const Link& a : fromStart) {
    for (const Link& b : fromGoal)
      if (componentOf(a) == componentOf(b)) {
        ps = &a;
        pg = &b;
        break;
      }
    if (ps) break;
  }
  if (!ps) {
    r.status = VoronoiQueryStatus::NotConnected;
    r.reason = "start and goal retract onto different components of the Voronoi diagram (" +
               std::to_string(stats_.components) + " components, " + std::to_string(stats_.junctions) +
               " junction and " + std::to_string(stats_.undecided) + " dropped boxes)";
    return r;
  }
  const Link ls = *ps, lg = *pg;
  auto chordClearance = [&](const double* a, const double* b) {
    double m[3] = {0.0, 0.0, 0.0};
    for (int k = 0; k < dim; ++k) m[k] = 0.5 * (a[k] + b[k]);
    return std::min({rho(a), rho(b), rho(m)});
  };
  // The graph (its adjacency from the build) with the two links as nodes
  // S = n, G = n + 1 and their few arcs beside it.
  const int n = static_cast<int>(nodes_.size()), S = n, G = n + 1;
  std::vector<std::pair<int, Arc>> extra;  // (from, arc)
  auto arc = [&](int a, int b, double len, double clr) {
    extra.push_back({a, {b, len, clr}});
    extra.push_back({b, {a, len, clr}});
  };
  auto forArcs = [&](int v, auto&& f) {
    if (v < n)
      for (int k : incident_[v]) {
        const auto& e = edges_[k];
        const int w = e.a == v ? e.b : e.a;
        f(Arc{w, dist(nodes_[v].x, nodes_[w].x, dim), e.clearance});
      }
    for (const auto& [from, a] : extra)
      if (from == v) f(a);
  };
  auto attach = [&](int v, const Link& l) {
    if (l.node >= 0) {
      arc(v, l.node, 0.0, kInf);
      return;
    }
    // The two parts of the chord the link splits, each with its own clearance
    // (the part towards a spike's end can be far less clear than the other).
    const auto& e = edges_[l.edge];
    arc(v, e.a, dist(l.h, nodes_[e.a].x, dim), chordClearance(l.h, nodes_[e.a].x));
    arc(v, e.b, dist(l.h, nodes_[e.b].x, dim), chordClearance(l.h, nodes_[e.b].x));
  };
  attach(S, ls);
  attach(G, lg);
  if (ls.edge >= 0 && ls.edge == lg.edge) arc(S, G, dist(ls.h, lg.h, dim), chordClearance(ls.h, lg.h));
  // Largest bottleneck from S (maximin Dijkstra).
  std::vector<double> neck(n + 2, -kInf);
  neck[S] = kInf;
  std::priority_queue<std::pair<double, int>> pq;
  pq.push({kInf, S});
  while (!pq.empty()) {
    const auto [b, v] = pq.top();
    pq.pop();
    if (b < neck[v]) continue;
    forArcs(v, [&](const Arc& a) {
      const double nb = std::min(b, a.clearance);
      if (nb > neck[a.to]) {
        neck[a.to] = nb;
        pq.push({nb, a.to});
      }
    });
  }
  if (neck[G] == -kInf) {
    r.status = VoronoiQueryStatus::NotConnected;
    r.reason = "start and goal retract onto different components of the Voronoi diagram (" +
               std::to_string(stats_.components) + " components)";
    return r;
  }
  r.bottleneck = neck[G];
  // Shortest path among the arcs that keep that bottleneck.
  const double keep = std::isfinite(neck[G]) ? neck[G] - 1e-12 * std::max(1.0, std::abs(neck[G]))
                                             : -std::numeric_limits<double>::infinity();
  std::vector<double> len(n + 2, kInf);
  std::vector<int> prev(n + 2, -1);
  len[S] = 0.0;
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> q;
  q.push({0.0, S});
  while (!q.empty()) {
    const auto [d, v] = q.top();
    q.pop();
    if (d > len[v]) continue;
    if (v == G) break;
    forArcs(v, [&](const Arc& a) {
      if (a.clearance >= keep && d + a.length < len[a.to]) {
        len[a.to] = d + a.length;
        prev[a.to] = v;
        q.push({len[a.to], a.to});
      }
    });
  }
  std::vector<std::vector<double>> mid;
  for (int v = prev[G]; v >= 0 && v != S; v = prev[v]) {
    const std::vector<double> x = vec(nodes_[v].x, dim);
    // Drop the middle of three collinear points (a straight arc cut by box
    // sides, to rounding): the same curve with fewer segments to certify.
    if (mid.size() >= 2) {
      const auto& a = mid[mid.size() - 2];
      const auto& b = mid.back();
      double u[3] = {0.0, 0.0, 0.0}, w[3] = {0.0, 0.0, 0.0};
      for (int k = 0; k < dim; ++k) {
        u[k] = b[k] - a[k];
        w[k] = x[k] - b[k];
      }
      const double cross[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      const double zero[3] = {0.0, 0.0, 0.0};
      if (dist(cross, zero, 3) <= 1e-12 * dist(u, zero, 3) * dist(w, zero, 3) &&
          u[0] * w[0] + u[1] * w[1] + u[2] * w[2] > 0.0)
        mid.pop_back();
    }
    mid.push_back(x);
  }
  std::reverse(mid.begin(), mid.end());
  r.path.push_back(start);
  auto push = [&](const std::vector<double>& x) {
    if (x != r.path.back()) r.path.push_back(x);
  };
  if (ls.pushed) push(vec(ls.v, dim));
  push(vec(ls.h, dim));
  for (const auto& x : mid) push(x);
  push(vec(lg.h, dim));
  if (lg.pushed) push(vec(lg.v, dim));
  push(goal);
  r.status = VoronoiQueryStatus::PathFound;
  return r;
}

}  // namespace canny::voronoi

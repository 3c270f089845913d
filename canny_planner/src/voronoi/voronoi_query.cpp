// Queries on the simplified Voronoi diagram: retraction of start and goal onto
// V (the push of (5.8)) and the path of largest bottleneck clearance.
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

#include "canny_planner/algebra/error.h"
#include "canny_planner/voronoi/simplified_voronoi.h"

namespace canny::voronoi {

struct VoronoiDiagram::Link {
  double h[2] = {0.0, 0.0};  ///< where the retraction meets the graph
  int edge = -1;             ///< on this edge's chord, or
  int node = -1;             ///< at this node
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double dist(const double* a, const double* b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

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

std::vector<VoronoiDiagram::Link> VoronoiDiagram::links(const std::vector<double>& p, const SegmentTest& test,
                                                        size_t wanted) const {
  std::vector<Link> out;
  if (nodes_.empty()) return out;
  // The push of (5.8): along the gradient of a critical constraint, which
  // grows until another constraint becomes critical, i.e. until V. Every
  // chord the ray meets is a candidate, nearest first.
  std::vector<std::tuple<double, double, double, int>> hits;  // t, hit, edge
  const int ng = set_->numGroups();
  for (const PieceId& c : criticalPieces(p.data(), 1e-12)) {
    double g[2] = {0.0, 0.0};
    if (c.group < ng) {
      set_->pieceGradient(c.group, c.piece, p.data(), g);
    } else {
      const int k = c.group - ng;
      g[k / 2] = k % 2 == 0 ? 1.0 : -1.0;
    }
    const double norm = std::hypot(g[0], g[1]);
    if (!(norm > 0.0)) continue;
    const double d[2] = {g[0] / norm, g[1] / norm};
    for (size_t e = 0; e < edges_.size(); ++e) {
      double t, h[2];
      if (rayHit(p.data(), d, nodes_[edges_[e].a].x, nodes_[edges_[e].b].x, t, h))
        hits.emplace_back(t, h[0], h[1], static_cast<int>(e));
    }
  }
  std::sort(hits.begin(), hits.end());
  std::vector<char> seen(stats_.components, 0);
  auto take = [&](const Link& l, int comp) {
    if (seen[comp]) return;  // one link per component: the nearest
    seen[comp] = 1;
    out.push_back(l);
  };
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
  // Then the nearest nodes with edges the test accepts a straight link to.
  std::vector<std::pair<double, int>> near;
  for (size_t v = 0; v < nodes_.size(); ++v)
    if (!incident_[v].empty()) near.emplace_back(dist(p.data(), nodes_[v].x), static_cast<int>(v));
  const size_t k = std::min<size_t>(near.size(), 16);
  std::partial_sort(near.begin(), near.begin() + k, near.end());
  for (size_t i = 0; i < k && out.size() < wanted; ++i) {
    const auto& nd = nodes_[near[i].second];
    const int comp = component_[near[i].second];
    if (seen[comp] || !test(p, {nd.x[0], nd.x[1]})) continue;
    Link l;
    l.h[0] = nd.x[0];
    l.h[1] = nd.x[1];
    l.node = near[i].second;
    take(l, comp);
  }
  return out;
}

VoronoiQueryResult VoronoiDiagram::query(const std::vector<double>& start, const std::vector<double>& goal,
                                         const SegmentTest& linkTest) const {
  if (start.size() != 2 || goal.size() != 2) throw Error("VoronoiDiagram::query: start and goal need 2 coordinates");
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
    const double m[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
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
        f(Arc{w, dist(nodes_[v].x, nodes_[w].x), e.clearance});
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
    arc(v, e.a, dist(l.h, nodes_[e.a].x), chordClearance(l.h, nodes_[e.a].x));
    arc(v, e.b, dist(l.h, nodes_[e.b].x), chordClearance(l.h, nodes_[e.b].x));
  };
  attach(S, ls);
  attach(G, lg);
  if (ls.edge >= 0 && ls.edge == lg.edge) arc(S, G, dist(ls.h, lg.h), chordClearance(ls.h, lg.h));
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
    const std::vector<double> x{nodes_[v].x[0], nodes_[v].x[1]};
    // Drop the middle of three collinear points (a straight arc cut by box
    // sides, to rounding): the same curve with fewer segments to certify.
    if (mid.size() >= 2) {
      const auto& a = mid[mid.size() - 2];
      const auto& b = mid.back();
      const double ux = b[0] - a[0], uy = b[1] - a[1], wx = x[0] - b[0], wy = x[1] - b[1];
      if (std::abs(ux * wy - uy * wx) <= 1e-12 * std::hypot(ux, uy) * std::hypot(wx, wy) && ux * wx + uy * wy > 0.0)
        mid.pop_back();
    }
    mid.push_back(x);
  }
  std::reverse(mid.begin(), mid.end());
  r.path.push_back(start);
  auto push = [&](const std::vector<double>& x) {
    if (x != r.path.back()) r.path.push_back(x);
  };
  push({ls.h[0], ls.h[1]});
  for (const auto& x : mid) push(x);
  push({lg.h[0], lg.h[1]});
  push(goal);
  r.status = VoronoiQueryStatus::PathFound;
  return r;
}

}  // namespace canny::voronoi

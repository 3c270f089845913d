#include "box_classifier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace canny::voronoi::detail {

using algebra::Interval;

double gridLine(const Interval& range, long k, long n) {
  return range.lo() + (range.hi() - range.lo()) * (static_cast<double>(k) / static_cast<double>(n));
}

int sign(const Interval& v) { return v.lo() > 0.0 ? 1 : (v.hi() < 0.0 ? -1 : 0); }

BoxClassifier::BoxClassifier(const VoronoiDiagram& d, const constraints::MinMaxSet& s, const VoronoiOptions& o,
                             std::vector<VoronoiNode>& nodes, std::vector<VoronoiEdge>& edges, VoronoiStats& st)
    : diagram_(d), set_(s), opt_(o), nodes_(nodes), edges_(edges), stats_(st), dim_(s.dimension()),
      n_(1L << o.maxLevels), numSetGroups_(s.numGroups()), numWalls_(o.walls ? 2 * s.dimension() : 0) {
  box_ = s.box();
  for (int k = 0; k < dim_; ++k) {
    finest_[k] = measure(k, box_[k]) / static_cast<double>(1L << o.maxDepth);
    finestAtBoundary_[k] = finest_[k] / static_cast<double>(1L << o.boundaryDepth);
  }
  findDuplicates();
}

std::vector<int> BoxClassifier::allGroups() const {
  std::vector<int> groups(numSetGroups_ + numWalls_);
  for (size_t i = 0; i < groups.size(); ++i) groups[i] = static_cast<int>(i);
  return groups;
}

/// Pieces that are the same function, in one group or in two (a translating
/// box's two vertices on a line parallel to an obstacle face; the coplanar
/// top faces of two aligned obstacles): one constraint of the diagram, not a
/// tie of dimension one less. Found by equal values and gradients at three
/// fixed points of the box (sorted by the first value, so only near-equal
/// neighbours are compared); a coincidence there that is not an identity
/// would only drop parts of V, never put the graph in collision.
void BoxClassifier::findDuplicates() {
  const double at[3][3] = {{0.3141, 0.7271, 0.1618}, {0.8618, 0.2236, 0.6931}, {0.5772, 0.4142, 0.8284}};
  const int stride = 1 + dim_;
  std::vector<PieceId> all;
  std::vector<std::array<double, 12>> f;
  rep_.resize(numSetGroups_);
  for (int g = 0; g < numSetGroups_; ++g) {
    const int np = set_.numPieces(g);
    rep_[g].resize(2 * np);
    for (int p = 0; p < np; ++p) {
      rep_[g][2 * p] = {g, p};
      rep_[g][2 * p + 1] = {g, p, true};
      std::array<double, 12> v{};
      for (int k = 0; k < 3; ++k) {
        double x[3];
        for (int a = 0; a < dim_; ++a) x[a] = box_[a].lo() + at[k][a] * (box_[a].hi() - box_[a].lo());
        v[stride * k] = set_.pieceValue(g, p, x);
        set_.pieceGradient(g, p, x, &v[stride * k + 1]);
      }
      all.push_back({g, p});
      f.push_back(v);
      if (!set_.pieceSigned(g, p)) continue;
      for (double& y : v) y = -y;  // -C: a constraint of its own, maybe equal to another one
      all.push_back({g, p, true});
      f.push_back(v);
    }
  }
  std::vector<size_t> order(all.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return f[x][0] < f[y][0]; });
  auto close = [](double x, double y) { return std::abs(x - y) <= 1e-12 * (1.0 + std::abs(y)); };
  // Classes of equal pieces (union-find, the smallest index as the root).
  std::vector<size_t> parent(all.size());
  for (size_t k = 0; k < parent.size(); ++k) parent[k] = k;
  auto find = [&](size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (size_t i = 0; i < order.size(); ++i) {
    const size_t p = order[i];
    for (size_t j = i; j-- > 0 && close(f[order[j]][0], f[p][0]);) {
      const size_t q = order[j];
      bool same = true;
      for (int k = 1; k < 3 * stride && same; ++k) same = close(f[p][k], f[q][k]);
      if (!same) continue;
      const size_t rp = find(p), rq = find(q);
      parent[std::max(rp, rq)] = std::min(rp, rq);
    }
  }
  for (size_t k = 0; k < all.size(); ++k) rep_[all[k].group][all[k].code()] = all[find(k)];
}

/// Enclosures of every leaf of a group over b (walls: their single leaf).
void BoxClassifier::leafBounds(int g, const constraints::MappedBox& b, std::vector<Interval>& out) const {
  if (g < numSetGroups_) {
    out.resize(set_.numLeaves(g));
    set_.groupBoundsMapped(g, b, out.data());
    return;
  }
  out.resize(1);
  out[0] = wallBound(g - numSetGroups_, b.hull);
}

Interval BoxClassifier::wallBound(int k, const Interval* b) const {
  const int axis = k / 2;
  return k % 2 == 0 ? b[axis] - Interval(box_[axis].lo()) : Interval(box_[axis].hi()) - b[axis];
}

Interval BoxClassifier::pieceBound(const PieceId& p, const Interval* b) const {
  if (p.group >= numSetGroups_) return wallBound(p.group - numSetGroups_, b);
  const Interval v = set_.pieceBound(p.group, p.piece, b);
  return p.negated ? -v : v;
}

void BoxClassifier::pieceGradientBound(const PieceId& p, const Interval* b, Interval* g) const {
  if (p.group >= numSetGroups_) {
    const int k = p.group - numSetGroups_;
    for (int a = 0; a < dim_; ++a) g[a] = Interval(0.0);
    g[k / 2] = Interval(k % 2 == 0 ? 1.0 : -1.0);
    return;
  }
  set_.pieceGradientBound(p.group, p.piece, b, g);
  if (p.negated)
    for (int a = 0; a < dim_; ++a) g[a] = -g[a];
}

/// b is bounded as a mapped box of its own, so the set's centred forms also
/// drop the leaves that lie below another leaf and the pieces that lie above
/// another piece of their leaf throughout b (most boxes near V keep one piece
/// per leaf so, where the enclosures alone keep several).
Interval BoxClassifier::candidates(const Interval* b, const std::vector<int>& groups,
                                   std::vector<GroupCandidates>& out) const {
  const constraints::OwnMappedBox own(b, dim_);
  // One pass per group while the set's table of its pieces over b is the
  // one it keeps (it keeps one group's); groups above rho everywhere in b
  // are dropped once every group's enclosure is known.
  std::vector<Interval> leaves;
  std::vector<double> lows;  // per entry of out: its group's lower bound
  double rhoLo = std::numeric_limits<double>::infinity(), rhoHi = rhoLo;
  out.clear();
  for (size_t k = 0; k < groups.size(); ++k) {
    leafBounds(groups[k], own.box, leaves);
    double lo = -std::numeric_limits<double>::infinity(), hi = lo;
    for (const Interval& v : leaves) {
      lo = std::max(lo, v.lo());
      hi = std::max(hi, v.hi());
    }
    rhoLo = std::min(rhoLo, lo);
    rhoHi = std::min(rhoHi, hi);
    if (lo > rhoHi) continue;  // above another group everywhere in b
    GroupCandidates gc;
    gc.group = groups[k];
    std::vector<int> maximal;
    for (size_t j = 0; j < leaves.size(); ++j)
      if (leaves[j].hi() >= lo) maximal.push_back(static_cast<int>(j));  // may be the group's maximum
    if (gc.group < numSetGroups_) set_.maximalLeavesMapped(gc.group, own.box, maximal);
    for (int j : maximal) {
      gc.leaves.push_back(j);
      std::vector<PieceId> ps;
      if (gc.group < numSetGroups_) {
        std::vector<int> idx;
        set_.candidatePiecesMapped(gc.group, j, own.box, idx);
        for (int p : idx) {
          if (!set_.pieceSigned(gc.group, p)) {
            ps.push_back(rep_[gc.group][2 * p]);
            continue;
          }
          // The leaf takes it as +C or -C: those of the two that may equal it.
          const Interval v = set_.pieceBoundMapped(gc.group, p, own.box);
          if (algebra::overlaps(v, leaves[j])) ps.push_back(rep_[gc.group][2 * p]);
          if (algebra::overlaps(-v, leaves[j])) ps.push_back(rep_[gc.group][2 * p + 1]);
        }
        std::sort(ps.begin(), ps.end());
        ps.erase(std::unique(ps.begin(), ps.end()), ps.end());
      } else {
        ps = {PieceId{gc.group, 0}};
      }
      gc.pieces.push_back(ps);
    }
    out.push_back(std::move(gc));
    lows.push_back(lo);
  }
  // Above rho everywhere in b: never the minimum.
  size_t kept = 0;
  for (size_t g = 0; g < out.size(); ++g) {
    if (lows[g] > rhoHi) continue;
    if (kept != g) out[kept] = std::move(out[g]);
    ++kept;
  }
  out.resize(kept);
  return Interval::fromBoundsUnchecked(rhoLo, rhoHi);
}

bool BoxClassifier::decidedPair(const std::vector<GroupCandidates>& gc, PieceId& a, PieceId& b, bool& convex) {
  // Leaves with the same candidate pieces have the same value in b (two
  // faces with one separating axis): one leaf for this purpose.
  std::vector<std::vector<std::vector<PieceId>>> sets(gc.size());
  for (size_t k = 0; k < gc.size(); ++k) {
    sets[k] = gc[k].pieces;
    std::sort(sets[k].begin(), sets[k].end());
    sets[k].erase(std::unique(sets[k].begin(), sets[k].end()), sets[k].end());
  }
  // Groups that attain rho through the same constraints (coplanar faces of
  // aligned obstacles: one constraint of the diagram) are one group here.
  std::sort(sets.begin(), sets.end());
  sets.erase(std::unique(sets.begin(), sets.end()), sets.end());
  if (sets.size() == 2) {
    for (const auto& ls : sets)
      if (ls.size() != 1 || ls[0].size() != 1) return false;
    a = sets[0][0][0];
    b = sets[1][0][0];
    convex = false;
    return !(a == b);
  }
  if (sets.size() != 1) return false;
  const auto& ls = sets[0];
  if (ls.size() == 1 && ls[0].size() == 2) {
    // Two pieces of one leaf tie under the leaf's own min/max node.
    a = ls[0][0];
    b = ls[0][1];
    convex = false;
    return true;
  }
  if (ls.size() == 2 && ls[0].size() == 1 && ls[1].size() == 1 && !(ls[0][0] == ls[1][0])) {
    a = ls[0][0];
    b = ls[1][0];
    convex = true;
    return true;
  }
  return false;
}

std::vector<PieceId> BoxClassifier::distinctPieces(const std::vector<GroupCandidates>& gc) {
  std::set<PieceId> all;
  for (const auto& g : gc)
    for (const auto& ps : g.pieces) all.insert(ps.begin(), ps.end());
  return {all.begin(), all.end()};
}

/// 0 in the enclosure of C_p - C_q, natural and mean-value forms
/// intersected. Every point of V in b is a tie of such a pair.
std::vector<std::pair<PieceId, PieceId>> BoxClassifier::livePairs(const std::vector<PieceId>& pieces,
                                                                  const Interval* b) const {
  // Per piece: enclosure over b, at the centre, gradient over b (evaluated
  // in this order, so each kinematic chain is computed once per box).
  const size_t m = pieces.size();
  std::vector<Interval> nat(m), mid(m), grad(dim_ * m);
  for (size_t k = 0; k < m; ++k) nat[k] = pieceBound(pieces[k], b);
  std::vector<std::pair<size_t, size_t>> maybe;
  std::vector<char> used(m, 0);
  for (size_t p = 0; p < m; ++p)
    for (size_t q = p + 1; q < m; ++q)
      if ((nat[p] - nat[q]).containsZero()) {
        maybe.emplace_back(p, q);
        used[p] = used[q] = 1;
      }
  std::vector<std::pair<PieceId, PieceId>> out;
  if (maybe.empty()) return out;
  // The mean-value form only for pieces of pairs the natural form keeps.
  Interval cp[3], off[3];
  for (int a = 0; a < dim_; ++a) cp[a] = Interval(b[a].mid());
  for (size_t k = 0; k < m; ++k)
    if (used[k]) mid[k] = pieceBound(pieces[k], cp);
  for (size_t k = 0; k < m; ++k)
    if (used[k]) pieceGradientBound(pieces[k], b, &grad[dim_ * k]);
  for (int a = 0; a < dim_; ++a) off[a] = b[a] - cp[a];
  for (const auto& [p, q] : maybe) {
    Interval mv = mid[p] - mid[q];
    for (int a = 0; a < dim_; ++a) mv = mv + (grad[dim_ * p + a] - grad[dim_ * q + a]) * off[a];
    if (mv.containsZero()) out.emplace_back(pieces[p], pieces[q]);
  }
  return out;
}

/// The natural form alone loses the cancellation between two constraints of
/// one link.
Interval BoxClassifier::difference(const PieceId& a, const PieceId& c, const Interval* b) const {
  const Interval nat = pieceBound(a, b) - pieceBound(c, b);
  bool point = true;
  for (int k = 0; k < dim_; ++k) point = point && b[k].isPoint();
  if (point) return nat;
  Interval cp[3], ga[3], gc[3];
  for (int k = 0; k < dim_; ++k) cp[k] = Interval(b[k].mid());
  pieceGradientBound(a, b, ga);
  pieceGradientBound(c, b, gc);
  Interval mv = pieceBound(a, cp) - pieceBound(c, cp);
  for (int k = 0; k < dim_; ++k) mv = mv + (ga[k] - gc[k]) * (b[k] - cp[k]);
  const Interval both = intersect(nat, mv);
  return both.isEmpty() ? nat : both;
}

Interval BoxClassifier::locate(const PieceId& a, const PieceId& c, const double* point, int along, double t0,
                               double t1, int s0) const {
  Interval pt[3];
  for (int k = 0; k < dim_; ++k) pt[k] = Interval(point[k]);
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (t0 + t1);
    if (m <= t0 || m >= t1) break;
    pt[along] = Interval(m);
    const int s = sign(difference(a, c, pt));
    if (s == 0) break;  // the root is within rounding of m: keep the bracket
    if (s == s0) t0 = m;
    else t1 = m;
  }
  return Interval(t0, t1);
}

int BoxClassifier::criticalAt(const PieceId& a, const PieceId& c, const Interval* at, const std::vector<int>& groups,
                              bool& convex) const {
  std::vector<GroupCandidates> gc;
  candidates(at, groups, gc);
  const std::vector<PieceId> there = distinctPieces(gc);
  const bool hasA = std::find(there.begin(), there.end(), a) != there.end();
  const bool hasC = std::find(there.begin(), there.end(), c) != there.end();
  if (!hasA || !hasC) return 0;  // a tie of constraints that are not the closest ones
  PieceId p, q;
  return decidedPair(gc, p, q, convex) ? 1 : -1;
}

BoxClassifier::Step BoxClassifier::classify(
    const Interval* box, int depth, const std::vector<int>& groups,
    const std::function<int(const std::pair<PieceId, PieceId>&, double)>& resolve, double* rhoLo,
    std::vector<int>& sub) {
  std::vector<GroupCandidates> gc;
  const Interval rho = candidates(box, groups, gc);
  const std::vector<PieceId> pieces = rho.hi() <= 0.0 ? std::vector<PieceId>{} : distinctPieces(gc);
  const auto live = pieces.size() < 2 ? std::vector<std::pair<PieceId, PieceId>>{} : livePairs(pieces, box);
  if (live.empty()) {
    ++stats_.emptyBoxes;  // inside the obstacle, or no two constraints that may be critical tie here
    return Step::Done;
  }
  if (live.size() == 1 && rho.lo() > 0.0 && depth >= kMinResolveDepth && resolve(live[0], rho.lo()) >= 0)
    return Step::Done;
  if (finest(box, depth, finest_)) {
    if (rho.lo() > 0.0) {
      ++stats_.junctions;
      *rhoLo = rho.lo();
      return Step::Junction;
    }
    if (finest(box, depth, finestAtBoundary_)) {
      ++stats_.undecided;
      return Step::Done;
    }
  }
  sub.clear();
  sub.reserve(gc.size());
  for (const auto& g : gc) sub.push_back(g.group);
  return Step::Split;
}

double BoxClassifier::measure(int axis, const Interval& range) const {
  return opt_.measure ? opt_.measure(axis, range.lo(), range.hi()) : range.hi() - range.lo();
}

bool BoxClassifier::finest(const Interval* box, int depth, const double* size) const {
  if (depth >= opt_.maxLevels) return true;
  for (int k = 0; k < dim_; ++k)
    if (measure(k, box[k]) > size[k]) return false;
  return true;
}

int BoxClassifier::addNode(const double* x, VoronoiNode::Kind kind) {
  VoronoiNode nd;
  for (int k = 0; k < dim_; ++k) nd.x[k] = x[k];
  nd.kind = kind;
  nd.rho = diagram_.rho(nd.x);
  nodes_.push_back(nd);
  return static_cast<int>(nodes_.size()) - 1;
}

void BoxClassifier::addEdge(int a, int b, PieceId c1, PieceId c2, bool convex, double certified) {
  // Once per pair of nodes (an arc along a box side is found from both sides).
  if (a == b || !edgeSet_.insert({std::min(a, b), std::max(a, b)}).second) return;
  VoronoiEdge e;
  e.a = a;
  e.b = b;
  e.c1 = c1;
  e.c2 = c2;
  e.convex = convex;
  double mid[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < dim_; ++k) mid[k] = 0.5 * (nodes_[a].x[k] + nodes_[b].x[k]);
  e.clearance = std::min({nodes_[a].rho, nodes_[b].rho, diagram_.rho(mid)});
  e.certifiedClearance = certified;
  edges_.push_back(e);
}

bool BoxClassifier::stop(int depth) {
  if (stats_.budgetSpent || stats_.cancelled) return true;
  if (opt_.cancel && opt_.cancel->load()) {
    stats_.cancelled = true;
    return true;
  }
  if (++stats_.boxes > opt_.maxBoxes) {
    stats_.budgetSpent = true;
    return true;
  }
  stats_.maxDepthReached = std::max(stats_.maxDepthReached, depth);
  return false;
}

}  // namespace canny::voronoi::detail

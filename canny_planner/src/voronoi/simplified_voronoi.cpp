#include "canny_planner/voronoi/simplified_voronoi.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>


#include "canny_planner/algebra/error.h"

namespace canny::voronoi {

using algebra::Interval;

namespace {

/// Coordinate of grid line k of n over [lo, hi] (the same formula for every
/// box, so neighbours agree on their shared side bit for bit).
double gridLine(const Interval& range, long k, long n) {
  return range.lo() + (range.hi() - range.lo()) * (static_cast<double>(k) / static_cast<double>(n));
}

/// Sign of an enclosure: +1, -1, or 0 when it contains zero (undecided).
int sign(const Interval& v) { return v.lo() > 0.0 ? 1 : (v.hi() < 0.0 ? -1 : 0); }

constexpr int kMinResolveDepth = 4;

struct GroupCandidates {
  int group = -1;
  std::vector<int> leaves;                ///< leaves that may be the group's maximum
  std::vector<std::vector<PieceId>> pieces;  ///< per such leaf: pieces that may equal it (representatives)
};

}  // namespace

// ------------------------------------------------------------------ builder

/// One quadtree pass: classifies boxes, records arcs and junctions.
class VoronoiBuilder {
public:
  VoronoiBuilder(const VoronoiDiagram& d, const constraints::MinMaxSet& s, const VoronoiOptions& o,
                 std::vector<VoronoiNode>& nodes, std::vector<VoronoiEdge>& edges, VoronoiStats& st)
      : diagram_(d), set_(s), opt_(o), nodes_(nodes), edges_(edges), stats_(st),
        n_(1L << o.maxLevels), numSetGroups_(s.numGroups()), numWalls_(o.walls ? 4 : 0) {
    box_ = s.box();
    for (int k = 0; k < 2; ++k) {
      finest_[k] = measure(k, box_[k]) / static_cast<double>(1L << o.maxDepth);
      finestAtBoundary_[k] = finest_[k] / static_cast<double>(1L << o.boundaryDepth);
    }
    findDuplicates();
  }

  void run() {
    std::vector<int> groups(numSetGroups_ + numWalls_);
    for (size_t i = 0; i < groups.size(); ++i) groups[i] = static_cast<int>(i);
    visit(0, 0, 0, groups);
    joinJunctions();
  }

private:
  struct Side {
    int axis;        ///< the coordinate held constant
    long line;       ///< its grid line
    long from, to;   ///< span along the other coordinate (grid indices)
  };

  /// Pieces that are the same function, in one group or in two (a
  /// translating box's two vertices on a line parallel to an obstacle face;
  /// the coplanar top faces of two aligned obstacles): one constraint of the
  /// diagram, not a two-dimensional tie. Found by equal values and gradients
  /// at three fixed points of the box (sorted by the first value, so only
  /// near-equal neighbours are compared); a coincidence there that is not an
  /// identity would only drop arcs of V, never put the graph in collision.
  void findDuplicates() {
    const double at[3][2] = {{0.3141, 0.7271}, {0.8618, 0.2236}, {0.5772, 0.4142}};
    std::vector<PieceId> all;
    std::vector<std::array<double, 9>> f;
    rep_.resize(numSetGroups_);
    for (int g = 0; g < numSetGroups_; ++g) {
      const int np = set_.numPieces(g);
      rep_[g].resize(np);
      for (int p = 0; p < np; ++p) {
        rep_[g][p] = {g, p};
        std::array<double, 9> v{};
        for (int k = 0; k < 3; ++k) {
          const double x[2] = {box_[0].lo() + at[k][0] * (box_[0].hi() - box_[0].lo()),
                               box_[1].lo() + at[k][1] * (box_[1].hi() - box_[1].lo())};
          v[3 * k] = set_.pieceValue(g, p, x);
          set_.pieceGradient(g, p, x, &v[3 * k + 1]);
        }
        all.push_back({g, p});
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
        for (int k = 1; k < 9 && same; ++k) same = close(f[p][k], f[q][k]);
        if (!same) continue;
        const size_t rp = find(p), rq = find(q);
        parent[std::max(rp, rq)] = std::min(rp, rq);
      }
    }
    for (size_t k = 0; k < all.size(); ++k) rep_[all[k].group][all[k].piece] = all[find(k)];
  }

  std::vector<Interval> cellBox(long i, long j, int depth) const {
    const long w = n_ >> depth;
    return {Interval(gridLine(box_[0], i, n_), gridLine(box_[0], i + w, n_)),
            Interval(gridLine(box_[1], j, n_), gridLine(box_[1], j + w, n_))};
  }

  /// Enclosures of every leaf of a group over b (walls: their single leaf).
  void leafBounds(int g, const constraints::MappedBox& b, std::vector<Interval>& out) const {
    if (g < numSetGroups_) {
      out.resize(set_.numLeaves(g));
      set_.groupBoundsMapped(g, b, out.data());
      return;
    }
    out.resize(1);
    out[0] = wallBound(g - numSetGroups_, b.hull);
  }

  Interval wallBound(int k, const Interval* b) const {
    const int axis = k / 2;
    return k % 2 == 0 ? b[axis] - Interval(box_[axis].lo()) : Interval(box_[axis].hi()) - b[axis];
  }

  Interval pieceBound(const PieceId& p, const Interval* b) const {
    if (p.group >= numSetGroups_) return wallBound(p.group - numSetGroups_, b);
    return set_.pieceBound(p.group, p.piece, b);
  }

  void pieceGradientBound(const PieceId& p, const Interval* b, Interval* g) const {
    if (p.group >= numSetGroups_) {
      const int k = p.group - numSetGroups_;
      g[0] = g[1] = Interval(0.0);
      g[k / 2] = Interval(k % 2 == 0 ? 1.0 : -1.0);
      return;
    }
    set_.pieceGradientBound(p.group, p.piece, b, g);
  }

  /// rho's enclosure over b and the candidates for criticality. b is bounded
  /// as a mapped box of its own, so the set's centred forms also drop the
  /// leaves that lie below another leaf and the pieces that lie above another
  /// piece of their leaf throughout b (most boxes near V keep one piece per
  /// leaf so, where the enclosures alone keep several).
  Interval candidates(const Interval* b, const std::vector<int>& groups, std::vector<GroupCandidates>& out) const {
    const constraints::OwnMappedBox own(b, 2);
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
          for (int p : idx) ps.push_back(rep_[gc.group][p]);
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

  /// The two pieces that decide every level of the tree in b, when there are
  /// exactly two such (then V in b is exactly {C_a = C_b} with rho > 0).
  static bool decidedPair(const std::vector<GroupCandidates>& gc, PieceId& a, PieceId& b, bool& convex) {
    // Leaves with the same candidate pieces have the same value in b (two
    // faces with one separating axis): one leaf for this purpose.
    std::vector<std::vector<std::vector<PieceId>>> sets(gc.size());
    for (size_t k = 0; k < gc.size(); ++k) {
      sets[k] = gc[k].pieces;
      std::sort(sets[k].begin(), sets[k].end());
      sets[k].erase(std::unique(sets[k].begin(), sets[k].end()), sets[k].end());
    }
    if (gc.size() == 2) {
      for (const auto& ls : sets)
        if (ls.size() != 1 || ls[0].size() != 1) return false;
      a = sets[0][0][0];
      b = sets[1][0][0];
      convex = false;
      return !(a == b);
    }
    if (gc.size() != 1) return false;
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

  static std::vector<PieceId> distinctPieces(const std::vector<GroupCandidates>& gc) {
    std::set<PieceId> all;
    for (const auto& g : gc)
      for (const auto& ps : g.pieces) all.insert(ps.begin(), ps.end());
    return {all.begin(), all.end()};
  }

  /// Pairs of candidate pieces that may tie somewhere in b (0 in the
  /// enclosure of C_p - C_q, natural and mean-value forms intersected).
  /// Every point of V in b is a tie of such a pair.
  std::vector<std::pair<PieceId, PieceId>> livePairs(const std::vector<PieceId>& pieces, const Interval* b) const {
    // Per piece: enclosure over b, at the centre, gradient over b (evaluated
    // in this order, so each kinematic chain is computed once per box).
    const size_t m = pieces.size();
    std::vector<Interval> nat(m), mid(m), grad(2 * m);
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
    const Interval cp[2] = {Interval(b[0].mid()), Interval(b[1].mid())};
    for (size_t k = 0; k < m; ++k)
      if (used[k]) mid[k] = pieceBound(pieces[k], cp);
    for (size_t k = 0; k < m; ++k)
      if (used[k]) pieceGradientBound(pieces[k], b, &grad[2 * k]);
    const Interval off[2] = {b[0] - cp[0], b[1] - cp[1]};
    for (const auto& [p, q] : maybe) {
      const Interval mv = (mid[p] - mid[q]) + (grad[2 * p] - grad[2 * q]) * off[0] +
                          (grad[2 * p + 1] - grad[2 * q + 1]) * off[1];
      if (mv.containsZero()) out.emplace_back(pieces[p], pieces[q]);
    }
    return out;
  }

  /// Enclosure of C_a - C_c over b: the natural and the mean-value forms
  /// intersected (the natural form alone loses the cancellation between two
  /// constraints of one link).
  Interval difference(const PieceId& a, const PieceId& c, const Interval* b) const {
    const Interval nat = pieceBound(a, b) - pieceBound(c, b);
    if (b[0].isPoint() && b[1].isPoint()) return nat;
    const Interval cp[2] = {Interval(b[0].mid()), Interval(b[1].mid())};
    Interval ga[2], gc[2];
    pieceGradientBound(a, b, ga);
    pieceGradientBound(c, b, gc);
    const Interval mv = (pieceBound(a, cp) - pieceBound(c, cp)) + (ga[0] - gc[0]) * (b[0] - cp[0]) +
                        (ga[1] - gc[1]) * (b[1] - cp[1]);
    const Interval both = intersect(nat, mv);
    return both.isEmpty() ? nat : both;
  }

  /// Crossing of the side [p0, p1] (grid coordinates along `along`), where
  /// the signs at its ends are s0 != s1, by bisection with certified signs.
  Interval locate(const PieceId& a, const PieceId& b, int axis, double fixed, double t0, double t1, int s0) const {
    const int along = 1 - axis;
    Interval pt[2];
    pt[axis] = Interval(fixed);
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (t0 + t1);
      if (m <= t0 || m >= t1) break;
      pt[along] = Interval(m);
      const int s = sign(difference(a, b, pt));
      if (s == 0) break;  // the root is within rounding of m: keep the bracket
      if (s == s0) t0 = m;
      else t1 = m;
    }
    return Interval(t0, t1);
  }

  struct Crossing {
    int axis;
    long line;
    double at;       ///< coordinate along the side
    Interval where;  ///< holds the crossing (certified bracket)
    long other = -1; ///< at a grid corner: the grid line of `at`
  };

  /// Resolves b for the pair (a, c): 0 = empty, 1 = one arc (crossings out),
  /// -1 = not resolvable at this size.
  int resolveArc(const PieceId& a, const PieceId& c, const Interval* box, long i, long j, int depth,
                 std::vector<Crossing>& out) const {
    Interval ga[2], gc[2];
    pieceGradientBound(a, box, ga);
    pieceGradientBound(c, box, gc);
    const Interval df[2] = {ga[0] - gc[0], ga[1] - gc[1]};
    if (sign(df[0]) == 0 && sign(df[1]) == 0) return -1;  // possibly singular or closed
    const long w = n_ >> depth;
    const Side sides[4] = {{1, j, i, i + w}, {1, j + w, i, i + w}, {0, i, j, j + w}, {0, i + w, j, j + w}};
    out.clear();
    // Corners first: the curve may pass exactly through one (bisectors of
    // walls run along grid diagonals); such a corner is a crossing of its
    // own, recorded on its vertical line so that every box around it agrees.
    auto cornerSign = [&](long ci, long cj) {
      const Interval pt[2] = {Interval(gridLine(box_[0], ci, n_)), Interval(gridLine(box_[1], cj, n_))};
      const Interval v = difference(a, c, pt);
      if (v.lo() == 0.0 && v.hi() == 0.0) return 0;
      return v.lo() > 0.0 ? 1 : (v.hi() < 0.0 ? -1 : 2);
    };
    const long ci[4] = {i, i + w, i, i + w}, cj[4] = {j, j, j + w, j + w};
    int corner[4];
    for (int k = 0; k < 4; ++k) {
      corner[k] = cornerSign(ci[k], cj[k]);
      if (corner[k] == 2) return -1;  // undecided at a corner: decide on smaller boxes
      if (corner[k] == 0) {
        const double y = gridLine(box_[1], cj[k], n_);
        out.push_back({0, ci[k], y, Interval(y), cj[k]});
      }
    }
    // Corner indices of each side's ends (sides as listed above).
    const int ends[4][2] = {{0, 1}, {2, 3}, {0, 2}, {1, 3}};
    for (int k = 0; k < 4; ++k) {
      const Side& s = sides[k];
      const int along = 1 - s.axis;
      const double fixed = gridLine(box_[s.axis], s.line, n_);
      const double t0 = gridLine(box_[along], s.from, n_), t1 = gridLine(box_[along], s.to, n_);
      Interval sideBox[2];
      sideBox[s.axis] = Interval(fixed);
      sideBox[along] = Interval(t0, t1);
      const Interval v = difference(a, c, sideBox);
      if (sign(v) != 0) continue;  // no zero on this side
      const int s0 = corner[ends[k][0]], s1 = corner[ends[k][1]];
      // Exactly zero on the whole side: the curve runs along it (the gradient
      // across it is bounded away from zero), the arc between its corners.
      if (v.lo() == 0.0 && v.hi() == 0.0 && s0 == 0 && s1 == 0 && sign(df[s.axis]) != 0) continue;
      if (sign(df[along]) == 0) return -1;  // not monotone along it
      if (s0 == 0 && s1 == 0) return -1;
      if (s0 == 0 || s1 == 0 || s0 == s1) continue;  // monotone: no zero inside
      const Interval at = locate(a, c, s.axis, fixed, t0, t1, s0);
      out.push_back({s.axis, s.line, at.mid(), at});
    }
    if (out.empty()) return 0;
    // Touched at one corner only: the curve cannot enter (it would leave
    // through a side or another corner); that point belongs to a neighbour.
    if (out.size() == 1 && out[0].where.isPoint()) return 0;
    return out.size() == 2 ? 1 : -1;
  }

  /// The node of a crossing, shared with the neighbours that find the same
  /// point on their sides (a grid corner is looked up on both its lines).
  int crossingNode(const Crossing& c, const PieceId& a, const PieceId& b) {
    double x[2];
    x[c.axis] = gridLine(box_[c.axis], c.line, n_);
    x[1 - c.axis] = c.at;
    std::vector<std::pair<int, long>> keys{{c.axis, c.line}};
    if (c.other >= 0) keys.emplace_back(1 - c.axis, c.other);
    for (const auto& [axis, line] : keys) {
      const double tol = 1e-9 * (box_[1 - axis].hi() - box_[1 - axis].lo());
      for (const auto& [at, id] : crossings_[std::make_tuple(axis, line, a.group, a.piece, b.group, b.piece)])
        if (std::abs(at - x[1 - axis]) <= tol) return id;
    }
    const int id = addNode(x[0], x[1], VoronoiNode::Crossing);
    for (const auto& [axis, line] : keys) {
      crossings_[std::make_tuple(axis, line, a.group, a.piece, b.group, b.piece)].emplace_back(x[1 - axis], id);
      onLine_[{axis, line}].emplace_back(x[1 - axis], id);
    }
    return id;
  }

  int addNode(double x, double y, VoronoiNode::Kind kind) {
    VoronoiNode nd;
    nd.x[0] = x;
    nd.x[1] = y;
    nd.kind = kind;
    nd.rho = diagram_.rho(nd.x);
    nodes_.push_back(nd);
    return static_cast<int>(nodes_.size()) - 1;
  }

  void addEdge(int a, int b, PieceId c1, PieceId c2, bool convex, double certified) {
    // Once per pair of nodes (an arc along a box side is found from both sides).
    if (a == b || !edgeSet_.insert({std::min(a, b), std::max(a, b)}).second) return;
    VoronoiEdge e;
    e.a = a;
    e.b = b;
    e.c1 = c1;
    e.c2 = c2;
    e.convex = convex;
    const double mid[2] = {0.5 * (nodes_[a].x[0] + nodes_[b].x[0]), 0.5 * (nodes_[a].x[1] + nodes_[b].x[1])};
    e.clearance = std::min({nodes_[a].rho, nodes_[b].rho, diagram_.rho(mid)});
    e.certifiedClearance = certified;
    edges_.push_back(e);
  }

  /// b holds one live pair (a, c) and rho > 0 on it. V in b lies in the
  /// arcs of {C_a = C_c}, and along one arc criticality of a and c cannot
  /// change: it would need a third critical constraint tying with them, i.e.
  /// another live pair. So one arc is all of V in b when a and c are critical
  /// at one of its points (checked on the crossing's certified bracket), and
  /// none of it when they are not. 0 = no V, 1 = one arc added, -1 = split.
  int resolveBox(PieceId a, PieceId c, const Interval* box, long i, long j, int depth, const std::vector<int>& groups,
                 double rhoLo) {
    if (c < a) std::swap(a, c);  // one key per bisector for the crossings of neighbours
    std::vector<Crossing> cr;
    const int r = resolveArc(a, c, box, i, j, depth, cr);
    if (r <= 0) {
      if (r == 0) ++stats_.emptyBoxes;
      return r;
    }
    Interval at[2];
    at[cr[0].axis] = Interval(gridLine(box_[cr[0].axis], cr[0].line, n_));
    at[1 - cr[0].axis] = cr[0].where;
    std::vector<GroupCandidates> gc;
    candidates(at, groups, gc);
    const std::vector<PieceId> there = distinctPieces(gc);
    const bool hasA = std::find(there.begin(), there.end(), a) != there.end();
    const bool hasC = std::find(there.begin(), there.end(), c) != there.end();
    if (!hasA || !hasC) {
      ++stats_.emptyBoxes;  // a tie of constraints that are not the closest ones
      return 0;
    }
    PieceId p, q;
    bool convex = false;
    if (!decidedPair(gc, p, q, convex)) return -1;
    ++stats_.resolvedArcs;
    addEdge(crossingNode(cr[0], a, c), crossingNode(cr[1], a, c), a, c, convex, rhoLo);
    return 1;
  }

  void visit(long i, long j, int depth, const std::vector<int>& groups) {
    if (stats_.budgetSpent || stats_.cancelled) return;
    if (opt_.cancel && opt_.cancel->load()) {
      stats_.cancelled = true;
      return;
    }
    if (++stats_.boxes > opt_.maxBoxes) {
      stats_.budgetSpent = true;
      return;
    }
    stats_.maxDepthReached = std::max(stats_.maxDepthReached, depth);
    const std::vector<Interval> box = cellBox(i, j, depth);
    std::vector<GroupCandidates> gc;
    const Interval rho = candidates(box.data(), groups, gc);
    const std::vector<PieceId> pieces = rho.hi() <= 0.0 ? std::vector<PieceId>{} : distinctPieces(gc);
    const auto live = pieces.size() < 2 ? std::vector<std::pair<PieceId, PieceId>>{} : livePairs(pieces, box.data());
    if (live.empty()) {
      ++stats_.emptyBoxes;  // inside the obstacle, or no two constraints that may be critical tie here
      return;
    }
    // Arcs become chords: resolved only in boxes of at most 1/16 of the box
    // (a curved bisector's chord then stays near it).
    if (live.size() == 1 && rho.lo() > 0.0 && depth >= kMinResolveDepth) {
      const int r = resolveBox(live[0].first, live[0].second, box.data(), i, j, depth, groups, rho.lo());
      if (r >= 0) return;
    }
    auto finest = [&](const double* size) {
      return depth >= opt_.maxLevels || (measure(0, box[0]) <= size[0] && measure(1, box[1]) <= size[1]);
    };
    if (finest(finest_)) {
      if (rho.lo() > 0.0) {
        ++stats_.junctions;
        junctions_.push_back({i, j, n_ >> depth, rho.lo()});
        return;
      }
      if (finest(finestAtBoundary_)) {
        ++stats_.undecided;
        return;
      }
    }
    std::vector<int> sub;
    sub.reserve(gc.size());
    for (const auto& g : gc) sub.push_back(g.group);
    const long h = (n_ >> depth) / 2;
    visit(i, j, depth + 1, sub);
    visit(i + h, j, depth + 1, sub);
    visit(i, j + h, depth + 1, sub);
    visit(i + h, j + h, depth + 1, sub);
  }

  double measure(int axis, const Interval& range) const {
    return opt_.measure ? opt_.measure(axis, range.lo(), range.hi()) : range.hi() - range.lo();
  }

  /// Junctions: their centre joined to every crossing on their sides and,
  /// through the middle of the shared part of a side, to the centres of
  /// adjacent junctions (chords inside boxes proven free).
  void joinJunctions() {
    const PieceId none;
    struct SideSpan {
      long from, to;
      int centre;
      bool low;  ///< the box lies above/right of the line
      double rhoLo;
    };
    std::map<std::pair<int, long>, std::vector<SideSpan>> spans;
    for (const auto& jn : junctions_) {
      const double x = gridLine(box_[0], 2 * jn.i + jn.w, 2 * n_), y = gridLine(box_[1], 2 * jn.j + jn.w, 2 * n_);
      const int c = addNode(x, y, VoronoiNode::Junction);
      const Side sides[4] = {{1, jn.j, jn.i, jn.i + jn.w}, {1, jn.j + jn.w, jn.i, jn.i + jn.w},
                             {0, jn.i, jn.j, jn.j + jn.w}, {0, jn.i + jn.w, jn.j, jn.j + jn.w}};
      for (int k = 0; k < 4; ++k) {
        const Side& s = sides[k];
        spans[{s.axis, s.line}].push_back({s.from, s.to, c, k % 2 == 0, jn.rhoLo});
        auto it = onLine_.find({s.axis, s.line});
        if (it == onLine_.end()) continue;
        const int along = 1 - s.axis;
        const double t0 = gridLine(box_[along], s.from, n_), t1 = gridLine(box_[along], s.to, n_);
        for (const auto& [at, id] : it->second)
          if (at >= t0 && at <= t1) addEdge(c, id, none, none, false, jn.rhoLo);
      }
    }
    for (auto& [line, list] : spans) {
      // Sides on one side of a line never overlap (the boxes tile the
      // plane): walk the two sorted lists together.
      std::vector<SideSpan> lo, hi;
      for (const auto& sp : list) (sp.low ? lo : hi).push_back(sp);
      auto byFrom = [](const SideSpan& x, const SideSpan& y) { return x.from < y.from; };
      std::sort(lo.begin(), lo.end(), byFrom);
      std::sort(hi.begin(), hi.end(), byFrom);
      const int along = 1 - line.first;
      for (size_t p = 0, q = 0; p < lo.size() && q < hi.size();) {
        const long from = std::max(lo[p].from, hi[q].from), to = std::min(lo[p].to, hi[q].to);
        if (from < to) {
          double x[2];
          x[line.first] = gridLine(box_[line.first], line.second, n_);
          x[along] = gridLine(box_[along], from + to, 2 * n_);
          const int m = addNode(x[0], x[1], VoronoiNode::Junction);
          addEdge(lo[p].centre, m, none, none, false, lo[p].rhoLo);
          addEdge(hi[q].centre, m, none, none, false, hi[q].rhoLo);
        }
        if (lo[p].to < hi[q].to) ++p;
        else ++q;
      }
    }
  }

  struct Junction {
    long i, j, w;
    double rhoLo;
  };

  const VoronoiDiagram& diagram_;
  const constraints::MinMaxSet& set_;
  const VoronoiOptions& opt_;
  std::vector<VoronoiNode>& nodes_;
  std::vector<VoronoiEdge>& edges_;
  VoronoiStats& stats_;
  std::vector<Interval> box_;
  const long n_;
  const int numSetGroups_, numWalls_;
  std::map<std::tuple<int, long, int, int, int, int>, std::vector<std::pair<double, int>>> crossings_;
  std::map<std::pair<int, long>, std::vector<std::pair<double, int>>> onLine_;
  std::vector<Junction> junctions_;
  double finest_[2] = {0.0, 0.0};
  double finestAtBoundary_[2] = {0.0, 0.0};  ///< the same for boxes where rho's enclosure holds 0
  std::set<std::pair<int, int>> edgeSet_;
  std::vector<std::vector<PieceId>> rep_;  ///< per group and piece: the first piece equal to it (itself if none)
};

// ------------------------------------------------------------------ diagram

std::shared_ptr<const VoronoiDiagram> VoronoiDiagram::build(std::shared_ptr<const constraints::MinMaxSet> set,
                                                            const VoronoiOptions& options) {
  if (!set) throw Error("VoronoiDiagram::build: null set");
  if (set->dimension() != 2 || set->numEqualities() != 0)
    throw Error("the simplified Voronoi diagram is built for two-dimensional configuration spaces without "
                "circle charts; this one has " + std::to_string(set->dimension()) + " coordinates and " +
                std::to_string(set->numEqualities()) + " chart equations");
  if (options.maxDepth < 1 || options.maxDepth > 24 || options.maxLevels < options.maxDepth || options.maxLevels > 26)
    throw Error("VoronoiOptions: maxDepth must lie in [1, 24] and maxLevels in [maxDepth, 26], got " +
                std::to_string(options.maxDepth) + " and " + std::to_string(options.maxLevels));
  if (options.boundaryDepth < 0 || options.boundaryDepth > 6)
    throw Error("VoronoiOptions: boundaryDepth must lie in [0, 6], got " + std::to_string(options.boundaryDepth));
  const auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<VoronoiDiagram> d(new VoronoiDiagram());
  d->set_ = std::move(set);
  d->options_ = options;
  VoronoiBuilder(*d, *d->set_, d->options_, d->nodes_, d->edges_, d->stats_).run();
  // Adjacency (kept for queries) and components (breadth-first).
  const int n = static_cast<int>(d->nodes_.size());
  d->incident_.assign(n, {});
  for (size_t k = 0; k < d->edges_.size(); ++k) {
    d->incident_[d->edges_[k].a].push_back(static_cast<int>(k));
    d->incident_[d->edges_[k].b].push_back(static_cast<int>(k));
  }
  d->component_.assign(n, -1);
  int comps = 0;
  for (int s = 0; s < n; ++s) {
    if (d->component_[s] >= 0) continue;
    std::vector<int> stack{s};
    d->component_[s] = comps;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int k : d->incident_[v])
        if (const int w = d->edges_[k].a == v ? d->edges_[k].b : d->edges_[k].a; d->component_[w] < 0) {
          d->component_[w] = comps;
          stack.push_back(w);
        }
    }
    ++comps;
  }
  d->stats_.nodes = n;
  d->stats_.edges = static_cast<int>(d->edges_.size());
  d->stats_.components = comps;
  d->stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

int VoronoiDiagram::numConstraintGroups() const { return set_->numGroups() + (options_.walls ? 4 : 0); }

double VoronoiDiagram::pieceValue(const PieceId& id, const double* x) const {
  const int ng = set_->numGroups();
  if (id.group < ng) return set_->pieceValue(id.group, id.piece, x);
  const int k = id.group - ng, axis = k / 2;
  const auto& b = set_->box()[axis];
  return k % 2 == 0 ? x[axis] - b.lo() : b.hi() - x[axis];
}

double VoronoiDiagram::rho(const double* x) const {
  double r = std::numeric_limits<double>::infinity();
  for (int g = 0; g < set_->numGroups(); ++g) {
    double m = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < set_->numLeaves(g); ++l) m = std::max(m, set_->value(g, l, x));
    r = std::min(r, m);
  }
  if (options_.walls)
    for (int k = 0; k < 4; ++k) r = std::min(r, pieceValue({set_->numGroups() + k, 0}, x));
  return r;
}

std::vector<PieceId> VoronoiDiagram::criticalPieces(const double* x, double tol) const {
  const double r = rho(x);
  std::vector<PieceId> out;
  const Interval pt[2] = {Interval(x[0]), Interval(x[1])};
  for (int g = 0; g < numConstraintGroups(); ++g) {
    if (g >= set_->numGroups()) {
      if (std::abs(pieceValue({g, 0}, x) - r) <= tol) out.push_back({g, 0});
      continue;
    }
    double m = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < set_->numLeaves(g); ++l) m = std::max(m, set_->value(g, l, x));
    if (std::abs(m - r) > tol) continue;
    for (int l = 0; l < set_->numLeaves(g); ++l) {
      const double lv = set_->value(g, l, x);
      if (std::abs(lv - m) > tol) continue;
      std::vector<int> ps;
      set_->candidatePieces(g, l, pt, ps);
      for (int p : ps)
        if (std::abs(set_->pieceValue(g, p, x) - lv) <= tol &&
            std::find(out.begin(), out.end(), PieceId{g, p}) == out.end())
          out.push_back({g, p});
    }
  }
  return out;
}

std::string VoronoiDiagram::pieceName(const PieceId& id) const {
  const int ng = set_->numGroups();
  if (id.group < 0) return "junction";
  if (id.group < ng) return set_->pieceName(id.group, id.piece);
  const int k = id.group - ng;
  return std::string("wall ") + (k % 2 == 0 ? "lower" : "upper") + " coordinate " + std::to_string(k / 2);
}

}  // namespace canny::voronoi

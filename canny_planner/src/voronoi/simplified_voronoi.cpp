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
#include "box_classifier.h"

namespace canny::voronoi {

using algebra::Interval;

namespace detail {

/// The quadtree over a two-dimensional box: classifies boxes, records arcs
/// and junctions.
class QuadtreeBuilder : public BoxClassifier {
public:
  using BoxClassifier::BoxClassifier;

  void run() {
    visit(0, 0, 0, allGroups());
    joinJunctions();
  }

private:
  struct Side {
    int axis;        ///< the coordinate held constant
    long line;       ///< its grid line
    long from, to;   ///< span along the other coordinate (grid indices)
  };

  std::vector<Interval> cellBox(long i, long j, int depth) const {
    const long w = n_ >> depth;
    return {Interval(gridLine(box_[0], i, n_), gridLine(box_[0], i + w, n_)),
            Interval(gridLine(box_[1], j, n_), gridLine(box_[1], j + w, n_))};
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
      double point[2];
      point[s.axis] = fixed;
      point[along] = t0;
      const Interval at = locate(a, c, point, along, t0, t1, s0);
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
      for (const auto& [at, id] : crossings_[std::make_tuple(axis, line, a.group, a.code(), b.group, b.code())])
        if (std::abs(at - x[1 - axis]) <= tol) return id;
    }
    const int id = addNode(x, VoronoiNode::Crossing);
    for (const auto& [axis, line] : keys) {
      crossings_[std::make_tuple(axis, line, a.group, a.code(), b.group, b.code())].emplace_back(x[1 - axis], id);
      onLine_[{axis, line}].emplace_back(x[1 - axis], id);
    }
    return id;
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
    bool convex = false;
    const int crit = criticalAt(a, c, at, groups, convex);
    if (crit == 0) {
      ++stats_.emptyBoxes;  // a tie of constraints that are not the closest ones
      return 0;
    }
    if (crit < 0) return -1;
    ++stats_.resolvedArcs;
    addEdge(crossingNode(cr[0], a, c), crossingNode(cr[1], a, c), a, c, convex, rhoLo);
    return 1;
  }

  void visit(long i, long j, int depth, const std::vector<int>& groups) {
    if (stop(depth)) return;
    const std::vector<Interval> box = cellBox(i, j, depth);
    double rhoLo = 0.0;
    std::vector<int> sub;
    const Step step = classify(
        box.data(), depth, groups,
        [&](const std::pair<PieceId, PieceId>& pair, double lo) {
          return resolveBox(pair.first, pair.second, box.data(), i, j, depth, groups, lo);
        },
        &rhoLo, sub);
    if (step == Step::Junction) junctions_.push_back({i, j, n_ >> depth, rhoLo});
    if (step != Step::Split) return;
    const long h = (n_ >> depth) / 2;
    visit(i, j, depth + 1, sub);
    visit(i + h, j, depth + 1, sub);
    visit(i, j + h, depth + 1, sub);
    visit(i + h, j + h, depth + 1, sub);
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
      const double x[2] = {gridLine(box_[0], 2 * jn.i + jn.w, 2 * n_), gridLine(box_[1], 2 * jn.j + jn.w, 2 * n_)};
      const int c = addNode(x, VoronoiNode::Junction);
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
          const int m = addNode(x, VoronoiNode::Junction);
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

  std::map<std::tuple<int, long, int, int, int, int>, std::vector<std::pair<double, int>>> crossings_;
  std::map<std::pair<int, long>, std::vector<std::pair<double, int>>> onLine_;
  std::vector<Junction> junctions_;
};

void buildQuadtree(const VoronoiDiagram& d, const constraints::MinMaxSet& s, const VoronoiOptions& o,
                   std::vector<VoronoiNode>& nodes, std::vector<VoronoiEdge>& edges, VoronoiStats& st) {
  QuadtreeBuilder(d, s, o, nodes, edges, st).run();
}

}  // namespace detail

// ------------------------------------------------------------------ diagram

std::shared_ptr<const VoronoiDiagram> VoronoiDiagram::build(std::shared_ptr<const constraints::MinMaxSet> set,
                                                            const VoronoiOptions& options) {
  if (!set) throw Error("VoronoiDiagram::build: null set");
  if (set->dimension() < 2 || set->dimension() > 3 || set->numEqualities() != 0)
    throw Error("the simplified Voronoi diagram is built for configuration spaces of two or three coordinates "
                "without circle charts; this one has " + std::to_string(set->dimension()) + " coordinates and " +
                std::to_string(set->numEqualities()) + " chart equations");
  VoronoiOptions opt = options;
  if (opt.maxDepth == 0) opt.maxDepth = set->dimension() == 2 ? 8 : 6;
  if (opt.maxDepth < 1 || opt.maxDepth > 24 || opt.maxLevels < opt.maxDepth || opt.maxLevels > 26)
    throw Error("VoronoiOptions: maxDepth must be 0 or lie in [1, 24] and maxLevels in [maxDepth, 26], got " +
                std::to_string(options.maxDepth) + " and " + std::to_string(options.maxLevels));
  if (opt.boundaryDepth == -1) opt.boundaryDepth = set->dimension() == 2 ? 2 : 0;
  if (opt.boundaryDepth < 0 || opt.boundaryDepth > 6)
    throw Error("VoronoiOptions: boundaryDepth must be -1 or lie in [0, 6], got " +
                std::to_string(options.boundaryDepth));
  const auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<VoronoiDiagram> d(new VoronoiDiagram());
  d->set_ = std::move(set);
  d->options_ = opt;
  if (d->set_->dimension() == 2) detail::buildQuadtree(*d, *d->set_, d->options_, d->nodes_, d->edges_, d->stats_);
  else detail::buildOctree(*d, *d->set_, d->options_, d->nodes_, d->edges_, d->stats_);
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

int VoronoiDiagram::numConstraintGroups() const { return set_->numGroups() + (options_.walls ? 2 * set_->dimension() : 0); }

double VoronoiDiagram::pieceValue(const PieceId& id, const double* x) const {
  const int ng = set_->numGroups();
  if (id.group < ng) return id.negated ? -set_->pieceValue(id.group, id.piece, x) : set_->pieceValue(id.group, id.piece, x);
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
    for (int k = 0; k < 2 * set_->dimension(); ++k) r = std::min(r, pieceValue({set_->numGroups() + k, 0}, x));
  return r;
}

std::vector<PieceId> VoronoiDiagram::criticalPieces(const double* x, double tol) const {
  const double r = rho(x);
  std::vector<PieceId> out;
  Interval pt[3];
  for (int k = 0; k < set_->dimension(); ++k) pt[k] = Interval(x[k]);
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
        for (const bool neg : {false, true}) {
          if (neg && !set_->pieceSigned(g, p)) continue;
          const PieceId id{g, p, neg};
          if (std::abs(pieceValue(id, x) - lv) <= tol && std::find(out.begin(), out.end(), id) == out.end())
            out.push_back(id);
        }
    }
  }
  return out;
}

std::string VoronoiDiagram::pieceName(const PieceId& id) const {
  const int ng = set_->numGroups();
  if (id.group < 0) return "junction";
  if (id.group < ng) return (id.negated ? "-(" + set_->pieceName(id.group, id.piece) + ")" : set_->pieceName(id.group, id.piece));
  const int k = id.group - ng;
  return std::string("wall ") + (k % 2 == 0 ? "lower" : "upper") + " coordinate " + std::to_string(k / 2);
}

}  // namespace canny::voronoi

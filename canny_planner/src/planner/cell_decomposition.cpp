#include "canny_planner/planner/cell_decomposition.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <optional>
#include <queue>
#include <sstream>

#include "canny_planner/algebra/error.h"
#include "canny_planner/roadmap/roadmap_graph.h"
#include "cell_refinement.h"

namespace canny::planner {

using algebra::Interval;

namespace {

namespace magic {
/// Nodes between two looks at the cancel flag.
constexpr long kCancelStride = 256;
constexpr const char* kHeader = "canny_cell_decomposition 1";
} // namespace magic

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

std::string hex64(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

} // namespace

const char* toString(CellQueryStatus s) {
  switch (s) {
    case CellQueryStatus::PathFound: return "PathFound";
    case CellQueryStatus::ProvenNoPath: return "ProvenNoPath";
    case CellQueryStatus::NotFound: return "NotFound";
  }
  return "?";
}

CellDecomposition::CellDecomposition() {
  static std::atomic<std::uint64_t> next{1};
  id_ = next++;
}

double CellDecomposition::coord(int axis, long k) const {
  return detail::gridCoord(set_->box()[axis], depth_, k);
}

void CellDecomposition::adopt(std::shared_ptr<const constraints::Constraints> problem,
                              std::shared_ptr<const constraints::MinMaxSet> set, const char* who) {
  if (!problem) {  // a set alone (buildSet)
    set_ = std::move(set);
    dim_ = set_->dimension();
    periodic_.assign(dim_, 0);
    for (int i = 0; i < dim_; ++i) periodic_[i] = set_->periodic(i);
    return;
  }
  if (!set) set = problem;
  chart_ = dynamic_cast<const constraints::ChartedSet*>(set.get());
  if (chart_ ? chart_->baseDimension() != problem->dimension()
             : set->dimension() != problem->dimension() || set->numEqualities() != problem->numEqualities())
    throw Error(std::string("CellDecomposition::") + who + ": the set does not have the problem's coordinates" +
                (chart_ ? " as its base" : ""));
  problem_ = std::move(problem);
  set_ = std::move(set);
  dim_ = set_->dimension();
  periodic_.assign(dim_, 0);
  for (int i = 0; i < dim_; ++i) periodic_[i] = set_->periodic(i);
}

std::vector<double> CellDecomposition::fromProblem(const std::vector<double>& q) const {
  return chart_ ? chart_->fromBase(q) : q;
}

std::vector<double> CellDecomposition::toProblem(const std::vector<double>& x) const {
  return chart_ ? chart_->toBase(x) : x;
}

std::vector<double> CellDecomposition::centre(int leaf) const {
  const Leaf& L = leaves_[leaf];
  std::vector<double> c(dim_);
  for (int i = 0; i < dim_; ++i) c[i] = 0.5 * (coord(i, L.lo[i]) + coord(i, L.lo[i] + L.size));
  return c;
}

std::shared_ptr<const CellDecomposition> CellDecomposition::build(
    std::shared_ptr<const constraints::Constraints> problem, const CellOptions& options,
    std::shared_ptr<const constraints::MinMaxSet> set) {
  if (!problem) throw Error("CellDecomposition::build: null problem");
  return construct(std::move(problem), options, std::move(set));
}

std::shared_ptr<const CellDecomposition> CellDecomposition::buildSet(std::shared_ptr<const constraints::MinMaxSet> set,
                                                                     const CellOptions& options) {
  if (!set) throw Error("CellDecomposition::buildSet: null set");
  return construct(nullptr, options, std::move(set));
}

int CellDecomposition::openComponent(const std::vector<double>& x) const {
  if (static_cast<int>(x.size()) != dim_) return -1;
  const int leaf = locate(x);
  return leaf < 0 ? -1 : openComp_[leaf];
}

std::shared_ptr<const CellDecomposition> CellDecomposition::construct(
    std::shared_ptr<const constraints::Constraints> problem, const CellOptions& options,
    std::shared_ptr<const constraints::MinMaxSet> set) {
  std::shared_ptr<CellDecomposition> cd(new CellDecomposition());
  cd->adopt(std::move(problem), std::move(set), "build");
  const int d = cd->dim_;
  if (d < 1 || d > 3)
    throw Error("CellDecomposition::build: configuration space of dimension " + std::to_string(d) +
                " (certified cell decomposition supports 1 to 3 coordinates; use the roadmap planner)");
  if (options.maxDepth < 1 || options.maxDepth > 12)
    throw Error("CellDecomposition::build: maxDepth " + std::to_string(options.maxDepth) + " outside [1, 12]");
  if (options.linkAttempts < 0 || options.linkAttempts > 1000)
    throw Error("CellDecomposition::build: linkAttempts " + std::to_string(options.linkAttempts) + " outside [0, 1000]");
  if (options.maxCells < 1000 || options.maxCells > 100000000)
    throw Error("CellDecomposition::build: maxCells " + std::to_string(options.maxCells) + " outside [1e3, 1e8]");
  const auto t0 = std::chrono::steady_clock::now();
  cd->depth_ = options.maxDepth;
  cd->linkAttempts_ = options.linkAttempts;
  const constraints::MinMaxSet& P = *cd->set_;
  const int nChildren = 1 << d;

  // Frontier of one level: node index, lower fine corner, groups still undecided.
  struct Pending {
    int node;
    int lo[3];
    int groupsBegin, groupsEnd;  // into pool
  };
  std::vector<int> pool, nextPool;
  std::vector<Pending> frontier, next;
  std::vector<Kind> nodeKind;  // per node, for leaves
  {
    std::vector<int> all;
    P.candidateGroups(P.box().data(), all);
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    pool = all;
    frontier.push_back({0, {0, 0, 0}, 0, static_cast<int>(pool.size())});
  }
  cd->nodes_.emplace_back();
  nodeKind.push_back(Undecided);
  long leafCount = 1;
  long processed = 0;
  bool cancelled = false;
  std::vector<Interval> box(d);
  std::vector<int> kept;
  detail::BoxScratch scratch;
  for (int level = 0; level <= options.maxDepth && !frontier.empty(); ++level) {
    if (options.progress)
      options.progress(static_cast<double>(level) / (options.maxDepth + 1),
                       "cell decomposition: level " + std::to_string(level) + ", " +
                           std::to_string(frontier.size()) + " boxes");
    const int size = 1 << (options.maxDepth - level);
    next.clear();
    nextPool.clear();
    for (const Pending& pn : frontier) {
      if (!cancelled && options.cancel && (++processed % magic::kCancelStride) == 0 && options.cancel->load())
        cancelled = true;
      if (cancelled) continue;  // stays undecided
      for (int i = 0; i < d; ++i)
        box[i] = Interval(cd->coord(i, pn.lo[i]), cd->coord(i, pn.lo[i] + size));
      const Kind kind = detail::classifyBox(P, box.data(), pool.data() + pn.groupsBegin,
                                            pn.groupsEnd - pn.groupsBegin, level > 0, kept, scratch);
      if (kind != Undecided) {
        nodeKind[pn.node] = kind;
        continue;
      }
      if (level == options.maxDepth || leafCount + nChildren - 1 > options.maxCells) continue;  // undecided
      const int first = static_cast<int>(cd->nodes_.size());
      cd->nodes_[pn.node].firstChild = first;
      leafCount += nChildren - 1;
      const int gb = static_cast<int>(nextPool.size());
      nextPool.insert(nextPool.end(), kept.begin(), kept.end());
      const int ge = static_cast<int>(nextPool.size());
      const int half = size / 2;
      for (int c = 0; c < nChildren; ++c) {
        cd->nodes_.emplace_back();
        nodeKind.push_back(Undecided);
        Pending ch{first + c, {pn.lo[0], pn.lo[1], pn.lo[2]}, gb, ge};
        for (int i = 0; i < d; ++i)
          if (c & (1 << i)) ch.lo[i] += half;
        next.push_back(ch);
      }
    }
    frontier.swap(next);
    pool.swap(nextPool);
  }
  // Leaves in node order.
  for (size_t n = 0; n < cd->nodes_.size(); ++n)
    if (cd->nodes_[n].firstChild < 0) {
      cd->nodes_[n].leaf = static_cast<int>(cd->leaves_.size());
      Leaf L;
      L.kind = nodeKind[n];
      cd->leaves_.push_back(L);
    }
  cd->stats_.cancelled = cancelled;
  if (options.progress) options.progress(0.95, "cell decomposition: adjacency and components");
  cd->finish();
  cd->stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.progress) options.progress(1.0, "cell decomposition: done");
  return cd;
}

int CellDecomposition::locateFine(const int* p) const {
  int n = 0;
  int level = 0;
  while (nodes_[n].firstChild >= 0) {
    int c = 0;
    for (int i = 0; i < dim_; ++i) c |= ((p[i] >> (depth_ - level - 1)) & 1) << i;
    n = nodes_[n].firstChild + c;
    ++level;
  }
  return nodes_[n].leaf;
}

void CellDecomposition::finish() {
  // Corners and sizes of the leaves by descending the tree (breadth first).
  {
    struct Item { int node, level, lo[3]; };
    std::vector<Item> stack{{0, 0, {0, 0, 0}}};
    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      const Node& nd = nodes_[it.node];
      const int size = 1 << (depth_ - it.level);
      if (nd.firstChild < 0) {
        Leaf& L = leaves_[nd.leaf];
        for (int i = 0; i < 3; ++i) L.lo[i] = it.lo[i];
        L.size = size;
        continue;
      }
      for (int c = 0; c < (1 << dim_); ++c) {
        Item ch{nd.firstChild + c, it.level + 1, {it.lo[0], it.lo[1], it.lo[2]}};
        for (int i = 0; i < dim_; ++i)
          if (c & (1 << i)) ch.lo[i] += size / 2;
        stack.push_back(ch);
      }
    }
  }
  const int nl = static_cast<int>(leaves_.size());
  stats_.freeCells = stats_.blockedCells = stats_.undecidedCells = 0;
  for (const Leaf& L : leaves_)
    (L.kind == Free ? stats_.freeCells : L.kind == Blocked ? stats_.blockedCells : stats_.undecidedCells)++;
  UnionFind freeUf(nl), openUf(nl);
  forEachTouchingPair([&](int a, int b, bool face) {
    openUf.unite(a, b);
    if (face && leaves_[a].kind == Free && leaves_[b].kind == Free) freeUf.unite(a, b);
  });
  freeComp_.assign(nl, -1);
  openComp_.assign(nl, -1);
  std::vector<int> freeLabel(nl, -1), openLabel(nl, -1);
  int nf = 0, no = 0;
  for (int a = 0; a < nl; ++a) {
    if (leaves_[a].kind == Blocked) continue;
    const int ro = openUf.find(a);
    if (openLabel[ro] < 0) openLabel[ro] = no++;
    openComp_[a] = openLabel[ro];
    if (leaves_[a].kind != Free) continue;
    const int rf = freeUf.find(a);
    if (freeLabel[rf] < 0) freeLabel[rf] = nf++;
    freeComp_[a] = freeLabel[rf];
  }
  stats_.freeComponents = nf;
  stats_.openComponents = no;
}

void CellDecomposition::forEachTouchingPair(const std::function<void(int, int, bool)>& f) const {
  // Every pair of intersecting leaves is found from the smaller one (or both when
  // equal): along an axis where the two overlap, the larger contains the
  // smaller's range, so the probe at the smaller's lower corner lies in it; where
  // they touch, the probe one unit beyond the smaller's face does (on a
  // periodic axis, beyond a face of the box is the first unit of the other).
  const int nl = static_cast<int>(leaves_.size());
  const int n = 1 << depth_;
  int nDirs = 1;
  for (int i = 0; i < dim_; ++i) nDirs *= 3;
  for (int a = 0; a < nl; ++a) {
    const Leaf& A = leaves_[a];
    if (A.kind == Blocked) continue;
    for (int code = 0; code < nDirs; ++code) {
      int p[3] = {0, 0, 0};
      int nonzero = 0, rest = code;
      bool inside = true;
      for (int i = 0; i < dim_; ++i) {
        const int delta = rest % 3 - 1;
        rest /= 3;
        if (delta != 0) ++nonzero;
        p[i] = delta < 0 ? A.lo[i] - 1 : delta > 0 ? A.lo[i] + A.size : A.lo[i];
        if (periodic_[i]) p[i] = (p[i] + n) % n;  // across the seam: the opposite face
        if (p[i] < 0 || p[i] >= n) inside = false;
      }
      if (nonzero == 0 || !inside) continue;
      const int b = locateFine(p);
      const Leaf& B = leaves_[b];
      if (B.size < A.size || B.kind == Blocked) continue;
      f(a, b, nonzero == 1);
    }
  }
}

std::shared_ptr<const CellDecomposition::WidthOrder> CellDecomposition::widthOrder(
    const std::function<double(const std::vector<double>&)>& score) const {
  auto order = std::make_shared<WidthOrder>();
  order->owner = id_;
  const int nl = static_cast<int>(leaves_.size());
  order->width.assign(nl, -HUGE_VAL);
  for (int k = 0; k < nl; ++k)
    if (leaves_[k].kind != Blocked) {
      const double v = score(centre(k));
      order->width[k] = std::isnan(v) ? -HUGE_VAL : v;  // a NaN would break the order
    }
  const std::vector<double>& w = order->width;
  forEachTouchingPair([&](int p, int q, bool) { order->pairs.push_back({p, q}); });
  auto key = [&](const std::array<int, 2>& e) { return std::min(w[e[0]], w[e[1]]); };
  std::sort(order->pairs.begin(), order->pairs.end(),
            [&](const std::array<int, 2>& x, const std::array<int, 2>& y) { return key(x) > key(y); });
  return order;
}

std::optional<std::vector<double>> CellDecomposition::widestPassage(
    const std::vector<double>& x0, const std::vector<double>& x1,
    const std::function<double(const std::vector<double>&)>& score, double endRadius) const {
  return widestPassage(x0, x1, *widthOrder(score), endRadius);
}

std::optional<std::vector<double>> CellDecomposition::widestPassage(const std::vector<double>& x0,
                                                                    const std::vector<double>& x1,
                                                                    const WidthOrder& order, double endRadius) const {
  if (order.owner != id_) throw Error("CellDecomposition::widestPassage: a width order of another decomposition");
  if (static_cast<int>(x0.size()) != dim_ || static_cast<int>(x1.size()) != dim_) return std::nullopt;
  const int a = locate(x0), b = locate(x1);
  if (a < 0 || b < 0 || a == b || openComp_[a] < 0 || openComp_[a] != openComp_[b]) return std::nullopt;
  // Kruskal's order on the touching pairs, widest first: the pair that first
  // joins the two leaves holds the least width of a widest chain. The end
  // leaves (those of x0 and x1, and those whose centre lies within endRadius
  // of either) count as infinitely wide, so the passage is never one of
  // them: their pairs take the other leaf's width, and go first where that
  // puts them.
  const std::vector<double>& w = order.width;
  std::vector<char> end(leaves_.size(), 0);
  end[a] = end[b] = 1;
  if (endRadius > 0.0)
    for (size_t k = 0; k < leaves_.size(); ++k) {
      if (openComp_[k] != openComp_[a]) continue;
      const std::vector<double> c = centre(static_cast<int>(k));
      double d0 = 0.0, d1 = 0.0;
      for (int i = 0; i < dim_; ++i) {
        d0 += (c[i] - x0[i]) * (c[i] - x0[i]);
        d1 += (c[i] - x1[i]) * (c[i] - x1[i]);
      }
      if (std::min(d0, d1) <= endRadius * endRadius) end[k] = 1;
    }
  auto isEnd = [&](int k) { return end[k] != 0; };
  auto width = [&](int p, int q) { return isEnd(p) ? (isEnd(q) ? HUGE_VAL : w[q]) : isEnd(q) ? w[p] : std::min(w[p], w[q]); };
  std::vector<std::array<int, 2>> ends;
  for (const auto& e : order.pairs)
    if (isEnd(e[0]) || isEnd(e[1])) ends.push_back(e);
  std::stable_sort(ends.begin(), ends.end(), [&](const std::array<int, 2>& x, const std::array<int, 2>& y) {
    return width(x[0], x[1]) > width(y[0], y[1]);
  });
  UnionFind uf(leaves_.size());
  size_t next = 0;  // into ends
  auto join = [&](const std::array<int, 2>& e) -> std::optional<std::optional<std::vector<double>>> {
    uf.unite(e[0], e[1]);
    if (uf.find(a) != uf.find(b)) return std::nullopt;
    if (isEnd(e[0]) && isEnd(e[1])) return std::optional<std::vector<double>>();  // the ends' leaves touch
    const int narrower = isEnd(e[0]) ? e[1] : isEnd(e[1]) ? e[0] : w[e[0]] <= w[e[1]] ? e[0] : e[1];
    return std::optional<std::vector<double>>(centre(narrower));
  };
  for (const auto& e : order.pairs) {
    if (isEnd(e[0]) || isEnd(e[1])) continue;
    const double here = std::min(w[e[0]], w[e[1]]);
    for (; next < ends.size() && width(ends[next][0], ends[next][1]) >= here; ++next)
      if (auto done = join(ends[next])) return *done;
    if (auto done = join(e)) return *done;
  }
  for (; next < ends.size(); ++next)
    if (auto done = join(ends[next])) return *done;
  return std::nullopt;
}

int CellDecomposition::locate(const std::vector<double>& x) const {
  int p[3] = {0, 0, 0};
  for (int i = 0; i < dim_; ++i) {
    const Interval& b = set_->box()[i];
    if (!(x[i] >= b.lo() && x[i] <= b.hi())) return -1;
    p[i] = detail::gridIndex(b, depth_, x[i]);
  }
  return locateFine(p);
}

CellQueryResult CellDecomposition::query(const std::vector<double>& startQ, const std::vector<double>& goalQ,
                                         const collision::PathChecker& checker,
                                         const CellQueryOptions& options, CellQueryWorkspace* workspace) const {
  if (!problem_) throw Error("CellDecomposition::query: a decomposition of a set alone (buildSet) has no problem");
  for (const auto* v : {&startQ, &goalQ}) {
    const char* what = v == &startQ ? "start" : "goal";
    if (static_cast<int>(v->size()) != problem_->dimension())
      throw Error(std::string("CellDecomposition::query: ") + what + " has " + std::to_string(v->size()) +
                  " coordinates, expected " + std::to_string(problem_->dimension()));
    for (double x : *v)
      if (!std::isfinite(x)) throw Error(std::string("CellDecomposition::query: non-finite ") + what + " coordinate");
  }
  CellQueryResult r = queryCells(startQ, goalQ, fromProblem(startQ), fromProblem(goalQ), checker, options, workspace);
  // Paths come back in problem coordinates; their ends exactly the query's.
  if (chart_ && r.path.size() >= 2) {
    for (auto& x : r.path) x = toProblem(x);
    r.path.front() = startQ;
    r.path.back() = goalQ;
  }
  return r;
}

CellQueryResult CellDecomposition::queryCells(const std::vector<double>& startQ, const std::vector<double>& goalQ,
                                              const std::vector<double>& start, const std::vector<double>& goal,
                                              const collision::PathChecker& checker, const CellQueryOptions& options,
                                              CellQueryWorkspace* workspace) const {
  CellQueryResult r;
  const int ls = locate(start), lg = locate(goal);
  if (ls < 0 || lg < 0) {
    r.reason = std::string(ls < 0 ? "start" : "goal") + " lies outside the configuration box";
    return r;
  }
  for (int which = 0; which < 2; ++which) {
    const constraints::Evaluation e = problem_->evaluate(which == 0 ? startQ : goalQ);
    if (!e.free) {
      r.reason = std::string(which == 0 ? "start" : "goal") + " configuration is in collision (rho = " +
                 std::to_string(e.rho) + ")";
      return r;
    }
  }
  if (openComp_[ls] < 0 || openComp_[lg] < 0) {
    // Cannot happen for free points (a blocked cell holds none); report rather than guess.
    r.reason = "a query point lies in a cell proven blocked (inconsistent with its evaluation)";
    return r;
  }
  if (openComp_[ls] != openComp_[lg]) {
    r.status = CellQueryStatus::ProvenNoPath;
    r.reason = "start and goal lie in different components of the non-blocked cells (" +
               std::to_string(stats_.openComponents) + " components); every free configuration lies in them";
    return r;
  }
  if (set_->numEqualities() > 0) {
    r.reason = "cell paths need a chart without equalities (circle or quaternion coordinates present)";
    return r;
  }
  if (ls == lg && leaves_[ls].kind == Free) {
    r.status = CellQueryStatus::PathFound;
    r.reason = "start and goal in one free cell";
    r.path = {start, goal};
    return r;
  }
  const bool startFree = leaves_[ls].kind == Free, goalFree = leaves_[lg].kind == Free;
  if (!startFree || !goalFree) {
    if (checker.certifiedFreeCoordinates(startQ, goalQ)) {
      r.status = CellQueryStatus::PathFound;
      r.reason = "direct segment certified by the exact path checker";
      r.path = {start, goal};
      return r;
    }
  }
  if (!workspace) return detail::CellRefiner(*this, options).search(start, goal, checker);
  std::lock_guard<std::mutex> lock(workspace->mutex_);
  if (!workspace->refiner_ || workspace->owner_ != id_ || workspace->refiner_->cells() > workspace->maxCells_ ||
      !workspace->refiner_->sameOptions(options)) {
    workspace->refiner_ = std::make_unique<detail::CellRefiner>(*this, options);
    workspace->owner_ = id_;
  }
  return workspace->refiner_->search(start, goal, checker, options);
}

CellQueryWorkspace::CellQueryWorkspace(long maxCells) : maxCells_(maxCells) {}
CellQueryWorkspace::~CellQueryWorkspace() = default;

long CellQueryWorkspace::cells() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return refiner_ ? refiner_->cells() : 0;
}

std::string CellDecomposition::serialize() const {
  if (!problem_) throw Error("CellDecomposition::serialize: a decomposition of a set alone (buildSet) has no problem");
  std::ostringstream os;
  os << magic::kHeader << "\n";
  os << "hash " << problem_->contentHash() << "\n";
  os << "dim " << dim_ << " depth " << depth_ << " link_attempts " << linkAttempts_ << "\n";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", stats_.seconds);
  os << "seconds " << buf << " cancelled " << (stats_.cancelled ? 1 : 0) << "\n";
  os << "nodes " << nodes_.size() << "\n";
  // One character per node in breadth-first order: S split, 0/1/2 leaf kind.
  std::string codes(nodes_.size(), 'S');
  for (size_t n = 0; n < nodes_.size(); ++n)
    if (nodes_[n].firstChild < 0) codes[n] = static_cast<char>('0' + leaves_[nodes_[n].leaf].kind);
  for (size_t i = 0; i < codes.size(); i += 100) os << codes.substr(i, 100) << "\n";
  std::string body = os.str();
  return body + "checksum " + hex64(roadmap::fnv1a(body)) + "\n";
}

std::shared_ptr<const CellDecomposition> CellDecomposition::deserialize(
    const std::string& text, std::shared_ptr<const constraints::Constraints> problem,
    std::shared_ptr<const constraints::MinMaxSet> set) {
  if (!problem) throw Error("CellDecomposition::deserialize: null problem");
  const size_t pos = text.rfind("checksum ");
  if (pos == std::string::npos || (pos > 0 && text[pos - 1] != '\n'))
    throw Error("CellDecomposition::deserialize: no checksum line");
  const std::string body = text.substr(0, pos);
  std::string sum = text.substr(pos + 9);
  while (!sum.empty() && (sum.back() == '\n' || sum.back() == '\r')) sum.pop_back();
  if (sum != hex64(roadmap::fnv1a(body)))
    throw Error("CellDecomposition::deserialize: checksum mismatch (corrupt cell decomposition)");
  std::istringstream is(body);
  std::string line, key, hash;
  std::getline(is, line);
  if (line != magic::kHeader) throw Error("CellDecomposition::deserialize: unknown header '" + line + "'");
  std::shared_ptr<CellDecomposition> cd(new CellDecomposition());
  cd->adopt(problem, std::move(set), "deserialize");
  const int setDim = cd->dim_;
  size_t nNodes = 0;
  int cancelled = 0;
  std::string k1, k2, k3;
  if (!(is >> key >> hash) || key != "hash") throw Error("CellDecomposition::deserialize: missing hash");
  if (hash != problem->contentHash())
    throw Error("CellDecomposition::deserialize: problem hash mismatch (file " + hash + ", problem " +
                problem->contentHash() + ")");
  if (!(is >> k1 >> cd->dim_ >> k2 >> cd->depth_ >> k3 >> cd->linkAttempts_) || k1 != "dim" || k2 != "depth")
    throw Error("CellDecomposition::deserialize: bad dimension line");
  if (!(is >> k1 >> cd->stats_.seconds >> k2 >> cancelled) || k1 != "seconds")
    throw Error("CellDecomposition::deserialize: bad statistics line");
  if (!(is >> k1 >> nNodes) || k1 != "nodes") throw Error("CellDecomposition::deserialize: bad node count");
  if (cd->dim_ != setDim || cd->depth_ < 1 || cd->depth_ > 12)
    throw Error("CellDecomposition::deserialize: dimension or depth does not fit the problem");
  std::string codes, chunk;
  while (is >> chunk) codes += chunk;
  if (codes.size() != nNodes || nNodes == 0) throw Error("CellDecomposition::deserialize: node count mismatch");
  cd->stats_.cancelled = cancelled != 0;
  const int nChildren = 1 << cd->dim_;
  cd->nodes_.resize(nNodes);
  size_t nextFree = 1;
  for (size_t n = 0; n < nNodes; ++n) {
    const char c = codes[n];
    if (c == 'S') {
      if (nextFree + nChildren > nNodes) throw Error("CellDecomposition::deserialize: truncated tree");
      cd->nodes_[n].firstChild = static_cast<int>(nextFree);
      nextFree += nChildren;
    } else if (c >= '0' && c <= '2') {
      cd->nodes_[n].leaf = static_cast<int>(cd->leaves_.size());
      Leaf L;
      L.kind = static_cast<Kind>(c - '0');
      cd->leaves_.push_back(L);
    } else {
      throw Error(std::string("CellDecomposition::deserialize: bad node code '") + c + "'");
    }
  }
  if (nextFree != nNodes) throw Error("CellDecomposition::deserialize: tree does not use every node");
  cd->finish();
  return cd;
}

void CellDecomposition::forEachCell(
    const std::function<void(const std::vector<double>&, const std::vector<double>&, int)>& f) const {
  std::vector<double> lo(dim_), hi(dim_);
  for (const Leaf& L : leaves_) {
    for (int i = 0; i < dim_; ++i) {
      lo[i] = coord(i, L.lo[i]);
      hi[i] = coord(i, L.lo[i] + L.size);
    }
    f(lo, hi, L.kind);
  }
}

} // namespace canny::planner

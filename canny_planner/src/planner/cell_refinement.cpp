#include "cell_refinement.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <queue>
#include <string>

namespace canny::planner::detail {

using algebra::Interval;
using Kind = CellDecomposition::Kind;

namespace {

namespace magic {
/// Units of 2^-kMaxDepth must fit an int with room for lo + size.
constexpr int kMaxDepth = 20;
/// Entering an undecided cell costs this many times its length, plus one for
/// every level it lies below the built depth, so channels prefer cells
/// already proven free and stay off the thin undecided band along the
/// C-obstacle boundary, which refinement narrows but never clears.
constexpr double kUndecidedCost = 2.0;
/// ... and this many times that again when rho <= 0 at its centre (in
/// floating point: it only steers). Such a cell mostly lies across a wall;
/// without this the channel crossed walls round after round, each crossing
/// refined away before the search went round (measured with `make bench`'s
/// queries within 1 s: the SE(2) bug trap 28 of 37 feasible instead of 37,
/// median 0.35 s instead of 0.006 s; planar_3r_narrow 43 of 50 instead of
/// 50; factors 10 and 100 less good; docs/cell_decomposition.md).
constexpr double kBlockedCentreCost = 30.0;
/// Search steps between looks at the clock and the cancel flag.
constexpr int kClockStride = 128;
/// Free cells gathered around a point before the nearest are tried as links.
constexpr int kLinkCandidates = 96;
constexpr int kLinkVisits = 4000;
/// Widest box (relative to the space, per coordinate) bounded by centred forms too.
constexpr double kCentredWidth = 0.25;
/// A round of the query refinement splits the channel's undecided cells of
/// at least 1/kSplitLevels of the largest one's edge (two levels).
constexpr int kSplitLevels = 4;
/// Rounds over which the amortized split grows to its full size (measured:
/// the SE(2) maze's sealed room proven in 8 s instead of 11 without the
/// ramp's delay costing planar_3r_narrow's median query; docs/cell_decomposition.md).
constexpr double kAmortizeRounds = 128;
} // namespace magic

/// Whether [alo, alo + asize] and [blo, blo + bsize] (grid units of an axis
/// of n units) meet, across the seam too when the axis is periodic.
bool axisMeets(int alo, int asize, int blo, int bsize, int n, bool periodic) {
  if (alo <= blo + bsize && blo <= alo + asize) return true;
  return periodic && ((alo == 0 && blo + bsize == n) || (blo == 0 && alo + asize == n));
}

void drop(std::vector<int>& list, int c) {
  const auto it = std::find(list.begin(), list.end(), c);
  if (it != list.end()) list.erase(it);
}

} // namespace

double gridCoord(const Interval& b, int depth, long k) {
  if (k <= 0) return b.lo();
  if (k >= (1L << depth)) return b.hi();
  return std::min(b.lo() + (b.hi() - b.lo()) * std::ldexp(static_cast<double>(k), -depth), b.hi());
}

int gridIndex(const Interval& b, int depth, double x) {
  const long n = 1L << depth;
  long k = static_cast<long>(std::floor((x - b.lo()) / (b.hi() - b.lo()) * static_cast<double>(n)));
  k = std::clamp(k, 0L, n - 1);
  // Correct the rounding so that gridCoord(k) <= x <= gridCoord(k + 1) holds exactly.
  while (k > 0 && gridCoord(b, depth, k) > x) --k;
  while (k < n - 1 && gridCoord(b, depth, k + 1) < x) ++k;
  return static_cast<int>(k);
}

void candidateGroupSet(const constraints::MinMaxSet& P, const Interval* box, std::vector<int>& out) {
  P.candidateGroups(box, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

Kind classifyBox(const constraints::MinMaxSet& P, const Interval* box, const int* groups, int n, bool filter,
                 std::vector<int>& kept, BoxScratch& scratch) {
  kept.clear();
  for (int k = 0; k < P.numEqualities(); ++k)
    if (!P.equalityBound(k, box).containsZero()) return CellDecomposition::Blocked;
  std::vector<int>& cand = scratch.candidates;
  cand.clear();
  if (filter && n > 0) {
    P.candidateGroups(box, cand);
    std::sort(cand.begin(), cand.end());
  }
  // The centred form of a pair's leaves about the box's midpoint, made when
  // the natural enclosure leaves a pair undecided: on small boxes it is the
  // tighter one (its width shrinks with the box at the rate of the gradient,
  // where the natural enclosure's dependency grows along the kinematic
  // chain), so cells along the C-obstacle boundary are decided levels sooner.
  // Only on boxes at most a quarter of the space wide per coordinate: on
  // wider ones it seldom decides what the natural enclosure did not, and
  // costs as much again.
  std::unique_ptr<constraints::OwnMappedBox> centred;
  int small = -1;  // whether the box is that narrow, once asked
  auto isSmall = [&] {
    if (small < 0) {
      double relative = 0.0;
      for (int i = 0; i < P.dimension(); ++i) relative = std::max(relative, box[i].width() / P.box()[i].width());
      small = relative <= magic::kCentredWidth;
    }
    return small == 1;
  };
  for (int gi = 0; gi < n; ++gi) {
    const int g = groups[gi];
    if (filter && !std::binary_search(cand.begin(), cand.end(), g)) continue;
    const int leaves = P.numLeaves(g);
    scratch.bounds.resize(leaves);
    P.groupBounds(g, box, scratch.bounds.data());
    auto decide = [&] {  // 1: some leaf > 0 (free); -1: every leaf < 0 (blocked); 0: undecided
      double maxLo = -HUGE_VAL, maxHi = -HUGE_VAL;
      for (const Interval& b : scratch.bounds) {
        maxLo = std::max(maxLo, b.lo());
        maxHi = std::max(maxHi, b.hi());
      }
      return maxHi < 0.0 ? -1 : maxLo > 0.0 ? 1 : 0;
    };
    int sign = decide();
    if (sign == 0 && isSmall()) {
      if (!centred) centred = std::make_unique<constraints::OwnMappedBox>(box, P.dimension());
      scratch.centred.resize(leaves);
      P.groupBoundsMapped(g, centred->box, scratch.centred.data());
      for (int l = 0; l < leaves; ++l) {  // both enclose the leaf's range, so they meet
        const Interval both = algebra::intersect(scratch.bounds[l], scratch.centred[l]);
        if (!both.isEmpty()) scratch.bounds[l] = both;
      }
      sign = decide();
    }
    if (sign == 0 && P.provenOverlap(g, box)) sign = -1;  // a witness where the leaves' bounds are too wide
    if (sign < 0) return CellDecomposition::Blocked;  // this pair collides everywhere in the box
    if (sign == 0) kept.push_back(g);                 // undecided pair
  }
  return kept.empty() ? CellDecomposition::Free : CellDecomposition::Undecided;
}

CellRefiner::CellRefiner(const CellDecomposition& cd, const CellQueryOptions& options)
    : cd_(cd), set_(cd.set_ ? *cd.set_ : *cd.problem_), opt_(options), dim_(cd.dim_) {
  shift_ = std::clamp(options.refineLevels, 0, magic::kMaxDepth - cd.depth_);
  depth_ = cd.depth_ + shift_;
  Cell root;
  root.size = 1 << depth_;
  root.built = 0;
  if (cd.nodes_[0].firstChild < 0) root.kind = cd.leaves_[cd.nodes_[0].leaf].kind;
  setCentre(root);
  cells_.push_back(root);
}

bool CellRefiner::isLeaf(int c) const {
  const Cell& x = cells_[c];
  return x.firstChild < 0 && !(x.built >= 0 && cd_.nodes_[x.built].firstChild >= 0);
}

bool CellRefiner::splittable(int c) const { return cells_[c].kind == CellDecomposition::Undecided && cells_[c].size > 1; }

CellRefiner::Cell CellRefiner::child(const Cell& parent, int k) const {
  // Child k has the upper half along axis i when bit i of k is set (the build's order).
  Cell ch;
  const int half = parent.size / 2;
  for (int i = 0; i < dim_; ++i) ch.lo[i] = parent.lo[i] + ((k >> i) & 1 ? half : 0);
  ch.size = half;
  setCentre(ch);
  return ch;
}

void CellRefiner::setCentre(Cell& x) const {
  for (int i = 0; i < dim_; ++i) x.mid[i] = 0.5 * (coord(i, x.lo[i]) + coord(i, x.lo[i] + x.size));
}

void CellRefiner::materialize(int c) {
  const Cell parent = cells_[c];
  const int first = static_cast<int>(cells_.size());
  for (int k = 0; k < (1 << dim_); ++k) {
    Cell ch = child(parent, k);
    ch.built = cd_.nodes_[parent.built].firstChild + k;
    if (cd_.nodes_[ch.built].firstChild < 0) ch.kind = cd_.leaves_[cd_.nodes_[ch.built].leaf].kind;
    if (ch.kind == CellDecomposition::Undecided) ch.midBlocked = !(set_.rhoAt(ch.mid) > 0.0);
    cells_.push_back(ch);
  }
  cells_[c].firstChild = first;
}

double CellRefiner::coord(int axis, long k) const { return gridCoord(cd_.box()[axis], depth_, k); }

double CellRefiner::gap(const double* a, const double* b) const {
  double s = 0.0;
  for (int i = 0; i < dim_; ++i) {
    double d = std::fabs(a[i] - b[i]);
    if (cd_.periodic_[i]) d = std::min(d, cd_.box()[i].width() - d);  // the other way round
    s += d * d;
  }
  return std::sqrt(s);
}

std::vector<Interval> CellRefiner::box(int c) const {
  std::vector<Interval> b(dim_);
  for (int i = 0; i < dim_; ++i)
    b[i] = Interval(coord(i, cells_[c].lo[i]), coord(i, cells_[c].lo[i] + cells_[c].size));
  return b;
}

std::vector<double> CellRefiner::centre(int c) const {
  return std::vector<double>(cells_[c].mid, cells_[c].mid + dim_);
}

std::vector<double> CellRefiner::meeting(int a, int b, std::vector<double>* inB) const {
  const Cell &A = cells_[a], &B = cells_[b];
  const int n = 1 << depth_;
  std::vector<double> x(dim_);
  if (inB) inB->resize(dim_);
  for (int i = 0; i < dim_; ++i) {
    const int lo = std::max(A.lo[i], B.lo[i]);
    const int hi = std::min(A.lo[i] + A.size, B.lo[i] + B.size);
    if (lo <= hi) {
      x[i] = lo == hi ? coord(i, lo) : 0.5 * (coord(i, lo) + coord(i, hi));
      if (inB) (*inB)[i] = x[i];
      continue;
    }
    // They meet across the seam of a periodic axis: A's face there, B's the other.
    const bool low = A.lo[i] == 0;
    x[i] = coord(i, low ? 0 : n);
    if (inB) (*inB)[i] = coord(i, low ? n : 0);
  }
  return x;
}

bool CellRefiner::overBudget() const {
  if (classified_ > opt_.maxRefineCells) return true;
  if (opt_.cancel && opt_.cancel->load()) return true;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() > opt_.maxSeconds;
}

bool CellRefiner::split(int c) {
  if (overBudget()) return false;
  std::vector<int> kept;
  if (!cells_[c].groupsKnown) {
    // A built leaf: its undecided groups were not kept, so classify it once more.
    const std::vector<Interval> b = box(c);
    std::vector<int> all;
    candidateGroupSet(set_, b.data(), all);
    const Kind k = classifyBox(set_, b.data(), all.data(), static_cast<int>(all.size()), false, kept, scratch_);
    ++classified_;
    cells_[c].groupsBegin = static_cast<int>(pool_.size());
    pool_.insert(pool_.end(), kept.begin(), kept.end());
    cells_[c].groupsEnd = static_cast<int>(pool_.size());
    cells_[c].groupsKnown = true;
    if (k != CellDecomposition::Undecided) {  // a leaf the build left unclassified (cancelled)
      if (k == CellDecomposition::Blocked) {
        // Lists hold non-blocked leaves only: c leaves those of its neighbours.
        const std::vector<int> around = neighbours(c);
        for (int n : around)
          if (adjKnown_[n]) drop(adj_[n], c);
        forget(c);
      }
      cells_[c].kind = k;
      return true;
    }
  }
  // The parent's neighbours, taken before it stops being a leaf: those of its
  // children are among them and the children themselves.
  const std::vector<int> around = neighbours(c);
  const Cell parent = cells_[c];
  const std::vector<int> groups(pool_.begin() + parent.groupsBegin, pool_.begin() + parent.groupsEnd);
  const int first = static_cast<int>(cells_.size());
  for (int k = 0; k < (1 << dim_); ++k) {
    cells_.push_back(child(parent, k));
    const int id = static_cast<int>(cells_.size()) - 1;
    const std::vector<Interval> b = box(id);
    const Kind kind = classifyBox(set_, b.data(), groups.data(), static_cast<int>(groups.size()), true, kept, scratch_);
    ++classified_;
    cells_[id].kind = kind;
    if (kind == CellDecomposition::Undecided)
      cells_[id].midBlocked = !(centreValue(cells_[id], kept.data(), static_cast<int>(kept.size())) > 0.0);
    cells_[id].groupsBegin = static_cast<int>(pool_.size());
    pool_.insert(pool_.end(), kept.begin(), kept.end());
    cells_[id].groupsEnd = static_cast<int>(pool_.size());
    cells_[id].groupsKnown = true;
  }
  cells_[c].firstChild = first;
  ensureSlots();
  const int last = first + (1 << dim_);
  for (int id = first; id < last; ++id) {
    if (cells_[id].kind == CellDecomposition::Blocked) continue;
    std::vector<int>& list = adj_[id];
    for (int n : around)
      if (meets(n, id)) list.push_back(n);
    for (int sib = first; sib < last; ++sib)  // siblings share at least the parent's centre
      if (sib != id && cells_[sib].kind != CellDecomposition::Blocked) list.push_back(sib);
    adjKnown_[id] = 1;
  }
  for (int n : around) {
    if (!adjKnown_[n]) continue;
    std::vector<int>& list = adj_[n];
    drop(list, c);
    for (int id = first; id < last; ++id)
      if (cells_[id].kind != CellDecomposition::Blocked && meets(n, id)) list.push_back(id);
  }
  forget(c);
  return true;
}

std::string CellRefiner::checkNeighbourLists() {
  std::vector<int> walked, kept;
  for (int c = 0; c < static_cast<int>(adjKnown_.size()); ++c) {
    if (!adjKnown_[c]) continue;
    if (!isLeaf(c) || cells_[c].kind == CellDecomposition::Blocked)
      return "cell " + std::to_string(c) + " keeps a list but is not a non-blocked leaf";
    touching(c, walked);
    kept = adj_[c];
    std::sort(walked.begin(), walked.end());
    std::sort(kept.begin(), kept.end());
    if (walked != kept)
      return "cell " + std::to_string(c) + ": " + std::to_string(kept.size()) + " kept neighbours, " +
             std::to_string(walked.size()) + " by the walk";
  }
  return "";
}

long CellRefiner::listedLeaves() const { return std::count(adjKnown_.begin(), adjKnown_.end(), 1); }

bool CellRefiner::meets(int a, int b) const {
  const Cell &A = cells_[a], &B = cells_[b];
  for (int i = 0; i < dim_; ++i)
    if (!axisMeets(A.lo[i], A.size, B.lo[i], B.size, 1 << depth_, cd_.periodic_[i])) return false;
  return true;
}

void CellRefiner::ensureSlots() {
  if (adj_.size() < cells_.size()) {
    adj_.resize(cells_.size());
    adjKnown_.resize(cells_.size(), 0);
  }
}

void CellRefiner::forget(int c) {
  std::vector<int>().swap(adj_[c]);
  adjKnown_[c] = 0;
}

const std::vector<int>& CellRefiner::neighbours(int c) {
  ensureSlots();
  if (!adjKnown_[c]) {
    std::vector<int> found;
    touching(c, found);  // may materialize built nodes
    ensureSlots();
    adj_[c] = std::move(found);
    adjKnown_[c] = 1;
  }
  return adj_[c];
}

int CellRefiner::leafAt(const std::vector<double>& x) {
  int p[3] = {0, 0, 0};
  for (int i = 0; i < dim_; ++i) p[i] = gridIndex(cd_.box()[i], depth_, x[i]);
  int c = 0;
  while (!isLeaf(c)) {
    if (cells_[c].firstChild < 0) materialize(c);
    const Cell& x0 = cells_[c];
    int k = 0;
    for (int i = 0; i < dim_; ++i)
      if (p[i] - x0.lo[i] >= x0.size / 2) k |= 1 << i;
    c = x0.firstChild + k;
  }
  return c;
}

void CellRefiner::touching(int c, std::vector<int>& out) {
  out.clear();
  int lo[3], hi[3];
  for (int i = 0; i < dim_; ++i) {
    lo[i] = cells_[c].lo[i];
    hi[i] = lo[i] + cells_[c].size;
  }
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    bool meets = true;
    for (int i = 0; i < dim_ && meets; ++i)
      meets = axisMeets(lo[i], hi[i] - lo[i], cells_[n].lo[i], cells_[n].size, 1 << depth_, cd_.periodic_[i]);
    if (!meets) continue;
    if (isLeaf(n)) {
      if (n != c && cells_[n].kind != CellDecomposition::Blocked) out.push_back(n);
      continue;
    }
    if (cells_[n].firstChild < 0) materialize(n);
    for (int k = 0; k < (1 << dim_); ++k) stack.push_back(cells_[n].firstChild + k);
  }
}

std::vector<int> CellRefiner::channel(int s, int g, const std::vector<double>& goal) {
  std::vector<double> cost;
  std::vector<int> prev;
  std::vector<char> closed;
  auto grow = [&] {
    if (cost.size() < cells_.size()) {
      cost.resize(cells_.size(), HUGE_VAL);
      prev.resize(cells_.size(), -1);
      closed.resize(cells_.size(), 0);
    }
  };
  grow();
  using QE = std::pair<double, int>;
  std::priority_queue<QE, std::vector<QE>, std::greater<QE>> open;
  cost[s] = 0.0;
  open.emplace(gap(cells_[s].mid, goal.data()), s);
  int steps = 0;
  while (!open.empty()) {
    const int a = open.top().second;
    open.pop();
    if (closed[a]) continue;
    closed[a] = 1;
    if (a == g) break;
    if (++steps % magic::kClockStride == 0 && overBudget()) return {};
    // A reference: nothing below lists neighbours (which may grow adj_).
    const std::vector<int>& next = neighbours(a);
    grow();
    const double* ca = cells_[a].mid;
    for (int b : next) {
      const bool undecided = cells_[b].kind == CellDecomposition::Undecided;
      if (closed[b] || (undecided && !splittable(b))) continue;
      const double* cb = cells_[b].mid;
      const double nc = cost[a] + gap(ca, cb) * (undecided ? undecidedCost(b) : 1.0);
      if (nc < cost[b]) {
        cost[b] = nc;
        prev[b] = a;
        open.emplace(nc + gap(cb, goal.data()), b);
      }
    }
  }
  if (!(cost[g] < HUGE_VAL)) return {};
  std::vector<int> path;
  for (int a = g; a >= 0; a = prev[a]) path.push_back(a);
  std::reverse(path.begin(), path.end());
  return path;
}

double CellRefiner::centreValue(const Cell& x, const int* groups, int count) const {
  double rho = HUGE_VAL;
  for (int k = 0; k < count; ++k) {
    const int g = groups[k];
    double best = -HUGE_VAL;
    for (int l = 0; l < set_.numLeaves(g) && !(best > rho); ++l) best = std::max(best, set_.value(g, l, x.mid));
    rho = std::min(rho, best);
  }
  return rho;
}

double CellRefiner::undecidedCost(int c) const {
  int level = depth_;
  for (int size = cells_[c].size; size > 1; size >>= 1) --level;
  return (magic::kUndecidedCost + std::max(0, level - cd_.depth_)) *
         (cells_[c].midBlocked ? magic::kBlockedCentreCost : 1.0);
}

bool CellRefiner::connected(int s, int g) {
  // A proof: not cut by the budget, only by the cancel flag (then "connected", proving nothing).
  std::vector<char> seen(cells_.size(), 0);
  std::vector<int> todo{s};
  seen[s] = 1;
  int steps = 0;
  while (!todo.empty()) {
    const int a = todo.back();
    todo.pop_back();
    if (a == g) return true;
    if (++steps % magic::kClockStride == 0 && opt_.cancel && opt_.cancel->load()) return true;
    const std::vector<int>& next = neighbours(a);
    if (seen.size() < cells_.size()) seen.resize(cells_.size(), 0);
    for (int b : next)
      if (!seen[b]) {
        seen[b] = 1;
        todo.push_back(b);
      }
  }
  return false;
}

int CellRefiner::link(const std::vector<double>& x, int c, const collision::PathChecker& checker) {
  // Free cells around c, nearest first, each tried with one exact segment check.
  std::vector<std::pair<double, int>> found;
  std::vector<char> seen(cells_.size(), 0);
  std::vector<int> todo{c};
  seen[c] = 1;
  for (size_t head = 0; head < todo.size() && static_cast<int>(head) < magic::kLinkVisits &&
                        static_cast<int>(found.size()) < magic::kLinkCandidates; ++head) {
    const std::vector<int>& next = neighbours(todo[head]);
    if (seen.size() < cells_.size()) seen.resize(cells_.size(), 0);
    for (int b : next) {
      if (seen[b]) continue;
      seen[b] = 1;
      todo.push_back(b);
      if (cells_[b].kind == CellDecomposition::Free) found.emplace_back(gap(x.data(), cells_[b].mid), b);
    }
  }
  std::sort(found.begin(), found.end());
  int attempts = 0;
  for (const auto& f : found) {
    if (attempts++ >= cd_.linkAttempts_) break;
    if (checker.certifiedFreeCoordinates(cd_.toProblem(x), cd_.toProblem(centre(f.second)))) return f.second;
  }
  return -1;
}

bool CellRefiner::sameOptions(const CellQueryOptions& options) const {
  return std::clamp(options.refineLevels, 0, magic::kMaxDepth - cd_.depth_) == shift_;
}

CellQueryResult CellRefiner::search(const std::vector<double>& start, const std::vector<double>& goal,
                                    const collision::PathChecker& checker, const CellQueryOptions* options) {
  if (options) opt_ = *options;
  t0_ = std::chrono::steady_clock::now();
  classified_ = 0;
  CellQueryResult r;
  auto spent = [&] {
    r.reason = "refinement budget spent (" + std::to_string(classified_) + " boxes classified, " +
               std::to_string(cells_.size()) + " cells) before a free channel was found";
    return r;
  };
  // The cell of a query point, refined until free or at the finest resolution.
  auto settle = [&](const std::vector<double>& x) {
    int c = leafAt(x);
    while (splittable(c) && split(c)) c = leafAt(x);
    return c;
  };
  int sFree = -1, gFree = -1;
  for (int round = 0;; ++round) {
    const int s = settle(start), g = settle(goal);
    if (cells_[s].kind == CellDecomposition::Blocked || cells_[g].kind == CellDecomposition::Blocked) {
      r.reason = "a query point lies in a cell proven blocked (inconsistent with its evaluation)";
      return r;
    }
    if (overBudget()) return spent();
    // Points whose cells stay undecided at the finest resolution are linked by an exact segment.
    // (Free cells are never split, so a link found in one round holds in the next.)
    const bool linkedS = cells_[s].kind != CellDecomposition::Free;
    const bool linkedG = cells_[g].kind != CellDecomposition::Free;
    if (!linkedS) sFree = s;
    else if (sFree < 0) sFree = link(start, s, checker);
    if (!linkedG) gFree = g;
    else if (gFree < 0) gFree = link(goal, g, checker);
    if (sFree < 0 || gFree < 0) {
      if (!connected(s, g)) {
        r.status = CellQueryStatus::ProvenNoPath;
        r.reason = "start and goal lie in different components of the non-blocked cells (refined to 2^-" +
                   std::to_string(depth_) + " of the box)";
        return r;
      }
      r.reason = std::string(sFree < 0 ? "start" : "goal") + " lies in a cell undecided at the finest resolution (2^-" +
                 std::to_string(depth_) + ") and no certified link to a free cell was found in " +
                 std::to_string(cd_.linkAttempts_) + " attempts";
      return r;
    }
    const auto tSearch = std::chrono::steady_clock::now();
    const std::vector<int> ch = channel(sFree, gFree, goal);
    const double searchSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tSearch).count();
    if (ch.empty()) {
      if (overBudget()) return spent();
      if (!connected(s, g)) {
        r.status = CellQueryStatus::ProvenNoPath;
        r.reason = "start and goal lie in different components of the non-blocked cells (refined to 2^-" +
                   std::to_string(depth_) + " of the box, " + std::to_string(classified_) + " boxes classified)";
        return r;
      }
      r.reason = "start and goal are connected only through cells undecided at the finest resolution (2^-" +
                 std::to_string(depth_) + " of the box)";
      return r;
    }
    // The undecided cells of the channel within two levels of the largest
    // are split. Coarse doubt first: a coarse cell may turn out mostly
    // blocked and the channel move, so the finer ones wait. But not only the
    // largest: every round searches all cells again, and a narrow passage
    // holds a long chain of small undecided cells, which one size at a time
    // would take a search each (planar_3r_narrow: 47 of 50 queries within
    // their budget instead of 41; docs/cell_decomposition.md).
    int largest = 0;
    for (int c : ch)
      if (cells_[c].kind != CellDecomposition::Free) largest = std::max(largest, cells_[c].size);
    std::vector<int> undecided;
    for (int c : ch)
      if (cells_[c].kind != CellDecomposition::Free && cells_[c].size * magic::kSplitLevels >= largest)
        undecided.push_back(c);
    if (undecided.empty()) {
      auto push = [&](const std::vector<double>& x) {
        if (r.path.empty() || r.path.back() != x) r.path.push_back(x);
      };
      push(start);
      if (linkedS) push(centre(ch.front()));
      std::vector<double> other;
      for (size_t i = 1; i < ch.size(); ++i) {
        push(meeting(ch[i - 1], ch[i], &other));
        push(other);  // the same point from ch[i]'s face where they meet across a seam
      }
      if (linkedG) push(centre(ch.back()));
      push(goal);
      r.status = CellQueryStatus::PathFound;
      r.reason = "path through " + std::to_string(ch.size()) + " certified free cells (" +
                 std::to_string(classified_) + " boxes refined for this query)";
      return r;
    }
    // Amortized: where a search costs more than classifying these cells'
    // children (long channels through many cells, as through a maze, round
    // after round), the round splits more, so that searching and classifying
    // take about equal time once the query has run kAmortizeRounds rounds
    // (less before: short queries split as they did): the other undecided
    // cells of the channel, then the undecided neighbours of its undecided
    // cells (the rest of a wall the channel tries to cross), largest first.
    if (boxSeconds_ > 0.0) {
      const double ramp = std::min(1.0, static_cast<double>(round) / magic::kAmortizeRounds);
      const double want = ramp * searchSeconds / (boxSeconds_ * (1 << dim_));
      if (want > static_cast<double>(undecided.size())) {
        std::vector<int> more;
        std::vector<char> taken(cells_.size(), 0);
        for (int c : undecided) taken[c] = 1;
        for (int c : ch)
          if (cells_[c].kind != CellDecomposition::Free && !taken[c]) {
            taken[c] = 1;
            more.push_back(c);
          }
        for (int c : ch) {
          if (cells_[c].kind == CellDecomposition::Free) continue;
          const std::vector<int>& around = neighbours(c);  // may materialize cells
          taken.resize(cells_.size(), 0);
          for (int b : around)
            if (!taken[b] && splittable(b)) {
              taken[b] = 1;
              more.push_back(b);
            }
        }
        std::stable_sort(more.begin(), more.end(), [&](int a, int b) { return cells_[a].size > cells_[b].size; });
        for (int c : more) {
          if (static_cast<double>(undecided.size()) >= want) break;
          if (splittable(c)) undecided.push_back(c);
        }
      }
    }
    const auto tSplit = std::chrono::steady_clock::now();
    const long before = classified_;
    for (int c : undecided)
      if (splittable(c) && !split(c)) return spent();
    if (classified_ > before)
      boxSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - tSplit).count() /
                    static_cast<double>(classified_ - before);
  }
}

} // namespace canny::planner::detail

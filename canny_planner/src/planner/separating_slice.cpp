#include "canny_planner/planner/separating_slice.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "canny_planner/algebra/error.h"
#include "cell_refinement.h"

namespace canny::planner {

using algebra::Interval;

namespace {

enum class BoxClass { Blocked, FreePoint, Unknown };

/// Blocked when some of `groups` has every leaf's upper bound below 0 (rho <
/// 0 on the box: the cell decomposition's classification, centred forms
/// included); FreePoint when every group is proven apart over the box or rho
/// > 0 at its centre. `kept` receives the groups left undecided: a group
/// proven apart over a box is apart over its sub-boxes, so they need only
/// those.
BoxClass classify(const constraints::MinMaxSet& set, const std::vector<Interval>& box, const std::vector<int>& groups,
                  detail::BoxScratch& scratch, std::vector<int>& kept, std::vector<double>& centre) {
  const auto kind =
      detail::classifyBox(set, box.data(), groups.data(), static_cast<int>(groups.size()), true, kept, scratch);
  if (kind == CellDecomposition::Blocked) return BoxClass::Blocked;
  if (kind == CellDecomposition::Free) return BoxClass::FreePoint;
  // Only a pruning test (a free point means no certificate).
  for (size_t i = 0; i < box.size(); ++i) centre[i] = box[i].mid();
  return set.rhoAt(centre.data()) > 0.0 ? BoxClass::FreePoint : BoxClass::Unknown;
}

} // namespace

namespace {
using Clock = std::chrono::steady_clock;
bool outOfTime(const SliceSearchOptions& opt, Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count() > opt.maxSeconds;
}
bool stopped(const SliceSearchOptions& opt, long budget, Clock::time_point t0) {
  return budget <= 0 || (opt.cancel && opt.cancel->load()) || outOfTime(opt, t0);
}
/// Proven: rho < 0 on the whole slice; Refuted: a free point, or a box at
/// the depth limit not proven blocked; Spent: the budget, the clock or the
/// cancel flag stopped it first.
enum class Outcome { Proven, Refuted, Spent };
Outcome sliceBlockedSince(const constraints::MinMaxSet& set, int axis, double c, const SliceSearchOptions& opt,
                          long& budget, long* boxes, Clock::time_point t0);
} // namespace

bool sliceBlocked(const constraints::MinMaxSet& set, int axis, double c, const SliceSearchOptions& opt,
                  long& budget, long* boxes) {
  return sliceBlockedSince(set, axis, c, opt, budget, boxes, Clock::now()) == Outcome::Proven;
}

namespace {
Outcome sliceBlockedSince(const constraints::MinMaxSet& set, int axis, double c, const SliceSearchOptions& opt,
                          long& budget, long* boxes, Clock::time_point t0) {
  const int d = set.dimension();
  if (axis < 0 || axis >= d) throw Error("sliceBlocked: axis " + std::to_string(axis) + " outside 0.." + std::to_string(d - 1));
  const std::vector<Interval>& full = set.box();
  if (!(c >= full[axis].lo() && c <= full[axis].hi())) return Outcome::Refuted;
  struct Item {
    std::vector<Interval> box;
    int depth;
    std::vector<int> groups;  ///< those its parent left undecided
  };
  std::vector<Item> stack;
  stack.push_back({full, 0, {}});
  stack.back().box[axis] = Interval(c);
  detail::candidateGroupSet(set, stack.back().box.data(), stack.back().groups);
  detail::BoxScratch scratch;
  std::vector<int> kept;
  std::vector<double> centre(d);
  long proven = 0;
  while (!stack.empty()) {
    if (stopped(opt, budget, t0)) return Outcome::Spent;
    --budget;
    Item it = std::move(stack.back());
    stack.pop_back();
    const BoxClass k = classify(set, it.box, it.groups, scratch, kept, centre);
    if (k == BoxClass::Blocked) {
      ++proven;
      continue;
    }
    if (k == BoxClass::FreePoint || it.depth >= opt.maxDepth) return Outcome::Refuted;
    // Split the other coordinate that is widest relative to the space's box.
    int split = -1;
    double widest = 0.0;
    for (int i = 0; i < d; ++i) {
      if (i == axis) continue;
      const double w = it.box[i].width() / std::max(full[i].width(), 1e-300);
      if (w > widest) {
        widest = w;
        split = i;
      }
    }
    if (split < 0) return Outcome::Refuted;  // a point that is not proven blocked
    const double m = it.box[split].mid();
    Item lo{it.box, it.depth + 1, kept}, hi{std::move(it.box), it.depth + 1, kept};
    lo.box[split] = Interval(lo.box[split].lo(), m);
    hi.box[split] = Interval(m, hi.box[split].hi());
    stack.push_back(std::move(hi));
    stack.push_back(std::move(lo));
  }
  if (boxes) *boxes = proven;
  return Outcome::Proven;
}
} // namespace

namespace {

namespace magic {
/// Lattice points per axis sampled on every candidate slice before any box
/// is bounded (4^(d-1) points on the slice of a d-coordinate space).
constexpr int kSampleResolution = 4;
/// Boxes the first try of a candidate may spend; each later try of the same
/// candidate doubles it.
constexpr long long kFirstCap = 8;
} // namespace magic

/// The largest rho found on the lattice of `res` cell centres per axis on the
/// slice x_axis = c, by point evaluation (stopping at the first free point).
/// A slice with a free point separates nothing, and point evaluations cost a
/// fraction of one box's enclosure, so most candidate values end here; the
/// others are ordered by it (deepest in the obstacle first). Only a pruning
/// test and a heuristic: a slice is still proven box by box.
double sampledRho(const constraints::MinMaxSet& set, int axis, double c, int res) {
  const int d = set.dimension();
  const std::vector<Interval>& full = set.box();
  std::vector<int> others;
  for (int i = 0; i < d; ++i)
    if (i != axis) others.push_back(i);
  std::vector<double> x(d);
  x[axis] = c;
  long total = 1;
  for (size_t j = 0; j < others.size(); ++j) total *= res;
  double most = -std::numeric_limits<double>::infinity();
  for (long idx = 0; idx < total; ++idx) {
    long r = idx;
    for (int i : others) {
      x[i] = full[i].lo() + full[i].width() * (static_cast<double>(r % res) + 0.5) / res;
      r /= res;
    }
    const double rho = set.rhoAt(x.data());
    most = std::max(most, rho);
    if (most > 0.0) break;
  }
  return most;
}

} // namespace

std::optional<SeparatingSlice> findSeparatingSlice(const constraints::MinMaxSet& set, const std::vector<double>& start,
                                                   const std::vector<double>& goal, const SliceSearchOptions& opt) {
  const int d = set.dimension();
  if (static_cast<int>(start.size()) != d || static_cast<int>(goal.size()) != d)
    throw Error("findSeparatingSlice: start and goal need " + std::to_string(d) + " coordinates");
  if (opt.levels < 1 || opt.levels > 12) throw Error("findSeparatingSlice: levels outside [1, 12]");
  if (!(opt.maxSeconds > 0.0)) throw Error("findSeparatingSlice: maxSeconds must be positive");
  if (set.numEqualities() > 0) return std::nullopt;
  // Candidate values: dyadic points of [start_i, goal_i], coarse first, for
  // every coordinate; those with a free sample dropped, the others ordered
  // deepest first. They are then tried dovetailed: in round t candidate i
  // (i <= t) may bound kFirstCap * 2^(t - i) boxes, so a slice that a free
  // point refutes only deep in its subdivision does not hold up the next
  // one, which may be the blocked slice.
  struct Candidate {
    double depth;  ///< largest sampled rho (< 0)
    int axis;
    double value;
    bool open;
  };
  const Clock::time_point t0 = Clock::now();
  std::vector<Candidate> cands;
  for (int level = 0; level < opt.levels; ++level)
    for (int axis = 0; axis < d; ++axis) {
      if (set.periodic(axis)) continue;  // a path goes round it: a slice separates nothing
      const double a = std::min(start[axis], goal[axis]), b = std::max(start[axis], goal[axis]);
      if (!(b > a)) continue;
      const long n = 1L << level;
      for (long k = 0; k < n; ++k) {
        // Odd multiples of 2^-(level+1): each value is tried once over all levels.
        const double c = a + (b - a) * static_cast<double>(2 * k + 1) / static_cast<double>(2 * n);
        if (!(c > a && c < b)) continue;
        const double rho = sampledRho(set, axis, c, magic::kSampleResolution);
        if (rho <= 0.0) cands.push_back({rho, axis, c, true});
        if ((opt.cancel && opt.cancel->load()) || outOfTime(opt, t0)) return std::nullopt;
      }
    }
  std::stable_sort(cands.begin(), cands.end(), [](const Candidate& x, const Candidate& y) { return x.depth < y.depth; });
  long budget = opt.maxBoxes;
  const int n = static_cast<int>(cands.size());
  for (int round = 0, left = n; left > 0; ++round) {
    for (int i = 0; i <= std::min(round, n - 1); ++i) {
      Candidate& q = cands[i];
      if (!q.open) continue;
      long mine = static_cast<long>(std::min<long long>(budget, magic::kFirstCap << std::min(round - i, 40)));
      const long given = mine;
      long boxes = 0;
      const Outcome o = sliceBlockedSince(set, q.axis, q.value, opt, mine, &boxes, t0);
      budget -= given - mine;
      if (o == Outcome::Proven) return SeparatingSlice{q.axis, q.value, boxes};
      if (o == Outcome::Refuted) {
        q.open = false;
        --left;
      } else if (stopped(opt, budget, t0)) {
        return std::nullopt;
      }
    }
  }
  return std::nullopt;
}

} // namespace canny::planner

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

/// Blocked when some candidate group has every leaf's upper bound below 0
/// (rho < 0 on the box: the cell decomposition's classification, centred
/// forms included); FreePoint when rho > 0 at the box centre.
BoxClass classify(const constraints::MinMaxSet& set, const std::vector<Interval>& box, std::vector<int>& cand,
                  detail::BoxScratch& scratch, std::vector<int>& kept, std::vector<double>& centre) {
  set.candidateGroups(box.data(), cand);
  if (detail::classifyBox(set, box.data(), cand.data(), static_cast<int>(cand.size()), false, kept, scratch) ==
      CellDecomposition::Blocked)
    return BoxClass::Blocked;
  // Only a pruning test (a free point means no certificate): groups the broad
  // phase leaves out are apart in the box.
  for (size_t i = 0; i < box.size(); ++i) centre[i] = box[i].mid();
  double rho = std::numeric_limits<double>::infinity();
  for (int g : cand) {
    double m = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < set.numLeaves(g); ++l) m = std::max(m, set.value(g, l, centre.data()));
    rho = std::min(rho, m);
  }
  return rho > 0.0 ? BoxClass::FreePoint : BoxClass::Unknown;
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
bool sliceBlockedSince(const constraints::MinMaxSet& set, int axis, double c, const SliceSearchOptions& opt,
                       long& budget, long* boxes, Clock::time_point t0);
} // namespace

bool sliceBlocked(const constraints::MinMaxSet& set, int axis, double c, const SliceSearchOptions& opt,
                  long& budget, long* boxes) {
  return sliceBlockedSince(set, axis, c, opt, budget, boxes, Clock::now());
}

namespace {
bool sliceBlockedSince(const constraints::MinMaxSet& set, int axis, double c, const SliceSearchOptions& opt,
                       long& budget, long* boxes, Clock::time_point t0) {
  const int d = set.dimension();
  if (axis < 0 || axis >= d) throw Error("sliceBlocked: axis " + std::to_string(axis) + " outside 0.." + std::to_string(d - 1));
  const std::vector<Interval>& full = set.box();
  if (!(c >= full[axis].lo() && c <= full[axis].hi())) return false;
  struct Item {
    std::vector<Interval> box;
    int depth;
  };
  std::vector<Item> stack;
  stack.push_back({full, 0});
  stack.back().box[axis] = Interval(c);
  std::vector<int> cand;
  detail::BoxScratch scratch;
  std::vector<int> kept;
  std::vector<double> centre(d);
  long proven = 0;
  while (!stack.empty()) {
    if (stopped(opt, budget, t0)) return false;
    --budget;
    Item it = std::move(stack.back());
    stack.pop_back();
    const BoxClass k = classify(set, it.box, cand, scratch, kept, centre);
    if (k == BoxClass::Blocked) {
      ++proven;
      continue;
    }
    if (k == BoxClass::FreePoint || it.depth >= opt.maxDepth) return false;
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
    if (split < 0) return false;  // a point that is not proven blocked
    const double m = it.box[split].mid();
    Item lo{it.box, it.depth + 1}, hi{std::move(it.box), it.depth + 1};
    lo.box[split] = Interval(lo.box[split].lo(), m);
    hi.box[split] = Interval(m, hi.box[split].hi());
    stack.push_back(std::move(hi));
    stack.push_back(std::move(lo));
  }
  if (boxes) *boxes = proven;
  return true;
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
  long budget = opt.maxBoxes;
  const Clock::time_point t0 = Clock::now();
  for (int level = 0; level < opt.levels; ++level)
    for (int axis = 0; axis < d; ++axis) {
      const double a = std::min(start[axis], goal[axis]), b = std::max(start[axis], goal[axis]);
      if (!(b > a)) continue;
      const long n = 1L << level;
      for (long k = 0; k < n; ++k) {
        // Odd multiples of 2^-(level+1): each value is tried once over all levels.
        const double c = a + (b - a) * static_cast<double>(2 * k + 1) / static_cast<double>(2 * n);
        if (!(c > a && c < b)) continue;
        long boxes = 0;
        if (sliceBlockedSince(set, axis, c, opt, budget, &boxes, t0)) return SeparatingSlice{axis, c, boxes};
        if (stopped(opt, budget, t0)) return std::nullopt;
      }
    }
  return std::nullopt;
}

} // namespace canny::planner

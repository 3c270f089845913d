#include "canny_planner/roadmap/roadmap_builder.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "canny_planner/algebra/error.h"
#include "canny_planner/roadmap/line_check.h"
#include "canny_planner/roadmap/stratum_system.h"
#include "canny_planner/roadmap/transformed_set.h"

namespace canny::roadmap {

using algebra::Interval;
using Box = std::vector<Interval>;

int defaultThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(std::min(n, 256u));
}

void BuildStats::merge(const BuildStats& o) {
  strata += o.strata;
  silhouetteCurves += o.silhouetteCurves;
  criticalPoints += o.criticalPoints;
  joins += o.joins;
  slices += o.slices;
  undecided += o.undecided;
  flatSystems += o.flatSystems;
  freeBoxes += o.freeBoxes;
  blockedBoxes += o.blockedBoxes;
  boundaryBoxes += o.boundaryBoxes;
  cancelled = cancelled || o.cancelled;
  const std::string prefix = kRemarkPrefix;
  for (const auto& n : o.notes) {
    const bool isRemark = n.compare(0, prefix.size(), prefix) == 0;
    if (notes.size() < (isRemark ? 20u : 50u)) notes.push_back(n);
  }
}

std::string BuildStats::firstUndecided() const {
  const std::string prefix = kRemarkPrefix;
  for (const auto& n : notes)
    if (n.compare(0, prefix.size(), prefix) != 0) return n;
  return "";
}

namespace {

double boxScale(const Box& b) {
  double s = 0;
  for (const auto& i : b) s = std::max(s, i.width());
  return s;
}

bool cancelled(const BuildOptions& opt) { return opt.cancel && opt.cancel->load(); }

void note(BuildStats& st, const std::string& s) {
  ++st.undecided;
  if (st.notes.size() < 50) st.notes.push_back(s);
}

/// A decision left open that cannot change the components: recorded, not
/// counted, and only among the first 20 notes (the rest stay for the reasons
/// a build is not certified).
void remark(BuildStats& st, const std::string& s) {
  if (st.notes.size() < 20) st.notes.push_back(BuildStats::kRemarkPrefix + s);
}

// Where each stage of the top level starts in the reported progress, by
// their share of typical builds (the default arm: localization about 12 %,
// events 53 %, traces 2 %, slices 33 % of the time).
constexpr double kEventsFrom = 0.10, kTraceFrom = 0.60, kSlicesFrom = 0.65, kMergeFrom = 0.97;

}  // namespace

void parallelFor(size_t count, int threads, const std::atomic<bool>* cancel,
                 const std::function<void(size_t, bool)>& body) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  auto worker = [&](bool main) {
    try {
      for (size_t k; !failed && !(cancel && cancel->load()) && (k = next++) < count;) body(k, main);
    } catch (...) {
      failed = true;
      throw;
    }
  };
  const size_t workers = std::min(count, static_cast<size_t>(std::max(1, threads)));
  if (workers < 2) return worker(true);
  std::vector<std::future<void>> others;
  for (size_t w = 1; w < workers; ++w) others.push_back(std::async(std::launch::async, worker, false));
  std::exception_ptr first;
  try {
    worker(true);
  } catch (...) {
    first = std::current_exception();
  }
  for (auto& f : others) {
    try {
      f.get();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

namespace {

// ------------------------------------------------------------ dim 1
/// A run of the line's coordinate already proven inside (+1) or outside (-1)
/// the set, by the localization of the plane the line lies in.
struct SignedRun {
  double lo, hi;
  int sign;
};

/// The runs of a line, and how many places its plane's boxes contradicted
/// each other there (a free and a blocked box overlapping: an unsound bound).
struct SignedRuns {
  std::vector<SignedRun> runs;
  int conflicts = 0;
};

LevelResult buildLine(const constraints::MinMaxSet& set, const std::vector<Eigen::VectorXd>& queries,
                      const SignedRuns& known = {}) {
  LevelResult res;
  if (known.conflicts > 0) {
    res.stats.undecided += known.conflicts;
    note(res.stats, "line: " + std::to_string(known.conflicts) +
                        " place(s) where a free and a blocked box of the plane overlap (an unsound bound)");
  }
  Eigen::VectorXd p0(1), p1(1);
  p0[0] = set.box()[0].lo();
  p1[0] = set.box()[0].hi();
  // Known runs as parameter runs, rounded inward. The analysis stands for the
  // points p0 + t d with d the double p1 - p0 (its boxes are p0 + T d), so
  // the runs are converted with that same d: t = (x - p0) / d.
  std::vector<KnownRun> runs;
  const Interval P0(p0[0]), D(p1[0] - p0[0]);
  for (const SignedRun& k : known.runs) {
    const double t0 = ((Interval(k.lo) - P0) / D).hi(), t1 = ((Interval(k.hi) - P0) / D).lo();
    if (t0 < t1) runs.push_back({t0, t1, k.sign});
  }
  LineResult line = analyzeLine(set, p0, p1, {}, runs);
  for (size_t i = 0; i < line.undecided.size(); ++i)
    if (line.undecidedRho[i].lo() < -1e-9 && line.undecidedRho[i].hi() >= 0)
      note(res.stats, "line: undecided piece of width " + std::to_string(line.undecided[i].second - line.undecided[i].first));
  auto at = [&](double t) { return Eigen::VectorXd(p0 + t * (p1 - p0)); };
  std::vector<std::pair<double, int>> runNodes;
  // The piece of a leaf that vanishes at a run end (the stratum that a
  // silhouette curve crossing this line follows there).
  auto pieceAt = [&](LeafId leaf, const Eigen::VectorXd& x) {
    std::vector<Interval> X(x.size());
    for (int i = 0; i < x.size(); ++i) X[i] = Interval(x[i]);
    std::vector<int> cand;
    set.candidatePieces(leaf.group, leaf.leaf, X.data(), cand);
    int best = cand.empty() ? leaf.leaf : cand[0];
    double bestV = 1e300;
    for (int p : cand) {
      double v = std::abs(set.pieceValue(leaf.group, p, x.data()));
      if (v < bestV) {
        bestV = v;
        best = p;
      }
    }
    return LeafId{leaf.group, best};
  };
  for (const auto& r : line.free) {
    RoadmapNode a{at(r.t0), NodeKind::Event, Certainty::Proven, {}, ""}, b{at(r.t1), NodeKind::Event, Certainty::Proven, {}, ""};
    if (r.leaf0.valid()) a.leaves = {pieceAt(r.leaf0, a.x)};
    if (r.leaf1.valid()) b.leaves = {pieceAt(r.leaf1, b.x)};
    int ia = res.graph.addNode(a), ib = res.graph.addNode(b);
    res.graph.addEdge({ia, ib, {a.x, b.x}, EdgeKind::Slice, "L"});
  }
  for (const auto& q : queries) {
    int node = -1;
    const auto& edges = res.graph.edges();
    for (size_t e = 0; e < edges.size() && node < 0; ++e) {
      double lo = edges[e].polyline.front()[0], hi = edges[e].polyline.back()[0];
      if (q[0] >= lo && q[0] <= hi) {
        node = res.graph.addNode({q, NodeKind::Query, Certainty::Proven, {}, "query"});
        res.graph.splitEdge(static_cast<int>(e), 0, q, node);
      }
    }
    if (node < 0) note(res.stats, "query point not in a certified free run of its line");
    res.queryNodes.push_back(node);
  }
  return res;
}

/// Whether the point x lies on the stratum where the pieces `zero` vanish.
Certainty pointOnStratum(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero, const Eigen::VectorXd& x) {
  Box b(x.size());
  for (int i = 0; i < x.size(); ++i) b[i] = Interval(x[i]);
  return stratumMembership(set, zero, b.data());
}

/// Whether an inner point of a traced polyline (corrected onto the curve) is
/// proven to be on the stratum where `expected` says it is not, or the reverse.
/// Points within `near` of an end (its event) are not asked: other pieces
/// vanish there too, and the tracer may end a step just past the event.
/// A missed event changes the membership from it to one end of the piece, so
/// the first and last inner points are asked, and two evenly spaced ones
/// between them (for two missed events in one piece). Asking every point
/// cost a 2R build 12 % of its time; these four, 6 %.
bool changesAlong(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero,
                  const std::vector<Eigen::VectorXd>& pl, Certainty expected, double near) {
  const Certainty other = expected == Certainty::Proven ? Certainty::Refuted : Certainty::Proven;
  if (pl.size() < 3) return false;
  const size_t first = 1, last = pl.size() - 2, between = 2;
  auto asks = [&](size_t i) {
    if ((pl[i] - pl.front()).norm() <= near || (pl[i] - pl.back()).norm() <= near) return false;
    return pointOnStratum(set, zero, pl[i]) == other;
  };
  if (last - first + 1 <= between + 2) {
    for (size_t i = first; i <= last; ++i)
      if (asks(i)) return true;
    return false;
  }
  if (asks(first) || asks(last)) return true;
  for (size_t k = 1; k <= between; ++k)
    if (asks(first + k * (last - first) / (between + 1))) return true;
  return false;
}

// ------------------------------------------------------------ localize (DESIGN §5 step 1)
/// A group that is neither positive nor excluded in a box, with the leaves
/// that may be its maximum there. A sub-box inherits the list: a group proven
/// positive on a box is positive on its parts, and a leaf that is below
/// another throughout a box is never the maximum on its parts, so the maximum
/// over the kept leaves is the group's value everywhere in the sub-box.
struct OpenGroup {
  int group;
  std::vector<int> leaves;
};

struct Localized {
  /// Candidate strata (combinations of pieces) with the boundary boxes they
  /// were seen in: outside those boxes some piece of the combination cannot
  /// vanish, cannot be its leaf's value, or its leaf cannot be its group's
  /// maximum, so no point of that stratum lies there.
  std::map<std::vector<LeafId>, std::vector<int>> combos;  ///< indices into boxes
  std::vector<Box> boxes;                                   ///< the boundary boxes
  long bytes = 0;                                           ///< estimated memory of boxes and combos
  long maxBytes = 0;                                        ///< budget on bytes
  bool truncated = false;                                   ///< the budget stopped the recursion
  int freeBoxes = 0, blockedBoxes = 0, boundaryBoxes = 0;
  /// With keepSigned (dimension 2): the free and blocked boxes themselves, so
  /// that the lines of the level need not decide them again.
  bool keepSigned = false;
  std::vector<Box> freeList, blockedList;
  int crowded = 0;  ///< boxes with more possibly decisive pieces than combinations kept
  bool degenerate = false;  ///< some leaf has a piece that is identically zero on a box
  const std::atomic<bool>* cancel = nullptr;  ///< stops the recursion when set
  /// With `deferred`: boxes at depth `deferDepth`, and boundary boxes above
  /// it, are not searched but appended there, in the order the recursion
  /// meets them, to be searched on their own (localizeInParallel).
  struct Task;
  std::vector<Task>* deferred = nullptr;
  int deferDepth = 0;
};

/// \brief A box of the localization left for later, with the groups it inherits.
struct Localized::Task {
  Box box;
  int depth;
  bool inherits;
  std::vector<OpenGroup> open;
};

/// Most possibly decisive pieces per localization box whose combinations are taken.
constexpr size_t kMaxDecisive = 16;
/// Boxes with more possibly decisive pieces split on past the depth limit:
/// every combination of them becomes a candidate stratum searched in the box
/// (up to 41 of at most three pieces from 6, 696 from 16), so smaller boxes
/// near crowded places cost less in the event solver than they add here.
constexpr size_t kSplitDecisive = 6;

/// Solver steps on one localization box before its sub-boxes are also tested
/// for the stratum (mayHoldStratum): on the 2R bench scenes, testing every
/// sub-box made builds up to 2.5 times slower; from the 32nd step on it costs
/// nothing there and prunes the 3R systems that split far.
constexpr int kHoldAfter = 32;


/// Dimension 3: the candidate strata that a combination of pieces stands for,
/// given the contact curves of its pairs (MinMaxSet::contactCurves). A pair
/// that is not a curve's own pair (p, q) is replaced by the own pair of each
/// of its curves, and where it is two curves (a vertex on a vertex and an edge
/// along an edge) their crossing is added (one curve's pair with a piece of
/// the other). A combination with a third piece that vanishes on the curve of
/// two of its pieces is left out: its zero set is that curve, not points, and
/// the curve is the stratum of its own pair.
void contactStrata(const constraints::MinMaxSet& set, const std::vector<LeafId>& c,
                   std::vector<std::vector<LeafId>>& out) {
  std::vector<constraints::MinMaxSet::ContactCurve> curves;
  for (size_t i = 0; i < c.size(); ++i)
    for (size_t j = i + 1; j < c.size(); ++j) {
      const int g = c[i].group;
      if (c[j].group != g || !set.contactCurves(g, c[i].leaf, c[j].leaf, curves)) continue;
      std::vector<LeafId> rest;
      for (size_t k = 0; k < c.size(); ++k)
        if (k != i && k != j) rest.push_back(c[k]);
      auto onCurve = [&](const constraints::MinMaxSet::ContactCurve& k) {
        return std::any_of(rest.begin(), rest.end(), [&](const LeafId& r) {
          return r.group == g && std::find(k.pieces.begin(), k.pieces.end(), r.leaf) != k.pieces.end();
        });
      };
      if (ownPair(curves, c[i].leaf, c[j].leaf)) {
        if (onCurve(curves[0])) return;
        continue;  // the curve's own pair
      }
      const std::vector<constraints::MinMaxSet::ContactCurve> these = curves;
      for (const auto& k : these) {
        if (onCurve(k)) continue;
        std::vector<LeafId> n = rest;
        n.push_back({g, k.p});
        n.push_back({g, k.q});
        std::sort(n.begin(), n.end());
        contactStrata(set, n, out);
      }
      if (these.size() == 2 && rest.empty())
        for (int r : these[1].pieces)
          if (std::find(these[0].pieces.begin(), these[0].pieces.end(), r) == these[0].pieces.end()) {
            std::vector<LeafId> n{{g, these[0].p}, {g, these[0].q}, {g, r}};
            std::sort(n.begin(), n.end());
            contactStrata(set, n, out);
            break;
          }
      return;
    }
  out.push_back(c);
}

long boxBytes(const Box& X) { return static_cast<long>(sizeof(Box) + X.size() * sizeof(Interval) + 16); }  // vector + heap block

void keepSignedBox(Localized& out, std::vector<Box>& list, const Box& X) {
  list.push_back(X);
  out.bytes += boxBytes(X);
}

void localize(const constraints::MinMaxSet& set, const Box& X, int depth, int maxDepth, Localized& out,
              const std::vector<OpenGroup>* inherited = nullptr) {
  if (out.cancel && out.cancel->load()) return;
  if (out.deferred && depth >= out.deferDepth) {
    out.deferred->push_back({X, depth, inherited != nullptr, inherited ? *inherited : std::vector<OpenGroup>{}});
    return;
  }
  if (out.bytes >= out.maxBytes) {  // memory budget spent: what is left is not searched
    out.truncated = true;
    return;
  }
  const int m = set.dimension();
  std::vector<OpenGroup> candidates, open;
  std::vector<int> groups;
  set.candidateGroups(X.data(), groups);
  std::sort(groups.begin(), groups.end());
  if (!inherited) {
    for (int g : groups) {
      candidates.push_back({g, std::vector<int>(set.numLeaves(g))});
      for (int j = 0; j < set.numLeaves(g); ++j) candidates.back().leaves[j] = j;
    }
    inherited = &candidates;
  }
  std::vector<LeafId> decisive;
  std::vector<int> pieces;
  std::vector<Interval> bounds;
  bool blocked = false;
  for (const OpenGroup& og : *inherited) {
    const int g = og.group, nl = static_cast<int>(og.leaves.size());
    if (!std::binary_search(groups.begin(), groups.end(), g)) continue;  // apart (broad phase)
    bounds.resize(std::max(nl, set.numLeaves(g)));
    if (nl == set.numLeaves(g)) {
      set.groupBounds(g, X.data(), bounds.data());
    } else {
      for (int k = 0; k < nl; ++k) bounds[k] = set.bound(g, og.leaves[k], X.data());
    }
    Interval mx;
    for (int k = 0; k < nl; ++k) mx = k == 0 ? bounds[k] : algebra::max(mx, bounds[k]);
    if (mx.certainlyPositive()) continue;
    if (mx.certainlyNegative()) blocked = true;
    OpenGroup next{g, {}};
    // Leaves that may be the group's maximum (kept for the sub-boxes); of
    // those that may vanish here, the pieces that may be the leaf's value and
    // vanish (strata are by piece).
    for (int k = 0; k < nl; ++k)
      if (bounds[k].hi() >= mx.lo()) next.leaves.push_back(og.leaves[k]);
    if (next.leaves.size() > 1) set.maximalLeaves(g, X.data(), next.leaves);
    for (size_t k = 0, at = 0; k < next.leaves.size(); ++k) {
      const int j = next.leaves[k];
      while (at < og.leaves.size() && og.leaves[at] != j) ++at;  // both lists in the same order
      if (at == og.leaves.size()) throw Error("roadmap: maximalLeaves reordered the leaves of group " + std::to_string(g));
      if (!bounds[at].containsZero()) continue;
      bool degenerate = false;
      set.candidatePieces(g, j, X.data(), pieces, &degenerate);
      if (degenerate) out.degenerate = true;
      for (int p : pieces)
        if (set.pieceBound(g, p, X.data()).containsZero()) decisive.push_back({g, p});
    }
    open.push_back(std::move(next));
  }
  const bool anyOpen = !open.empty();
  std::sort(decisive.begin(), decisive.end());
  decisive.erase(std::unique(decisive.begin(), decisive.end()), decisive.end());
  if (blocked) {
    ++out.blockedBoxes;
    if (out.keepSigned) keepSignedBox(out, out.blockedList, X);
    return;
  }
  if (!anyOpen) {
    ++out.freeBoxes;
    if (out.keepSigned) keepSignedBox(out, out.freeList, X);
    return;
  }
  // Boxes with many pieces split on past the depth limit, up to eight more
  // bisections per coordinate (kSplitDecisive); beyond kMaxDecisive at the
  // end they are crowded (below).
  const bool busy = decisive.size() > kSplitDecisive && depth < (maxDepth + 8) * m;
  if (static_cast<int>(decisive.size()) > m && (depth < maxDepth * m || busy)) {
    int k = depth % m;
    double c = X[k].mid();
    Box a = X, b = X;
    a[k] = Interval(X[k].lo(), c);
    b[k] = Interval(c, X[k].hi());
    localize(set, a, depth + 1, maxDepth, out, &open);
    localize(set, b, depth + 1, maxDepth, out, &open);
    return;
  }
  if (out.deferred) {  // searched again as a task, so that its index follows the recursion's order
    out.deferred->push_back({X, depth, inherited != nullptr, *inherited});
    return;
  }
  ++out.boundaryBoxes;
  if (decisive.size() > kMaxDecisive) {  // crowded box: strata of the pieces left out would be missed
    decisive.resize(kMaxDecisive);
    ++out.crowded;
  }
  const int n = static_cast<int>(decisive.size());
  const int index = static_cast<int>(out.boxes.size());
  out.boxes.push_back(X);
  out.bytes += boxBytes(X);
  // Every combination of at most m of them, in increasing index order (the
  // pieces are sorted, so each key is sorted).
  std::vector<int> pick;
  std::vector<LeafId> c;
  std::vector<std::vector<LeafId>> strata;
  // Two pieces of a group that cannot vanish together in the box (their
  // difference keeps a sign) are in no stratum of it.
  std::vector<char> apart(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (decisive[i].group == decisive[j].group &&
          !set.canVanishTogether(decisive[i].group, decisive[i].leaf, decisive[j].leaf, X.data()))
        apart[i * n + j] = 1;
  std::function<void(int)> extend = [&](int from) {
    for (int i = from; i < n; ++i) {
      if (std::any_of(pick.begin(), pick.end(), [&](int k) { return apart[k * n + i] != 0; })) continue;
      pick.push_back(i);
      c.clear();
      for (int k : pick) c.push_back(decisive[k]);
      strata.clear();
      if (m == 3 && c.size() > 1) contactStrata(set, c, strata);
      else strata.push_back(c);
      for (const auto& key : strata) {
        auto [it, inserted] = out.combos.try_emplace(key);
        if (inserted)  // map node, key and index vector headers
          out.bytes += static_cast<long>(64 + it->first.size() * sizeof(LeafId) + 2 * sizeof(std::vector<int>));
        if (!it->second.empty() && it->second.back() == index) continue;  // the same stratum twice from this box
        it->second.push_back(index);
        out.bytes += static_cast<long>(sizeof(int));
      }
      if (static_cast<int>(pick.size()) < m) extend(i + 1);
      pick.pop_back();
    }
  };
  extend(0);
}

/// Estimated memory of a localization's boxes and candidate strata, as
/// localize() counts it while it stores them.
long localizedBytes(const Localized& l) {
  long bytes = 0;
  for (const auto* list : {&l.boxes, &l.freeList, &l.blockedList})
    for (const Box& X : *list) bytes += boxBytes(X);
  for (const auto& kv : l.combos)
    bytes += static_cast<long>(64 + kv.first.size() * sizeof(LeafId) + 2 * sizeof(std::vector<int>) +
                               kv.second.size() * sizeof(int));
  return bytes;
}

/// localize() on two threads: the recursion down to a depth of 2m
/// bisections is run first, its deeper boxes (and boundary boxes above) are
/// searched as tasks, and their results are joined in the recursion's order,
/// so the boxes, their indices and every combination's list are those of
/// the one-thread recursion. That recursion stops at the memory budget; if
/// the joined result reaches it (or a task stopped there), the one-thread
/// recursion is run instead, so the result is the same in every case (the
/// kept free and blocked boxes may come in another order; their users sort
/// them).
void localizeInParallel(const constraints::MinMaxSet& set, const Box& X, int maxDepth, int threads, Localized& out) {
  std::vector<Localized::Task> tasks;
  Localized first;
  first.cancel = out.cancel;
  first.maxBytes = out.maxBytes;
  first.deferred = &tasks;
  first.deferDepth = 2 * set.dimension();
  first.keepSigned = out.keepSigned;
  localize(set, X, 0, maxDepth, first);
  std::vector<Localized> parts(tasks.size());
  std::atomic<long> spent{0};
  parallelFor(tasks.size(), threads, out.cancel, [&](size_t t, bool) {
    Localized& part = parts[t];
    part.cancel = out.cancel;
    // At most `threads` parts hold memory at once: each gets a share that
    // keeps them within twice the budget together (two threads: all that is
    // left, as before). A part that runs out truncates, and the whole
    // localization is then redone in one thread with the full budget (below).
    part.maxBytes = std::min(out.maxBytes - spent.load(), 2 * out.maxBytes / std::max(2, threads));
    part.keepSigned = out.keepSigned;
    const Localized::Task& task = tasks[t];
    localize(set, task.box, task.depth, maxDepth, part, task.inherits ? &task.open : nullptr);
    spent += part.bytes;
  });
  Localized& joined = first;
  joined.deferred = nullptr;
  for (Localized& part : parts) {
    const int offset = static_cast<int>(joined.boxes.size());
    for (auto& b : part.boxes) joined.boxes.push_back(std::move(b));
    for (auto& b : part.freeList) joined.freeList.push_back(std::move(b));
    for (auto& b : part.blockedList) joined.blockedList.push_back(std::move(b));
    for (auto& kv : part.combos) {
      std::vector<int>& to = joined.combos[kv.first];
      for (int i : kv.second) to.push_back(i + offset);
    }
    joined.truncated = joined.truncated || part.truncated;
    joined.freeBoxes += part.freeBoxes;
    joined.blockedBoxes += part.blockedBoxes;
    joined.boundaryBoxes += part.boundaryBoxes;
    joined.crowded += part.crowded;
    joined.degenerate = joined.degenerate || part.degenerate;
    part = Localized{};
  }
  joined.bytes = localizedBytes(joined);
  if (joined.truncated || joined.bytes >= out.maxBytes) {
    joined = Localized{};
    joined.cancel = out.cancel;
    joined.maxBytes = out.maxBytes;
    joined.keepSigned = out.keepSigned;
    localize(set, X, 0, maxDepth, joined);
  }
  out = std::move(joined);
}

bool meets(const Box& a, const Interval* b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].hi() < b[i].lo() || b[i].hi() < a[i].lo()) return false;
  return true;
}

struct Event {
  EventSpec spec;
  Eigen::VectorXd x;
  Box box;
  Certainty certainty;
  int node = -1;
};

}  // namespace

// ------------------------------------------------------------ merge of a slice
std::vector<int> mergeSlice(const constraints::MinMaxSet& set, RoadmapGraph& parent, double c, const LevelResult& child,
                            BuildStats& stats) {
  AtomEvaluator ev(set);
  const int m = set.dimension();
  std::vector<int> map(child.graph.nodes().size());
  for (size_t i = 0; i < child.graph.nodes().size(); ++i) {
    RoadmapNode n = child.graph.nodes()[i];
    Eigen::VectorXd x(m);
    x[0] = c;
    x.tail(m - 1) = n.x;
    n.x = x;
    if (n.kind != NodeKind::Query) n.kind = NodeKind::Link;
    map[i] = parent.addNode(std::move(n));
  }
  const size_t parentEdges = parent.edges().size();
  for (const auto& e : child.graph.edges()) {
    RoadmapEdge le = e;
    le.a = map[e.a];
    le.b = map[e.b];
    le.kind = EdgeKind::Slice;
    for (auto& p : le.polyline) {
      Eigen::VectorXd x(m);
      x[0] = c;
      x.tail(m - 1) = p;
      p = x;
    }
    parent.addEdge(std::move(le));
  }
  double scale = boxScale(set.box());
  // Silhouette edges of this level crossing x1 = c (new pieces from splits are scanned too).
  for (size_t e = 0; e < parent.edges().size(); ++e) {
    if (e >= parentEdges && e < parentEdges + child.graph.edges().size()) continue;
    const RoadmapEdge& edge = parent.edges()[e];
    if (edge.kind != EdgeKind::Silhouette) continue;
    for (size_t i = 0; i + 1 < edge.polyline.size(); ++i) {
      double u = edge.polyline[i][0] - c, w = edge.polyline[i + 1][0] - c;
      if (!((u < 0 && w > 0) || (u > 0 && w < 0))) continue;
      CurveSpec curve;
      curve.kind = edge.stratum[0] == 'C' ? CurveKind::Boundary2D
                                          : (edge.stratum[0] == 'S' ? CurveKind::Silhouette3D : CurveKind::Edge3D);
      curve.leaves = parent.nodes()[edge.a].leaves;  // placeholder, replaced below
      {
        // Leaves from the key "K:g.l|g.l".
        curve.leaves.clear();
        std::string s = edge.stratum.substr(2);
        size_t p = 0;
        while (p < s.size()) {
          size_t q = s.find('|', p);
          std::string tok = s.substr(p, q == std::string::npos ? std::string::npos : q - p);
          size_t dot = tok.find('.');
          curve.leaves.push_back({std::stoi(tok.substr(0, dot)), std::stoi(tok.substr(dot + 1))});
          if (q == std::string::npos) break;
          p = q + 1;
        }
      }
      double s = u / (u - w);
      Eigen::VectorXd q = edge.polyline[i] + s * (edge.polyline[i + 1] - edge.polyline[i]);
      q[0] = c;
      // The curve stays within a tenth of a step of its chords (the tracer's
      // midpoint test), so its crossing lies within two chord lengths of the
      // chord's.
      if (!correctAtFixedX1(ev, curve, q, 2.0 * (edge.polyline[i + 1] - edge.polyline[i]).norm())) {
        note(stats, "crossing of " + edge.stratum + " with slice not refined");
        break;
      }
      int node = parent.addNode({q, NodeKind::Link, Certainty::Proven, curve.leaves, "crossing"});
      parent.splitEdge(static_cast<int>(e), static_cast<int>(i), q, node);
      // Matching child node: the nearest with the same vanishing pieces, else
      // (a line's run ends name the first vanishing leaf's piece) the nearest
      // in the same groups.
      auto groupsOf = [](const std::vector<LeafId>& ls) {
        std::vector<int> g;
        for (const auto& l : ls) g.push_back(l.group);
        std::sort(g.begin(), g.end());
        g.erase(std::unique(g.begin(), g.end()), g.end());
        return g;
      };
      int best = -1;
      for (int pass = 0; pass < 2 && best < 0; ++pass) {
        double bestD = 1e-6 * scale;
        for (size_t k = 0; k < child.graph.nodes().size(); ++k) {
          const auto& cn = child.graph.nodes()[k];
          if (pass == 0 ? cn.leaves != curve.leaves : groupsOf(cn.leaves) != groupsOf(curve.leaves)) continue;
          double d = (parent.nodes()[map[k]].x - q).norm();
          if (d < bestD) {
            bestD = d;
            best = static_cast<int>(k);
          }
        }
      }
      if (best < 0) {
        note(stats, "crossing of " + edge.stratum + " at x1 = " + std::to_string(c) + " has no slice node");
      } else {
        parent.addEdge({node, map[best], {q, parent.nodes()[map[best]].x}, EdgeKind::Link, ""});
      }
      break;  // the rest of this edge is now edge parent.edges().size()-1, scanned later
    }
  }
  std::vector<int> queries;
  for (int qn : child.queryNodes) queries.push_back(qn < 0 ? -1 : map[qn]);
  return queries;
}

/// The runs of the line x0 = c (in x1) that the free and blocked boxes of a
/// two-dimensional localization decide: the boxes are closed and their signs
/// hold on them, so on the line too. Boxes that meet end to end with the same
/// sign are joined (they share their bisection point exactly), so the line
/// is not cut into slivers at their joints.
SignedRuns signedRunsOn(const Localized& loc, double c) {
  std::vector<SignedRun> runs;
  for (int sign : {1, -1})
    for (const Box& X : sign > 0 ? loc.freeList : loc.blockedList)
      if (X[0].lo() <= c && c <= X[0].hi()) runs.push_back({X[1].lo(), X[1].hi(), sign});
  std::sort(runs.begin(), runs.end(), [](const SignedRun& a, const SignedRun& b) { return a.lo < b.lo; });
  SignedRuns out;
  std::vector<SignedRun>& joined = out.runs;
  for (const SignedRun& r : runs) {
    if (!joined.empty() && r.lo < joined.back().hi) {  // boxes on both sides of x0 = c overlap
      if (r.sign != joined.back().sign) {  // a point in and out of S: some bound is wrong
        ++out.conflicts;
        continue;
      }
      joined.back().hi = std::max(joined.back().hi, r.hi);
      continue;
    }
    if (!joined.empty() && r.lo == joined.back().hi && r.sign == joined.back().sign) {
      joined.back().hi = r.hi;
      continue;
    }
    if (!joined.empty() && r.lo == joined.back().hi) ++out.conflicts;  // a free and a blocked box touch
    joined.push_back(r);
  }
  return out;
}

// ------------------------------------------------------------ one level
LevelResult buildLevel(std::shared_ptr<const constraints::MinMaxSet> setPtr, const std::vector<Eigen::VectorXd>& queries,
                       const BuildOptions& opt, int depth) {
  const constraints::MinMaxSet& set = *setPtr;
  const int m = set.dimension();
  if (m == 1) return buildLine(set, queries);
  if (m > 3)
    throw Error("roadmap: sets of dimension " + std::to_string(m) +
                " need the Lagrange form of the silhouette (not implemented); dimension <= 3 supported");
  LevelResult res;
  const Box& box = set.box();
  const double scale = boxScale(box);
  auto progress = [&](double f, const std::string& s) {
    if (depth == 0 && opt.progress) opt.progress(f, s);
  };

  // 1. Localize.
  progress(0.0, "localize");
  Localized loc;
  loc.cancel = opt.cancel;
  loc.maxBytes = opt.maxLocalizeBytes;
  loc.keepSigned = m == 2;
  if (depth == 0 && opt.threads > 1) localizeInParallel(set, box, opt.localizeDepth, opt.threads, loc);
  else localize(set, box, 0, opt.localizeDepth, loc);
  if (cancelled(opt)) {
    res.stats.cancelled = true;
    return res;
  }
  res.stats.freeBoxes = loc.freeBoxes;
  res.stats.blockedBoxes = loc.blockedBoxes;
  res.stats.boundaryBoxes = loc.boundaryBoxes;
  std::vector<std::vector<LeafId>> combos;
  for (const auto& kv : loc.combos) combos.push_back(kv.first);
  res.stats.strata = static_cast<int>(combos.size());
  if (loc.degenerate)
    note(res.stats, "a leaf has a piece that vanishes identically on a box (a contact holding on an open set, "
                    "e.g. parallel edges sliding along each other): no curve follows it");
  if (loc.truncated)
    note(res.stats, "localization stopped at its memory budget of " + std::to_string(opt.maxLocalizeBytes >> 20) +
                        " MiB: part of the space was not searched for strata");
  if (loc.crowded > 0)
    note(res.stats, std::to_string(loc.crowded) + " localization box(es) with more than " + std::to_string(kMaxDecisive) + " possibly decisive pieces "
                    "at the depth limit (strata of the pieces left out not searched)");

  // 2. Events.
  progress(kEventsFrom, "events");
  AtomEvaluator ev(set);
  std::vector<Event> events;
  // Flat pieces' slice systems, decided once per piece (shared by the threads).
  std::map<LeafId, FlatSilhouette> flat;
  std::mutex flatMutex;
  auto flatOf = [&](LeafId leaf, const KrawczykOptions& ko) {
    {
      std::lock_guard<std::mutex> lock(flatMutex);
      auto it = flat.find(leaf);
      if (it != flat.end()) return it->second;
    }
    // A piece's combination {piece} is one stratum, so one thread asks (its
    // critical system first); the lock only guards the map.
    const FlatSilhouette f = flatSilhouette(setPtr, leaf, ko);
    std::lock_guard<std::mutex> lock(flatMutex);
    return flat.emplace(leaf, f).first->second;
  };
  // The systems of one candidate stratum are solved together, box by box,
  // so that their first steps on a box find its kinematic chain and piece
  // enclosures still cached (planar_3r within +-1.5 rad near a block: the
  // whole build 30.4 -> 27.8 s).
  const std::vector<EventSpec> specs = eventSystems(m, combos, &set);
  struct Pending {
    const EventSpec* spec;
    SquareSystem sys;
    KrawczykOptions ko;
    KrawczykResult kr;
  };
  // One candidate stratum: specs [first, last), all built on the same combination.
  struct Group {
    size_t first, last;
    std::vector<Event> events;
    BuildStats stats;  // undecided decisions (notes) and flat systems
  };
  std::vector<Group> groups;
  for (size_t s0 = 0, s1; s0 < specs.size(); s0 = s1) {
    for (s1 = s0; s1 < specs.size() && specs[s1].combo == specs[s0].combo; ++s1) {
    }
    groups.push_back({s0, s1, {}, {}});
  }
  auto solveGroup = [&](Group& grp) {
    std::vector<Pending> todo;
    for (size_t si = grp.first; si < grp.last; ++si) {
      const EventSpec& spec = specs[si];
      KrawczykOptions ko = opt.solver;
      ko.minWidth = std::max(ko.minWidth, 1e-9 * scale);
      ko.noJacobianWidth *= scale;
      if (spec.exclusionOnly) ko.maxBoxes = std::min(ko.maxBoxes, 20000);
      // A piece constant along a direction across the slices: its critical and
      // fold systems are decided once, in one slice (flatSilhouette), instead
      // of in every box where it may vanish.
      if (m == 3 && spec.leaves.size() == 1 && (spec.kind == EventKind::Critical || spec.kind == EventKind::Fold) &&
          flatAcrossSlices(set, spec.leaves[0])) {
        const FlatSilhouette f = flatOf(spec.leaves[0], ko);
        if (f.decided && (spec.kind == EventKind::Critical ? f.noCritical : f.noFold)) {
          ++grp.stats.flatSystems;
          continue;
        }
      }
      todo.push_back({&spec, ev.system(spec.atoms), ko, {}});
    }
    // Only where localization saw this combination can its stratum (hence
    // the event) lie: solve in each of those boxes (closed, so a root on a
    // shared face is found from both sides and kept once).
    for (int wi : loc.combos.at(specs[grp.first].combo)) {
      if (todo.empty() || cancelled(opt)) break;
      const Box& w = loc.boxes[wi];
      for (Pending& p : todo) {
        // Sub-boxes where the stratum cannot lie hold no event of it (a root
        // there would be refuted by its membership). The test costs about a
        // solver step, so it starts once a box has needed a few (kHoldAfter).
        // A cancel drops the remaining boxes at once (the build then returns cancelled).
        // Its scope over w (the leaves that may be maximal there) is found
        // once, and then only those leaves are bounded over each sub-box.
        int calls = 0;
        std::optional<StratumScope> scope;
        KrawczykResult part = solveSquareSystem(p.sys, w, p.ko, [&](const Interval* sub) {
          if (cancelled(opt)) return true;
          if (++calls <= kHoldAfter) return false;
          if (!scope) scope = stratumScope(set, p.spec->leaves, w.data());
          return !mayHoldStratum(set, p.spec->leaves, sub, &*scope);
        });
        for (auto& r : part.roots) {
          bool seen = false;
          for (const auto& q : p.kr.roots) seen = seen || meets(q.box, r.box.data());
          if (!seen) p.kr.roots.push_back(std::move(r));
        }
        for (auto& u : part.undecided) p.kr.undecided.push_back(std::move(u));
        p.kr.boxesProcessed += part.boxesProcessed;
      }
    }
    if (cancelled(opt)) return;
    for (Pending& p : todo) {
      const EventSpec& spec = *p.spec;
      for (auto& r : p.kr.roots) {
        Certainty c = stratumMembership(set, spec.leaves, r.box.data());
        if (c == Certainty::Refuted) continue;
        if (spec.needsHessianBounds && !ev.hasHessianBounds()) c = Certainty::Undecided;
        grp.events.push_back({spec, r.x, r.box, c});
      }
      if (!p.kr.undecided.empty()) {
        // Boxes neither excluded nor proven: keep those that may touch S as undecided.
        int kept = 0;
        for (const auto& ub : p.kr.undecided) {
          if (stratumMembership(set, spec.leaves, ub.data()) == Certainty::Refuted) continue;
          ++kept;
        }
        if (kept > 0)
          note(grp.stats, spec.key() + ": " + std::to_string(kept) + " box(es) not decided" +
                              (spec.exclusionOnly ? " (fold: no third-order bounds; located by tracing)" : ""));
      }
    }
  };
  // The strata are independent: at the top level the threads take them, the
  // most localization boxes first (the long ones do not end up last), and
  // their results are joined in stratum order, so the graph does not depend
  // on the threads.
  std::vector<size_t> order(groups.size());
  for (size_t g = 0; g < order.size(); ++g) order[g] = g;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return loc.combos.at(specs[groups[a].first].combo).size() > loc.combos.at(specs[groups[b].first].combo).size();
  });
  parallelFor(order.size(), depth == 0 ? opt.threads : 1, opt.cancel, [&](size_t k, bool main) {
    solveGroup(groups[order[k]]);
    const size_t pct = (k + 1) * 100 / order.size();
    if (main && pct != k * 100 / order.size()) progress(kEventsFrom + (kTraceFrom - kEventsFrom) * 0.01 * static_cast<double>(pct), "events");
  });
  if (cancelled(opt)) {
    res.stats.cancelled = true;
    return res;
  }
  for (Group& grp : groups) {
    for (auto& e : grp.events) events.push_back(std::move(e));
    res.stats.merge(grp.stats);
  }
  for (const auto& e : events)
    if (e.certainty == Certainty::Undecided) {
      std::string w;
      for (const auto& b : e.box) w += " " + std::to_string(b.width());
      // The event stays a node with its slices. If it is not in S, no edge
      // proven inside S ends at it (S is closed, so an endpoint of such an
      // edge lies in S) and its slices are exact: components can only be
      // joined through points of S, so a "no path" stays sound.
      remark(res.stats, "event " + e.spec.key() + " membership undecided (box widths" + w + ")");
    }

  // 3. Trace every curve through its events.
  progress(kTraceFrom, "trace");
  std::map<std::string, CurveSpec> curves;
  std::map<std::string, std::vector<int>> onCurve;  // event indices per curve
  for (size_t i = 0; i < events.size(); ++i)
    for (const auto& c : events[i].spec.curves) {
      curves[c.key()] = c;
      onCurve[c.key()].push_back(static_cast<int>(i));
    }
  // Events at one point (several systems vanishing at the same configuration,
  // as where a polygon vertex touches a vertex) are one node.
  std::vector<int> same(events.size());
  for (size_t i = 0; i < events.size(); ++i) {
    same[i] = static_cast<int>(i);
    for (size_t j = 0; j < i; ++j)
      if ((events[j].x - events[i].x).norm() <= 1e-9 * (1.0 + events[i].x.norm())) {
        same[i] = same[j];
        break;
      }
  }
  // Points where a Critical or Fold event lies (by their first event).
  std::vector<char> turns(events.size(), 0);
  for (size_t i = 0; i < events.size(); ++i)
    if (events[i].spec.kind == EventKind::Critical || events[i].spec.kind == EventKind::Fold) turns[same[i]] = 1;
  auto nodeOf = [&](int ei) {
    Event& e = events[same[ei]];
    if (e.node < 0)
      e.node = res.graph.addNode({e.x, e.spec.kind == EventKind::Critical || e.spec.kind == EventKind::Fold
                                           ? NodeKind::Critical : NodeKind::Event,
                                  e.certainty, e.spec.leaves, e.spec.key()});
    return e.node;
  };
  TraceOptions to = opt.trace;
  to.initialStep *= scale;
  to.maxStep *= scale;
  to.minStep *= scale;
  for (const auto& [key, curve] : curves) {
    const std::vector<int>& idx = onCurve[key];
    std::vector<Eigen::VectorXd> pts;
    for (int i : idx) pts.push_back(events[i].x);
    std::set<std::pair<int, int>> done;  // (local event, direction)
    for (size_t s = 0; s < idx.size(); ++s)
      for (int dir : {1, -1}) {
        if (done.count({static_cast<int>(s), dir})) continue;
        if (cancelled(opt)) {
          res.stats.cancelled = true;
          return res;
        }
        done.insert({static_cast<int>(s), dir});
        TraceResult tr = traceCurve(ev, curve, box, pts, static_cast<int>(s), dir, to);
        if (tr.status == TraceResult::LeftBox && tr.polyline.size() >= 2) {
          // Leaving the box is fine when the piece lies outside S (box faces
          // are leaves, so a piece in S meets one at an event). A point of it
          // in S means an event on it was not found.
          Eigen::VectorXd mid = tr.polyline[tr.polyline.size() / 2];
          if (pointOnStratum(set, curve.leaves, mid) == Certainty::Refuted) {
            if (changesAlong(set, curve.leaves, tr.polyline, Certainty::Refuted, 1e-9 * scale))
              note(res.stats, "trace of " + key + " left the box outside S but holds points of S: an event on it was not found");
            continue;
          }
        }
        if (tr.status != TraceResult::ReachedEvent || tr.polyline.size() < 2) {
          note(res.stats, "trace of " + key + " did not reach an event (status " + std::to_string(tr.status) + ")");
          continue;
        }
        // Mark the reverse traversal from the end event as done.
        {
          Eigen::VectorXd F;
          Eigen::MatrixXd J;
          ev.curve(curve, pts[tr.endEvent].data(), F, J);
          Eigen::VectorXd t = curveTangent(J);
          const auto& pl = tr.polyline;
          Eigen::VectorXd back = pl[pl.size() - 2] - pl.back();
          done.insert({tr.endEvent, back.dot(t) >= 0 ? 1 : -1});
        }
        // Split at inserted critical points; classify each piece at its middle.
        std::vector<int> cuts{0};
        for (int ci : tr.criticalAt) {
          // A sign change of the x1-tangent at an end that is a critical
          // point or a fold is that end's event (a trace that starts at a
          // critical point, whose tangent has x1 part zero up to rounding,
          // may see one in its first step).
          const Eigen::VectorXd& q = tr.polyline[ci];
          if (((q - tr.polyline.front()).norm() <= 1e-9 * scale && turns[same[idx[s]]]) ||
              ((q - tr.polyline.back()).norm() <= 1e-9 * scale && turns[same[idx[tr.endEvent]]]))
            continue;
          // A sign change of the x1-tangent outside S bounds no piece of the roadmap.
          if (pointOnStratum(set, curve.leaves, q) != Certainty::Refuted) cuts.push_back(ci);
        }
        cuts.push_back(static_cast<int>(tr.polyline.size()) - 1);
        int prevNode = nodeOf(idx[s]);
        for (size_t k = 0; k + 1 < cuts.size(); ++k) {
          int endNode;
          if (k + 2 == cuts.size()) {
            endNode = nodeOf(idx[tr.endEvent]);
          } else {
            endNode = res.graph.addNode({tr.polyline[cuts[k + 1]], NodeKind::Critical, Certainty::Undecided,
                                         curve.leaves, "fold:" + key});
            note(res.stats, "critical point of pi1 on " + key + " found by tracing (uniqueness not certified)");
          }
          std::vector<Eigen::VectorXd> pl(tr.polyline.begin() + cuts[k], tr.polyline.begin() + cuts[k + 1] + 1);
          // Classified at a point of the curve: an inner vertex of the
          // polyline (a corrected point), or the chord's midpoint corrected
          // onto the curve (the chord itself may run where the stratum does not).
          Eigen::VectorXd mid = pl[pl.size() / 2];
          bool onCurve = true;
          if (pl.size() <= 2) {
            // Across the chord, not at fixed x1: along a curve that runs
            // nearly parallel to the slices, holding x1 would slide the point
            // along the curve, far from a chord that the curve is close to.
            const Eigen::VectorXd chord = pl.back() - pl.front();
            mid = 0.5 * (pl.front() + pl.back());
            const Eigen::VectorXd guess = mid;
            // Newton must stay near the chord (not jump to another branch).
            onCurve = chord.norm() > 0 && correctInHyperplane(ev, curve, chord / chord.norm(), mid) &&
                      (mid - guess).norm() <= 0.1 * chord.norm();
          }
          Certainty mc = onCurve ? pointOnStratum(set, curve.leaves, mid) : Certainty::Undecided;
          // Between events the piece is on the stratum throughout or nowhere;
          // a polyline point that says otherwise means an event was missed.
          if (mc != Certainty::Undecided && changesAlong(set, curve.leaves, pl, mc, 1e-9 * scale))
            note(res.stats, "piece of " + key + " is on the stratum only in part: an event on it was not found");
          if (mc == Certainty::Proven) {
            res.graph.addEdge({prevNode, endNode, pl, EdgeKind::Silhouette, key});
            ++res.stats.silhouetteCurves;
          } else if (mc == Certainty::Undecided) {
            note(res.stats, "piece of " + key + " membership undecided (dropped)");
          }
          prevNode = endNode;
        }
      }
  }

  // 4. Critical values: x1 of every node in S (events and critical points),
  // but for the joins, where curves meet and run on through and the slices
  // keep their topology: a gap that holds joins behaves as one without them
  // (docs/roadmap.md, "Joins are no critical values"). They only keep the
  // slices away from them. A node is a join when
  //  - only Meet events (a silhouette curve ending on an edge or a contact
  //    curve: the boundary points B of (4.25)) or Vertex events lie there,
  //    no critical point or fold;
  //  - its edges leave it towards smaller and towards larger x1, so every
  //    curve that reaches it goes on, whichever way a slice lies;
  //  - S is proven to be one side of a graph across the slices around it
  //    (graphAcrossSlices over its events' boxes): pi1 is locally trivial
  //    on S there, so no slice component begins, ends, splits or merges.
  const size_t nodes = res.graph.nodes().size();
  std::vector<char> sides(nodes, 0), candidate(nodes, 0);  // sides: bit 1 towards smaller x1, bit 2 larger
  std::vector<Box> around(nodes);
  for (const RoadmapEdge& e : res.graph.edges()) {
    if (e.a == e.b) continue;  // a loop is not counted (fewer joins: conservative)
    const auto& pl = e.polyline;
    const double da = pl[1][0] - pl[0][0], db = pl[pl.size() - 2][0] - pl.back()[0];
    if (da != 0) sides[e.a] |= da < 0 ? 1 : 2;
    if (db != 0) sides[e.b] |= db < 0 ? 1 : 2;
  }
  for (size_t i = 0; i < events.size(); ++i) {
    const int n = events[same[i]].node;
    if (n >= 0 && sides[n] == 3) candidate[n] = 1;
  }
  for (size_t i = 0; i < events.size(); ++i) {
    const int n = events[same[i]].node;
    if (n < 0 || !candidate[n]) continue;
    const Event& e = events[i];
    if ((e.spec.kind != EventKind::Meet && e.spec.kind != EventKind::Vertex) || e.certainty != Certainty::Proven) {
      candidate[n] = 0;
      continue;
    }
    if (around[n].empty()) around[n] = e.box;
    else
      for (int k = 0; k < m; ++k) around[n][k] = algebra::hull(around[n][k], e.box[k]);
  }
  std::vector<char> essential(nodes, 1);
  for (size_t n = 0; n < nodes; ++n)
    if (candidate[n] && graphAcrossSlices(set, around[n].data())) {
      essential[n] = 0;
      res.graph.mutableNodes()[n].kind = NodeKind::Join;
    }
  std::vector<double> values, joins;
  for (size_t n = 0; n < res.graph.nodes().size(); ++n)
    (essential[n] ? values : joins).push_back(res.graph.nodes()[n].x[0]);
  for (size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    // An isolated critical point (no curve traced through it) still needs its slices.
    if (events[same[i]].node < 0 && e.spec.kind == EventKind::Critical && e.certainty != Certainty::Refuted) {
      nodeOf(static_cast<int>(i));
      values.push_back(e.x[0]);
    }
  }
  res.stats.criticalPoints = static_cast<int>(values.size());
  res.stats.joins = static_cast<int>(joins.size());
  std::sort(values.begin(), values.end());
  std::sort(joins.begin(), joins.end());
  std::vector<double> uniq;
  for (double v : values)
    if (uniq.empty() || v - uniq.back() > 1e-10 * scale) uniq.push_back(v);
    else if (v != uniq.back()) note(res.stats, "two critical values coincide within 1e-10 (not in general position)");
  // One slice in every gap between consecutive critical values, and one just
  // outside the first and the last. All slices of a gap are alike (no
  // critical value between them, and the silhouette curves cross the whole
  // gap or end on curves that do), so one serves for both of its ends. It is
  // put where it is farthest from every node's x1: at the middle of the
  // widest stretch of the gap between joins, as slices near a node hold
  // nearly tangent curves or nearly coincident points, which no solver
  // separates.
  std::vector<double> sliceAt;
  if (!uniq.empty()) {
    sliceAt.push_back(uniq.front() - opt.sliceOffset * scale);
    auto join = joins.begin();
    for (size_t i = 0; i + 1 < uniq.size(); ++i) {
      double lo = uniq[i], best = 0.5 * (uniq[i] + uniq[i + 1]), widest = 0;
      while (join != joins.end() && *join <= uniq[i]) ++join;
      for (; join != joins.end() && *join < uniq[i + 1]; lo = *join++)
        if (*join - lo > widest) widest = *join - lo, best = 0.5 * (lo + *join);
      if (uniq[i + 1] - lo > widest) best = 0.5 * (lo + uniq[i + 1]);
      sliceAt.push_back(best);
    }
    sliceAt.push_back(uniq.back() + opt.sliceOffset * scale);
  }

  // 5. Slices (and the slices through query points, Algorithm 4.5).
  progress(kSlicesFrom, "slices");
  struct Job {
    double c;
    std::vector<Eigen::VectorXd> q;
    std::vector<int> queryIndex;
  };
  std::vector<Job> jobs;
  for (double c : sliceAt)
    if (box[0].contains(c)) jobs.push_back({c, {}, {}});
  for (size_t i = 0; i < queries.size(); ++i) {
    auto it = std::find_if(jobs.begin(), jobs.end(), [&](const Job& j) { return j.c == queries[i][0]; });
    if (it == jobs.end()) {
      jobs.push_back({queries[i][0], {}, {}});
      it = jobs.end() - 1;
    }
    it->q.push_back(queries[i].tail(m - 1));
    it->queryIndex.push_back(static_cast<int>(i));
  }
  std::vector<LevelResult> children(jobs.size());
  auto runJob = [&](size_t j) {
    auto slice = std::make_shared<SliceSet>(setPtr, jobs[j].c);
    if (m == 2) return buildLine(*slice, jobs[j].q, signedRunsOn(loc, jobs[j].c));
    return buildLevel(slice, jobs[j].q, opt, depth + 1);
  };
  parallelFor(jobs.size(), depth == 0 ? opt.threads : 1, opt.cancel, [&](size_t j, bool main) {
    children[j] = runJob(j);
    if (main) progress(kSlicesFrom + (kMergeFrom - kSlicesFrom) * static_cast<double>(j + 1) / jobs.size(), "slices");
  });
  if (cancelled(opt)) {
    res.stats.cancelled = true;
    return res;
  }
  progress(kMergeFrom, "merge");
  res.queryNodes.assign(queries.size(), -1);
  for (size_t j = 0; j < jobs.size(); ++j) {
    // A slice's notes say where it is (the first coordinate of this level).
    char where[64];
    std::snprintf(where, sizeof where, "slice x1 = %.17g: ", jobs[j].c);
    const std::string prefix = BuildStats::kRemarkPrefix;
    for (auto& n : children[j].stats.notes) {
      const size_t at = n.compare(0, prefix.size(), prefix) == 0 ? prefix.size() : 0;
      n.insert(at, where);
    }
    res.stats.merge(children[j].stats);
    ++res.stats.slices;
    std::vector<int> qn = mergeSlice(set, res.graph, jobs[j].c, children[j], res.stats);
    for (size_t k = 0; k < jobs[j].queryIndex.size(); ++k) res.queryNodes[jobs[j].queryIndex[k]] = qn[k];
  }
  progress(1.0, "done");
  return res;
}

} // namespace canny::roadmap

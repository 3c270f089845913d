#pragma once
/// \file
/// \brief Truth sets of predicates along a path parameter s (thesis §2.4):
/// sorted lists of disjoint closed intervals, merged by the linear-time
/// intersection and union of the thesis ("algorithm intersect"), and combined
/// over many constraints in divide-and-conquer phases, O(N log N).
///
/// Certification. A predicate's truth set is carried as three lists: `outer`
/// (every s where it may hold: certain parts, root enclosures and undecided
/// pieces), `inner` (where it provably holds) and `unresolved` (pieces that
/// root isolation could not decide). AND and OR are monotone, so outer and
/// inner propagate exactly through the AND-OR tree of (2.13); the tree only
/// negates at the leaves (a leaf is {num <= 0} or {num >= 0}).
/// Every endpoint carries the id of the primitive that produced it, so the
/// contact that starts a collision interval can be named (figure 2.3).

#include <cstdint>
#include <vector>

namespace canny::collision {

/// \brief A closed interval [lo, hi] of the path parameter with the ids of
/// the primitives that produced its ends (-1: none).
struct Span {
  double lo = 0.0, hi = 0.0;
  std::int64_t tagLo = -1, tagHi = -1;
};

/// Sorted, pairwise disjoint spans (touching spans are merged).
using IntervalList = std::vector<Span>;

/// Appends s (sorted after the last span), coalescing overlapping or touching spans.
void appendSpan(IntervalList& list, const Span& s);
/// \brief Intersection, linear in |a| + |b| (the thesis' merge).
IntervalList intersectLists(const IntervalList& a, const IntervalList& b);
/// \brief Union, linear in |a| + |b|; overlapping or touching spans coalesce.
IntervalList uniteLists(const IntervalList& a, const IntervalList& b);
/// \brief a minus the open interiors of the spans of b (closed result), linear.
IntervalList subtractInteriors(const IntervalList& a, const IntervalList& b);
/// Total length.
double measure(const IntervalList& a);
/// True iff some span of a intersects [lo, hi].
bool intersects(const IntervalList& a, double lo, double hi);

/// \brief Three-list truth set (see file comment). Invariant: inner ⊆ outer,
/// unresolved ⊆ outer.
struct TruthSet {
  IntervalList outer, inner, unresolved;

  /// True everywhere on [lo, hi] (proven), tagged with `tag`.
  static TruthSet full(double lo, double hi, std::int64_t tag);
  /// Nowhere true.
  static TruthSet none() { return {}; }
  bool certainlyEmpty() const { return outer.empty(); }
  /// Proven true on all of [lo, hi].
  bool certainlyCovers(double lo, double hi) const;
};

/// Kleene AND / OR of truth sets.
TruthSet andSets(const TruthSet& a, const TruthSet& b);
TruthSet orSets(const TruthSet& a, const TruthSet& b);

/// \brief AND / OR of many sets merged pairwise in phases (divide and
/// conquer of §2.4): O(I log N) for N sets of I intervals in total.
TruthSet andAll(std::vector<TruthSet> sets);
TruthSet orAll(std::vector<TruthSet> sets);

} // namespace canny::collision

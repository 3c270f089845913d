#include "canny_planner/collision/interval_list.h"

#include <algorithm>

namespace canny::collision {

namespace {

/// Appends s to out, coalescing with the last span when they overlap or touch.
void appendCoalesced(IntervalList& out, const Span& s) {
  if (!out.empty() && s.lo <= out.back().hi) {
    if (s.hi > out.back().hi) {
      out.back().hi = s.hi;
      out.back().tagHi = s.tagHi;
    }
    return;
  }
  out.push_back(s);
}

} // namespace

void appendSpan(IntervalList& list, const Span& s) { appendCoalesced(list, s); }

IntervalList intersectLists(const IntervalList& a, const IntervalList& b) {
  IntervalList out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const Span& x = a[i];
    const Span& y = b[j];
    if (x.hi < y.lo) {
      ++i;
    } else if (y.hi < x.lo) {
      ++j;
    } else {
      Span r;
      if (x.lo >= y.lo) {
        r.lo = x.lo;
        r.tagLo = x.tagLo;
      } else {
        r.lo = y.lo;
        r.tagLo = y.tagLo;
      }
      if (x.hi <= y.hi) {
        r.hi = x.hi;
        r.tagHi = x.tagHi;
      } else {
        r.hi = y.hi;
        r.tagHi = y.tagHi;
      }
      appendCoalesced(out, r);
      if (x.hi < y.hi) ++i; else ++j;
    }
  }
  return out;
}

IntervalList uniteLists(const IntervalList& a, const IntervalList& b) {
  IntervalList out;
  out.reserve(a.size() + b.size());
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    const bool takeA = j >= b.size() || (i < a.size() && a[i].lo <= b[j].lo);
    appendCoalesced(out, takeA ? a[i++] : b[j++]);
  }
  return out;
}

IntervalList subtractInteriors(const IntervalList& a, const IntervalList& b) {
  IntervalList out;
  size_t j = 0;
  for (const Span& s : a) {
    Span cur = s;
    bool alive = true;
    while (j < b.size() && b[j].hi <= cur.lo) ++j;
    for (size_t k = j; k < b.size() && b[k].lo < cur.hi; ++k) {
      const Span& m = b[k];
      if (m.lo > cur.lo) {
        Span left = cur;
        left.hi = m.lo;
        left.tagHi = m.tagLo;
        out.push_back(left);
      }
      if (m.hi >= cur.hi) {
        // The rest of cur lies in m's interior except possibly its end point.
        if (m.hi == cur.hi && m.lo < cur.hi) {
          // closed end point survives
          Span pt = cur;
          pt.lo = cur.hi;
          pt.tagLo = cur.tagHi;
          out.push_back(pt);
        }
        alive = false;
        break;
      }
      cur.lo = m.hi;
      cur.tagLo = m.tagHi;
    }
    if (alive) out.push_back(cur);
  }
  IntervalList merged;
  for (const Span& s : out) appendCoalesced(merged, s);
  return merged;
}

double measure(const IntervalList& a) {
  double m = 0.0;
  for (const Span& s : a) m += s.hi - s.lo;
  return m;
}

bool intersects(const IntervalList& a, double lo, double hi) {
  auto it = std::lower_bound(a.begin(), a.end(), lo,
                             [](const Span& s, double v) { return s.hi < v; });
  return it != a.end() && it->lo <= hi;
}

TruthSet TruthSet::full(double lo, double hi, std::int64_t tag) {
  TruthSet t;
  t.outer.push_back({lo, hi, tag, tag});
  t.inner = t.outer;
  return t;
}

bool TruthSet::certainlyCovers(double lo, double hi) const {
  for (const Span& s : inner)
    if (s.lo <= lo && hi <= s.hi) return true;
  return false;
}

TruthSet andSets(const TruthSet& a, const TruthSet& b) {
  TruthSet r;
  r.outer = intersectLists(a.outer, b.outer);
  if (r.outer.empty()) return r;
  r.inner = intersectLists(a.inner, b.inner);
  if (!a.unresolved.empty() || !b.unresolved.empty())
    r.unresolved = uniteLists(intersectLists(a.unresolved, b.outer), intersectLists(b.unresolved, a.outer));
  return r;
}

TruthSet orSets(const TruthSet& a, const TruthSet& b) {
  TruthSet r;
  r.outer = uniteLists(a.outer, b.outer);
  r.inner = uniteLists(a.inner, b.inner);
  if (!a.unresolved.empty() || !b.unresolved.empty())
    r.unresolved = subtractInteriors(uniteLists(a.unresolved, b.unresolved), r.inner);
  return r;
}

namespace {
template <class Op>
TruthSet mergeAll(std::vector<TruthSet> sets, Op op) {
  if (sets.empty()) return TruthSet::none();
  while (sets.size() > 1) {
    std::vector<TruthSet> next;
    next.reserve((sets.size() + 1) / 2);
    for (size_t k = 0; k + 1 < sets.size(); k += 2) next.push_back(op(sets[k], sets[k + 1]));
    if (sets.size() % 2) next.push_back(std::move(sets.back()));
    sets = std::move(next);
  }
  return std::move(sets.front());
}
} // namespace

TruthSet andAll(std::vector<TruthSet> sets) { return mergeAll(std::move(sets), andSets); }
TruthSet orAll(std::vector<TruthSet> sets) { return mergeAll(std::move(sets), orSets); }

} // namespace canny::collision

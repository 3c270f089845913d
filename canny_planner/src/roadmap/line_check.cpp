#include "canny_planner/roadmap/line_check.h"

#include <algorithm>
#include <cmath>

namespace canny::roadmap {

using algebra::Interval;

namespace {

// Sign of a group (the max of its leaves) on a parameter piece: +1 / -1
// proven, 0 a root enclosure (proven simple root of `leaf` inside), 2
// undecided (`leaf`: the leaf that may vanish there, if one is known).
struct Piece {
  double lo, hi;
  int sign;
  LeafId leaf;
};

/// One group along the segment. Where its bounds leave one leaf as the only
/// possible maximum, that leaf's roots are isolated (interval Newton on
/// monotone pieces, else bisection); elsewhere the group is bisected. Leaves
/// that are never the maximum cost nothing.
class GroupOnLine {
public:
  GroupOnLine(const constraints::MinMaxSet& set, int group, const Eigen::VectorXd& p0, const Eigen::VectorXd& d,
              const LineOptions& opt)
      : set_(set), g_(group), p0_(p0), d_(d), opt_(opt), n_(set.dimension()), bs_(set.numLeaves(group)) {}

  /// Pieces covering [0, 1]; only the parameter runs in `alive` (sorted,
  /// disjoint) are analysed, the rest is given sign +1, which leaves the
  /// minimum over groups to the group that proved it negative.
  std::vector<Piece> analyze(const std::vector<std::pair<double, double>>& alive) {
    pieces_.clear();
    double at = 0.0;
    for (const auto& [lo, hi] : alive) {
      if (lo > at) push(at, lo, 1, -1);
      run(Interval(lo, hi), 0, -1);
      at = hi;
    }
    if (at < 1.0) push(at, 1.0, 1, -1);
    return pieces_;
  }

private:
  std::vector<Interval> boxOf(const Interval& T) const {
    std::vector<Interval> X(n_);
    for (int i = 0; i < n_; ++i) X[i] = Interval(p0_[i]) + T * Interval(d_[i]);
    return X;
  }
  /// Group bounds over T into bs_; returns their max.
  Interval groupMax(const Interval& T) {
    ++evaluations_;
    set_.groupBounds(g_, boxOf(T).data(), bs_.data());
    Interval mx = bs_[0];
    for (size_t j = 1; j < bs_.size(); ++j) mx = algebra::max(mx, bs_[j]);
    return mx;
  }
  /// A leaf that is the maximum everywhere on T (by bs_), or -1: one leaf
  /// above all others, or leaves that may be the maximum all being one and the
  /// same piece there (merged duplicates, docs/roadmap.md).
  int dominant(const Interval& T) const {
    int best = 0;
    for (size_t j = 1; j < bs_.size(); ++j)
      if (bs_[j].lo() > bs_[best].lo()) best = static_cast<int>(j);
    bool alone = true;
    for (size_t j = 0; j < bs_.size() && alone; ++j)
      alone = static_cast<int>(j) == best || bs_[j].hi() < bs_[best].lo();
    if (alone) return best;
    const std::vector<Interval> X = boxOf(T);
    std::vector<int> cand;
    int piece = -1;
    for (size_t j = 0; j < bs_.size(); ++j) {
      if (bs_[j].hi() < bs_[best].lo()) continue;
      bool degenerate = false;  // a piece vanishing identically could be the leaf's value too
      set_.candidatePieces(g_, static_cast<int>(j), X.data(), cand, &degenerate);
      if (degenerate || cand.size() != 1 || (piece >= 0 && cand[0] != piece)) return -1;
      piece = cand[0];
    }
    return best;
  }
  /// A leaf that may be the maximum and vanish on the last groupMax() box,
  /// to name an undecided piece by (-1 if none).
  int zeroCandidate() const {
    double top = bs_[0].lo();
    for (const auto& b : bs_) top = std::max(top, b.lo());
    for (size_t j = 0; j < bs_.size(); ++j)
      if (bs_[j].containsZero() && bs_[j].hi() >= top) return static_cast<int>(j);
    return -1;
  }
  Interval f(int leaf, const Interval& T) {
    ++evaluations_;
    return set_.bound(g_, leaf, boxOf(T).data());
  }
  Interval df(int leaf, const Interval& T) const {
    std::vector<Interval> X = boxOf(T), g(n_);
    set_.gradientBound(g_, leaf, X.data(), g.data());
    Interval s(0.0);
    for (int i = 0; i < n_; ++i) s = s + g[i] * Interval(d_[i]);
    return s;
  }
  void push(double lo, double hi, int sign, int leaf) {
    if (hi < lo) return;
    const LeafId id = leaf >= 0 ? LeafId{g_, leaf} : LeafId{};
    // Adjacent pieces of one sign join (undecided ones only when they name the
    // same leaf, so each end of a run keeps the leaf that vanishes there).
    if (!pieces_.empty() && pieces_.back().sign == sign && sign != 0 && pieces_.back().hi == lo &&
        (sign != 2 || pieces_.back().leaf == id)) {
      pieces_.back().hi = hi;
      return;
    }
    pieces_.push_back({lo, hi, sign, id});
  }
  /// leaf >= 0: that leaf is known to be the group's maximum on T.
  void run(const Interval& T, int depth, int leaf) {
    Interval F = leaf >= 0 ? f(leaf, T) : groupMax(T);
    if (F.certainlyPositive()) return push(T.lo(), T.hi(), 1, leaf);
    if (F.certainlyNegative()) return push(T.lo(), T.hi(), -1, leaf);
    if (leaf < 0) leaf = dominant(T);
    const int name = leaf >= 0 ? leaf : zeroCandidate();  // here bs_ is T's (groupMax above)
    if (T.hi() <= T.lo() || static_cast<int>(pieces_.size()) > opt_.maxPiecesPerLeaf || depth > 200 ||
        evaluations_ > 40 * opt_.maxPiecesPerLeaf)
      return push(T.lo(), T.hi(), 2, name);
    if (leaf >= 0) {
      const Interval D = df(leaf, T);
      if (!D.containsZero() && D.isFinite()) return monotone(T, depth, leaf, D);
    }
    if (T.width() < opt_.minWidth) return push(T.lo(), T.hi(), 2, name);
    double c = T.mid();
    // A dominant leaf stays dominant on the halves (enclosures only shrink).
    run(Interval(T.lo(), c), depth + 1, leaf);
    run(Interval(c, T.hi()), depth + 1, leaf);
  }

  /// Proven sign of the leaf at the point t: +1, -1, or 0 where its
  /// enclosure there holds zero.
  int signAtPoint(int leaf, double t) {
    const Interval F = f(leaf, Interval(t));
    return F.certainlyPositive() ? 1 : (F.certainlyNegative() ? -1 : 0);
  }
  /// The leaf, the group's maximum on T, is strictly monotone there (its
  /// derivative bound D excludes zero): it has at most one root on T, one
  /// sign before it and the other after. Interval Newton narrows the place of
  /// the root; then a bisection on proven point signs narrows it to where the
  /// arithmetic can no longer tell. Each side then takes its sign from a
  /// proven point (monotonicity carries it to the whole side), and the place
  /// between is one root enclosure, or undecided where no root is proven.
  /// Bisecting such a place as if nothing were known would instead leave
  /// proven pieces of one sign between undecided ones, each a separate run.
  void monotone(const Interval& T, int depth, int leaf, const Interval& D) {
    const int before = D.hi() < 0 ? 1 : -1, after = -before;
    Interval R = T;
    bool proven = false;
    for (int it = 0; it < 60; ++it) {
      const double m = R.mid();
      const Interval Fm = f(leaf, Interval(m));
      const Interval N = Interval(m) - Fm / D;
      const Interval Rn = algebra::intersect(R, N);
      if (Rn.isEmpty()) {
        R = Interval::empty();  // no root on T: one sign
        break;
      }
      if (R.interiorContains(N)) proven = true;
      const bool progress = Rn.width() < 0.5 * R.width();
      R = Rn;
      if (R.width() <= opt_.minWidth * 0.5 || !progress) break;
    }
    if (R.isEmpty()) {
      // One sign on T; monotone, so |leaf| is largest at an end.
      int s = signAtPoint(leaf, T.lo());
      if (s == 0) s = signAtPoint(leaf, T.hi());
      if (s == 0) s = signAtPoint(leaf, T.mid());
      return push(T.lo(), T.hi(), s == 0 ? 2 : s, leaf);
    }
    double lo = R.lo(), hi = R.hi();
    int sLo = signAtPoint(leaf, lo), sHi = signAtPoint(leaf, hi);
    if (sLo == after || sHi == before) {
      // The root is not inside R: T has one sign (no root outside R either).
      return push(T.lo(), T.hi(), sLo == after ? after : before, leaf);
    }
    // Bisection on point signs. Points whose sign is not proven form a zone
    // [zLo, zHi]; the ends then move on towards it alone, each as far as a
    // sign is proven.
    bool zone = false;
    double zLo = 0, zHi = 0;
    for (int it = 0; it < 400; ++it) {
      const double gapL = zone ? zLo - lo : hi - lo, gapR = zone ? hi - zHi : 0.0;
      if (std::max(gapL, gapR) <= opt_.minWidth) break;
      const double m = !zone ? 0.5 * (lo + hi) : (gapL >= gapR ? 0.5 * (lo + zLo) : 0.5 * (zHi + hi));
      if (!(m > lo && m < hi)) break;
      const int s = signAtPoint(leaf, m);
      if (s == before) {
        lo = m;
        sLo = before;
      } else if (s == after) {
        hi = m;
        sHi = after;
      } else {
        zLo = zone ? std::min(zLo, m) : m;
        zHi = zone ? std::max(zHi, m) : m;
        zone = true;
      }
      if (zone) {
        zLo = std::max(zLo, lo);
        zHi = std::min(zHi, hi);
        zone = zLo <= zHi;
      }
    }
    // Outside [lo, hi] no root: one sign on each side. At a proven end it is
    // that end's (monotone); else it is still to be found.
    auto side = [&](double a, double b, int sEnd) {
      if (b <= a) return;
      if (sEnd != 0) return push(a, b, sEnd, leaf);
      int s = signAtPoint(leaf, a == T.lo() ? a : b);
      if (s == 0) s = signAtPoint(leaf, 0.5 * (a + b));
      if (s != 0) return push(a, b, s, leaf);
      if (depth < 200) return run(Interval(a, b), depth + 1, leaf);
      push(a, b, 2, leaf);
    };
    side(T.lo(), lo, sLo);
    const bool root = proven || (sLo == before && sHi == after);
    push(lo, hi, root ? 0 : 2, leaf);
    side(hi, T.hi(), sHi);
  }

  const constraints::MinMaxSet& set_;
  int g_;
  const Eigen::VectorXd& p0_;
  Eigen::VectorXd d_;
  const LineOptions& opt_;
  int n_;
  std::vector<Interval> bs_;
  std::vector<Piece> pieces_;
  long evaluations_ = 0;  // budget: a leaf vanishing along the whole segment ends undecided
};

/// The runs of `alive` outside the pieces of sign -1 (both sorted).
std::vector<std::pair<double, double>> withoutNegative(const std::vector<std::pair<double, double>>& alive,
                                                       const std::vector<Piece>& ps) {
  std::vector<std::pair<double, double>> out;
  size_t k = 0;
  for (auto [lo, hi] : alive) {
    while (k < ps.size() && ps[k].hi <= lo) ++k;
    for (size_t j = k; j < ps.size() && ps[j].lo < hi && lo < hi; ++j) {
      if (ps[j].sign != -1) continue;
      if (ps[j].lo > lo) out.push_back({lo, std::min(hi, ps[j].lo)});
      lo = std::max(lo, ps[j].hi);
    }
    if (lo < hi) out.push_back({lo, hi});
  }
  return out;
}

int signAt(const std::vector<Piece>& ps, double lo, double hi, size_t& cursor) {
  while (cursor + 1 < ps.size() && ps[cursor].hi <= lo) ++cursor;
  // The elementary interval [lo, hi] lies inside one piece (breakpoints are shared).
  const Piece& p = ps[cursor];
  return (p.lo <= lo && hi <= p.hi) ? (p.sign == 0 ? 2 : p.sign) : 2;
}

}  // namespace

Interval rhoBound(const constraints::MinMaxSet& set, const Interval* box) {
  std::vector<int> groups;
  set.candidateGroups(box, groups);
  Interval rho = Interval::entire();
  bool first = true;
  for (int g : groups) {
    std::vector<Interval> bs(set.numLeaves(g));
    set.groupBounds(g, box, bs.data());
    Interval mx;
    for (int j = 0; j < set.numLeaves(g); ++j) mx = (j == 0) ? bs[j] : algebra::max(mx, bs[j]);
    rho = first ? mx : algebra::min(rho, mx);
    first = false;
  }
  if (first) return Interval(1.0);  // no group can matter: every point of the box is free
  return rho;
}

LineResult analyzeLine(const constraints::MinMaxSet& set, const Eigen::VectorXd& p0, const Eigen::VectorXd& p1,
                       const LineOptions& opt, const std::vector<KnownRun>& known) {
  const int n = set.dimension();
  Eigen::VectorXd d = p1 - p0;
  std::vector<Interval> hullBox(n);
  for (int i = 0; i < n; ++i) hullBox[i] = Interval::hullOf(p0[i], p1[i]);
  std::vector<int> groups;
  set.candidateGroups(hullBox.data(), groups);

  std::vector<std::vector<Piece>> pieces;
  std::vector<double> cuts{0.0, 1.0};
  // rho is the minimum over groups: where one group is proven negative the
  // segment is blocked whatever the others do, so the groups after it are
  // analysed only on the runs still alive.
  // The known runs: a pseudo group carries their signs (+1 elsewhere), and
  // the groups are analysed only between them.
  std::vector<std::pair<double, double>> alive;
  {
    std::vector<Piece> given;
    double at = 0.0;
    for (const KnownRun& k : known) {
      const double lo = std::max(k.t0, at), hi = std::min(k.t1, 1.0);
      if (hi <= lo || (k.sign != 1 && k.sign != -1)) continue;
      if (lo > at) {
        alive.push_back({at, lo});
        given.push_back({at, lo, 1, {}});
      }
      given.push_back({lo, hi, k.sign, {}});
      at = hi;
    }
    if (at < 1.0) {
      alive.push_back({at, 1.0});
      given.push_back({at, 1.0, 1, {}});
    }
    if (!known.empty()) {
      for (const auto& p : given) {
        cuts.push_back(p.lo);
        cuts.push_back(p.hi);
      }
      pieces.push_back(std::move(given));
    }
  }
  for (int g : groups) {
    if (alive.empty()) break;
    GroupOnLine gol(set, g, p0, d, opt);
    pieces.push_back(gol.analyze(alive));
    for (const auto& p : pieces.back()) {
      cuts.push_back(p.lo);
      cuts.push_back(p.hi);
    }
    alive = withoutNegative(alive, pieces.back());
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  std::vector<size_t> cursor(pieces.size(), 0);
  struct Elem {
    double lo, hi;
    int state;  // +1 free, -1 blocked, 2 unknown
  };
  std::vector<Elem> elems;
  // rho = min over groups of each group's sign.
  auto evalRange = [&](double lo, double hi) {
    int rho = 1;
    for (size_t k = 0; k < pieces.size(); ++k) {
      const int s = signAt(pieces[k], lo, hi, cursor[k]);
      if (s == -1) rho = -1;
      else if (s == 2 && rho == 1) rho = 2;
    }
    return rho;
  };
  for (size_t c = 0; c + 1 < cuts.size(); ++c) elems.push_back({cuts[c], cuts[c + 1], evalRange(cuts[c], cuts[c + 1])});
  if (elems.empty()) elems.push_back({0.0, 1.0, evalRange(0.0, 1.0)});

  // Which leaf has a root piece touching parameter t (for naming run ends).
  auto rootLeafAt = [&](double t) {
    for (const auto& ps : pieces)
      for (const auto& p : ps)
        if ((p.sign == 0 || p.sign == 2) && p.lo <= t && t <= p.hi && p.leaf.valid()) return p.leaf;
    return LeafId{};
  };

  LineResult res;
  for (size_t i = 0; i < elems.size();) {
    size_t j = i;
    while (j + 1 < elems.size() && elems[j + 1].state == elems[i].state) ++j;
    double lo = elems[i].lo, hi = elems[j].hi;
    if (elems[i].state == 1) {
      FreeRun r{lo, hi, {}, {}};
      if (lo > 0.0) r.leaf0 = rootLeafAt(lo);
      if (hi < 1.0) r.leaf1 = rootLeafAt(hi);
      res.free.push_back(r);
    } else if (elems[i].state == -1) {
      res.blocked.push_back({lo, hi});
    } else {
      res.undecided.push_back({lo, hi});
      std::vector<Interval> X(n);
      Interval T(lo, hi);
      for (int q = 0; q < n; ++q) X[q] = Interval(p0[q]) + T * Interval(d[q]);
      res.undecidedRho.push_back(rhoBound(set, X.data()));
    }
    i = j + 1;
  }
  return res;
}

Certainty segmentInSet(const constraints::MinMaxSet& set, const Eigen::VectorXd& p0, const Eigen::VectorXd& p1,
                       double tol, const LineOptions& opt) {
  LineResult r = analyzeLine(set, p0, p1, opt);
  Certainty c = Certainty::Proven;
  const int n = set.dimension();
  Eigen::VectorXd d = p1 - p0;
  for (const auto& b : r.blocked) {
    // rho < 0 is proven on the whole run; its depth at the middle decides
    // between a real collision and a dip within tolerance.
    std::vector<Interval> X(n);
    Interval T(0.5 * (b.first + b.second));
    for (int q = 0; q < n; ++q) X[q] = Interval(p0[q]) + T * Interval(d[q]);
    Interval rho = rhoBound(set, X.data());
    if (rho.hi() < -tol) return Certainty::Refuted;
    c = Certainty::Undecided;
  }
  for (const auto& rho : r.undecidedRho)
    if (rho.lo() < -tol) c = Certainty::Undecided;
  return c;
}

} // namespace canny::roadmap

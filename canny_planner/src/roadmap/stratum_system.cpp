#include "canny_planner/roadmap/stratum_system.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include <Eigen/Geometry>

#include "canny_planner/algebra/error.h"
#include "canny_planner/roadmap/transformed_set.h"

namespace canny::roadmap {

namespace {
/// How far below 0 a bound may be proven by rounding alone, at a point that
/// Newton's method left off the stratum (about 1e-16 there; far below the
/// scale of the leaves' values in every set here).
constexpr double kRoundingMargin = 1e-12;
}  // namespace

using algebra::Interval;

std::string leavesKey(const std::vector<LeafId>& leaves) {
  std::string s;
  for (const auto& l : leaves) s += (s.empty() ? "" : "|") + std::to_string(l.group) + "." + std::to_string(l.leaf);
  return s;
}

std::vector<Atom> CurveSpec::atoms() const {
  switch (kind) {
    case CurveKind::Boundary2D: return {{Atom::Value, leaves[0], {}, 0}};
    case CurveKind::Silhouette3D: return {{Atom::Value, leaves[0], {}, 0}, {Atom::Partial, leaves[0], {}, 2}};
    case CurveKind::Edge3D: return {{Atom::Value, leaves[0], {}, 0}, {Atom::Value, leaves[1], {}, 0}};
  }
  return {};
}

std::string CurveSpec::key() const {
  const char* k = kind == CurveKind::Boundary2D ? "C" : (kind == CurveKind::Silhouette3D ? "S" : "E");
  return std::string(k) + ":" + leavesKey(leaves);
}

std::string EventSpec::key() const {
  const char* k[] = {"vertex", "critical", "meet", "fold"};
  return std::string(k[static_cast<int>(kind)]) + ":" + leavesKey(leaves);
}

AtomEvaluator::AtomEvaluator(const constraints::MinMaxSet& set)
    : set_(set), hess_(set.providesHessianBounds()), third_(set.providesThirdBounds()), n_(set.dimension()) {}

void AtomEvaluator::point(const Atom& t, const double* x, double& v, double* grad) const {
  const int n = n_;
  std::vector<double> g(n), H(n * n);
  switch (t.kind) {
    case Atom::Value:
      v = set_.pieceValue(t.a.group, t.a.leaf, x);
      set_.pieceGradient(t.a.group, t.a.leaf, x, grad);
      return;
    case Atom::Partial:
      set_.pieceGradient(t.a.group, t.a.leaf, x, g.data());
      set_.pieceHessian(t.a.group, t.a.leaf, x, H.data());
      v = g[t.j];
      for (int i = 0; i < n; ++i) grad[i] = H[t.j * n + i];
      return;
    case Atom::Cross: {  // ∂1 a ∂2 b - ∂2 a ∂1 b (0-based coordinates 1, 2)
      std::vector<double> gb(n), Hb(n * n);
      set_.pieceGradient(t.a.group, t.a.leaf, x, g.data());
      set_.pieceHessian(t.a.group, t.a.leaf, x, H.data());
      set_.pieceGradient(t.b.group, t.b.leaf, x, gb.data());
      set_.pieceHessian(t.b.group, t.b.leaf, x, Hb.data());
      v = g[1] * gb[2] - g[2] * gb[1];
      for (int i = 0; i < n; ++i)
        grad[i] = H[n + i] * gb[2] + g[1] * Hb[2 * n + i] - H[2 * n + i] * gb[1] - g[2] * Hb[n + i];
      return;
    }
    case Atom::SecondPartial: {
      set_.pieceHessian(t.a.group, t.a.leaf, x, H.data());
      v = H[t.j * n + t.j];
      std::vector<double> e(n, 0.0);
      e[t.j] = 1.0;
      if (set_.pieceThird(t.a.group, t.a.leaf, x, e.data(), grad)) return;
      // A set without third derivatives: central differences, used only for
      // Newton refinement, never for a proof.
      std::vector<double> y(x, x + n), Hp(n * n), Hm(n * n);
      for (int i = 0; i < n; ++i) {
        double h = 1e-6 * (1.0 + std::abs(x[i]));
        y[i] = x[i] + h;
        set_.pieceHessian(t.a.group, t.a.leaf, y.data(), Hp.data());
        y[i] = x[i] - h;
        set_.pieceHessian(t.a.group, t.a.leaf, y.data(), Hm.data());
        y[i] = x[i];
        grad[i] = (Hp[t.j * n + t.j] - Hm[t.j * n + t.j]) / (2 * h);
      }
      return;
    }
  }
}

namespace {

/// The enclosures of a system's pieces over the last box, each computed once
/// however many atoms use it (a critical system {a, b, cross(a, b)} uses
/// each gradient three times) and shared between the value test and the
/// Jacobian of one solver step on the same box. One system, one thread.
class PieceMemo {
public:
  PieceMemo(const constraints::MinMaxSet& set, const std::vector<Atom>& atoms) : set_(set), n_(set.dimension()) {
    auto index = [&](LeafId id) {
      for (size_t k = 0; k < pieces_.size(); ++k)
        if (pieces_[k].id == id) return static_cast<int>(k);
      pieces_.emplace_back();
      pieces_.back().id = id;
      return static_cast<int>(pieces_.size()) - 1;
    };
    for (const auto& t : atoms) {
      slots_.push_back({index(t.a), t.kind == Atom::Cross ? index(t.b) : -1});
    }
    for (auto& pc : pieces_) {
      pc.grad.resize(n_);
      pc.hess.resize(static_cast<size_t>(n_) * n_);
    }
  }
  /// Starts a new box (forgets the enclosures unless X is the last box).
  void at(const Interval* X) {
    bool same = static_cast<int>(X_.size()) == n_;
    for (int i = 0; same && i < n_; ++i) same = X_[i].lo() == X[i].lo() && X_[i].hi() == X[i].hi();
    if (same) return;
    X_.assign(X, X + n_);
    for (auto& pc : pieces_) pc.bound = pc.gradient = pc.hessian = false;
  }
  const Interval& bound(int k) {
    Piece& pc = pieces_[k];
    if (!pc.bound) pc.v = set_.pieceBound(pc.id.group, pc.id.leaf, X_.data());
    pc.bound = true;
    return pc.v;
  }
  const Interval* gradient(int k) {
    Piece& pc = pieces_[k];
    if (!pc.gradient) set_.pieceGradientBound(pc.id.group, pc.id.leaf, X_.data(), pc.grad.data());
    pc.gradient = true;
    return pc.grad.data();
  }
  const Interval* hessian(int k) {
    Piece& pc = pieces_[k];
    if (!pc.hessian) set_.pieceHessianBound(pc.id.group, pc.id.leaf, X_.data(), pc.hess.data());
    pc.hessian = true;
    return pc.hess.data();
  }
  const std::pair<int, int>& slot(int i) const { return slots_[i]; }

private:
  struct Piece {
    LeafId id;
    bool bound = false, gradient = false, hessian = false;
    Interval v;
    std::vector<Interval> grad, hess;
  };
  const constraints::MinMaxSet& set_;
  int n_;
  std::vector<Piece> pieces_;
  std::vector<std::pair<int, int>> slots_;  // per atom: its pieces (a, b or -1)
  std::vector<Interval> X_;
};


// An atom's enclosure over the memo's box (and its gradient, atomBox):
// the formulas of every atom kind, once.
Interval atomValue(PieceMemo& memo, int i, const Atom& t, int n) {
  const auto [a, b] = memo.slot(i);
  switch (t.kind) {
    case Atom::Value: return memo.bound(a);
    case Atom::Partial: return memo.gradient(a)[t.j];
    case Atom::Cross: {
      const Interval *g = memo.gradient(a), *gb = memo.gradient(b);
      return g[1] * gb[2] - g[2] * gb[1];
    }
    case Atom::SecondPartial: return memo.hessian(a)[t.j * n + t.j];
  }
  return Interval::entire();
}

/// False when no gradient enclosure is available (no Hessian or third bounds).
bool atomBox(PieceMemo& memo, const constraints::MinMaxSet& set, bool hess, bool third, int i, const Atom& t,
             const Interval* X, Interval& v, Interval* grad) {
  const int n = set.dimension();
  const auto [a, b] = memo.slot(i);
  v = atomValue(memo, i, t, n);
  switch (t.kind) {
    case Atom::Value: {
      const Interval* g = memo.gradient(a);
      std::copy(g, g + n, grad);
      return true;
    }
    case Atom::Partial: {
      const Interval* H = memo.hessian(a);
      std::copy(H + t.j * n, H + (t.j + 1) * n, grad);
      return hess;
    }
    case Atom::Cross: {  // the gradient of d1 a d2 b - d2 a d1 b
      const Interval *g = memo.gradient(a), *gb = memo.gradient(b);
      const Interval *H = memo.hessian(a), *Hb = memo.hessian(b);
      for (int k = 0; k < n; ++k)
        grad[k] = H[n + k] * gb[2] + g[1] * Hb[2 * n + k] - H[2 * n + k] * gb[1] - g[2] * Hb[n + k];
      return hess;
    }
    case Atom::SecondPartial: {
      std::vector<Interval> e(n, Interval(0.0));
      e[t.j] = Interval(1.0);
      if (third && set.pieceThirdBound(t.a.group, t.a.leaf, X, e.data(), grad)) return hess;
      std::fill(grad, grad + n, Interval::entire());
      return false;
    }
  }
  return false;
}

}  // namespace

bool AtomEvaluator::box(const Atom& t, const Interval* X, Interval& v, Interval* grad) const {
  PieceMemo memo(set_, {t});
  memo.at(X);
  return atomBox(memo, set_, hess_, third_, 0, t, X, v, grad);
}

SquareSystem AtomEvaluator::system(const std::vector<Atom>& atoms) const {
  if (static_cast<int>(atoms.size()) != n_)
    throw Error("AtomEvaluator::system: " + std::to_string(atoms.size()) + " equations in " + std::to_string(n_) +
                " unknowns");
  SquareSystem s;
  s.n = n_;
  auto memo = std::make_shared<PieceMemo>(set_, atoms);
  s.point = [this, atoms](const double* x, double* F, double* J) {
    for (int i = 0; i < n_; ++i) point(atoms[i], x, F[i], J + i * n_);
  };
  s.box = [this, atoms, memo](const Interval* X, Interval* F, Interval* J) {
    memo->at(X);
    bool ok = true;
    for (int i = 0; i < n_; ++i) ok = atomBox(*memo, set_, hess_, third_, i, atoms[i], X, F[i], J + i * n_) && ok;
    return ok;
  };
  s.values = [this, atoms, memo](const Interval* X, Interval* F) {
    memo->at(X);
    for (int i = 0; i < n_; ++i) F[i] = atomValue(*memo, i, atoms[i], n_);
  };
  // The cheapest enclosures first (values, then first and second
  // derivatives): a box that a piece's value excludes needs no gradient.
  std::vector<int> order(atoms.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return atoms[a].kind < atoms[b].kind; });
  s.excludes = [this, atoms, memo, order](const Interval* X) {
    memo->at(X);
    for (int i : order)
      if (!atomValue(*memo, i, atoms[i], n_).containsZero()) return true;
    return false;
  };
  return s;
}

Interval AtomEvaluator::boxValue(const Atom& t, const Interval* X) const {
  PieceMemo memo(set_, {t});
  memo.at(X);
  return atomValue(memo, 0, t, n_);
}

void AtomEvaluator::curve(const CurveSpec& c, const double* x, Eigen::VectorXd& F, Eigen::MatrixXd& J) const {
  std::vector<Atom> atoms = c.atoms();
  F.resize(atoms.size());
  J.resize(atoms.size(), n_);
  std::vector<double> g(n_);
  for (size_t i = 0; i < atoms.size(); ++i) {
    point(atoms[i], x, F[i], g.data());
    for (int k = 0; k < n_; ++k) J(i, k) = g[k];
  }
}

Eigen::VectorXd curveTangent(const Eigen::MatrixXd& J) {
  Eigen::VectorXd t(J.cols());
  if (J.cols() == 2) {
    t << -J(0, 1), J(0, 0);
  } else {
    Eigen::Vector3d a = J.row(0).transpose(), b = J.row(1).transpose();
    t = a.cross(b);
  }
  double nrm = t.norm();
  return nrm > 0 ? Eigen::VectorXd(t / nrm) : t;
}

bool ownPair(const std::vector<constraints::MinMaxSet::ContactCurve>& curves, int p, int q) {
  return curves.size() == 1 && std::minmax(curves[0].p, curves[0].q) == std::minmax(p, q);
}

void contactCovered(const constraints::MinMaxSet& set, int group, const std::vector<int>& pieces,
                    std::vector<int>& covered) {
  thread_local std::vector<constraints::MinMaxSet::ContactCurve> curves;
  covered.clear();
  for (size_t a = 0; a < pieces.size(); ++a)
    for (size_t b = a + 1; b < pieces.size(); ++b)
      if (set.contactCurves(group, pieces[a], pieces[b], curves))
        for (const auto& k : curves) covered.insert(covered.end(), k.pieces.begin(), k.pieces.end());
}

namespace {

/// Adds to `vanishing` the pieces that vanish wherever two of `pieces` (one group) do.
void contactVanishing(const constraints::MinMaxSet& set, int group, const std::vector<int>& pieces,
                      std::vector<int>& vanishing) {
  thread_local std::vector<constraints::MinMaxSet::ContactCurve> curves;
  for (size_t a = 0; a < pieces.size(); ++a)
    for (size_t b = a + 1; b < pieces.size(); ++b) {
      if (!set.contactCurves(group, pieces[a], pieces[b], curves)) continue;
      // The common zero set of the two is the union of the curves: a piece
      // vanishes at each of its points when every curve holds it.
      for (int r : curves[0].pieces) {
        bool everywhere = true;
        for (size_t k = 1; k < curves.size() && everywhere; ++k)
          everywhere = std::find(curves[k].pieces.begin(), curves[k].pieces.end(), r) != curves[k].pieces.end();
        if (everywhere && std::find(vanishing.begin(), vanishing.end(), r) == vanishing.end()) vanishing.push_back(r);
      }
    }
}

}  // namespace

std::vector<EventSpec> eventSystems(int m, const std::vector<std::vector<LeafId>>& combos,
                                    const constraints::MinMaxSet* set) {
  std::vector<EventSpec> out;
  std::vector<constraints::MinMaxSet::ContactCurve> contact;
  auto V = [](LeafId a) { return Atom{Atom::Value, a, {}, 0}; };
  auto P = [](LeafId a, int j) { return Atom{Atom::Partial, a, {}, j}; };
  for (const auto& c : combos) {
    if (m == 2) {
      if (c.size() == 1)
        out.push_back({EventKind::Critical, c, {V(c[0]), P(c[0], 1)}, {{CurveKind::Boundary2D, c}}, true, false, {}});
      if (c.size() == 2) {
        // Where the two pieces vanish together only on contact curves (of
        // which they are not the own pair), their common zeros are those of
        // each curve's own pair. Those systems are solved instead: a mixed
        // pair's two curves cross, and a slice near the crossing holds two
        // nearly tangent zero sets of the pair, whose two close roots no
        // solver separates, while each own pair meets transversally.
        const int g = c[0].group;
        if (set && c[1].group == g && set->contactCurves(g, c[0].leaf, c[1].leaf, contact) &&
            !ownPair(contact, c[0].leaf, c[1].leaf)) {
          for (const auto& k : contact)
            out.push_back({EventKind::Vertex, c, {V({g, k.p}), V({g, k.q})},
                           {{CurveKind::Boundary2D, {c[0]}}, {CurveKind::Boundary2D, {c[1]}}}, false, false, {}});
        } else {
          out.push_back({EventKind::Vertex, c, {V(c[0]), V(c[1])},
                         {{CurveKind::Boundary2D, {c[0]}}, {CurveKind::Boundary2D, {c[1]}}}, false, false, {}});
        }
      }
    } else if (m == 3) {
      if (c.size() == 1) {
        out.push_back({EventKind::Critical, c, {V(c[0]), P(c[0], 1), P(c[0], 2)}, {{CurveKind::Silhouette3D, c}},
                       true, false, {}});
        // Its Jacobian holds third derivatives: without them only exclusion.
        out.push_back({EventKind::Fold, c, {V(c[0]), P(c[0], 2), Atom{Atom::SecondPartial, c[0], {}, 2}},
                       {{CurveKind::Silhouette3D, c}}, true, !(set && set->providesThirdBounds()), {}});
      }
      if (c.size() == 2) {
        out.push_back({EventKind::Critical, c, {V(c[0]), V(c[1]), Atom{Atom::Cross, c[0], c[1], 0}},
                       {{CurveKind::Edge3D, c}}, true, false, {}});
        for (int k = 0; k < 2; ++k) {  // silhouette of c[k] meets the zero set of the other
          LeafId a = c[k], b = c[1 - k];
          out.push_back({EventKind::Meet, c, {V(a), P(a, 2), V(b)},
                         {{CurveKind::Silhouette3D, {a}}, {CurveKind::Edge3D, c}}, true, false, {}});
        }
        const int g = c[0].group;
        if (set && c[1].group == g && set->contactCurves(g, c[0].leaf, c[1].leaf, contact) &&
            ownPair(contact, c[0].leaf, c[1].leaf))
          for (int r : contact[0].pieces) {
            if (r == c[0].leaf || r == c[1].leaf) continue;
            const LeafId lr{g, r};
            std::vector<LeafId> zero{c[0], c[1], lr};
            std::sort(zero.begin(), zero.end());
            out.push_back({EventKind::Meet, zero, {V(c[0]), V(c[1]), P(lr, 2)},
                           {{CurveKind::Silhouette3D, {lr}}, {CurveKind::Edge3D, c}}, true, false, {}});
          }
      }
      if (c.size() == 3) {
        std::vector<CurveSpec> through{{CurveKind::Edge3D, {c[0], c[1]}}, {CurveKind::Edge3D, {c[0], c[2]}},
                                       {CurveKind::Edge3D, {c[1], c[2]}}};
        // Where two of the pieces are a contact curve's own pair, every piece
        // of that curve vanishes at the event, so the edge of each of them
        // with the third piece runs through it too (a wall's face meets the
        // curve of a link's vertex on the wall's vertex: the edges of that
        // face with each face at the vertex end there).
        for (int i = 0; i < 3; ++i)
          for (int j = i + 1; j < 3; ++j) {
            const int g = c[i].group;
            if (!set || c[j].group != g || !set->contactCurves(g, c[i].leaf, c[j].leaf, contact) ||
                !ownPair(contact, c[i].leaf, c[j].leaf))
              continue;
            const LeafId t = c[3 - i - j];
            const std::vector<int> pieces = contact[0].pieces;
            std::vector<constraints::MinMaxSet::ContactCurve> tr;
            for (int r : pieces) {
              if (r == c[i].leaf || r == c[j].leaf || (t.group == g && r == t.leaf)) continue;
              // A pair whose common zeros are contact curves of its own is no
              // edge; the vertex then lies on one of those curves, which the
              // membership check along traces watches (roadmap_builder.cpp).
              if (t.group == g && set->contactCurves(g, t.leaf, r, tr)) continue;
              std::vector<LeafId> e{t, {g, r}};
              std::sort(e.begin(), e.end());
              through.push_back({CurveKind::Edge3D, e});
            }
          }
        out.push_back({EventKind::Vertex, c, {V(c[0]), V(c[1]), V(c[2])}, std::move(through), false, false, {}});
      }
    } else {
      throw Error("eventSystems: sets of dimension " + std::to_string(m) +
                  " need the Lagrange form of the silhouette, not implemented");
    }
    for (auto it = out.rbegin(); it != out.rend() && it->combo.empty(); ++it) it->combo = c;
  }
  return out;
}

StratumScope stratumScope(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero, const Interval* W) {
  StratumScope sc;
  std::vector<Interval> bs;
  for (size_t i = 0; i < zero.size(); ++i) {
    const int g = zero[i].group;
    if (i > 0 && zero[i - 1].group == g) continue;
    StratumScope::Group sg;
    sg.group = g;
    bs.resize(set.numLeaves(g));
    set.groupBounds(g, W, bs.data());
    double top = bs[0].lo();
    for (const auto& b : bs) top = std::max(top, b.lo());
    // A leaf below another throughout W, or below zero, is never the
    // maximum where the group vanishes in a sub-box.
    for (int j = 0; j < static_cast<int>(bs.size()); ++j)
      if (!bs[j].certainlyNegative() && bs[j].hi() >= top) sg.leaves.push_back(j);
    if (sg.leaves.size() > 1) set.maximalLeaves(g, W, sg.leaves);
    for (int j : sg.leaves) {
      bool degenerate = false;
      sg.candidates.emplace_back();
      set.candidatePieces(g, j, W, sg.candidates.back(), &degenerate);
      sg.degenerate.push_back(degenerate);
    }
    sc.groups.push_back(std::move(sg));
  }
  return sc;
}

bool mayHoldStratum(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero, const Interval* X,
                    const StratumScope* scope) {
  thread_local std::vector<Interval> bs;
  thread_local std::vector<int> cand, covered, zeroHere;
  size_t k = 0;  // the group's entry in scope
  for (size_t i = 0; i < zero.size(); ++i) {
    const int g = zero[i].group;
    if (i > 0 && zero[i - 1].group == g) continue;  // sorted: one pass per group
    const StratumScope::Group* sg = scope ? &scope->groups.at(k++) : nullptr;
    if (sg && sg->group != g) throw Error("mayHoldStratum: a scope of other pieces (group " + std::to_string(sg->group) + ", not " + std::to_string(g) + ")");
    // The leaves that may be the maximum: all, or those of the scope (each
    // bounded alone, which costs only its own pieces).
    if (sg) {
      if (sg->leaves.empty()) return false;  // negative throughout
      bs.resize(sg->leaves.size());
      for (size_t a = 0; a < sg->leaves.size(); ++a) bs[a] = set.bound(g, sg->leaves[a], X);
    } else {
      bs.resize(set.numLeaves(g));
      set.groupBounds(g, X, bs.data());
    }
    Interval mx = bs[0];
    for (size_t j = 1; j < bs.size(); ++j) mx = algebra::max(mx, bs[j]);
    if (!mx.containsZero()) return false;  // the pair is apart or overlaps throughout
    zeroHere.clear();
    for (size_t a = i; a < zero.size() && zero[a].group == g; ++a) zeroHere.push_back(zero[a].leaf);
    contactCovered(set, g, zeroHere, covered);
    for (int z : zeroHere) {
      if (std::find(covered.begin(), covered.end(), z) != covered.end()) continue;
      bool value = false;
      for (size_t j = 0; j < bs.size() && !value; ++j) {
        if (bs[j].certainlyNegative() || bs[j].hi() < mx.lo()) continue;  // below 0 or below another leaf
        if (sg) {  // the scope's candidates over W, a superset of those over X
          const std::vector<int>& c = sg->candidates[j];
          value = sg->degenerate[j] || std::find(c.begin(), c.end(), z) != c.end();
          continue;
        }
        bool degenerate = false;  // a piece exactly 0 on the box is left out of the candidates
        set.candidatePieces(g, static_cast<int>(j), X, cand, &degenerate);
        value = degenerate || std::find(cand.begin(), cand.end(), z) != cand.end();
      }
      if (!value) return false;
    }
  }
  return true;
}

bool flatAcrossSlices(const constraints::MinMaxSet& set, LeafId piece) {
  if (set.dimension() != 3) return false;
  std::vector<Interval> d(3);
  return set.pieceFlatDirection(piece.group, piece.leaf, d.data()) && !d[0].containsZero();
}

FlatSilhouette flatSilhouette(const std::shared_ptr<const constraints::MinMaxSet>& set, LeafId piece,
                              const KrawczykOptions& options) {
  FlatSilhouette r;
  std::vector<Interval> d(3);
  if (set->dimension() != 3 || !set->pieceFlatDirection(piece.group, piece.leaf, d.data()) || d[0].containsZero())
    return r;
  const std::vector<Interval>& Y = set->box();
  const double c = Y[0].mid();
  // The box's shadow along d on y1 = c (for every direction in the enclosure d).
  const Interval t = (Y[0] - Interval(c)) / d[0];
  const std::vector<Interval> Z{Y[1] - t * d[1], Y[2] - t * d[2]};
  auto slice = std::make_shared<SliceSet>(set, c);
  AtomEvaluator ev(*slice);
  const SquareSystem sys = ev.system({Atom{Atom::Value, piece, {}, 0}, Atom{Atom::Partial, piece, {}, 1}});
  const KrawczykResult kr = solveSquareSystem(sys, Z, options);
  r.roots = static_cast<int>(kr.roots.size());
  if (!kr.undecided.empty()) return r;
  r.decided = true;
  r.noCritical = r.noFold = true;
  std::vector<Interval> g(2), H(4);
  for (const auto& root : kr.roots) {
    slice->pieceGradientBound(piece.group, piece.leaf, root.box.data(), g.data());
    slice->pieceHessianBound(piece.group, piece.leaf, root.box.data(), H.data());
    if (g[0].containsZero()) r.noCritical = false;  // d2 g: the slice's first coordinate is y2
    if (H[3].containsZero()) r.noFold = false;      // d33 g
  }
  return r;
}

Certainty stratumMembership(const constraints::MinMaxSet& set, const std::vector<LeafId>& zero, const Interval* X) {
  // `zero` names pieces ({group, piece}) assumed to vanish at the point. It
  // lies on the boundary stratum of those pieces when every other group is
  // positive and, in each group with a zero piece, every leaf is negative or
  // equals (as its only candidate pieces) some of the zero pieces.
  std::vector<int> groups;
  set.candidateGroups(X, groups);
  for (const auto& z : zero)
    if (std::find(groups.begin(), groups.end(), z.group) == groups.end()) groups.push_back(z.group);
  Certainty c = Certainty::Proven;
  std::vector<int> cand;
  for (int g : groups) {
    bool hasZero = false;
    for (const auto& z : zero) hasZero = hasZero || z.group == g;
    std::vector<Interval> bs(set.numLeaves(g));
    set.groupBounds(g, X, bs.data());
    if (!hasZero) {
      int best = -1;  // -1 all negative, 1 some positive, 2 unknown
      for (const auto& b : bs) {
        if (b.certainlyPositive()) best = 1;
        else if (!b.certainlyNegative() && best == -1) best = 2;
      }
      if (best == -1) return Certainty::Refuted;
      if (best == 2) c = Certainty::Undecided;
      continue;
    }
    bool anyZeroLeaf = false, unknown = false;
    std::vector<int> zeroHere, active;  // the group's zero pieces; those that are a leaf's value
    for (const auto& z : zero)
      if (z.group == g) zeroHere.push_back(z.leaf);
    // Where two zero pieces vanish together only on contact curves, the
    // pieces every one of those curves holds vanish at the point too (exactly).
    std::vector<int> vanishing = zeroHere;
    contactVanishing(set, g, zeroHere, vanishing);
    for (int j = 0; j < set.numLeaves(g); ++j) {
      // A leaf that can only be one of the zero pieces vanishes at the point,
      // whatever the rounding of a point found by Newton's method gives it.
      bool degenerate = false;
      set.candidatePieces(g, j, X, cand, &degenerate);
      bool allZero = !cand.empty() && !degenerate;
      for (int p : cand) allZero = allZero && std::find(vanishing.begin(), vanishing.end(), p) != vanishing.end();
      // Such a leaf is active too where its bound is proven negative only by
      // rounding: at a point that Newton's method left 1e-16 off the stratum.
      // Clearly negative (a box of the solver away from it), it is not.
      if ((allZero && bs[j].hi() > -kRoundingMargin) || !bs[j].certainlyNegative()) {
        // A piece exactly 0 on the box is left out of the candidates
        // (degenerate): every zero piece may be that one.
        if (degenerate) active.insert(active.end(), zeroHere.begin(), zeroHere.end());
        for (int p : cand)
          if (std::find(zeroHere.begin(), zeroHere.end(), p) != zeroHere.end()) active.push_back(p);
      }
      if (allZero) {
        anyZeroLeaf = true;
        continue;
      }
      if (bs[j].certainlyNegative()) continue;
      if (bs[j].certainlyPositive()) return Certainty::Refuted;  // the pair is apart: interior of S
      unknown = true;
    }
    // A zero piece that is no leaf's value there (or only of negative
    // leaves) bounds nothing: the point is not on this stratum, only on the
    // zero set of that piece. Pieces of a contact curve of two zero pieces are
    // exempt: the curve is a stratum where any of its pieces bound.
    std::vector<int> covered;
    contactCovered(set, g, zeroHere, covered);
    for (int z : zeroHere)
      if (std::find(active.begin(), active.end(), z) == active.end() &&
          std::find(covered.begin(), covered.end(), z) == covered.end())
        return Certainty::Refuted;
    // A leaf that is one of the zero pieces makes the group's maximum at
    // least 0 whatever its undecided leaves are (they may vanish too, as on a
    // contact curve, or be positive): the point is in S.
    if (anyZeroLeaf) continue;
    if (unknown) c = Certainty::Undecided;
    else return Certainty::Refuted;
  }
  return c;
}

bool graphAcrossSlices(const constraints::MinMaxSet& set, const Interval* X) {
  const int n = set.dimension();
  std::vector<int> groups, cand;
  set.candidateGroups(X, groups);
  std::vector<std::vector<Interval>> grads;
  std::vector<Interval> lb, g(n);
  for (int gr : groups) {
    lb.resize(set.numLeaves(gr));
    set.groupBounds(gr, X, lb.data());
    if (std::any_of(lb.begin(), lb.end(), [](const Interval& b) { return b.certainlyPositive(); })) continue;
    if (std::all_of(lb.begin(), lb.end(), [](const Interval& b) { return b.certainlyNegative(); })) return false;  // outside S
    for (int l = 0; l < static_cast<int>(lb.size()); ++l) {
      if (!lb[l].containsZero()) continue;  // a negative leaf is not the maximum where its group vanishes
      bool degenerate = false;
      set.candidatePieces(gr, l, X, cand, &degenerate);
      if (degenerate) return false;
      for (int p : cand) {
        if (!set.pieceBound(gr, p, X).containsZero()) continue;  // a constant sign: no part of the boundary
        set.pieceGradientBound(gr, p, X, g.data());
        grads.push_back(g);
      }
    }
  }
  if (grads.empty()) return false;
  // A direction from the midpoints: the middle of the smallest arc holding
  // every gradient's (x2, x3) part, if that arc is shorter than pi.
  std::vector<double> w(n, 0.0);
  if (n == 2) {
    w[1] = grads[0][1].mid() >= 0 ? 1.0 : -1.0;
  } else {
    std::vector<double> angle;
    for (const auto& G : grads) angle.push_back(std::atan2(G[2].mid(), G[1].mid()));
    std::sort(angle.begin(), angle.end());
    double gap = angle.front() + 2 * M_PI - angle.back(), from = angle.back();
    for (size_t k = 0; k + 1 < angle.size(); ++k)
      if (angle[k + 1] - angle[k] > gap) gap = angle[k + 1] - angle[k], from = angle[k];
    if (gap <= M_PI) return false;
    const double middle = from + 0.5 * gap + M_PI;  // opposite the middle of the largest gap
    w[1] = std::cos(middle);
    w[2] = std::sin(middle);
  }
  for (const auto& G : grads) {
    Interval d(0.0);
    for (int i = 1; i < n; ++i) d = d + G[i] * Interval(w[i]);
    if (!d.certainlyPositive()) return false;
  }
  return true;
}

} // namespace canny::roadmap

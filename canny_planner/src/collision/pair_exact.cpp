#include "pair_exact.h"

#include <algorithm>
#include <numeric>
#include <unordered_map>

#include "canny_planner/algebra/root_isolation.h"
#include "canny_planner/constraints/primitive_forms.h"

namespace canny::collision::detail {

using constraints::PrimitiveRef;
using constraints::PrimitiveType;

std::vector<PairGeometry> pairGeometries(const constraints::Constraints& c) {
  std::vector<PairGeometry> out;
  const auto& rp = c.robotPieces();
  const auto& op = c.obstaclePieces();
  for (const auto& p : c.pairs()) {
    PairGeometry g;
    const auto& a = rp[p.robotPiece];
    g.P = &a.shape;
    g.bodyP = a.body;
    g.centerP = a.center;
    g.radiusP = a.radius;
    g.self = p.self;
    if (p.self) {
      const auto& b = rp[p.other];
      g.Q = &b.shape;
      g.bodyQ = b.body;
      g.centerQ = b.center;
      g.radiusQ = b.radius;
    } else {
      g.Q = &op[p.other].shape;
      g.boxQ = op[p.other].box;
    }
    out.push_back(g);
  }
  return out;
}

std::int64_t primitiveId(const PairGeometry& g, const PrimitiveRef& r) {
  const std::int64_t fP = g.P->faces.size(), vP = g.P->vertices.size();
  const std::int64_t fQ = g.Q->faces.size(), vQ = g.Q->vertices.size(), eQ = g.Q->edges.size();
  switch (r.type) {
    case PrimitiveType::A: return r.a * vQ + r.b;
    case PrimitiveType::B: return fP * vQ + r.a * fQ + r.b;
    default: return fP * vQ + vP * fQ + r.a * eQ + r.b;
  }
}

PrimitiveRef primitiveOf(const PairGeometry& g, std::int64_t id) {
  const std::int64_t fP = g.P->faces.size(), vP = g.P->vertices.size();
  const std::int64_t fQ = g.Q->faces.size(), vQ = g.Q->vertices.size(), eQ = g.Q->edges.size();
  PrimitiveRef r;
  if (id < fP * vQ) {
    r.type = PrimitiveType::A;
    r.a = static_cast<int>(id / vQ);
    r.b = static_cast<int>(id % vQ);
  } else if (id < fP * vQ + vP * fQ) {
    id -= fP * vQ;
    r.type = PrimitiveType::B;
    r.a = static_cast<int>(id / fQ);
    r.b = static_cast<int>(id % fQ);
  } else {
    id -= fP * vQ + vP * fQ;
    r.type = PrimitiveType::C;
    r.a = static_cast<int>(id / eQ);
    r.b = static_cast<int>(id % eQ);
  }
  return r;
}

void signSets(const PolyI& p, double a, double b, std::int64_t tag, const PathCheckOptions& options, TruthSet& le,
              TruthSet& ge) {
  le = TruthSet::none();
  ge = TruthSet::none();
  algebra::RootIsolationOptions ro;
  ro.maxNodes = options.maxRootNodes;
  const algebra::RootIsolationResult r = algebra::isolateRoots(p, a, b, ro);
  if (r.identicallyZero) {
    le = ge = TruthSet::full(a, b, tag);
    return;
  }
  struct Mark {
    double lo, hi;
    bool unresolved, exact;
  };
  std::vector<Mark> marks;
  for (size_t i = 0; i < r.roots.size(); ++i) {
    algebra::IsolatedRoot root = r.roots[i];
    // Coarse here; the ends that make it into the report are refined to
    // options.rootWidth afterwards (refineEndpoints), which saves refining
    // the many roots that the AND-OR merge discards.
    if (root.where.width() > kCoarseRootWidth) root = algebra::refineRoot(r, i, kCoarseRootWidth);
    marks.push_back({std::max(a, root.where.lo()), std::min(b, root.where.hi()), false, root.where.isPoint()});
  }
  for (const auto& u : r.undecided)
    marks.push_back({std::max(a, u.where.lo()), std::min(b, u.where.hi()), true, false});
  std::sort(marks.begin(), marks.end(), [](const Mark& x, const Mark& y) { return x.lo < y.lo; });
  auto gap = [&](double lo, double hi) {
    if (!(hi > lo)) return;
    const int sg = p.eval<Interval>(Interval(0.5 * (lo + hi))).certainSign();
    const Span sp{lo, hi, tag, tag};
    if (sg == -1) {
      appendSpan(le.outer, sp);
      appendSpan(le.inner, sp);
    } else if (sg == 1) {
      appendSpan(ge.outer, sp);
      appendSpan(ge.inner, sp);
    } else {
      for (TruthSet* t : {&le, &ge}) {
        appendSpan(t->outer, sp);
        appendSpan(t->unresolved, sp);
      }
    }
  };
  double cursor = a;
  for (const Mark& m : marks) {
    gap(cursor, m.lo);
    const Span sp{m.lo, m.hi, tag, tag};
    for (TruthSet* t : {&le, &ge}) {
      appendSpan(t->outer, sp);
      if (m.unresolved) appendSpan(t->unresolved, sp);
      if (m.exact) appendSpan(t->inner, sp);
    }
    cursor = std::max(cursor, m.hi);
  }
  gap(cursor, b);
}

namespace {

struct LiteralSets {
  TruthSet le, ge;
};

class PairSolver {
public:
  PairSolver(int pairIndex, const PairGeometry& g, const std::vector<HTP>& X, double a, double b,
             const PathCheckOptions& o, PathCheckStats& st)
      : pair_(pairIndex), g_(g), X_(X), a_(a), b_(b), opt_(o), stats_(st) {
    std::vector<HTI> XI;
    encloseTransforms(X, a, b, XI);
    P_.place(*g.P, XI[g.bodyP]);
    Q_.place(*g.Q, g.bodyQ >= 0 ? XI[g.bodyQ] : HTI::identity());
    XQ_ = g.bodyQ >= 0 ? X[g.bodyQ] : HTP::identity();
  }

  const LiteralSets& literal(const PrimitiveRef& ref) {
    const std::int64_t id = primitiveId(g_, ref);
    auto it = cache_.find(id);
    if (it != cache_.end()) return it->second;
    LiteralSets& L = cache_[id];
    const std::int64_t tag = makeTag(pair_, id);
    const Interval v = enclosure(ref);
    if (v.certainlyPositive() || v.certainlyNegative()) {
      ++stats_.literalsByInterval;
      (v.certainlyNegative() ? L.le : L.ge) = TruthSet::full(a_, b_, tag);
      return L;
    }
    ++stats_.literalsByPolynomial;
    const PolyI num = constraints::primitiveFraction<PolyI>(ref, *g_.P, X_[g_.bodyP], *g_.Q, XQ_).num;
    signSets(num, a_, b_, tag, opt_, L.le, L.ge);
    return L;
  }

  /// Overlap of the wedge of edge e of P (ofP) or of Q with edge g of the other: not (2.11).
  TruthSet notFree(bool ofP, int e, int g) {
    const geometry::Polyhedron& E = ofP ? *g_.P : *g_.Q;
    const geometry::Polyhedron& G = ofP ? *g_.Q : *g_.P;
    const geometry::Edge& we = E.edges[e];
    const geometry::Edge& eg = G.edges[g];
    auto vf = [&](int vertex, int face) {
      PrimitiveRef r;
      r.type = ofP ? PrimitiveType::A : PrimitiveType::B;
      r.a = ofP ? face : vertex;
      r.b = ofP ? vertex : face;
      return r;
    };
    PrimitiveRef cref;
    cref.type = PrimitiveType::C;
    cref.a = ofP ? e : g;
    cref.b = ofP ? g : e;
    const TruthSet& HL = literal(vf(eg.v1, we.leftFace)).le;
    const TruthSet& HR = literal(vf(eg.v1, we.rightFace)).le;
    const TruthSet& TL = literal(vf(eg.v0, we.leftFace)).le;
    const TruthSet& TR = literal(vf(eg.v0, we.rightFace)).le;
    // The negation of (2.11). With geometry::Edge's leftFace as L, (2.11)'s C+
    // is C > 0 of primitive_forms.h; (2.12) as printed pairs the clauses the
    // other way round, which is why wedge_form.cpp (written from (2.12))
    // uses -C there. Both are checked against each other in the tests.
    // (HL or (TL and (TR or C<=0))) and (HR or (TR and (TL or C>=0))), short-circuited.
    auto side = [&](const TruthSet& H, const TruthSet& T1, const TruthSet& T2, bool plus) -> TruthSet {
      if (H.certainlyCovers(a_, b_)) return H;
      if (T1.certainlyEmpty()) return H;
      TruthSet inner;
      if (T2.certainlyCovers(a_, b_)) {
        inner = T2;
      } else {
        const LiteralSets& C = literal(cref);
        inner = orSets(T2, plus ? C.le : C.ge);
      }
      return orSets(H, andSets(T1, inner));
    };
    TruthSet left = side(HL, TL, TR, true);
    if (left.certainlyEmpty()) return left;
    return andSets(left, side(HR, TR, TL, false));
  }

  TruthSet solve() {
    const int eP = static_cast<int>(g_.P->edges.size()), eQ = static_cast<int>(g_.Q->edges.size());
    std::vector<int> order(eP + eQ);
    std::iota(order.begin(), order.end(), 0);
    orderWedges(order);
    std::vector<TruthSet> clauses;
    for (int leaf : order) {
      const bool ofP = leaf < eP;
      const int e = ofP ? leaf : leaf - eP;
      const int n = ofP ? eQ : eP;
      std::vector<TruthSet> terms;
      bool covered = false;
      for (int g = 0; g < n && !covered; ++g) {
        TruthSet t = notFree(ofP, e, g);
        if (t.certainlyEmpty()) continue;
        covered = t.certainlyCovers(a_, b_);
        terms.push_back(std::move(t));
      }
      if (terms.empty()) return TruthSet::none();  // this wedge separates on all of [a, b]
      if (covered) continue;                         // neutral in the AND
      clauses.push_back(orAll(std::move(terms)));
      if (clauses.back().certainlyEmpty()) return TruthSet::none();
    }
    if (clauses.empty()) return TruthSet::full(a_, b_, makeTag(pair_, primitiveId(g_, firstPrimitive())));
    return andAll(std::move(clauses));
  }

private:
  PrimitiveRef firstPrimitive() const {
    PrimitiveRef r;
    r.type = PrimitiveType::A;
    r.a = 0;
    r.b = 0;
    return r;
  }

  Interval enclosure(const PrimitiveRef& r) const {
    switch (r.type) {
      case PrimitiveType::A: return dot(P_.normals[r.a], Q_.vertices[r.b]) - P_.offsets[r.a];
      case PrimitiveType::B: return dot(Q_.normals[r.b], P_.vertices[r.a]) - Q_.offsets[r.b];
      default: {
        const auto diff = Q_.vertices[g_.Q->edges[r.b].v0] - P_.vertices[g_.P->edges[r.a].v0];
        return dot(diff, cross(P_.directions[r.a], Q_.directions[r.b]));
      }
    }
  }

  /// Wedges most separating at mid-range first: an empty clause ends the pair early.
  void orderWedges(std::vector<int>& order) const {
    const double m = 0.5 * (a_ + b_);
    auto pose = [&](int body, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
      if (body < 0) {
        R.setIdentity();
        t.setZero();
        return;
      }
      const HTP& X = X_[body];
      const double w = X.w.enclose(Interval(m)).mid();
      for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = X.m[i].enclose(Interval(m)).mid() / w;
      for (int i = 0; i < 3; ++i) t[i] = X.t[i].enclose(Interval(m)).mid() / w;
    };
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    constraints::PlacedPiece P, Q;
    pose(g_.bodyP, R, t);
    P.place(*g_.P, R, t);
    pose(g_.bodyQ, R, t);
    Q.place(*g_.Q, R, t);
    constraints::WedgeWorkspace ws;
    constraints::fillVertexFaceTables(P, Q, ws);
    std::vector<double> value(order.size());
    for (size_t k = 0; k < order.size(); ++k) value[k] = constraints::wedgeValue(P, Q, ws, static_cast<int>(k));
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return value[x] > value[y]; });
  }

  int pair_;
  const PairGeometry& g_;
  const std::vector<HTP>& X_;
  double a_, b_;
  const PathCheckOptions& opt_;
  PathCheckStats& stats_;
  IntervalPiece P_, Q_;
  HTP XQ_;
  std::unordered_map<std::int64_t, LiteralSets> cache_;
};

} // namespace

double refineEndpoint(const PairGeometry& g, const std::vector<HTP>& X, std::int64_t primitive, double s, bool lower,
                      const PathCheckOptions& options) {
  const HTP XQ = g.bodyQ >= 0 ? X[g.bodyQ] : HTP::identity();
  const PolyI num = constraints::primitiveFraction<PolyI>(primitiveOf(g, primitive), *g.P, X[g.bodyP], *g.Q, XQ).num;
  const double a = lower ? s : std::max(0.0, s - 2 * kCoarseRootWidth);
  const double b = lower ? std::min(1.0, s + 2 * kCoarseRootWidth) : s;
  if (!(b > a)) return s;
  const algebra::RootIsolationResult r = algebra::isolateRoots(num, a, b);
  if (r.roots.empty() || !r.undecided.empty()) return s;
  const size_t i = lower ? 0 : r.roots.size() - 1;
  const algebra::IsolatedRoot root = algebra::refineRoot(r, i, options.rootWidth);
  return lower ? std::max(s, root.where.lo()) : std::min(s, root.where.hi());
}

TruthSet exactPairOverlap(int pairIndex, const PairGeometry& g, const std::vector<HTP>& X, double a, double b,
                          const PathCheckOptions& options, PathCheckStats& stats) {
  ++stats.pairsExact;
  PairSolver solver(pairIndex, g, X, a, b, options, stats);
  return solver.solve();
}

} // namespace canny::collision::detail

// Derivatives, interval bounds, equalities and the broad phase of
// Constraints (the MinMaxSet side; see constraints.h).
#include <algorithm>
#include <cstdint>
#include <limits>

#include "canny_planner/algebra/dual.h"
#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/constraints/primitive_forms.h"
#include "transform_cache.h"
#include "twist_derivatives.h"

namespace canny::constraints {
namespace {

using algebra::Interval;
using cspace::HTransform;
using D = algebra::Dual<double, Eigen::Dynamic>;
using DD = algebra::Dual<D, Eigen::Dynamic>;
using DI = algebra::Dual<Interval, Eigen::Dynamic>;

Interval imax(const Interval& a, const Interval& b) { return algebra::max(a, b); }
Interval imin(const Interval& a, const Interval& b) { return algebra::min(a, b); }
/// Two enclosures of one value: their intersection (the first where rounding
/// leaves them disjoint).
Interval both(const Interval& a, const Interval& b) {
  const Interval c = algebra::intersect(a, b);
  return c.isEmpty() ? a : c;
}

} // namespace

template <class S>
static void pairTransforms(const PairSpec& p, const std::vector<RobotPiece>& robot,
                           const std::vector<HTransform<S>>& X, HTransform<S>& XP, HTransform<S>& XQ) {
  XP = X[robot[p.robotPiece].body];
  XQ = p.self ? X[robot[p.other].body] : HTransform<S>::identity();
}

void Constraints::gradient(int group, int leaf, const double* x, double* grad) const {
  const PrimitiveRef r = criticalPrimitive(group, leaf, x);
  const int n = dimension();
  std::vector<D> xd(n);
  for (int i = 0; i < n; ++i) xd[i] = D::variable(x[i], i, n);
  std::vector<HTransform<D>> X;
  space_->bodyTransformsAt(xd.data(), X);
  HTransform<D> XP, XQ;
  const PairSpec& p = pairs_.at(group);
  pairTransforms(p, robot_, X, XP, XQ);
  const D v = primitiveValue(r, robot_[p.robotPiece].shape, XP, otherShape(p), XQ, options_.normalizeTypeC);
  for (int i = 0; i < n; ++i) grad[i] = v.grad(i);
}

void Constraints::hessian(int group, int leaf, const double* x, double* hess) const {
  const PrimitiveRef r = criticalPrimitive(group, leaf, x);
  const int n = dimension();
  std::vector<DD> xd(n);
  algebra::seedHessianVariables(x, n, xd.data());
  std::vector<HTransform<DD>> X;
  space_->bodyTransformsAt(xd.data(), X);
  HTransform<DD> XP, XQ;
  const PairSpec& p = pairs_.at(group);
  pairTransforms(p, robot_, X, XP, XQ);
  const DD v = primitiveValue(r, robot_[p.robotPiece].shape, XP, otherShape(p), XQ, options_.normalizeTypeC);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) hess[i * n + j] = v.grad(i).grad(j);
}

Interval Constraints::leafBound(int group, int leaf, const std::vector<HTransform<Interval>>& X,
                                std::vector<std::pair<PrimitiveRef, Interval>>* prims) const {
  const PairSpec& p = pairs_.at(group);
  const geometry::Polyhedron& P = robot_[p.robotPiece].shape;
  const geometry::Polyhedron& Q = otherShape(p);
  HTransform<Interval> XP, XQ;
  pairTransforms(p, robot_, X, XP, XQ);
  const int eP = static_cast<int>(P.edges.size());
  const bool inP = leaf < eP;
  const geometry::Polyhedron& W = inP ? P : Q;
  const geometry::Polyhedron& O = inP ? Q : P;
  const int e = inP ? leaf : leaf - eP;
  const geometry::Edge& we = W.edges.at(e);
  const int faces[2] = {we.leftFace, we.rightFace};
  auto eval = [&](const PrimitiveRef& r) { return primitiveValue(r, P, XP, Q, XQ, options_.normalizeTypeC); };
  // A values of every vertex of O against L and R, computed once.
  std::vector<Interval> a(2 * O.vertices.size());
  for (size_t v = 0; v < O.vertices.size(); ++v)
    for (int s = 0; s < 2; ++s) {
      PrimitiveRef r;
      r.type = inP ? PrimitiveType::A : PrimitiveType::B;
      r.a = inP ? faces[s] : static_cast<int>(v);
      r.b = inP ? static_cast<int>(v) : faces[s];
      a[2 * v + s] = eval(r);
      if (prims) prims->push_back({r, a[2 * v + s]});
    }
  Interval best(std::numeric_limits<double>::max());
  bool first = true;
  for (size_t g = 0; g < O.edges.size(); ++g) {
    const int H = O.edges[g].v1, T = O.edges[g].v0;
    const Interval hl = a[2 * H], hr = a[2 * H + 1], tl = a[2 * T], tr = a[2 * T + 1];
    PrimitiveRef cr;
    cr.type = PrimitiveType::C;
    cr.a = inP ? e : static_cast<int>(g);
    cr.b = inP ? static_cast<int>(g) : e;
    const Interval c = eval(cr);
    if (prims) {
      prims->push_back({cr, c});
      PrimitiveRef cn = cr;
      cn.sign = -1;
      prims->push_back({cn, -c});
    }
    // Clause 3 takes -C and clause 4 +C (orientation note in wedge_form.cpp).
    const Interval f = imin(imin(imax(hl, hr), imax(tl, tr)),
                            imin(imax(imax(hl, tr), -c), imax(imax(hr, tl), c)));
    best = first ? f : imin(best, f);
    first = false;
  }
  return best;
}

Interval Constraints::bound(int group, int leaf, const Interval* box) const {
  std::vector<HTransform<Interval>> X;
  space_->bodyTransformsAt(box, X);
  return leafBound(group, leaf, X, nullptr);
}

void Constraints::gradientBound(int group, int leaf, const Interval* box, Interval* grad) const {
  std::vector<HTransform<Interval>> X;
  space_->bodyTransformsAt(box, X);
  std::vector<std::pair<PrimitiveRef, Interval>> prims;
  const Interval lb = leafBound(group, leaf, X, &prims);
  const int n = dimension();
  std::vector<DI> xd(n);
  for (int i = 0; i < n; ++i) xd[i] = DI::variable(box[i], i, n);
  std::vector<HTransform<DI>> XD;
  space_->bodyTransformsAt(xd.data(), XD);
  HTransform<DI> XP, XQ;
  const PairSpec& p = pairs_.at(group);
  pairTransforms(p, robot_, XD, XP, XQ);
  bool any = false;
  for (const auto& pr : prims) {
    // Only a primitive whose range meets the leaf's range can be critical in the box.
    if (!algebra::overlaps(pr.second, lb)) continue;
    const DI v = primitiveValue(pr.first, robot_[p.robotPiece].shape, XP, otherShape(p), XQ, options_.normalizeTypeC);
    for (int i = 0; i < n; ++i) grad[i] = any ? algebra::hull(grad[i], v.grad(i)) : v.grad(i);
    any = true;
  }
  if (!any)
    for (int i = 0; i < n; ++i) grad[i] = Interval::entire();
}

double Constraints::equalityValue(int k, const double* x) const { return space_->equality(k, x); }

void Constraints::equalityGradient(int k, const double* x, double* grad) const {
  std::fill(grad, grad + dimension(), 0.0);
  for (int i : space_->equalityCoordinates(k)) grad[i] = 2.0 * x[i];
}

void Constraints::equalityHessian(int k, const double* x, double* hess) const {
  const int n = dimension();
  std::fill(hess, hess + n * n, 0.0);
  for (int i : space_->equalityCoordinates(k)) hess[i * n + i] = 2.0;
}

Interval Constraints::equalityBound(int k, const Interval* box) const {
  Interval r(-1.0);
  for (int i : space_->equalityCoordinates(k)) r = r + algebra::sqr(box[i]);
  return r;
}

void Constraints::equalityGradientBound(int k, const Interval* box, Interval* grad) const {
  for (int i = 0; i < dimension(); ++i) grad[i] = Interval(0.0);
  for (int i : space_->equalityCoordinates(k)) grad[i] = box[i] * 2.0;
}

void Constraints::candidateGroups(const Interval* box, std::vector<int>& out) const {
  out.clear();
  std::vector<HTransform<Interval>> X;
  space_->bodyTransformsAt(box, X);
  std::vector<Box3> boxes(robot_.size());
  for (size_t i = 0; i < robot_.size(); ++i) {
    const RobotPiece& rp = robot_[i];
    const auto& T = X[rp.body];
    const cspace::Vec3<Interval> c = T.apply(rp.center);
    Box3 b;
    for (int k = 0; k < 3; ++k) {
      const Interval ck = c[k] / T.w;
      b.lo[k] = ck.isFinite() ? ck.lo() - rp.radius : -std::numeric_limits<double>::infinity();
      b.hi[k] = ck.isFinite() ? ck.hi() + rp.radius : std::numeric_limits<double>::infinity();
    }
    // Outward by the rounding of the radius addition.
    b.lo.array() -= 1e-12 * (1.0 + b.lo.array().abs());
    b.hi.array() += 1e-12 * (1.0 + b.hi.array().abs());
    boxes[i] = b;
  }
  std::vector<int> near;
  for (size_t i = 0; i < robot_.size(); ++i) {
    if (obstacleGroupBase_[i] < 0) continue;
    near.clear();
    tree_.query(boxes[i], near);
    std::sort(near.begin(), near.end());
    for (int j : near) out.push_back(obstacleGroupBase_[i] + j);
  }
  for (size_t g = 0; g < pairs_.size(); ++g) {
    const PairSpec& p = pairs_[g];
    if (p.self && boxes[p.robotPiece].overlaps(boxes[p.other])) out.push_back(static_cast<int>(g));
  }
}

} // namespace canny::constraints

namespace canny::constraints {

namespace {

/// 0, 1, ..., n - 1 and more (per thread; valid until the next call).
const int* firstIndices(size_t n) {
  thread_local std::vector<int> ids;
  while (ids.size() < n) ids.push_back(static_cast<int>(ids.size()));
  return ids.data();
}

/// Vertices vs[0..nv) of Vp placed by Xv against faces fs[0..nf) of Fp placed
/// by Xf: the type A/B enclosure of fs[i] and vs[j] written to
/// to[j * vStride + i * fStride].
/// Each face normal is turned once and each vertex placed once; the
/// vertex-independent products are formed once per face by the same
/// operations as primitiveFraction(), so every enclosure is its bits.
void vertexFaceTable(const geometry::Polyhedron& Vp, const HTransform<Interval>& Xv, const int* vs, size_t nv,
                     const geometry::Polyhedron& Fp, const HTransform<Interval>& Xf, const int* fs, size_t nf,
                     Interval* to, size_t vStride, size_t fStride) {
  using V3 = cspace::Vec3<Interval>;
  thread_local std::vector<V3> N;
  thread_local std::vector<Interval> off, tw;
  N.resize(nf);
  off.resize(nf);
  tw.resize(nf);
  const Interval den = Xf.w * Xf.w * Xv.w;
  for (size_t i = 0; i < nf; ++i) {
    const geometry::Face& face = Fp.faces[fs[i]];
    N[i] = Xf.rotate(face.normal);
    off[i] = den * face.offset;
    tw[i] = Xv.w * dot(N[i], Xf.t);
  }
  for (size_t j = 0; j < nv; ++j) {
    const V3 Xp = Xv.apply(Vp.vertices[vs[j]]);
    for (size_t i = 0; i < nf; ++i) {
      const Interval num = Xf.w * dot(N[i], Xp) - off[i] - tw[i];
      to[j * vStride + i * fStride] = num / den;
    }
  }
}

} // namespace

// Every piece of one pair over a box at once: the chain is evaluated once and
// each A/B/C primitive once (a leaf alone recomputes 2|V| + |E| of them). The
// arithmetic is that of primitiveFraction() term by term, so the enclosures
// equal those of pieceBound().
void Constraints::pieceTable(int group, const std::vector<HTransform<Interval>>& X, Interval* out) const {
  const PairSpec& p = pairs_.at(group);
  const geometry::Polyhedron& P = robot_[p.robotPiece].shape;
  const geometry::Polyhedron& Q = otherShape(p);
  HTransform<Interval> XP, XQ;
  pairTransforms(p, robot_, X, XP, XQ);
  using V3 = cspace::Vec3<Interval>;
  const size_t FP = P.faces.size(), FQ = Q.faces.size(), VQ = Q.vertices.size();
  const size_t nA = FP * VQ, nB = P.vertices.size() * FQ;
  const size_t VP = P.vertices.size();
  const int* all = firstIndices(std::max({FP, FQ, VP, VQ}));
  vertexFaceTable(Q, XQ, all, VQ, P, XP, all, FP, out, 1, VQ);       // type A: face f of P, vertex v of Q at f * |V_Q| + v
  vertexFaceTable(P, XP, all, VP, Q, XQ, all, FQ, out + nA, FQ, 1);  // type B: vertex v of P, face f of Q
  Interval* cv = out + nA + nB;                                      // type C: edge a of P, edge b of Q
  const size_t EP = P.edges.size(), EQ = Q.edges.size();
  thread_local std::vector<V3> qP, dP, qQ, dQ, sP, sQ, crossTab;
  qP.resize(EP), dP.resize(EP), qQ.resize(EQ), dQ.resize(EQ), sP.resize(EP), sQ.resize(EQ);
  for (size_t e = 0; e < EP; ++e) {
    qP[e] = XP.apply(P.vertices[P.edges[e].v0]);
    dP[e] = XP.rotate(P.edges[e].direction);
  }
  for (size_t e = 0; e < EQ; ++e) {
    qQ[e] = XQ.apply(Q.vertices[Q.edges[e].v0]);
    dQ[e] = XQ.rotate(Q.edges[e].direction);
  }
  const Interval w2 = XP.w * XQ.w;
  const Interval cden = w2 * w2;
  // Type C: (w_P q_Q - w_Q q_P) . (d_P x d_Q) / cden. The scaled points once
  // per edge, and the cross products once per pair of edge directions: a box
  // has 3 directions among its 12 edges, and an opposite direction negates
  // every term exactly (directed rounding is symmetric under negation), so
  // the enclosures are bit for bit those of primitiveFraction().
  for (size_t b = 0; b < EQ; ++b) sQ[b] = scale(qQ[b], XP.w);
  for (size_t a = 0; a < EP; ++a) sP[a] = scale(qP[a], XQ.w);
  int repP[64], repQ[64];
  double sgnP[64], sgnQ[64];
  const bool dedupe = EP <= 64 && EQ <= 64;
  auto classify = [](const geometry::Polyhedron& X, int* rep, double* sgn) {
    for (size_t e = 0; e < X.edges.size(); ++e) {
      rep[e] = static_cast<int>(e);
      sgn[e] = 1.0;
      for (size_t r = 0; r < e; ++r) {
        if (rep[r] != static_cast<int>(r)) continue;
        const Eigen::Vector3d& d = X.edges[e].direction;
        const Eigen::Vector3d& q = X.edges[r].direction;
        if (d == q || d == -q) {
          rep[e] = static_cast<int>(r);
          sgn[e] = d == q ? 1.0 : -1.0;
          break;
        }
      }
    }
  };
  if (dedupe) {
    classify(P, repP, sgnP);
    classify(Q, repQ, sgnQ);
  }
  thread_local std::vector<char> haveCross;
  thread_local std::vector<Interval> crossSq;
  const bool normalizeC = options_.normalizeTypeC;
  crossTab.resize(dedupe ? EP * EQ : 0);
  crossSq.resize(normalizeC ? crossTab.size() : 0);
  haveCross.assign(crossTab.size(), 0);
  for (size_t a = 0; a < EP; ++a)
    for (size_t b = 0; b < EQ; ++b) {
      const V3 diff = sQ[b] - sP[a];
      if (!dedupe) {
        const V3 n = cross(dP[a], dQ[b]);
        const Interval c = dot(diff, n) / cden;
        cv[a * EQ + b] = normalizeC ? normalizedTypeC(c, dot(n, n), w2, dot(diff, diff)) : c;
        continue;
      }
      const size_t k = static_cast<size_t>(repP[a]) * EQ + static_cast<size_t>(repQ[b]);
      if (!haveCross[k]) {
        crossTab[k] = cross(dP[repP[a]], dQ[repQ[b]]);
        if (normalizeC) crossSq[k] = dot(crossTab[k], crossTab[k]);
        haveCross[k] = 1;
      }
      Interval c = dot(diff, crossTab[k]) / cden;
      if (normalizeC) c = normalizedTypeC(c, crossSq[k], w2, dot(diff, diff));
      cv[a * EQ + b] = sgnP[a] * sgnQ[b] > 0.0 ? c : -c;
    }
}

void Constraints::vertexFaceBounds(int group, const std::vector<int>& facesP, const std::vector<int>& verticesQ,
                                   const std::vector<int>& verticesP, const std::vector<int>& facesQ,
                                   const Interval* box, Interval* out) const {
  const PairSpec& p = pairs_.at(group);
  const geometry::Polyhedron& P = robot_[p.robotPiece].shape;
  const geometry::Polyhedron& Q = otherShape(p);
  auto check = [&](const std::vector<int>& ids, size_t size, const char* what) {
    for (int i : ids)
      if (i < 0 || static_cast<size_t>(i) >= size)
        throw Error("Constraints::vertexFaceBounds: " + std::string(what) + " " + std::to_string(i) +
                    " out of range in group " + std::to_string(group));
  };
  check(facesP, P.faces.size(), "face of the robot piece");
  check(verticesQ, Q.vertices.size(), "vertex of the other piece");
  check(verticesP, P.vertices.size(), "vertex of the robot piece");
  check(facesQ, Q.faces.size(), "face of the other piece");
  HTransform<Interval> XP, XQ;
  pairTransforms(p, robot_, detail::transformsAt<Interval>(space_, box, dimension(), detail::seedValues<Interval>), XP,
                 XQ);
  vertexFaceTable(Q, XQ, verticesQ.data(), verticesQ.size(), P, XP, facesP.data(), facesP.size(), out, 1,
                  verticesQ.size());
  vertexFaceTable(P, XP, verticesP.data(), verticesP.size(), Q, XQ, facesQ.data(), facesQ.size(),
                  out + facesP.size() * verticesQ.size(), 1, verticesP.size());
}

namespace {

/// Where the pieces of a wedge leaf sit in a pair's piece table (numPieces()
/// order): the leaf is edge e of piece W (P when inP), against piece O.
struct LeafLayout {
  const geometry::Polyhedron& O;
  const geometry::Edge& we;
  bool inP;
  size_t e, EQ, FQ, VQ, nA, nB;
  /// Vertex v of O against face f of W (type A when W is the first piece).
  size_t faceVertex(size_t v, int f) const { return inP ? static_cast<size_t>(f) * VQ + v : nA + v * FQ + f; }
  /// Edge g of O against the leaf's edge (type C).
  size_t cPiece(size_t g) const { return nA + nB + (inP ? e * EQ + g : g * EQ + e); }
};

LeafLayout leafLayout(const geometry::Polyhedron& P, const geometry::Polyhedron& Q, int leaf) {
  const size_t EP = P.edges.size();
  const bool inP = static_cast<size_t>(leaf) < EP;
  const size_t e = inP ? leaf : leaf - EP;
  return {inP ? Q : P, (inP ? P : Q).edges.at(e), inP, e, Q.edges.size(), Q.faces.size(), Q.vertices.size(),
          P.faces.size() * Q.vertices.size(), P.vertices.size() * Q.faces.size()};
}

}  // namespace

void Constraints::leafPieces(int group, int leaf, std::vector<int>& out) const {
  const PairSpec& p = pairs_.at(group);
  const LeafLayout L = leafLayout(robot_[p.robotPiece].shape, otherShape(p), leaf);
  out.clear();
  for (size_t v = 0; v < L.O.vertices.size(); ++v)
    for (int f : {L.we.leftFace, L.we.rightFace}) out.push_back(static_cast<int>(L.faceVertex(v, f)));
  for (size_t g = 0; g < L.O.edges.size(); ++g) out.push_back(static_cast<int>(L.cPiece(g)));
}

Interval Constraints::leafFromPieces(int group, int leaf, const Interval* pieces, std::vector<int>* candidates,
                                     bool* degenerate) const {
  const PairSpec& p = pairs_.at(group);
  const LeafLayout L = leafLayout(robot_[p.robotPiece].shape, otherShape(p), leaf);
  const geometry::Polyhedron& O = L.O;
  const geometry::Edge& we = L.we;
  Interval best;
  for (size_t g = 0; g < O.edges.size(); ++g) {
    const int H = O.edges[g].v1, T = O.edges[g].v0;
    const Interval hl = pieces[L.faceVertex(H, we.leftFace)], hr = pieces[L.faceVertex(H, we.rightFace)],
                   tl = pieces[L.faceVertex(T, we.leftFace)], tr = pieces[L.faceVertex(T, we.rightFace)];
    const Interval c = pieces[L.cPiece(g)];
    // Clause 3 takes -C and clause 4 +C (orientation note in wedge_form.cpp).
    const Interval f = imin(imin(imax(hl, hr), imax(tl, tr)), imin(imax(imax(hl, tr), -c), imax(imax(hr, tl), c)));
    best = g == 0 ? f : imin(best, f);
  }
  if (!candidates) return best;
  // The leaf's value is, at every point, one of its primitives' values; a
  // primitive whose range misses the leaf's range is never that one.
  candidates->clear();
  if (degenerate) *degenerate = false;
  auto consider = [&](size_t piece, bool bothSigns) {
    const Interval& v = pieces[piece];
    if (!algebra::overlaps(v, best) && !(bothSigns && algebra::overlaps(-v, best))) return;
    if (v.lo() == 0.0 && v.hi() == 0.0) {
      if (degenerate) *degenerate = true;
      return;
    }
    candidates->push_back(static_cast<int>(piece));
  };
  for (size_t v = 0; v < O.vertices.size(); ++v) {
    consider(L.faceVertex(v, we.leftFace), false);
    consider(L.faceVertex(v, we.rightFace), false);
  }
  for (size_t g = 0; g < O.edges.size(); ++g) consider(L.cPiece(g), true);
  std::sort(candidates->begin(), candidates->end());
  candidates->erase(std::unique(candidates->begin(), candidates->end()), candidates->end());
  return best;
}

namespace {
/// The last natural piece table per thread (groupBounds): the centred bounds
/// over a box ask for the same table next when the natural enclosure leaves
/// the pair undecided (the cells' classification), and take it from here.
struct NaturalTable {
  std::uint64_t owner = 0;
  int group = -1;
  std::vector<double> key;  ///< the box's endpoints
  std::vector<Interval> pieces;
  bool holds(std::uint64_t o, int g, const Interval* box, int n) const {
    if (owner != o || group != g || static_cast<int>(key.size()) != 2 * n) return false;
    for (int i = 0; i < n; ++i)
      if (key[2 * i] != box[i].lo() || key[2 * i + 1] != box[i].hi()) return false;
    return true;
  }
};
thread_local NaturalTable lastNatural;
}  // namespace

void Constraints::groupBounds(int group, const Interval* box, Interval* out) const {
  const int n = dimension();
  lastNatural.owner = 0;  // invalid while it is filled (pieceTable may throw)
  lastNatural.pieces.resize(numPieces(group));
  pieceTable(group, detail::transformsAt<Interval>(space_, box, n, detail::seedValues<Interval>),
             lastNatural.pieces.data());
  lastNatural.key.clear();
  for (int i = 0; i < n; ++i) {
    lastNatural.key.push_back(box[i].lo());
    lastNatural.key.push_back(box[i].hi());
  }
  lastNatural.owner = instance_;
  lastNatural.group = group;
  for (int leaf = 0; leaf < numLeaves(group); ++leaf)
    out[leaf] = leafFromPieces(group, leaf, lastNatural.pieces.data());
}

// ------------------------------------------------- bounds over a mapped box

const Constraints::MappedPieces* Constraints::mappedPieces(int group, const MappedBox& b, bool compute) const {
  thread_local MappedPieces memo;
  const int np = numPieces(group);
  if (memo.holds(instance_, group, b, dimension(), compute, np)) return &memo;
  if (!compute) return nullptr;
  if (lastNatural.holds(instance_, group, b.hull, dimension())) {  // the same table, already made
    std::copy(lastNatural.pieces.begin(), lastNatural.pieces.end(), memo.bounds.begin());
  } else {
    pieceTable(group, detail::transformsAt<Interval>(space_, b.hull, dimension(), detail::seedValues<Interval>),
               memo.bounds.data());
  }
  memo.centres = memo.bounds;
  if (centred_) {
    // Type A and B pieces come first (pieceIndex): their centred forms.
    const PairSpec& p = pairs_.at(group);
    const geometry::Polyhedron& P = robot_[p.robotPiece].shape;
    const geometry::Polyhedron& Q = otherShape(p);
    const int nAB = static_cast<int>(P.faces.size() * Q.vertices.size() + P.vertices.size() * Q.faces.size());
    thread_local std::vector<int> ab;
    thread_local std::vector<Interval> centred;
    ab.resize(nAB);
    centred.resize(nAB);
    for (int i = 0; i < nAB; ++i) ab[i] = i;
    centredPieceBounds(group, ab.data(), nAB, b, centred.data(), memo.centres.data(), memo.slopes.data());
    for (int i = 0; i < nAB; ++i) memo.bounds[i] = both(memo.bounds[i], centred[i]);
  }
  memo.owner = instance_;
  return &memo;
}

void Constraints::groupBoundsMapped(int group, const MappedBox& b, Interval* out) const {
  const MappedPieces& mp = *mappedPieces(group, b, true);
  for (int leaf = 0; leaf < numLeaves(group); ++leaf) out[leaf] = leafFromPieces(group, leaf, mp.bounds.data());
}

// A leaf or a piece alone (as the event solver asks for them) is bounded
// alone unless its group is kept for this box, with the same arithmetic per
// piece as the table (natural enclosure as in pieceTable, intersected with
// the centred form), so both give the same bits.
Interval Constraints::boundMapped(int group, int leaf, const MappedBox& b) const {
  if (const MappedPieces* mp = mappedPieces(group, b, false)) return leafFromPieces(group, leaf, mp->bounds.data());
  thread_local std::vector<Interval> pieces;
  thread_local std::vector<int> mine;
  pieces.assign(numPieces(group), Interval::entire());
  leafPieces(group, leaf, mine);
  for (int p : mine) pieces[p] = pieceBoundMapped(group, p, b);
  return leafFromPieces(group, leaf, pieces.data());
}

Interval Constraints::pieceBoundMapped(int group, int piece, const MappedBox& b) const {
  if (const MappedPieces* mp = mappedPieces(group, b, false)) return mp->bounds.at(piece);
  const Interval natural = pieceBound(group, piece, b.hull);
  if (!centred_ || pieceRef(group, piece).type == PrimitiveType::C) return natural;
  Interval centred;
  centredPieceBounds(group, &piece, 1, b, &centred);
  return both(natural, centred);
}

void Constraints::candidatePiecesMapped(int group, int leaf, const MappedBox& b, std::vector<int>& out,
                                        bool* degenerate) const {
  const MappedPieces& mp = *mappedPieces(group, b, true);
  leafFromPieces(group, leaf, mp.bounds.data(), &out, degenerate);
}

bool Constraints::canVanishTogetherMapped(int group, int p, int q, const MappedBox& b) const {
  const MappedPieces& mp = *mappedPieces(group, b, true);
  return !mp.above(p, q) && !mp.above(q, p);
}

} // namespace canny::constraints

namespace canny::constraints {

void Constraints::hessianBound(int group, int leaf, const Interval* box, Interval* hess) const {
  const int n = dimension();
  std::vector<HTransform<Interval>> X;
  space_->bodyTransformsAt(box, X);
  std::vector<std::pair<PrimitiveRef, Interval>> prims;
  const Interval lb = leafBound(group, leaf, X, &prims);
  // The leaf value is, at every point, the value of one of its primitives; a
  // primitive whose range misses the leaf's range is never that one. With a
  // single candidate the leaf equals it on the whole box (no kink there).
  const PrimitiveRef* only = nullptr;
  int count = 0;
  for (const auto& pr : prims)
    if (algebra::overlaps(pr.second, lb)) {
      only = &pr.first;
      ++count;
    }
  if (count != 1) {
    for (int i = 0; i < n * n; ++i) hess[i] = Interval::entire();
    return;
  }
  using DDI = algebra::Dual<DI, Eigen::Dynamic>;
  std::vector<DDI> xd(n);
  algebra::seedHessianVariables(box, n, xd.data());
  std::vector<HTransform<DDI>> XD;
  space_->bodyTransformsAt(xd.data(), XD);
  HTransform<DDI> XP, XQ;
  const PairSpec& p = pairs_.at(group);
  pairTransforms(p, robot_, XD, XP, XQ);
  const DDI v = primitiveValue(*only, robot_[p.robotPiece].shape, XP, otherShape(p), XQ, options_.normalizeTypeC);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) hess[i * n + j] = v.grad(i).grad(j);
}

} // namespace canny::constraints

namespace canny::constraints {

// ---------------------------------------------------------------- pieces

int Constraints::numPieces(int group) const {
  const PairSpec& p = pairs_.at(group);
  const geometry::Polyhedron& P = robot_[p.robotPiece].shape;
  const geometry::Polyhedron& Q = otherShape(p);
  return static_cast<int>(P.faces.size() * Q.vertices.size() + P.vertices.size() * Q.faces.size() +
                          P.edges.size() * Q.edges.size());
}

PrimitiveRef Constraints::pieceRef(int group, int piece) const {
  const PairSpec& p = pairs_.at(group);
  const geometry::Polyhedron& P = robot_[p.robotPiece].shape;
  const geometry::Polyhedron& Q = otherShape(p);
  const int nA = static_cast<int>(P.faces.size() * Q.vertices.size());
  const int nB = static_cast<int>(P.vertices.size() * Q.faces.size());
  PrimitiveRef r;
  if (piece < 0 || piece >= numPieces(group))
    throw Error("Constraints: piece " + std::to_string(piece) + " of group " + std::to_string(group) +
                " out of range");
  if (piece < nA) {
    r.type = PrimitiveType::A;
    r.a = piece / static_cast<int>(Q.vertices.size());
    r.b = piece % static_cast<int>(Q.vertices.size());
  } else if (piece < nA + nB) {
    r.type = PrimitiveType::B;
    r.a = (piece - nA) / static_cast<int>(Q.faces.size());
    r.b = (piece - nA) % static_cast<int>(Q.faces.size());
  } else {
    r.type = PrimitiveType::C;
    r.a = (piece - nA - nB) / static_cast<int>(Q.edges.size());
    r.b = (piece - nA - nB) % static_cast<int>(Q.edges.size());
  }
  return r;
}

int Constraints::pieceIndex(int group, const PrimitiveRef& r) const {
  const PairSpec& p = pairs_.at(group);
  const geometry::Polyhedron& P = robot_[p.robotPiece].shape;
  const geometry::Polyhedron& Q = otherShape(p);
  const int nA = static_cast<int>(P.faces.size() * Q.vertices.size());
  const int nB = static_cast<int>(P.vertices.size() * Q.faces.size());
  switch (r.type) {
    case PrimitiveType::A: return r.a * static_cast<int>(Q.vertices.size()) + r.b;
    case PrimitiveType::B: return nA + r.a * static_cast<int>(Q.faces.size()) + r.b;
    case PrimitiveType::C:
    default: return nA + nB + r.a * static_cast<int>(Q.edges.size()) + r.b;
  }
}

template <class S>
S Constraints::primitiveAt(int group, const PrimitiveRef& r, const std::vector<HTransform<S>>& X) const {
  HTransform<S> XP, XQ;
  const PairSpec& p = pairs_.at(group);
  pairTransforms(p, robot_, X, XP, XQ);
  return primitiveValue(r, robot_[p.robotPiece].shape, XP, otherShape(p), XQ, options_.normalizeTypeC);
}

using detail::appendKey;
using detail::seedGradient;
using detail::seedHessian;
using detail::seedValues;
using detail::transformsAt;


bool Constraints::provenOverlap(int group, const Interval* box) const {
  const PairSpec& p = pairs_.at(group);
  if (p.self || witnesses_.empty()) return false;
  const std::vector<Eigen::Vector3d>& points = witnesses_[p.robotPiece];
  if (points.empty()) return false;
  const geometry::Polyhedron& O = obstacles_[p.other].shape;
  const int nf = static_cast<int>(O.faces.size());
  if (!O.convex || nf == 0) return false;
  const HTransform<Interval>& X = transformsAt<Interval>(space_, box, dimension(), seedValues<Interval>)
                                      [robot_[p.robotPiece].body];
  if (nf > 63) {  // no face masks: points only
    for (const Eigen::Vector3d& w : points) {
      const cspace::Vec3<Interval> y = X.apply(w);
      bool inside = true;
      for (int f = 0; f < nf && inside; ++f) {
        const geometry::Face& F = O.faces[f];
        inside = (y.x * F.normal.x() + y.y * F.normal.y() + y.z * F.normal.z() - X.w * F.offset).hi() < 0.0;
      }
      if (inside) return true;
    }
    return false;
  }
  // Per point, the faces it is strictly below over the whole box:
  // n . (M w + t) / W < c  <=>  n . (M w + t) - c W < 0, as W > 0.
  const std::uint64_t all = (std::uint64_t{1} << nf) - 1;
  std::uint64_t below[64];
  const int np = std::min<int>(static_cast<int>(points.size()), 64);
  for (int k = 0; k < np; ++k) {
    const cspace::Vec3<Interval> y = X.apply(points[k]);
    std::uint64_t m = 0;
    for (int f = 0; f < nf; ++f) {
      const geometry::Face& F = O.faces[f];
      const Interval s = y.x * F.normal.x() + y.y * F.normal.y() + y.z * F.normal.z() - X.w * F.offset;
      if (s.hi() < 0.0) m |= std::uint64_t{1} << f;
    }
    if (m == all) return true;  // the point itself
    below[k] = m;
  }
  // A chord: for opposite faces f, h (n_h = -n_f), a point below every face
  // but h and another below every face but f. At each configuration the
  // segment between them lies in the robot piece (convex) and below every
  // other face (linear), and s_f + s_h = -(c_f + c_h) W < 0 along it, while
  // s_f < 0 at the first end and s_h < 0 at the second: s_f passes through
  // (-(c_f + c_h) W, 0), where both are < 0, so a point of the segment is
  // strictly inside the obstacle (a robot straddling a wall).
  const std::vector<int>& opposite = obstacleOpposite_[p.other];
  for (int h = 0; h < nf; ++h) {
    const int f = opposite[h];
    if (f == h) continue;
    const std::uint64_t butH = all & ~(std::uint64_t{1} << h), butF = all & ~(std::uint64_t{1} << f);
    bool first = false, second = false;
    for (int k = 0; k < np && !(first && second); ++k) {
      first = first || (below[k] & butH) == butH;
      second = second || (below[k] & butF) == butF;
    }
    if (first && second) return true;
  }
  return false;
}

void Constraints::candidatePieces(int group, int leaf, const Interval* box, std::vector<int>& out,
                                  bool* degenerate) const {
  const auto& X = transformsAt<Interval>(space_, box, dimension(), seedValues<Interval>);
  std::vector<std::pair<PrimitiveRef, Interval>> prims;
  const Interval lb = leafBound(group, leaf, X, &prims);
  out.clear();
  if (degenerate) *degenerate = false;
  // The leaf's value is, at every point, one of its primitives' values; a
  // primitive whose range misses the leaf's range is never that one.
  for (const auto& pr : prims) {
    if (!algebra::overlaps(pr.second, lb)) continue;
    if (pr.second.lo() == 0.0 && pr.second.hi() == 0.0) {
      if (degenerate) *degenerate = true;
      continue;
    }
    out.push_back(pieceIndex(group, pr.first));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

double Constraints::pieceValue(int group, int piece, const double* x) const {
  return primitiveAt(group, pieceRef(group, piece), transformsAt<double>(space_, x, dimension(), seedValues<double>));
}

template <class S>
bool Constraints::twistPieceDerivatives(int group, int piece, const std::vector<HTransform<S>>& X, const S* x, S* grad,
                                        S* hess, const S* dir, S* third) const {
  const PrimitiveRef ref = pieceRef(group, piece);
  if (!centred_ || ref.type == PrimitiveType::C) return false;
  for (const auto& T : X)
    if constexpr (std::is_same_v<S, double>) {
      if (T.w != 1.0) return false;
    } else {
      if (T.w.lo() != 1.0 || T.w.hi() != 1.0) return false;
    }
  const PairShapes pair = pairShapes(group);
  const geometry::Polyhedron& P = pair.P;
  const geometry::Polyhedron& Q = pair.Q;
  const int bP = pair.bodyP, bQ = pair.bodyQ;
  const HTransform<S> fixed = HTransform<S>::identity();
  const HTransform<S>& XP = X[bP];
  const HTransform<S>& XQ = bQ >= 0 ? X[bQ] : fixed;
  const bool a = ref.type == PrimitiveType::A;
  const cspace::Vec3<S> N = (a ? XP : XQ).rotate(a ? P.faces[ref.a].normal : Q.faces[ref.b].normal);
  const cspace::Vec3<S> V = (a ? XQ : XP).apply(a ? Q.vertices[ref.b] : P.vertices[ref.a]);
  // The twists of the last point or box (the solver asks for many pieces there).
  struct Cache {
    std::uint64_t owner = 0;
    std::vector<double> key;
    detail::Twists<S> t;
  };
  thread_local Cache cache;
  thread_local std::vector<double> key;
  key.clear();
  for (int i = 0; i < dimension(); ++i) appendKey(key, x[i]);
  if (cache.owner != instance_ || cache.key != key) {
    detail::twistsAt(*space_, X, x, cache.t);
    cache.owner = instance_;
    cache.key = key;
  }
  if (third)
    detail::twistThird(N, V, a ? bP : bQ, a ? bQ : bP, cache.t, moves_.data(), dimension(), dir, third);
  else
    detail::twistDerivatives(N, V, a ? bP : bQ, a ? bQ : bP, cache.t, moves_.data(), dimension(), grad, hess);
  return true;
}

void Constraints::pieceGradient(int group, int piece, const double* x, double* grad) const {
  const int n = dimension();
  if (twistPieceDerivatives(group, piece, transformsAt<double>(space_, x, n, seedValues<double>), x, grad,
                            static_cast<double*>(nullptr)))
    return;
  const D v = primitiveAt(group, pieceRef(group, piece), transformsAt<D>(space_, x, n, seedGradient<double>));
  for (int i = 0; i < n; ++i) grad[i] = v.grad(i);
}

void Constraints::pieceHessian(int group, int piece, const double* x, double* hess) const {
  const int n = dimension();
  thread_local std::vector<double> grad;
  grad.resize(n);
  if (twistPieceDerivatives(group, piece, transformsAt<double>(space_, x, n, seedValues<double>), x, grad.data(), hess))
    return;
  const DD v = primitiveAt(group, pieceRef(group, piece), transformsAt<DD>(space_, x, n, seedHessian<double>));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) hess[i * n + j] = v.grad(i).grad(j);
}

Interval Constraints::pieceBound(int group, int piece, const Interval* box) const {
  return primitiveAt(group, pieceRef(group, piece),
                     transformsAt<Interval>(space_, box, dimension(), seedValues<Interval>));
}

void Constraints::pieceGradientBound(int group, int piece, const Interval* box, Interval* grad) const {
  const int n = dimension();
  if (twistPieceDerivatives(group, piece, transformsAt<Interval>(space_, box, n, seedValues<Interval>), box, grad,
                            static_cast<Interval*>(nullptr)))
    return;
  const DI v = primitiveAt(group, pieceRef(group, piece), transformsAt<DI>(space_, box, n, seedGradient<Interval>));
  for (int i = 0; i < n; ++i) grad[i] = v.grad(i);
}

void Constraints::pieceHessianBound(int group, int piece, const Interval* box, Interval* hess) const {
  using DDI = algebra::Dual<DI, Eigen::Dynamic>;
  const int n = dimension();
  thread_local std::vector<Interval> grad;
  grad.resize(n);
  if (twistPieceDerivatives(group, piece, transformsAt<Interval>(space_, box, n, seedValues<Interval>), box,
                            grad.data(), hess))
    return;
  const DDI v = primitiveAt(group, pieceRef(group, piece), transformsAt<DDI>(space_, box, n, seedHessian<Interval>));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) hess[i * n + j] = v.grad(i).grad(j);
}

namespace {
// The scalar of third derivatives along a direction d: x(s, t, r) = x + (s + t) d + r,
// s and t one variable each (the two inner levels), r the gradient's n
// variables (the outer level), so that for a function f evaluated on the seeds,
// f.d[i].d[0].d[0] = sum_ab f_abi d_a d_b.
template <class T>
using Along = algebra::Dual<T, 1>;
template <class T>
using AlongTwice = algebra::Dual<Along<T>, 1>;
template <class T>
using Third = algebra::Dual<AlongTwice<T>, Eigen::Dynamic>;

template <class T>
void seedThird(const T* at, const T* dir, int n, Third<T>* out) {
  for (int i = 0; i < n; ++i) {
    typename Along<T>::Vec ds;
    ds[0] = dir[i];
    typename AlongTwice<T>::Vec dt;
    dt[0] = Along<T>(dir[i]);
    typename Third<T>::Vec dr = Third<T>::Vec::Constant(n, AlongTwice<T>(Along<T>(T(0.0))));
    dr[i] = AlongTwice<T>(Along<T>(T(1.0)));
    out[i] = Third<T>(AlongTwice<T>(Along<T>(at[i], ds), dt), dr);
  }
}
}  // namespace

template <class T>
void Constraints::pieceThirdAt(int group, int piece, const T* at, const T* dir, T* out) const {
  const int n = dimension();
  // Not through the transform cache: its key is the point alone, and the seeds depend on dir.
  thread_local std::vector<Third<T>> xs;
  thread_local std::vector<HTransform<Third<T>>> X;
  xs.resize(n);
  seedThird(at, dir, n, xs.data());
  space_->bodyTransformsAt(xs.data(), X);
  const Third<T> v = primitiveAt(group, pieceRef(group, piece), X);
  for (int i = 0; i < n; ++i) out[i] = v.grad(i).grad(0).grad(0);
}

bool Constraints::pieceThirdBound(int group, int piece, const Interval* box, const Interval* dir,
                                  Interval* out) const {
  if (!twistPieceDerivatives(group, piece, transformsAt<Interval>(space_, box, dimension(), seedValues<Interval>), box,
                             static_cast<Interval*>(nullptr), static_cast<Interval*>(nullptr), dir, out))
    pieceThirdAt(group, piece, box, dir, out);
  return true;
}

bool Constraints::pieceThird(int group, int piece, const double* x, const double* dir, double* out) const {
  if (!twistPieceDerivatives(group, piece, transformsAt<double>(space_, x, dimension(), seedValues<double>), x,
                             static_cast<double*>(nullptr), static_cast<double*>(nullptr), dir, out))
    pieceThirdAt(group, piece, x, dir, out);
  return true;
}

bool Constraints::pieceFlatDirection(int group, int piece, Interval* dir) const {
  // moves_ says which coordinates move a body along its chain; a mimic joint
  // (driven by a coordinate from elsewhere) or a chart other than tan-half
  // and linear is not in it (the same condition as the twist forms').
  if (!centred_) return false;
  const int n = dimension();
  const PairShapes pair = pairShapes(group);
  auto moves = [&](int body, int i) { return body >= 0 && moves_[static_cast<size_t>(body) * n + i] != 0; };
  for (int k = 0; k < n; ++k)
    if (moves(pair.bodyP, k) == moves(pair.bodyQ, k)) {
      for (int i = 0; i < n; ++i) dir[i] = Interval(i == k ? 1.0 : 0.0);
      return true;
    }
  return false;
}

std::string Constraints::pieceName(int group, int piece) const {
  return primitiveName(group, pieceRef(group, piece));
}

} // namespace canny::constraints

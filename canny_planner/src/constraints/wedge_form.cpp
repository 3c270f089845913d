#include "canny_planner/constraints/wedge_form.h"

#include "canny_planner/constraints/primitive_forms.h"

#include <algorithm>
#include <limits>

namespace canny::constraints {

const char* primitiveTypeName(PrimitiveType t) {
  switch (t) {
    case PrimitiveType::A: return "A";
    case PrimitiveType::B: return "B";
    case PrimitiveType::C: return "C";
  }
  return "?";
}

void PlacedPiece::place(const geometry::Polyhedron& body, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  shape = &body;
  rotation = R;
  directions_.resize(body.edges.size());
  turned_.assign(body.edges.size(), 0);
  vertices.resize(body.vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) vertices[i] = R * body.vertices[i] + t;
  normals.resize(body.faces.size());
  offsets.resize(body.faces.size());
  for (size_t i = 0; i < normals.size(); ++i) {
    normals[i] = R * body.faces[i].normal;
    offsets[i] = body.faces[i].offset + normals[i].dot(t);
  }
  lo = hi = vertices.empty() ? t : vertices[0];
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

void fillVertexFaceTables(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws) {
  const size_t fP = P.normals.size(), fQ = Q.normals.size();
  ws.aQP.resize(Q.vertices.size() * fP);
  for (size_t v = 0; v < Q.vertices.size(); ++v)
    for (size_t f = 0; f < fP; ++f) ws.aQP[v * fP + f] = P.normals[f].dot(Q.vertices[v]) - P.offsets[f];
  ws.aPQ.resize(P.vertices.size() * fQ);
  for (size_t v = 0; v < P.vertices.size(); ++v)
    for (size_t f = 0; f < fQ; ++f) ws.aPQ[v * fQ + f] = Q.normals[f].dot(P.vertices[v]) - Q.offsets[f];
}

double typeC(const PlacedPiece& P, int eP, const PlacedPiece& Q, int eQ, bool normalized) {
  const Eigen::Vector3d& qP = P.vertices[P.shape->edges[eP].v0];
  const Eigen::Vector3d& qQ = Q.vertices[Q.shape->edges[eQ].v0];
  const Eigen::Vector3d n = P.direction(eP).cross(Q.direction(eQ));
  const Eigen::Vector3d diff = qQ - qP;
  const double c = diff.dot(n);
  // Placed pieces are in the common frame (w = 1).
  return normalized ? normalizedTypeC(c, n.squaredNorm(), 1.0, diff.squaredNorm()) : c;
}

namespace {

struct Pick {
  double value;
  PrimitiveRef ref;
};

inline Pick maxOf(std::initializer_list<Pick> l) {
  Pick best = *l.begin();
  for (const auto& p : l)
    if (p.value > best.value) best = p;
  return best;
}

/// Wedge of edge e of W (faces L, R) against all edges of O. `aOW` holds
/// vertex-of-O vs face-of-W values; `wIsP` says whether W is the first piece.
/// The wedge is a minimum over the edges of O: with a `floor`, it returns as
/// soon as that minimum is below the floor (at or below it unless
/// `tieAbove`), with the minimum so far (then not the wedge, but below it too).
template <bool kTrack>
double wedgeOf(const PlacedPiece& W, const PlacedPiece& O, const std::vector<double>& aOW, int e, bool wIsP,
               bool normalizeC, PrimitiveRef* critical,
               double floor = -std::numeric_limits<double>::infinity(), bool tieAbove = false) {
  const geometry::Edge& we = W.shape->edges[e];
  const size_t nF = W.normals.size();
  const int L = we.leftFace, R = we.rightFace;
  const PrimitiveType vf = wIsP ? PrimitiveType::A : PrimitiveType::B;
  auto aRef = [&](int vertex, int face) {
    PrimitiveRef r;
    r.type = vf;
    if (wIsP) {
      r.a = face;
      r.b = vertex;
    } else {
      r.a = vertex;
      r.b = face;
    }
    return r;
  };
  double best = std::numeric_limits<double>::infinity();
  for (size_t g = 0; g < O.shape->edges.size(); ++g) {
    const geometry::Edge& oe = O.shape->edges[g];
    const int H = oe.v1, T = oe.v0;
    const double hl = aOW[H * nF + L], hr = aOW[H * nF + R];
    const double tl = aOW[T * nF + L], tr = aOW[T * nF + R];
    double f = std::min(std::max(hl, hr), std::max(tl, tr));
    const double need3 = std::max(hl, tr), need4 = std::max(hr, tl);
    // C is needed only when it could lower F (clauses 3 and 4 below f).
    if (kTrack || std::min(need3, need4) < std::min(f, best)) {
      // With geometry::Edge's leftFace (the face whose ccw loop runs v0 -> v1)
      // as L, the thesis's C+ of (2.12) is -C in our orientation.
      const double c = -(wIsP ? typeC(W, e, O, static_cast<int>(g), normalizeC)
                               : typeC(O, static_cast<int>(g), W, e, normalizeC));
      f = std::min(f, std::min(std::max(need3, c), std::max(need4, -c)));
      if (kTrack && f < best) {
        // c holds -C (see the note at typeC's use): clause 3 takes -C, clause 4 +C.
        PrimitiveRef cneg;
        cneg.type = PrimitiveType::C;
        cneg.a = wIsP ? e : static_cast<int>(g);
        cneg.b = wIsP ? static_cast<int>(g) : e;
        cneg.sign = -1;
        PrimitiveRef cref = cneg;
        cref.sign = 1;
        Pick c1 = maxOf({{hl, aRef(H, L)}, {hr, aRef(H, R)}});
        Pick c2 = maxOf({{tl, aRef(T, L)}, {tr, aRef(T, R)}});
        Pick c3 = maxOf({{hl, aRef(H, L)}, {tr, aRef(T, R)}, {c, cneg}});
        Pick c4 = maxOf({{hr, aRef(H, R)}, {tl, aRef(T, L)}, {-c, cref}});
        Pick m = c1;
        for (const Pick& p : {c2, c3, c4})
          if (p.value < m.value) m = p;
        if (critical) *critical = m.ref;
      }
    }
    best = std::min(best, f);
    if (best < floor || (!tieAbove && best == floor)) return best;
  }
  return best;
}

/// The pair's value, the largest wedge of its leaves, and the first leaf
/// that has it. A leaf's wedge is given up once it falls below the largest
/// so far (it cannot be the largest; a leaf before the largest takes over on
/// a tie), so the value and the leaf are those of the plain loop. `known`
/// (optional) is a leaf whose wedge `knownValue` is already computed.
double largestWedge(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, int* bestLeaf, int known,
                    double knownValue) {
  fillVertexFaceTables(P, Q, ws);
  const int eP = static_cast<int>(P.shape->edges.size());
  const int n = eP + static_cast<int>(Q.shape->edges.size());
  double best = known >= 0 ? knownValue : -std::numeric_limits<double>::infinity();
  int arg = known >= 0 ? known : 0;
  for (int l = 0; l < n; ++l) {
    if (l == known) continue;
    const bool tieWins = l < arg;  // only before `known`: every later leaf comes after arg
    const double v = l < eP ? wedgeOf<false>(P, Q, ws.aQP, l, true, ws.normalizeC, nullptr, best, tieWins)
                            : wedgeOf<false>(Q, P, ws.aPQ, l - eP, false, ws.normalizeC, nullptr, best, tieWins);
    if (v > best || (tieWins && v == best)) {
      best = v;
      arg = l;
    }
  }
  if (bestLeaf) *bestLeaf = arg;
  return best;
}

} // namespace

double wedgeValue(const PlacedPiece& P, const PlacedPiece& Q, const WedgeWorkspace& ws, int leaf,
                  PrimitiveRef* critical) {
  const int eP = static_cast<int>(P.shape->edges.size());
  if (leaf < eP) return wedgeOf<true>(P, Q, ws.aQP, leaf, true, ws.normalizeC, critical);
  return wedgeOf<true>(Q, P, ws.aPQ, leaf - eP, false, ws.normalizeC, critical);
}

double pairValue(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, int* bestLeaf) {
  return largestWedge(P, Q, ws, bestLeaf, -1, 0.0);
}

double pairValueBelow(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, double ceiling, int* hint) {
  const int eP = static_cast<int>(P.shape->edges.size());
  const int n = eP + static_cast<int>(Q.shape->edges.size());
  if (*hint >= 0 && *hint < n) {
    // The wedge of edge e of W reads the vertices of O against the two faces
    // of e only: those columns of the table, by fillVertexFaceTables()'s
    // expression (the same bits).
    const bool wIsP = *hint < eP;
    const PlacedPiece& W = wIsP ? P : Q;
    const PlacedPiece& O = wIsP ? Q : P;
    const int e = wIsP ? *hint : *hint - eP;
    std::vector<double>& a = wIsP ? ws.aQP : ws.aPQ;
    const size_t nF = W.normals.size();
    a.resize(O.vertices.size() * nF);
    const geometry::Edge& we = W.shape->edges[e];
    for (size_t v = 0; v < O.vertices.size(); ++v)
      for (const int f : {we.leftFace, we.rightFace}) a[v * nF + f] = W.normals[f].dot(O.vertices[v]) - W.offsets[f];
    const double v = wedgeOf<false>(W, O, a, e, wIsP, ws.normalizeC, nullptr);
    if (v >= ceiling) return v;
    return largestWedge(P, Q, ws, hint, *hint, v);  // the hint's wedge is not made again
  }
  return pairValue(P, Q, ws, hint);
}

namespace {

/// Read access to a piece in the common frame: placed copies, or a static
/// piece whose own frame is the common frame (the same values as placing it
/// with the identity, without the copy).
struct PlacedView {
  const PlacedPiece& p;
  const geometry::Polyhedron& shape() const { return *p.shape; }
  int numVertices() const { return static_cast<int>(p.vertices.size()); }
  int numFaces() const { return static_cast<int>(p.normals.size()); }
  const Eigen::Vector3d& vertex(int i) const { return p.vertices[i]; }
  const Eigen::Vector3d& normal(int f) const { return p.normals[f]; }
  double offset(int f) const { return p.offsets[f]; }
  const Eigen::Vector3d& direction(int e) const { return p.direction(e); }
};

struct FixedView {
  const geometry::Polyhedron& s;
  const geometry::Polyhedron& shape() const { return s; }
  int numVertices() const { return static_cast<int>(s.vertices.size()); }
  int numFaces() const { return static_cast<int>(s.faces.size()); }
  const Eigen::Vector3d& vertex(int i) const { return s.vertices[i]; }
  const Eigen::Vector3d& normal(int f) const { return s.faces[f].normal; }
  double offset(int f) const { return s.faces[f].offset; }
  const Eigen::Vector3d& direction(int e) const { return s.edges[e].direction; }
};

/// typeC() on views (the same expression).
template <class A, class B>
double typeCOf(const A& P, int eP, const B& Q, int eQ) {
  const Eigen::Vector3d& qP = P.vertex(P.shape().edges[eP].v0);
  const Eigen::Vector3d& qQ = Q.vertex(Q.shape().edges[eQ].v0);
  return (qQ - qP).dot(P.direction(eP).cross(Q.direction(eQ)));
}

/// A values of the vertices of O against the faces of W, computed on first
/// read with fillVertexFaceTables()'s expression.
template <class WV, class OV>
struct LazyTable {
  const WV& W;
  const OV& O;
  double* a;
  char* known;
  int nV;
  double operator()(int f, int v) const {
    const int k = f * nV + v;
    if (!known[k]) {
      a[k] = W.normal(f).dot(O.vertex(v)) - W.offset(f);
      known[k] = 1;
    }
    return a[k];
  }
  /// Every vertex of O strictly outside face f of W.
  bool faceSeparates(int f) const {
    for (int v = 0; v < nV; ++v)
      if (!((*this)(f, v) > 0)) return false;
    return true;
  }
};

/// Sign of wedgeOf(): true iff F(e, g) of (2.12) is > 0 for every edge g of
/// O. Clause by clause, reading only what the verdict needs; C is computed
/// only when exactly one of clauses 3 and 4 lacks a positive A value.
template <class WV, class OV>
bool wedgePositive(const WV& W, const OV& O, const LazyTable<WV, OV>& aOW, int e, bool wIsP, int& killer) {
  const geometry::Edge& we = W.shape().edges[e];
  const int L = we.leftFace, R = we.rightFace;
  const auto& oEdges = O.shape().edges;
  const int nE = static_cast<int>(oEdges.size());
  const int start = killer >= 0 && killer < nE ? killer : 0;
  for (int k = 0; k < nE; ++k) {
    const int g = start + k < nE ? start + k : start + k - nE;
    const int H = oEdges[g].v1, T = oEdges[g].v0;
    const double hl = aOW(L, H), hr = aOW(R, H);
    bool positive = std::max(hl, hr) > 0;
    if (positive) {
      const double tl = aOW(L, T), tr = aOW(R, T);
      const bool c3 = std::max(hl, tr) > 0, c4 = std::max(hr, tl) > 0;
      positive = std::max(tl, tr) > 0 && (c3 || c4);
      if (positive && !(c3 && c4)) {
        // c is -C as in wedgeOf(): clause 3 is max(.., c), clause 4 max(.., -c).
        const double c = -(wIsP ? typeCOf(W, e, O, g) : typeCOf(O, g, W, e));
        positive = c3 ? -c > 0 : c > 0;
      }
    }
    if (!positive) {
      killer = g;
      return false;
    }
  }
  return true;
}

template <class PV, class QV>
bool separated(const PV& P, const QV& Q, WedgeWorkspace& ws, int* hint) {
  const int fP = P.numFaces(), fQ = Q.numFaces(), vP = P.numVertices(), vQ = Q.numVertices();
  const int eP = static_cast<int>(P.shape().edges.size()), eQ = static_cast<int>(Q.shape().edges.size());
  ws.lazyQP.resize(static_cast<size_t>(fP) * vQ);
  ws.knownQP.assign(static_cast<size_t>(fP) * vQ, 0);
  ws.lazyPQ.resize(static_cast<size_t>(fQ) * vP);
  ws.knownPQ.assign(static_cast<size_t>(fQ) * vP, 0);
  const LazyTable<PV, QV> aQP{P, Q, ws.lazyQP.data(), ws.knownQP.data(), vQ};
  const LazyTable<QV, PV> aPQ{Q, P, ws.lazyPQ.data(), ws.knownPQ.data(), vP};
  // Witnesses: faces of P, faces of Q, wedges of P's edges, wedges of Q's edges.
  auto witnesses = [&](int w) {
    if (w < fP) return aQP.faceSeparates(w);
    if (w < fP + fQ) return aPQ.faceSeparates(w - fP);
    const int l = w - fP - fQ;
    return l < eP ? wedgePositive(P, Q, aQP, l, true, ws.killer) : wedgePositive(Q, P, aPQ, l - eP, false, ws.killer);
  };
  const int n = fP + fQ + eP + eQ;
  const int h = hint && *hint >= 0 && *hint < n ? *hint : -1;
  if (h >= 0 && witnesses(h)) return true;
  for (int w = 0; w < n; ++w) {
    if (w == h || !witnesses(w)) continue;
    if (hint) *hint = w;
    return true;
  }
  return false;
}

} // namespace

bool pairSeparated(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, int* hint) {
  return separated(PlacedView{P}, PlacedView{Q}, ws,
                   hint);
}

bool pairSeparated(const PlacedPiece& P, const geometry::Polyhedron& Q, WedgeWorkspace& ws, int* hint) {
  return separated(PlacedView{P}, FixedView{Q}, ws, hint);
}

} // namespace canny::constraints

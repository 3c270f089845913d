#include "canny_planner/constraints/wedge_form.h"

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
  vertices.resize(body.vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) vertices[i] = R * body.vertices[i] + t;
  normals.resize(body.faces.size());
  offsets.resize(body.faces.size());
  for (size_t i = 0; i < normals.size(); ++i) {
    normals[i] = R * body.faces[i].normal;
    offsets[i] = body.faces[i].offset + normals[i].dot(t);
  }
  directions.resize(body.edges.size());
  for (size_t i = 0; i < directions.size(); ++i) directions[i] = R * body.edges[i].direction;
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

double typeC(const PlacedPiece& P, int eP, const PlacedPiece& Q, int eQ) {
  const Eigen::Vector3d& qP = P.vertices[P.shape->edges[eP].v0];
  const Eigen::Vector3d& qQ = Q.vertices[Q.shape->edges[eQ].v0];
  return (qQ - qP).dot(P.directions[eP].cross(Q.directions[eQ]));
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
template <bool kTrack>
double wedgeOf(const PlacedPiece& W, const PlacedPiece& O, const std::vector<double>& aOW, int e, bool wIsP,
               PrimitiveRef* critical) {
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
      const double c = -(wIsP ? typeC(W, e, O, static_cast<int>(g)) : typeC(O, static_cast<int>(g), W, e));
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
  }
  return best;
}

} // namespace

double wedgeValue(const PlacedPiece& P, const PlacedPiece& Q, const WedgeWorkspace& ws, int leaf,
                  PrimitiveRef* critical) {
  const int eP = static_cast<int>(P.shape->edges.size());
  if (leaf < eP) return wedgeOf<true>(P, Q, ws.aQP, leaf, true, critical);
  return wedgeOf<true>(Q, P, ws.aPQ, leaf - eP, false, critical);
}

double pairValue(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, int* bestLeaf) {
  fillVertexFaceTables(P, Q, ws);
  const int eP = static_cast<int>(P.shape->edges.size());
  const int n = eP + static_cast<int>(Q.shape->edges.size());
  double best = -std::numeric_limits<double>::infinity();
  int arg = 0;
  for (int l = 0; l < n; ++l) {
    const double v = l < eP ? wedgeOf<false>(P, Q, ws.aQP, l, true, nullptr)
                            : wedgeOf<false>(Q, P, ws.aPQ, l - eP, false, nullptr);
    if (v > best) {
      best = v;
      arg = l;
    }
  }
  if (bestLeaf) *bestLeaf = arg;
  return best;
}

bool pairSeparated(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws) {
  fillVertexFaceTables(P, Q, ws);
  // A face with every vertex of the other piece strictly outside: each wedge
  // of its edges has that face's A value in all four clauses, so it is > 0.
  const size_t fP = P.normals.size(), fQ = Q.normals.size();
  for (size_t f = 0; f < fP; ++f) {
    bool all = true;
    for (size_t v = 0; v < Q.vertices.size() && all; ++v) all = ws.aQP[v * fP + f] > 0;
    if (all) return true;
  }
  for (size_t f = 0; f < fQ; ++f) {
    bool all = true;
    for (size_t v = 0; v < P.vertices.size() && all; ++v) all = ws.aPQ[v * fQ + f] > 0;
    if (all) return true;
  }
  const int eP = static_cast<int>(P.shape->edges.size());
  const int n = eP + static_cast<int>(Q.shape->edges.size());
  for (int l = 0; l < n; ++l) {
    const double v = l < eP ? wedgeOf<false>(P, Q, ws.aQP, l, true, nullptr)
                            : wedgeOf<false>(Q, P, ws.aPQ, l - eP, false, nullptr);
    if (v > 0) return true;
  }
  return false;
}

} // namespace canny::constraints

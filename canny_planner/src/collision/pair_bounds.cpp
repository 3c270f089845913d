#include "pair_bounds.h"

#include <algorithm>

namespace canny::collision::detail {

using cspace::Vec3;

void IntervalPiece::place(const geometry::Polyhedron& body, const HTI& X) {
  shape = &body;
  const Interval iw = Interval(1.0) / X.w;
  vertices.resize(body.vertices.size());
  for (size_t k = 0; k < body.vertices.size(); ++k) vertices[k] = scale(X.apply(body.vertices[k]), iw);
  const Vec3<Interval> t = scale(X.t, iw);
  normals.resize(body.faces.size());
  offsets.resize(body.faces.size());
  for (size_t k = 0; k < body.faces.size(); ++k) {
    normals[k] = scale(X.rotate(body.faces[k].normal), iw);
    offsets[k] = Interval(body.faces[k].offset) + dot(normals[k], t);
  }
  directions.resize(body.edges.size());
  for (size_t k = 0; k < body.edges.size(); ++k) directions[k] = X.rotate(body.edges[k].direction);
  for (int i = 0; i < 3; ++i) {
    lo[i] = hi[i] = vertices.empty() ? Interval(0.0) : vertices[0][i];
    for (const auto& v : vertices) {
      lo[i] = algebra::min(lo[i], v[i]);
      hi[i] = algebra::max(hi[i], v[i]);
    }
  }
}

bool sphereBoxApart(const Eigen::Vector3d& c, double r, const HTI& X, const constraints::Box3& box) {
  const Vec3<Interval> p = scale(X.apply(c), Interval(1.0) / X.w);
  for (int i = 0; i < 3; ++i) {
    if ((p[i] - r).lo() > box.hi[i]) return true;
    if ((p[i] + r).hi() < box.lo[i]) return true;
  }
  return false;
}

bool spheresApart(const Eigen::Vector3d& c1, double r1, const HTI& X1, const Eigen::Vector3d& c2, double r2,
                  const HTI& X2) {
  const Vec3<Interval> p = scale(X1.apply(c1), Interval(1.0) / X1.w);
  const Vec3<Interval> q = scale(X2.apply(c2), Interval(1.0) / X2.w);
  const Vec3<Interval> d = p - q;
  const Interval d2 = algebra::sqr(d.x) + algebra::sqr(d.y) + algebra::sqr(d.z);
  const Interval rr = algebra::sqr(Interval(r1) + Interval(r2));
  return (d2 - rr).certainlyPositive();
}

namespace {
bool allOutside(const IntervalPiece& F, const IntervalPiece& V) {
  for (size_t f = 0; f < F.normals.size(); ++f) {
    bool all = true;
    for (const auto& v : V.vertices) {
      if (!(dot(F.normals[f], v) - F.offsets[f]).certainlyPositive()) {
        all = false;
        break;
      }
    }
    if (all) return true;
  }
  return false;
}
} // namespace

bool separatedByFace(const IntervalPiece& P, const IntervalPiece& Q) {
  for (int i = 0; i < 3; ++i) {
    if (P.lo[i].lo() > Q.hi[i].hi() || Q.lo[i].lo() > P.hi[i].hi()) return true;
  }
  return allOutside(P, Q) || allOutside(Q, P);
}

namespace {

/// Non-overlap of the wedge of edge e of E with edge g of G, (2.12), Kleene.
Truth wedgeFree(const IntervalPiece& E, int e, const IntervalPiece& G, int g, const std::vector<Truth>& aGE,
                const Interval& cValue) {
  // With geometry::Edge's leftFace (ccw loop v0 -> v1) as L, the C+ of (2.12)
  // is -C of our (q_Q - q_P) . (d_P x d_Q) (as in wedge_form.cpp).
  const Truth cPlus = positive(-cValue), cMinus = positive(cValue);
  const geometry::Edge& we = E.shape->edges[e];
  const geometry::Edge& eg = G.shape->edges[g];
  const int nf = static_cast<int>(E.normals.size());
  const Truth HL = aGE[eg.v1 * nf + we.leftFace], HR = aGE[eg.v1 * nf + we.rightFace];
  const Truth TL = aGE[eg.v0 * nf + we.leftFace], TR = aGE[eg.v0 * nf + we.rightFace];
  auto mx = [](Truth a, Truth b) { return std::max(a, b); };
  Truth r = std::min({mx(HL, HR), mx(TL, TR), mx(mx(HL, TR), cPlus), mx(mx(HR, TL), cMinus)});
  return r;
}

} // namespace

Truth wedgeOverlap(const IntervalPiece& P, const IntervalPiece& Q) {
  const int vP = static_cast<int>(P.vertices.size()), vQ = static_cast<int>(Q.vertices.size());
  const int fP = static_cast<int>(P.normals.size()), fQ = static_cast<int>(Q.normals.size());
  std::vector<Truth> aQP(static_cast<size_t>(vQ) * fP), aPQ(static_cast<size_t>(vP) * fQ);
  for (int v = 0; v < vQ; ++v)
    for (int f = 0; f < fP; ++f) aQP[v * fP + f] = positive(dot(P.normals[f], Q.vertices[v]) - P.offsets[f]);
  for (int v = 0; v < vP; ++v)
    for (int f = 0; f < fQ; ++f) aPQ[v * fQ + f] = positive(dot(Q.normals[f], P.vertices[v]) - Q.offsets[f]);
  const int eP = static_cast<int>(P.shape->edges.size()), eQ = static_cast<int>(Q.shape->edges.size());
  // C+ of (edge i of P, edge j of Q): (q_Q - q_P) . (d_P x d_Q); the same value
  // serves the wedge of Q's edge against P's edge (see wedge_form.h).
  std::vector<Interval> c(static_cast<size_t>(eP) * eQ);
  for (int i = 0; i < eP; ++i)
    for (int j = 0; j < eQ; ++j) {
      const auto diff = Q.vertices[Q.shape->edges[j].v0] - P.vertices[P.shape->edges[i].v0];
      c[i * eQ + j] = dot(diff, cross(P.directions[i], Q.directions[j]));
    }
  // Non-overlap (2.9): some wedge with every edge of the other outside.
  Truth freeV = kFalse;
  for (int i = 0; i < eP && freeV != kTrue; ++i) {
    Truth w = kTrue;
    for (int j = 0; j < eQ && w != kFalse; ++j) w = std::min(w, wedgeFree(P, i, Q, j, aQP, c[i * eQ + j]));
    freeV = std::max(freeV, w);
  }
  for (int j = 0; j < eQ && freeV != kTrue; ++j) {
    Truth w = kTrue;
    for (int i = 0; i < eP && w != kFalse; ++i) w = std::min(w, wedgeFree(Q, j, P, i, aPQ, c[i * eQ + j]));
    freeV = std::max(freeV, w);
  }
  return static_cast<Truth>(2 - freeV);
}

} // namespace canny::collision::detail

#include "canny_planner/constraints/disjunctive_form.h"

#include "canny_planner/algebra/interval.h"

namespace canny::constraints {
namespace {

using algebra::Interval;

struct IVec {
  Interval x, y, z;
};
IVec iv(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
IVec sub(const IVec& a, const IVec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Interval idot(const IVec& a, const IVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
IVec icross(const IVec& a, const IVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// +1 / -1 when certain, 0 when not (including an exact zero).
int sgn(const Interval& v) {
  if (v.certainlyPositive()) return 1;
  if (v.certainlyNegative()) return -1;
  return 0;
}

/// Does the line through `base` with direction `dir`, crossing face f of Q,
/// cross it inside? +1 inside, -1 outside, 0 undecided. `side` = sign of
/// dir . n_f (type C signs flip with it, see (2.5)-(2.6); with ccw loops seen
/// from outside the crossing is inside iff every C has sign -side).
int crossingInsideFace(const IVec& base, const IVec& dir, int side, const PlacedPiece& Q, int f) {
  const auto& loop = Q.shape->faces[f].vertices;
  bool undecided = false;
  for (size_t i = 0; i < loop.size(); ++i) {
    const IVec a = iv(Q.vertices[loop[i]]);
    const IVec b = iv(Q.vertices[loop[(i + 1) % loop.size()]]);
    // C = (a - base) . (dir x (b - a)) = -(dir . n) * (leftness of the
    // crossing point w.r.t. the ccw edge a -> b): inside iff sign(C) = -side.
    const int s = sgn(idot(sub(a, base), icross(dir, sub(b, a))));
    if (s == side) return -1;
    if (s == 0) undecided = true;
  }
  return undecided ? 0 : 1;
}

/// Edge (T -> H) of P against face f of Q: +1 pierces, -1 not, 0 undecided.
int edgePiercesFace(const Eigen::Vector3d& T, const Eigen::Vector3d& H, const PlacedPiece& Q, int f) {
  const IVec n = iv(Q.normals[f]);
  const Interval c(Q.offsets[f]);
  const int sT = sgn(idot(n, iv(T)) - c), sH = sgn(idot(n, iv(H)) - c);
  if (sT != 0 && sT == sH) return -1;
  if (sT == 0 || sH == 0) {
    // An endpoint on (or too near) the plane: a strict pierce is impossible
    // only if the other endpoint is certain and the edge cannot cross; we
    // cannot tell which way rounding went, so undecided unless the face is
    // missed for every crossing point on the segment (not attempted).
    return 0;
  }
  const IVec tt = iv(T);
  return crossingInsideFace(tt, sub(iv(H), tt), sH, Q, f);
}

/// Seven fixed directions in general position (no three coplanar with the
/// coordinate axes by construction; irrational-looking components).
const Eigen::Vector3d kRays[7] = {
    {0.5773502691896258, 0.6123724356957945, 0.5400617248673217},
    {-0.7071067811865475, 0.4082482904638631, 0.5773502691896257},
    {0.2672612419124244, -0.8017837257372732, 0.5345224838248488},
    {0.8320502943378437, 0.1386750490563073, -0.5368754921931592},
    {-0.3015113445777636, -0.3015113445777636, -0.9045340337332909},
    {0.1048284836721918, 0.9434563530497265, -0.3144854510165755},
    {-0.6246950475544243, -0.7808688094430304, 0.0049875621120890},
};

/// Parity of ray crossings: +1 inside, -1 outside, 0 undecided.
int rayParity(const Eigen::Vector3d& p, const Eigen::Vector3d& r, const PlacedPiece& Q) {
  const IVec pp = iv(p), rr = iv(r);
  int count = 0;
  for (size_t f = 0; f < Q.normals.size(); ++f) {
    const IVec n = iv(Q.normals[f]);
    const int sp = sgn(idot(n, pp) - Interval(Q.offsets[f]));
    const int sr = sgn(idot(n, rr));
    if (sp == 0 || sr == 0) return 0;
    if (sp == sr) continue; // moving away from the plane: no crossing for t > 0
    const int in = crossingInsideFace(pp, rr, sr, Q, static_cast<int>(f));
    if (in == 0) return 0;
    if (in > 0) ++count;
  }
  return (count % 2) ? 1 : -1;
}

Eigen::Vector3d referencePoint(const PlacedPiece& P) {
  if (!P.shape->convex) return P.vertices[0];
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : P.vertices) c += v;
  return c / static_cast<double>(P.vertices.size());
}

} // namespace

Certainty pointInside(const Eigen::Vector3d& p, const PlacedPiece& Q) {
  if (Q.shape->convex) {
    // (2.2): inside iff strictly inside every face plane.
    bool undecided = false;
    const IVec pp = iv(p);
    for (size_t f = 0; f < Q.normals.size(); ++f) {
      const int s = sgn(idot(iv(Q.normals[f]), pp) - Interval(Q.offsets[f]));
      if (s > 0) return Certainty::Refuted;
      if (s == 0) undecided = true;
    }
    return undecided ? Certainty::Undecided : Certainty::Proven;
  }
  int in = 0, out = 0;
  for (const auto& r : kRays) {
    const int v = rayParity(p, r, Q);
    if (v > 0) ++in;
    if (v < 0) ++out;
  }
  // At most three generic rays meet edges (§2.1.1): four decided votes that
  // agree settle it; disagreement among decided rays cannot happen in exact
  // arithmetic, so it is reported as undecided rather than voted away.
  if (in >= 4 && out == 0) return Certainty::Proven;
  if (out >= 4 && in == 0) return Certainty::Refuted;
  return Certainty::Undecided;
}

Certainty overlapDisjunctive(const PlacedPiece& P, const PlacedPiece& Q) {
  bool undecided = false;
  auto note = [&](Certainty c) {
    if (c == Certainty::Proven) return true;
    if (c == Certainty::Undecided) undecided = true;
    return false;
  };
  if (note(pointInside(referencePoint(P), Q))) return Certainty::Proven;
  if (note(pointInside(referencePoint(Q), P))) return Certainty::Proven;
  auto edgesAgainstFaces = [&](const PlacedPiece& E, const PlacedPiece& F) {
    for (const auto& e : E.shape->edges)
      for (size_t f = 0; f < F.normals.size(); ++f) {
        const int r = edgePiercesFace(E.vertices[e.v0], E.vertices[e.v1], F, static_cast<int>(f));
        if (r > 0) return true;
        if (r == 0) undecided = true;
      }
    return false;
  };
  if (edgesAgainstFaces(P, Q) || edgesAgainstFaces(Q, P)) return Certainty::Proven;
  return undecided ? Certainty::Undecided : Certainty::Refuted;
}

} // namespace canny::constraints

// Centred forms of the pieces of Constraints over a mapped box (see
// Constraints::centredPieceBounds in constraints.h and MappedBox in
// min_max_set.h).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "canny_planner/constraints/constraints.h"
#include "canny_planner/constraints/primitive_forms.h"
#include "transform_cache.h"
#include "twist_derivatives.h"

namespace canny::constraints {
namespace {

using algebra::Interval;
using cspace::HTransform;
using cspace::Vec3;

/// What every piece over one mapped box shares: the chain over the hull and
/// at the centre, and the joint twists over the hull.
struct BoxData {
  std::uint64_t owner = 0;  ///< Constraints instance
  std::vector<double> key;  ///< hull and centre endpoints
  bool usable = false;      ///< every transform has w = 1 exactly
  std::vector<HTransform<Interval>> hull, centre;
  detail::Twists<Interval> twist;
};

bool unitDenominators(const std::vector<HTransform<Interval>>& X) {
  return std::all_of(X.begin(), X.end(), [](const HTransform<Interval>& x) { return x.w.lo() == 1.0 && x.w.hi() == 1.0; });
}

} // namespace

void Constraints::centredPieceBounds(int group, const int* pieces, int count, const MappedBox& b, Interval* out,
                                     Interval* centres, Interval* slopes) const {
  const int n = dimension();
  thread_local BoxData d;
  thread_local std::vector<double> key;
  b.key(n, false, key);
  if (d.owner != instance_ || d.key != key) {
    d.owner = instance_;
    d.key = key;
    // The hull's chain is shared with the piece evaluations over the same box
    // (the event solver asks for gradients there next); a point box (the
    // solver's centre) has one chain.
    d.hull = detail::transformsAt<Interval>(space_, b.hull, n, detail::seedValues<Interval>);
    if (std::equal(b.hull, b.hull + n, b.centre)) d.centre = d.hull;
    else space_->bodyTransformsAt(b.centre, d.centre);
    d.usable = centred_ && unitDenominators(d.hull) && unitDenominators(d.centre);
    if (d.usable) detail::twistsAt(*space_, d.hull, b.hull, d.twist);
  }
  const PairShapes pair = pairShapes(group);
  const geometry::Polyhedron& P = pair.P;
  const geometry::Polyhedron& Q = pair.Q;
  const int bP = pair.bodyP, bQ = pair.bodyQ;
  const HTransform<Interval> fixed = HTransform<Interval>::identity();
  const HTransform<Interval>& XPh = d.hull[bP];
  const HTransform<Interval>& XQh = bQ >= 0 ? d.hull[bQ] : fixed;
  if (!d.usable) {
    for (int j = 0; j < count; ++j) {
      out[j] = primitiveValue(pieceRef(group, pieces[j]), P, XPh, Q, XQh, options_.normalizeTypeC);
      if (centres) centres[j] = out[j];
      if (slopes) std::fill(slopes + j * b.k, slopes + (j + 1) * b.k, Interval::entire());
    }
    return;
  }
  const HTransform<Interval>& XPc = d.centre[bP];
  const HTransform<Interval>& XQc = bQ >= 0 ? d.centre[bQ] : fixed;
  auto moves = [&](int body, int i) { return body >= 0 && moves_[static_cast<size_t>(body) * n + i] != 0; };
  // Faces and vertices of both pieces in the world frame over the hull and at
  // the centre, each placed once per call (a face is shared by the pieces of
  // its leaf, a vertex by the faces of the other piece).
  // Every slot below is valid in the call that stamped it: nothing is reset
  // per call, which matters for the one-piece calls of the event solver.
  thread_local std::uint64_t call = 0;
  ++call;
  struct Placed {
    std::uint64_t call = 0;
    Vec3<Interval> hull, centre;
    std::vector<Vec3<Interval>> turn;  // faces: N x w_i per coordinate (revolute)
  };
  thread_local std::vector<Placed> faces, vertices;
  const size_t nf = P.faces.size() + Q.faces.size(), nv = P.vertices.size() + Q.vertices.size();
  faces.resize(std::max(faces.size(), nf));
  vertices.resize(std::max(vertices.size(), nv));
  auto face = [&](bool ofP, int f) -> const Placed& {
    Placed& r = faces[ofP ? f : P.faces.size() + f];
    if (r.call != call) {
      const Eigen::Vector3d& nrm = (ofP ? P : Q).faces[f].normal;
      r.hull = (ofP ? XPh : XQh).rotate(nrm);
      r.centre = (ofP ? XPc : XQc).rotate(nrm);
      r.turn.resize(n);
      for (int i = 0; i < n; ++i)
        if (d.twist.revolute[i]) r.turn[i] = cross(r.hull, d.twist.axis[i]);
      r.call = call;
    }
    return r;
  };
  auto vertex = [&](bool ofP, int v) -> const Placed& {
    Placed& r = vertices[ofP ? v : P.vertices.size() + v];
    if (r.call != call) {
      const Eigen::Vector3d& x = (ofP ? P : Q).vertices[v];
      r.hull = (ofP ? XPh : XQh).apply(x);
      r.centre = (ofP ? XPc : XQc).apply(x);
      r.call = call;
    }
    return r;
  };
  // What a face shares with its opposite face (outward normal exactly
  // negated, as boxes and prisms have) against one vertex: N . (X - t_F) over
  // the hull and at the centre, the slopes and the terms slope * [-r, r] of
  // the centred form. The opposite face's are these negated (every operation
  // is symmetric under sign; the terms, over symmetric radii, are equal), so
  // a box's six faces take three evaluations per vertex, each the bits that
  // the face's own evaluation gives.
  struct Shared {
    std::uint64_t call = 0;
    int face = -1;  // the face that computed it
    Interval hull, centre;
    std::vector<Interval> slope, term;
  };
  thread_local std::vector<Shared> shared;
  // Vertex-face slots: a face's slot is that of its opposite face (found
  // with the shapes, PairShapes), or its own; P's faces against the
  // vertices of Q, then Q's against those of P.
  const size_t nfP = P.faces.size();
  auto opposite = [&](bool ofP, int f) { return (ofP ? pair.oppositeP : pair.oppositeQ)[static_cast<size_t>(f)]; };
  auto flipped = [&](bool ofP, int f) { return opposite(ofP, f) != f; };
  auto sharedIndex = [&](bool ofP, int f, int v) {
    const int rep = opposite(ofP, f);
    return ofP ? rep * static_cast<int>(Q.vertices.size()) + v
               : static_cast<int>(nfP * Q.vertices.size()) + rep * static_cast<int>(P.vertices.size()) + v;
  };
  shared.resize(std::max(shared.size(), nfP * Q.vertices.size() + Q.faces.size() * P.vertices.size()));
  thread_local std::vector<Interval> g;
  g.resize(n);
  for (int j = 0; j < count; ++j) {
    const PrimitiveRef ref = pieceRef(group, pieces[j]);
    if (ref.type == PrimitiveType::C) {
      out[j] = primitiveValue(ref, P, XPh, Q, XQh, options_.normalizeTypeC);
      if (centres) centres[j] = out[j];
      if (slopes) std::fill(slopes + j * b.k, slopes + (j + 1) * b.k, Interval::entire());
      continue;
    }
    // Face f (outward normal n, offset c: n . x = c in its body frame) on body
    // F, vertex v on body V; the piece is N . (X - t_F) - c in the world.
    const bool a = ref.type == PrimitiveType::A;
    const int fi = a ? ref.a : ref.b, vi = a ? ref.b : ref.a;
    const geometry::Face& fc = (a ? P : Q).faces[fi];
    const Interval offset(fc.offset);
    Shared& sh = shared[static_cast<size_t>(sharedIndex(a, fi, vi))];
    if (sh.call != call) {
      sh.call = call;
      const int F = a ? bP : bQ, V = a ? bQ : bP;
      const Placed& fp = face(a, fi);
      const Placed& vp = vertex(!a, vi);
      const HTransform<Interval>& XFh = a ? XPh : XQh;
      const HTransform<Interval>& XFc = a ? XPc : XQc;
      sh.face = fi;
      sh.hull = dot(fp.hull, vp.hull - XFh.t);
      sh.centre = dot(fp.centre, vp.centre - XFc.t);
      for (int i = 0; i < n; ++i) {
        const int s = static_cast<int>(moves(V, i)) - static_cast<int>(moves(F, i));
        if (s == 0) {
          g[i] = Interval(0.0);
          continue;
        }
        // The gradient of twist_derivatives.h, with N x w_i kept per face.
        const Interval rate = d.twist.revolute[i] ? dot(vp.hull - d.twist.origin[i], fp.turn[i]) * d.twist.d1[i]
                                                  : dot(fp.hull, d.twist.axis[i]);
        g[i] = s > 0 ? rate : -rate;
      }
      sh.slope.resize(b.k);
      sh.term.resize(b.k);
      for (int k = 0; k < b.k; ++k) {
        Interval gk(0.0);
        for (int i = 0; i < n; ++i)
          if (g[i].lo() != 0.0 || g[i].hi() != 0.0) gk = gk + g[i] * b.map[i * b.k + k];
        sh.slope[k] = gk;
        sh.term[k] = gk * Interval(-b.radius[k], b.radius[k]);
      }
    }
    // The opposite face's values negated are this face's, to the bit, and the
    // terms over the symmetric radii are the same (see Shared).
    const bool flip = flipped(a, sh.face) != flipped(a, fi);
    const Interval natural = (flip ? -sh.hull : sh.hull) - offset;
    const Interval atCentre = (flip ? -sh.centre : sh.centre) - offset;
    Interval centred = atCentre;
    for (int k = 0; k < b.k; ++k) {
      centred = centred + sh.term[k];
      if (slopes) slopes[j * b.k + k] = flip ? -sh.slope[k] : sh.slope[k];
    }
    if (centres) centres[j] = atCentre;
    const Interval both = algebra::intersect(natural, centred);
    out[j] = both.isEmpty() ? natural : both;
  }
}

} // namespace canny::constraints

// The certified sweep (sweep.h): bisection over s with ball poses at node
// midpoints, motion bounds, separating planes and deep common points.
//
// Rounding. A ball pose gives the double rotation R and translation t with
// entry radii eR, et: the exact pose differs by at most those per entry. A
// body point p (exact double) placed in double as fl(R p + t) is within
// eV = eR |p|_1 + et + 6u ((1 + eR) |p|_1 + |t|_inf) per coordinate of its
// exact place, so within 2 eV in the Euclidean norm. Dot products of three
// terms err by at most 4u |a|_inf |y|_1 <= 12u |a|_inf max|y_i|. Each test
// below adds these bounds, and the model's own inconsistency between face
// planes and vertices (faceSlack), to what it must exceed.

#include "sweep.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "ball.h"

namespace canny::collision::detail {

namespace {

constexpr double kU = magic::kUnitRoundoff;

double upper(double x) { return x * magic::kRadiusSafety + magic::kTinyRadius; }

/// h * (sum over the joints of the piece's first n lever entries of angular
/// rate x lever + linear rate).
double pieceDelta(const SweepModel::Piece& p, const std::vector<double>& ang, const std::vector<double>& lin,
                  double h, size_t n) {
  double v = 0;
  for (size_t k = 0; k < std::min(n, p.lever.size()); ++k) {
    const auto [j, lever] = p.lever[k];
    v += ang[j] * lever + lin[j];
  }
  return upper(upper(v) * h);
}

/// Faces of a polyhedron with pairwise non-parallel normals (one of each
/// opposite pair): the separating-axis candidates of its face directions.
std::vector<int> axisFacesOf(const geometry::Polyhedron& p) {
  std::vector<int> out;
  for (size_t f = 0; f < p.faces.size(); ++f) {
    bool dup = false;
    for (int g : out) dup |= p.faces[g].normal.cross(p.faces[f].normal).squaredNorm() < 1e-18;
    if (!dup) out.push_back(static_cast<int>(f));
  }
  return out;
}

/// Pairwise non-parallel directions among the edges of a polyhedron.
std::vector<Eigen::Vector3d> uniqueDirections(const geometry::Polyhedron& p) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& e : p.edges) {
    bool dup = false;
    for (const auto& d : out) dup |= d.cross(e.direction).squaredNorm() < 1e-18;
    if (!dup) out.push_back(e.direction);
  }
  return out;
}

double faceSlackOf(const geometry::Polyhedron& p) {
  double s = 0;
  for (const auto& f : p.faces)
    for (int v : f.vertices) {
      const Eigen::Vector3d& x = p.vertices[v];
      s = std::max(s, std::fabs(f.normal.dot(x) - f.offset) + 8 * kU * (x.lpNorm<1>() + std::fabs(f.offset)));
    }
  return 2 * s;
}

Ball ball(const algebra::Interval& x) { return Ball::of(x); }

/// x / y for y certainly positive.
Ball divide(const Ball& x, const Ball& y) {
  const double q = x.m / y.m;
  const double ymin = (y.m - y.r) * (1.0 - 4 * kU);
  if (!(ymin > 0)) return {q, std::numeric_limits<double>::infinity()};
  return {q, upper((x.r + std::fabs(q) * y.r) / ymin * (1.0 + 4 * kU) + kU * std::fabs(q))};
}

struct BodyPose {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  double eR = 0, et = 0;
};

/// A piece placed at the node's midpoint (double), with its error and motion bounds.
struct Placed {
  long stamp = -1, faceStamp = -1, edgeStamp = -1;
  std::vector<Eigen::Vector3d> v;
  double maxAbs = 0, eV = 0, delta = 0;
  std::vector<Eigen::Vector3d> n;  ///< world face normals
  std::vector<double> c;           ///< world face offsets (approximate: only for choosing x)
  std::vector<Eigen::Vector3d> dirs;
};

enum class Verdict { Free, Colliding, Undecided };

class Sweeper {
public:
  Sweeper(const SweepModel& model, const SegmentMotion& motion, const SweepOptions& options, const LeafTest& leaf,
          PathCheckStats& stats)
      : M_(model), motion_(motion), opt_(options), leaf_(leaf), stats_(stats) {
    res_.perPair.resize(M_.pairs.size());
    placed_.resize(M_.pieces.size());
    axis_.assign(M_.pairs.size(), Eigen::Vector3d::Zero());
    budget_ = opt_.maxNodes;
  }

  SweepResult run() {
    std::vector<int> all(M_.pairs.size());
    for (size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
    if (all.empty()) return std::move(res_);
    if (opt_.stopAtFirstCollision && probeCollision(all)) return std::move(res_);
    if (opt_.stopAtFirstCollision) breadthFirst(std::move(all));
    else visit(0.0, 1.0, all);
    if (res_.stopped)
      for (const TruthSet& t : res_.perPair)
        if (!t.outer.empty()) res_.freeUntil = std::min(res_.freeUntil, t.outer.front().lo);
    return std::move(res_);
  }

private:
  // ------------------------------------------------------------ node setup
  void setupNode(double a, double b) {
    ++stamp_;
    const double m = 0.5 * (a + b);
    h_ = upper(std::max(m - a, b - m));
    m_ = m;
    motion_.inputsOver(m, m, inI_);
    inB_.resize(inI_.size());
    for (size_t j = 0; j < inI_.size(); ++j) {
      const auto& s = inI_[j];
      auto& d = inB_[j];
      d.c = ball(s.c), d.s = ball(s.s), d.w = ball(s.w), d.d = ball(s.d);
      d.qw = ball(s.qw), d.qx = ball(s.qx), d.qy = ball(s.qy), d.qz = ball(s.qz);
      d.x = {ball(s.x.x), ball(s.x.y), ball(s.x.z)};
    }
    motion_.space().bodyTransforms(inB_, XB_);
    poses_.resize(XB_.size());
    for (size_t k = 0; k < XB_.size(); ++k) {
      const auto& X = XB_[k];
      BodyPose& P = poses_[k];
      const bool unit = X.w.m == 1.0 && X.w.r == 0.0;
      P.eR = P.et = 0;
      for (int i = 0; i < 9; ++i) {
        const Ball e = unit ? X.m[i] : divide(X.m[i], X.w);
        P.R(i / 3, i % 3) = e.m;
        P.eR = std::max(P.eR, e.r);
      }
      for (int i = 0; i < 3; ++i) {
        const Ball e = unit ? X.t[i] : divide(X.t[i], X.w);
        P.t[i] = e.m;
        P.et = std::max(P.et, e.r);
      }
    }
    motion_.rates(a, b, ang_, lin_);
  }

  /// Motion bound of a piece over the node: pieceDelta() with each joint's
  /// lever cut to what the midpoint shows. In the frame of the body a joint
  /// moves, its axis is fixed and the piece moves only by the joints below, so
  /// over the node the piece's distance from the axis is at most its distance
  /// at the midpoint (bounding sphere, with the rounding of the placement)
  /// plus h times the speed the joints below give it (static levers).
  /// A piece's bounding-sphere centre at the node's midpoint, with a bound
  /// on the error of each coordinate; computed once per node.
  struct Centre {
    long stamp = -1;
    Eigen::Vector3d c;
    double e = 0;
    std::vector<double> delta;  ///< [n]: the bound from the first n lever entries
    long deltaStamp = -1;
  };
  Centre& centre(int piece) {
    if (centres_.size() != M_.pieces.size()) centres_.resize(M_.pieces.size());
    Centre& C = centres_[piece];
    if (C.stamp == stamp_) return C;
    C.stamp = stamp_;
    const SweepModel::Piece& sp = M_.pieces[piece];
    const BodyPose& X = poses_[sp.body];
    C.c = X.R * sp.center + X.t;
    C.e = X.eR * sp.center.lpNorm<1>() + X.et +
          6 * kU * ((1 + X.eR) * sp.center.lpNorm<1>() + X.t.lpNorm<Eigen::Infinity>());
    return C;
  }

  /// The motion bound from the joints of the piece's first n lever entries
  /// (n < 0: all of them).
  double deltaOf(int piece, int n = -1) {
    Centre& C = centre(piece);
    if (C.deltaStamp != stamp_) motionBounds(piece, C);
    return n < 0 ? C.delta.back() : C.delta[n];
  }

  void motionBounds(int piece, Centre& C) {
    C.deltaStamp = stamp_;
    const SweepModel::Piece& sp = M_.pieces[piece];
    const Eigen::Vector3d& c = C.c;
    const double eC = C.e;
    double v = 0, below = 0;
    C.delta.assign(sp.lever.size() + 1, 0.0);
    for (size_t k = 0; k < sp.lever.size(); ++k) {
      const auto [j, staticLever] = sp.lever[k];
      double lever = staticLever;
      if (ang_[j] > 0) {
        const BodyPose& B = poses_[sp.axes[k].body];
        const Eigen::Vector3d r = c - B.t;
        double d = r.norm();
        if (sp.axes[k].axis.squaredNorm() > 0) {
          const Eigen::Vector3d a = B.R * sp.axes[k].axis;
          d = (r - r.dot(a) * a).norm();
        }
        // eC and et bound coordinates: 2x covers their Euclidean norms.
        const double slack = 2 * (eC + B.et) + r.lpNorm<1>() * (12 * B.eR + 64 * kU) + magic::kTinyRadius;
        lever = std::min(staticLever, upper(upper(d * (1 + 8 * kU) + slack + sp.radius) + upper(h_ * below)));
      }
      v += ang_[j] * lever + lin_[j];
      below += ang_[j] * staticLever + lin_[j];
      below = upper(below);
      C.delta[k + 1] = upper(upper(v) * h_);
    }
  }

  Placed& place(int piece) {
    Placed& P = placed_[piece];
    if (P.stamp == stamp_) return P;
    P.stamp = stamp_;
    const SweepModel::Piece& sp = M_.pieces[piece];
    const BodyPose& X = poses_[sp.body];
    const auto& verts = sp.shape->vertices;
    P.v.resize(verts.size());
    P.maxAbs = 0;
    for (size_t i = 0; i < verts.size(); ++i) {
      P.v[i] = X.R * verts[i] + X.t;
      P.maxAbs = std::max(P.maxAbs, P.v[i].lpNorm<Eigen::Infinity>());
    }
    P.eV = upper(X.eR * sp.norm1 + X.et + 6 * kU * ((1 + X.eR) * sp.norm1 + X.t.lpNorm<Eigen::Infinity>()));
    P.delta = deltaOf(piece);
    return P;
  }

  Placed& faces(int piece) {
    Placed& P = place(piece);
    if (P.faceStamp == stamp_) return P;
    P.faceStamp = stamp_;
    const auto& F = M_.pieces[piece].shape->faces;
    const BodyPose& X = poses_[M_.pieces[piece].body];
    P.n.resize(F.size());
    P.c.resize(F.size());
    for (size_t f = 0; f < F.size(); ++f) {
      P.n[f] = X.R * F[f].normal;
      P.c[f] = F[f].offset + P.n[f].dot(X.t);
    }
    return P;
  }

  Placed& edges(int piece) {
    Placed& P = place(piece);
    if (P.edgeStamp == stamp_) return P;
    P.edgeStamp = stamp_;
    const auto& D = M_.pieces[piece].edgeDirs;
    const BodyPose& X = poses_[M_.pieces[piece].body];
    P.dirs.resize(D.size());
    for (size_t i = 0; i < D.size(); ++i) P.dirs[i] = X.R * D[i];
    return P;
  }

  // ------------------------------------------------------------ views of the other piece
  /// The second piece of a pair as the tests see it (an obstacle is exact).
  struct Other {
    const std::vector<Eigen::Vector3d>* v = nullptr;
    double maxAbs = 0, eV = 0;
  };

  Other other(const SweepModel::Pair& p) {
    Other o;
    if (p.self) {
      Placed& Q = place(p.other);
      o.v = &Q.v;
      o.maxAbs = Q.maxAbs, o.eV = Q.eV;
    } else {
      const auto& ob = M_.obstacles[p.other];
      o.v = &ob.shape->vertices;
      o.maxAbs = ob.maxAbs;
    }
    return o;
  }

  // ------------------------------------------------------------ tests
  bool spheresApart(const SweepModel::Pair& p) {
    const SweepModel::Piece& sp = M_.pieces[p.piece];
    const Centre& P = centre(p.piece);
    const Eigen::Vector3d& c = P.c;
    const double eC = P.e;
    const double dP = deltaOf(p.piece, p.leversP);
    if (!p.self) {
      const constraints::Box3& box = M_.obstacles[p.other].box;
      double d2 = 0;
      for (int i = 0; i < 3; ++i) {
        double g = std::max(box.lo[i] - c[i], c[i] - box.hi[i]);
        g = g * (1 - 4 * kU) - 2 * eC;
        if (g > 0) d2 += g * g;
      }
      return std::sqrt(d2) * (1 - 4 * kU) > upper(sp.radius + dP);
    }
    const SweepModel::Piece& sq = M_.pieces[p.other];
    const Centre& Q = centre(p.other);
    const Eigen::Vector3d& cq = Q.c;
    const double eCq = Q.e;
    const double dist = (c - cq).norm() * (1 - 8 * kU) - 2 * (eC + eCq) -
                        8 * kU * (c.lpNorm<Eigen::Infinity>() + cq.lpNorm<Eigen::Infinity>());
    return dist > upper(sp.radius + sq.radius + dP + deltaOf(p.other, p.leversQ));
  }

  /// Gap (minQ - maxP) along a, computed in double.
  static double gapAlong(const Eigen::Vector3d& a, const std::vector<Eigen::Vector3d>& P,
                         const std::vector<Eigen::Vector3d>& Q, double& reverse) {
    double maxP = -std::numeric_limits<double>::infinity(), minP = -maxP, maxQ = maxP, minQ = minP;
    for (const auto& x : P) {
      const double d = a.dot(x);
      maxP = std::max(maxP, d), minP = std::min(minP, d);
    }
    for (const auto& x : Q) {
      const double d = a.dot(x);
      maxQ = std::max(maxQ, d), minQ = std::min(minQ, d);
    }
    reverse = minP - maxQ;
    return minQ - maxP;
  }

  /// Certified: a plane with normal a at the midpoint separates P(s) and
  /// Q(s) for all s in the node, where no point of P (Q) moves farther than
  /// dP (dQ) from its place at the midpoint. The plane is fixed in the frame
  /// those bounds are relative to (the world for an obstacle pair, the common
  /// ancestor body of a self pair); distances do not depend on the frame.
  static bool planeSeparates(const Eigen::Vector3d& a, const Placed& P, const Other& Q, double dP, double dQ) {
    double rev;
    const double gap = gapAlong(a, P.v, *Q.v, rev);
    const double na = a.norm() * (1 + 4 * kU);
    const double need = na * (dP + dQ + 2 * P.eV + 2 * Q.eV) +
                        32 * kU * a.lpNorm<Eigen::Infinity>() * (P.maxAbs + Q.maxAbs) + magic::kTinyRadius;
    return gap > upper(need);
  }

  /// Separating-axis search at the midpoint (double, not itself a proof):
  /// the oriented unit axis with the largest gap, and that gap.
  double bestAxis(const SweepModel::Pair& p, Eigen::Vector3d& best) {
    Placed& P = faces(p.piece);
    const Other Q = other(p);
    double bestGap = -std::numeric_limits<double>::infinity();
    auto tryAxis = [&](Eigen::Vector3d a) {
      const double n = a.norm();
      if (!(n > 1e-9)) return;
      a /= n;
      double rev;
      const double g = gapAlong(a, P.v, *Q.v, rev);
      if (g > bestGap) bestGap = g, best = a;
      if (rev > bestGap) bestGap = rev, best = -a;
    };
    // One face per normal direction: gapAlong sees both orientations.
    for (int f : M_.pieces[p.piece].axisFaces) tryAxis(P.n[f]);
    const std::vector<Eigen::Vector3d>* qd;
    if (p.self) {
      Placed& Qp = faces(p.other);
      for (int f : M_.pieces[p.other].axisFaces) tryAxis(Qp.n[f]);
      qd = &edges(p.other).dirs;
    } else {
      const auto& qn = obstacleNormals(p.other);
      for (int f : M_.obstacles[p.other].axisFaces) tryAxis(qn[f]);
      qd = &M_.obstacles[p.other].edgeDirs;
    }
    // Edge-edge axes only where no face plane separates at all: a positive
    // face gap too small for the motion bounds shrinks with the node instead.
    if (bestGap > 0) return bestGap;
    const auto& pd = edges(p.piece).dirs;
    for (const auto& d1 : pd)
      for (const auto& d2 : *qd) tryAxis(d1.cross(d2));
    return bestGap;
  }

  const std::vector<Eigen::Vector3d>& obstacleNormals(int o) {
    if (obsNormals_.empty()) {
      obsNormals_.resize(M_.obstacles.size());
      obsOffsets_.resize(M_.obstacles.size());
    }
    auto& n = obsNormals_[o];
    if (n.empty()) {
      for (const auto& f : M_.obstacles[o].shape->faces) {
        n.push_back(f.normal);
        obsOffsets_[o].push_back(f.offset);
      }
    }
    return n;
  }

  /// Candidate points inside both pieces at the midpoint (double heuristic,
  /// certified afterwards): the vertices of each inside the other, the
  /// midpoints of their edges clipped to the other, and the centroid of these.
  void commonPoints(const SweepModel::Pair& p, std::vector<Eigen::Vector3d>& out) {
    out.clear();
    const Placed& P = faces(p.piece);
    const std::vector<Eigen::Vector3d>* qv;
    const std::vector<Eigen::Vector3d>* qn;
    const std::vector<double>* qc;
    const geometry::Polyhedron* qs;
    if (p.self) {
      const Placed& Q = faces(p.other);
      qv = &Q.v, qn = &Q.n, qc = &Q.c, qs = M_.pieces[p.other].shape;
    } else {
      qn = &obstacleNormals(p.other);
      qc = &obsOffsets_[p.other];
      qv = &M_.obstacles[p.other].shape->vertices;
      qs = M_.obstacles[p.other].shape;
    }
    auto inside = [](const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& N, const std::vector<double>& C) {
      for (size_t f = 0; f < N.size(); ++f)
        if (N[f].dot(x) - C[f] >= 0) return false;
      return true;
    };
    auto collect = [&](const std::vector<Eigen::Vector3d>& V, const geometry::Polyhedron& S,
                       const std::vector<Eigen::Vector3d>& N, const std::vector<double>& C) {
      for (const auto& v : V)
        if (inside(v, N, C)) out.push_back(v);
      for (const auto& e : S.edges) {
        const Eigen::Vector3d &p0 = V[e.v0], &p1 = V[e.v1];
        double t0 = 0, t1 = 1;
        for (size_t f = 0; f < N.size() && t0 < t1; ++f) {
          const double d0 = N[f].dot(p0) - C[f], d1 = N[f].dot(p1) - C[f];
          if (d0 > 0 && d1 > 0) t1 = -1;
          else if (d0 > 0) t0 = std::max(t0, d0 / (d0 - d1));
          else if (d1 > 0) t1 = std::min(t1, d0 / (d0 - d1));
        }
        if (t0 < t1) out.push_back(p0 + 0.5 * (t0 + t1) * (p1 - p0));
      }
    };
    collect(P.v, *M_.pieces[p.piece].shape, *qn, *qc);
    collect(*qv, *qs, P.n, P.c);
    if (out.size() > 1) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& x : out) c += x;
      out.push_back(c / static_cast<double>(out.size()));
    }
  }

  /// Certified lower bound of the depth of x inside robot piece `piece` at
  /// the midpoint (distance to the nearest face plane; <= 0: not proven inside).
  double depthInPiece(int piece, const Eigen::Vector3d& x) {
    const SweepModel::Piece& sp = M_.pieces[piece];
    const BodyPose& X = poses_[sp.body];
    const Eigen::Vector3d r = x - X.t;
    const Eigen::Vector3d xb = X.R.transpose() * r;
    const double r1 = r.lpNorm<1>();
    const double eX = X.eR * (r1 + 3 * X.et) + 3 * X.et * (1 + X.eR) +
                      8 * kU * ((1 + X.eR) * r1 + x.lpNorm<Eigen::Infinity>() + X.t.lpNorm<Eigen::Infinity>());
    double depth = std::numeric_limits<double>::infinity(), cmax = 0;
    for (const auto& f : sp.shape->faces) {
      depth = std::min(depth, f.offset - f.normal.dot(xb));
      cmax = std::max(cmax, std::fabs(f.offset));
    }
    const double err = 2 * eX + 16 * kU * (xb.lpNorm<Eigen::Infinity>() + cmax) + sp.faceSlack;
    return depth * (1 - 4 * kU) - upper(err);
  }

  double depthInObstacle(int o, const Eigen::Vector3d& x) {
    const auto& ob = M_.obstacles[o];
    double depth = std::numeric_limits<double>::infinity(), cmax = 0;
    for (const auto& f : ob.shape->faces) {
      depth = std::min(depth, f.offset - f.normal.dot(x));
      cmax = std::max(cmax, std::fabs(f.offset));
    }
    return depth * (1 - 4 * kU) - upper(16 * kU * (x.lpNorm<Eigen::Infinity>() + cmax) + ob.faceSlack);
  }

  /// Overlap proofs from the candidate points. Over the node: with depths dP,
  /// dQ of x and motion bounds delta_P, delta_Q, the pair overlaps for every
  /// s in [a, b] when (dP > delta_P and dQ > delta_Q: x stays in both), or
  /// (dP > 0 and dQ > delta_P + delta_Q: the material point of P at x stays
  /// in the ball of radius dQ that moves with Q), or symmetrically. At the
  /// midpoint: dP > 0 and dQ > 0.
  void overlapProofs(const SweepModel::Pair& p, bool& whole, bool& atMid) {
    whole = atMid = false;
    commonPoints(p, pts_);
    const double eP = place(p.piece).delta, eQ = p.self ? place(p.other).delta : 0.0;
    const double both = upper(eP + eQ);
    for (const auto& x : pts_) {
      const double dP = depthInPiece(p.piece, x);
      if (!(dP > 0)) continue;
      const double dQ = p.self ? depthInPiece(p.other, x) : depthInObstacle(p.other, x);
      if (!(dQ > 0)) continue;
      atMid = true;
      if ((dP > eP && dQ > eQ) || dQ > both || dP > both) {
        whole = true;
        return;
      }
    }
  }

  Verdict test(int k, bool& collidesAtMid) {
    collidesAtMid = false;
    const SweepModel::Pair& p = M_.pairs[k];
    if (spheresApart(p)) return Verdict::Free;
    Placed& P = place(p.piece);
    const Other Q = other(p);
    const double dP = deltaOf(p.piece, p.leversP), dQ = p.self ? deltaOf(p.other, p.leversQ) : 0.0;
    if (axis_[k].squaredNorm() > 0 && planeSeparates(axis_[k], P, Q, dP, dQ)) return Verdict::Free;
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    const double gap = bestAxis(p, a);
    if (gap > 0) {
      axis_[k] = a;
      return planeSeparates(a, P, Q, dP, dQ) ? Verdict::Free : Verdict::Undecided;
    }
    bool whole = false;
    overlapProofs(p, whole, collidesAtMid);
    return whole ? Verdict::Colliding : Verdict::Undecided;
  }

  // ------------------------------------------------------------ recursion
  /// Breadth first visits s out of order: spans are sorted and coalesced at the end.
  void put(IntervalList& l, const Span& s) const {
    if (opt_.stopAtFirstCollision) l.push_back(s);
    else appendSpan(l, s);
  }

  void add(int k, const Span& s, bool proven, bool unresolved) {
    TruthSet& t = res_.perPair[k];
    put(t.outer, s);
    if (proven) put(t.inner, s);
    if (unresolved) put(t.unresolved, s);
  }

  void stopAt(int k, double s) {
    res_.stopped = true;
    res_.provenAt = s;
    res_.provenPair = k;
  }

  /// Tests the active pairs on [a, b]; returns those left undecided (empty
  /// after a stop). Finest nodes go to the leaf test.
  std::vector<int> process(double a, double b, const std::vector<int>& active) {
    ++stats_.nodes;
    setupNode(a, b);
    std::vector<int> next;
    next.reserve(active.size());
    for (int k : active) {
      ++stats_.pairsConsidered;
      const std::int64_t tag = makeTag(k, kSweepTag);
      if (--budget_ < 0) {
        add(k, {a, b, tag, tag}, false, true);
        continue;
      }
      bool atMid = false;
      const Verdict v = test(k, atMid);
      if (v == Verdict::Free) continue;
      if (v == Verdict::Colliding) {
        add(k, {a, b, tag, tag}, true, false);
        if (opt_.stopAtFirstCollision) {
          stopAt(k, a);
          return {};
        }
        continue;
      }
      if (atMid && opt_.stopAtFirstCollision) {
        add(k, {m_, m_, tag, tag}, true, false);
        stopAt(k, m_);
        return {};
      }
      next.push_back(k);
    }
    if (next.empty()) return next;
    if (b - a <= opt_.leafWidth || !(m_ > a && m_ < b)) {
      for (int k : next) {
        const TruthSet t = leaf_(k, a, b);
        for (const Span& s : t.outer) put(res_.perPair[k].outer, s);
        for (const Span& s : t.inner) put(res_.perPair[k].inner, s);
        for (const Span& s : t.unresolved) put(res_.perPair[k].unresolved, s);
        if (opt_.stopAtFirstCollision && !t.inner.empty()) {
          stopAt(k, t.inner.front().lo);
          break;
        }
      }
      next.clear();
    }
    return next;
  }

  /// "Free or not": the double predicate at a few parameters in bisection
  /// order; where it sees a collision, a certified overlap at that very
  /// parameter (zero motion bound) ends the check.
  bool probeCollision(const std::vector<int>& all) {
    if (!M_.constraints) return false;
    constraints::EvaluationWorkspace ws;
    int done = 0;
    for (int level = 0; done < opt_.probes; ++level) {
      const int n = 1 << level;
      for (int i = 0; i < n && done < opt_.probes; ++i, ++done) {
        const double s = (2.0 * i + 1) / (2.0 * n);
        const std::vector<double> x = motion_.coordinatesAt(s);
        if (M_.constraints->isFree(x.data(), ws)) continue;
        setupNode(s, s);
        for (int k : all) {
          const SweepModel::Pair& p = M_.pairs[k];
          if (spheresApart(p)) continue;
          Eigen::Vector3d a = Eigen::Vector3d::Zero();
          if (bestAxis(p, a) > 0) continue;
          bool whole = false, atMid = false;
          overlapProofs(p, whole, atMid);
          if (!atMid) continue;
          const std::int64_t tag = makeTag(k, kSweepTag);
          add(k, {s, s, tag, tag}, true, false);
          stopAt(k, s);
          res_.freeUntil = 0.0;  // nothing before s was examined
          return true;
        }
      }
    }
    return false;
  }

  /// Full reports: depth first, left first, so every pair's spans come in increasing s.
  void visit(double a, double b, const std::vector<int>& active) {
    const std::vector<int> next = process(a, b, active);
    if (next.empty()) return;
    const double m = m_;
    visit(a, m, next);
    visit(m, b, next);
  }

  /// "Free or not": breadth first (coarse midpoints first, like bisection
  /// order sampling), stopping at the first proven collision.
  void breadthFirst(std::vector<int> all) {
    struct Node {
      double a, b;
      std::vector<int> active;
    };
    std::deque<Node> queue;
    queue.push_back({0.0, 1.0, std::move(all)});
    while (!queue.empty() && !res_.stopped) {
      Node n = std::move(queue.front());
      queue.pop_front();
      std::vector<int> next = process(n.a, n.b, n.active);
      if (res_.stopped) {
        res_.freeUntil = std::min(res_.provenAt, n.a);
        break;
      }
      if (next.empty()) continue;
      const double m = m_;
      queue.push_back({n.a, m, next});
      queue.push_back({m, n.b, std::move(next)});
    }
    for (const Node& n : queue) res_.freeUntil = std::min(res_.freeUntil, n.a);
    // Spans came level by level: restore the sorted, coalesced lists.
    for (TruthSet& t : res_.perPair)
      for (IntervalList* l : {&t.outer, &t.inner, &t.unresolved}) {
        std::sort(l->begin(), l->end(), [](const Span& x, const Span& y) { return x.lo < y.lo; });
        IntervalList merged;
        for (const Span& s : *l) appendSpan(merged, s);
        *l = std::move(merged);
      }
  }

  const SweepModel& M_;
  const SegmentMotion& motion_;
  const SweepOptions& opt_;
  const LeafTest& leaf_;
  PathCheckStats& stats_;
  SweepResult res_;
  long budget_ = 0;
  long stamp_ = 0;
  std::vector<Centre> centres_;  ///< per piece
  double m_ = 0, h_ = 0;
  std::vector<cspace::JointInput<Interval>> inI_;
  std::vector<cspace::JointInput<Ball>> inB_;
  std::vector<cspace::HTransform<Ball>> XB_;
  std::vector<BodyPose> poses_;
  std::vector<double> ang_, lin_;
  std::vector<Placed> placed_;
  std::vector<Eigen::Vector3d> axis_;
  std::vector<Eigen::Vector3d> pts_;
  std::vector<std::vector<Eigen::Vector3d>> obsNormals_;
  std::vector<std::vector<double>> obsOffsets_;
};

} // namespace

SweepModel::SweepModel(const constraints::Constraints& c) {
  const cspace::RobotModel& robot = c.space().robot();
  const auto& bodies = robot.bodies();
  const auto& joints = robot.joints();
  numBodies = static_cast<int>(bodies.size());
  // Largest translation a joint's own motion can add to its body's origin.
  std::vector<double> reach(joints.size(), 0.0);
  const auto& coords = c.space().coordinates();
  // Prismatic joints in the group or held at a fixed value (inside the limits).
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].kind == cspace::JointKind::Prismatic && joints[j].mimicOf.empty())
      reach[j] = std::max(std::fabs(joints[j].lower), std::fabs(joints[j].upper));
  for (const auto& gj : c.space().groupJoints()) {
    if (gj.chart == cspace::Chart::Planar || gj.chart == cspace::Chart::Floating) {
      double r2 = 0;
      const int nt = gj.chart == cspace::Chart::Planar ? 2 : 3;
      for (int i = 0; i < nt; ++i) {
        const auto& b = coords[gj.firstCoordinate + i];
        r2 += std::max(b.lo * b.lo, b.hi * b.hi);
      }
      reach[gj.joint] = std::sqrt(r2);
    }
  }
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].kind == cspace::JointKind::Prismatic && reach[j] == 0.0 && !joints[j].mimicOf.empty()) {
      const auto& src = joints[robot.jointIndex(joints[j].mimicOf)];
      reach[j] = std::fabs(joints[j].mimicMultiplier) * std::max(std::fabs(src.lower), std::fabs(src.upper)) +
                 std::fabs(joints[j].mimicOffset);
    }
  for (const auto& rp : c.robotPieces()) {
    Piece p;
    p.body = rp.body;
    p.shape = &rp.shape;
    double cx = 0;
    Eigen::Vector3d lo = rp.shape.vertices.front(), hi = lo;
    for (const auto& v : rp.shape.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    p.center = 0.5 * (lo + hi);
    double rho = 0;
    for (const auto& v : rp.shape.vertices) {
      cx = std::max(cx, (v - p.center).norm());
      rho = std::max(rho, v.norm());
      p.norm1 = std::max(p.norm1, v.lpNorm<1>());
    }
    p.radius = upper(cx * (1 + 8 * kU));
    p.edgeDirs = uniqueDirections(rp.shape);
    p.axisFaces = axisFacesOf(rp.shape);
    p.faceSlack = faceSlackOf(rp.shape);
    // Walk to the root: the distance from joint b's origin to the piece is at
    // most the link offsets (and prismatic reaches) below b plus rho.
    double L = rho;
    for (int b = rp.body; b > 0; b = bodies[b].parent) {
      const int j = bodies[b].joint;
      p.lever.push_back({j, upper(L)});
      Piece::Axis ax;
      ax.body = b;
      if (joints[j].kind != cspace::JointKind::Floating) ax.axis = joints[j].axis.normalized();
      p.axes.push_back(ax);
      L += bodies[b].X_PJ.translation().norm() * (1 + 4 * kU) + reach[j];
    }
    pieces.push_back(std::move(p));
  }
  for (const auto& op : c.obstaclePieces()) {
    Obstacle o;
    o.shape = &op.shape;
    // The exact bounding box of the vertices (the sphere test relies on it).
    o.box.lo = o.box.hi = op.shape.vertices.front();
    for (const auto& v : op.shape.vertices) {
      o.box.lo = o.box.lo.cwiseMin(v);
      o.box.hi = o.box.hi.cwiseMax(v);
      o.maxAbs = std::max(o.maxAbs, v.lpNorm<Eigen::Infinity>());
    }
    o.edgeDirs = uniqueDirections(op.shape);
    o.axisFaces = axisFacesOf(op.shape);
    o.faceSlack = faceSlackOf(op.shape);
    obstacles.push_back(std::move(o));
  }
  for (const auto& ps : c.pairs()) {
    Pair pr{ps.robotPiece, ps.other, ps.self};
    const Piece& P = pieces[ps.robotPiece];
    pr.leversP = static_cast<int>(P.lever.size());
    if (ps.self) {
      const Piece& Q = pieces[ps.other];
      // Common ancestor: the first body above Q's that is P's body or above it.
      std::vector<char> aboveP(bodies.size(), 0);
      for (int b = P.body;; b = bodies[b].parent) {
        aboveP[b] = 1;
        if (b == 0) break;
      }
      int anc = Q.body;
      while (!aboveP[anc]) anc = bodies[anc].parent;
      auto below = [anc](const Piece& x) {
        int n = 0;
        while (n < static_cast<int>(x.axes.size()) && x.axes[n].body != anc) ++n;
        return n;
      };
      pr.leversP = below(P);
      pr.leversQ = below(Q);
    }
    pairs.push_back(pr);
  }
  geometry = pairGeometries(c);
  constraints = &c;
}

double motionBound(const SweepModel& model, const SegmentMotion& motion, int piece, double a, double b, int levers) {
  std::vector<double> ang, lin;
  motion.rates(a, b, ang, lin);
  const double m = 0.5 * (a + b);
  const size_t n = levers < 0 ? model.pieces[piece].lever.size() : static_cast<size_t>(levers);
  return pieceDelta(model.pieces[piece], ang, lin, upper(std::max(m - a, b - m)), n);
}

SweepResult sweep(const SweepModel& model, const SegmentMotion& motion, const SweepOptions& options,
                  const LeafTest& leaf, PathCheckStats& stats) {
  Sweeper s(model, motion, options, leaf, stats);
  return s.run();
}

} // namespace canny::collision::detail

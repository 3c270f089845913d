#include "canny_planner/constraints/prism_form.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "canny_planner/algebra/error.h"

namespace canny::constraints {
namespace {

using algebra::Interval;

/// Heights closer than this (m) to touching are refused (no exact decision of the overlap).
constexpr double kHeightMargin = 1e-9;
/// A face normal this close to horizontal (vertical) is that of a side (cap)
/// face; the solid itself is checked exactly (cap vertices straight above each other).
constexpr double kNormalTolerance = 1e-12;

/// A convex piece that is a prism along z, exactly: its vertical faces and
/// its bottom-cap vertices (one below every top vertex), or false with why.
bool prismFeatures(const geometry::Polyhedron& S, std::vector<int>& vertical, std::vector<int>& cap, double& zlo,
                   double& zhi, std::string& why) {
  vertical.clear();
  cap.clear();
  zlo = std::numeric_limits<double>::infinity();
  zhi = -zlo;
  for (const auto& v : S.vertices) {
    zlo = std::min(zlo, v.z());
    zhi = std::max(zhi, v.z());
  }
  if (!(zhi > zlo)) {
    why = "piece '" + S.name + "' has no height";
    return false;
  }
  std::vector<int> top;
  for (size_t i = 0; i < S.vertices.size(); ++i) {
    const double z = S.vertices[i].z();
    if (z == zlo) {
      cap.push_back(static_cast<int>(i));
    } else if (z == zhi) {
      top.push_back(static_cast<int>(i));
    } else {
      why = "piece '" + S.name + "' has a vertex between its bottom and top";
      return false;
    }
  }
  if (top.size() != cap.size()) {
    why = "piece '" + S.name + "': top and bottom caps differ";
    return false;
  }
  for (int t : top) {
    const bool below = std::any_of(cap.begin(), cap.end(), [&](int b) {
      return S.vertices[b].x() == S.vertices[t].x() && S.vertices[b].y() == S.vertices[t].y();
    });
    if (!below) {
      why = "piece '" + S.name + "': top vertex " + std::to_string(t) + " has no vertex straight below it";
      return false;
    }
  }
  for (size_t f = 0; f < S.faces.size(); ++f) {
    const Eigen::Vector3d& n = S.faces[f].normal;
    // Normals are rounded from exact vertex data; the caps above fix the solid.
    if (std::abs(n.z()) <= kNormalTolerance) {
      vertical.push_back(static_cast<int>(f));
    } else if (!(std::abs(n.x()) <= kNormalTolerance && std::abs(n.y()) <= kNormalTolerance)) {
      why = "piece '" + S.name + "': face " + std::to_string(f) + " is neither vertical nor horizontal";
      return false;
    }
  }
  if (vertical.size() < 3) {
    why = "piece '" + S.name + "' has fewer than three side faces";
    return false;
  }
  return true;
}

/// Largest certified difference (m) between two pieces that are merged.
constexpr double kMergeTolerance = 1e-12;

/// Only prismatic joints between the root and body b: its orientation is constant.
bool translationOnly(const cspace::RobotModel& robot, int b) {
  for (; b >= 0; b = robot.bodies()[b].parent) {
    const int j = robot.bodies()[b].joint;
    if (j >= 0 && robot.joints()[j].kind != cspace::JointKind::Prismatic) return false;
  }
  return true;
}

/// Every movable body keeps its z axis along the root's: rotations about z and
/// horizontal translations only (exact structural test on the tree).
bool planarMotion(const cspace::RobotModel& robot, std::string& why) {
  for (const auto& b : robot.bodies()) {
    if (b.joint < 0) continue;
    const Eigen::Matrix3d& R = b.X_PJ.linear();
    if (R(0, 2) != 0.0 || R(1, 2) != 0.0 || R(2, 0) != 0.0 || R(2, 1) != 0.0) {
      why = "joint '" + robot.joints()[b.joint].name + "': its frame tilts the vertical axis";
      return false;
    }
    const cspace::JointModel& j = robot.joints()[b.joint];
    const Eigen::Vector3d& a = j.axis;
    bool ok = false;
    switch (j.kind) {
      case cspace::JointKind::Revolute:
      case cspace::JointKind::Continuous:
      case cspace::JointKind::Planar: ok = a.x() == 0.0 && a.y() == 0.0; break;
      case cspace::JointKind::Prismatic: ok = a.z() == 0.0; break;
      case cspace::JointKind::Floating: ok = false; break;
    }
    if (!ok) {
      why = std::string(cspace::jointKindName(j.kind)) + " joint '" + j.name + "' moves out of the horizontal plane";
      return false;
    }
  }
  return true;
}

} // namespace

std::shared_ptr<const PrismForm> PrismForm::build(std::shared_ptr<const Constraints> c, std::string* why) {
  std::string reason = "no constraints";
  std::shared_ptr<PrismForm> p(new PrismForm());
  if (!c || !p->analyse(*c, reason)) {
    if (why) *why = reason;
    return nullptr;
  }
  p->c_ = std::move(c);
  static std::atomic<std::uint64_t> instances{0};
  p->instance_ = ++instances;
  p->mergeAffineDuplicates();
  return p;
}

void PrismForm::mergeAffineDuplicates() {
  const cspace::RobotModel& robot = c_->space().robot();
  const std::vector<Interval>& box = c_->box();
  const int n = dimension();
  std::vector<Interval> centre(n);
  std::vector<double> radius(n);
  for (int i = 0; i < n; ++i) {
    centre[i] = Interval(box[i].mid());
    radius[i] = std::max((Interval(box[i].hi()) - Interval(box[i].mid())).hi(),
                         (Interval(box[i].mid()) - Interval(box[i].lo())).hi());  // rounded up
  }
  alias_.assign(pairs_.size(), {});
  merged_ = 0;
  lift_ = 0.0;
  for (size_t g = 0; g < pairs_.size(); ++g) {
    const int np = numPieces(static_cast<int>(g));
    std::vector<int>& rep = alias_[g];
    rep.resize(np);
    for (int k = 0; k < np; ++k) rep[k] = k;
    const PairSpec& spec = c_->pairs()[pairs_[g].group];
    const bool affine = translationOnly(robot, c_->robotPieces()[spec.robotPiece].body) &&
                        (!spec.self || translationOnly(robot, c_->robotPieces()[spec.other].body));
    if (!affine) continue;
    // Affine pieces: value at the centre and the (constant) gradient.
    std::vector<Interval> v(np), grad(static_cast<size_t>(np) * n);
    for (int k = 0; k < np; ++k) {
      const int src = c_->pieceIndex(pairs_[g].group, pieceRef(static_cast<int>(g), k));
      v[k] = c_->pieceBound(pairs_[g].group, src, centre.data());
      c_->pieceGradientBound(pairs_[g].group, src, centre.data(), &grad[static_cast<size_t>(k) * n]);
    }
    // Certified bound on |piece k - piece l| over the box.
    auto apart = [&](int k, int l) {
      Interval d = algebra::abs(v[k] - v[l]);
      for (int i = 0; i < n; ++i)
        d = d + algebra::abs(grad[static_cast<size_t>(k) * n + i] - grad[static_cast<size_t>(l) * n + i]) * Interval(radius[i]);
      return d.hi();
    };
    for (int k = 0; k < np; ++k)
      for (int l = 0; l < k && rep[k] == k; ++l)
        if (rep[l] == l && apart(k, l) <= kMergeTolerance) rep[k] = l;
    for (int k = 0; k < np; ++k)
      if (rep[k] != k) {
        ++merged_;
        lift_ = std::max(lift_, apart(k, rep[k]));
      }
  }
}

bool PrismForm::applies(const Constraints& c, std::string* why) {
  PrismForm p;
  std::string reason;
  const bool ok = p.analyse(c, reason);
  if (!ok && why) *why = reason;
  return ok;
}

bool PrismForm::analyse(const Constraints& c, std::string& reason) {
  const cspace::ConfigurationSpace& space = c.space();
  if (!planarMotion(space.robot(), reason)) return false;
  // Height of every body frame and the sign of its z axis (constant under planar motion).
  std::vector<double> mid;
  for (const auto& iv : space.box()) mid.push_back(iv.mid());
  const std::vector<Eigen::Isometry3d> poses = space.bodyPoses(mid);

  struct Features {
    std::vector<int> vertical, cap;
    double zlo = 0.0, zhi = 0.0;
  };
  auto robotFeatures = [&](int i, Features& f) {
    const RobotPiece& rp = c.robotPieces()[i];
    if (!prismFeatures(rp.shape, f.vertical, f.cap, f.zlo, f.zhi, reason)) return false;
    const Eigen::Isometry3d& X = poses[rp.body];
    const double s = X.linear()(2, 2), z0 = X.translation().z();
    const double a = s * f.zlo + z0, b = s * f.zhi + z0;
    f.zlo = std::min(a, b);
    f.zhi = std::max(a, b);
    return true;
  };

  pairs_.clear();
  dropped_ = 0;
  fromSource_.assign(c.numGroups(), -1);
  for (int g = 0; g < c.numGroups(); ++g) {
    const PairSpec& spec = c.pairs()[g];
    Features a, b;
    if (!robotFeatures(spec.robotPiece, a)) return false;
    if (spec.self) {
      if (!robotFeatures(spec.other, b)) return false;
    } else if (!prismFeatures(c.obstaclePieces()[spec.other].shape, b.vertical, b.cap, b.zlo, b.zhi, reason)) {
      return false;
    }
    const double overlap = std::min(a.zhi, b.zhi) - std::max(a.zlo, b.zlo);
    if (std::abs(overlap) <= kHeightMargin) {
      const std::string name = c.leafName(g, 0);
      reason = "pair '" + name.substr(0, name.find(':')) + "': heights touch within 1e-9 m";
      return false;
    }
    if (overlap < 0.0) {
      ++dropped_;
      continue;
    }
    Pair pr;
    pr.group = g;
    pr.facesP = a.vertical;
    pr.facesQ = b.vertical;
    pr.capP = a.cap;
    pr.capQ = b.cap;
    fromSource_[g] = static_cast<int>(pairs_.size());
    pairs_.push_back(std::move(pr));
  }
  return true;
}

int PrismForm::numLeaves(int group) const {
  const Pair& p = pairs_.at(group);
  return static_cast<int>(p.facesP.size() + p.facesQ.size());
}

int PrismForm::leafSize(int group, int leaf) const {
  const Pair& p = pairs_[group];
  return static_cast<int>(leaf < static_cast<int>(p.facesP.size()) ? p.capQ.size() : p.capP.size());
}

int PrismForm::numPieces(int group) const {
  const Pair& p = pairs_.at(group);
  return static_cast<int>(p.facesP.size() * p.capQ.size() + p.facesQ.size() * p.capP.size());
}

PrimitiveRef PrismForm::pieceRef(int group, int piece) const {
  const Pair& p = pairs_.at(group);
  const int nA = static_cast<int>(p.facesP.size() * p.capQ.size());
  PrimitiveRef r;
  if (piece < 0 || piece >= numPieces(group))
    throw Error("PrismForm: piece " + std::to_string(piece) + " of group " + std::to_string(group) + " out of range");
  if (piece < nA) {
    r.type = PrimitiveType::A;
    r.a = p.facesP[piece / p.capQ.size()];
    r.b = p.capQ[piece % p.capQ.size()];
  } else {
    const int k = piece - nA;
    r.type = PrimitiveType::B;
    r.a = p.capP[k % p.capP.size()];
    r.b = p.facesQ[k / p.capP.size()];
  }
  return r;
}

int PrismForm::pieceOffset(int group, int leaf) const {
  const Pair& p = pairs_[group];
  const int nP = static_cast<int>(p.facesP.size());
  return leaf < nP ? leaf * static_cast<int>(p.capQ.size())
                   : nP * static_cast<int>(p.capQ.size()) + (leaf - nP) * static_cast<int>(p.capP.size());
}

int PrismForm::sourceIndex(int group, int piece) const {
  const int rep = merged_ > 0 ? alias_[group][piece] : piece;
  return c_->pieceIndex(pairs_.at(group).group, pieceRef(group, rep));
}

int PrismForm::sourcePiece(int group, int leaf, int k) const { return sourceIndex(group, pieceOffset(group, leaf) + k); }

int PrismForm::argMin(int group, int leaf, const double* x) const {
  int best = 0;
  double v = std::numeric_limits<double>::infinity();
  for (int k = 0; k < leafSize(group, leaf); ++k) {
    const double w = c_->pieceValue(pairs_[group].group, sourcePiece(group, leaf, k), x);
    if (w < v) {
      v = w;
      best = k;
    }
  }
  return best;
}

double PrismForm::value(int group, int leaf, const double* x) const {
  double v = std::numeric_limits<double>::infinity();
  for (int k = 0; k < leafSize(group, leaf); ++k)
    v = std::min(v, c_->pieceValue(pairs_[group].group, sourcePiece(group, leaf, k), x));
  return lifted(v);
}

void PrismForm::gradient(int group, int leaf, const double* x, double* grad) const {
  c_->pieceGradient(pairs_[group].group, sourcePiece(group, leaf, argMin(group, leaf, x)), x, grad);
}

void PrismForm::hessian(int group, int leaf, const double* x, double* hess) const {
  c_->pieceHessian(pairs_[group].group, sourcePiece(group, leaf, argMin(group, leaf, x)), x, hess);
}

Interval PrismForm::leafEnclosure(int group, int leaf, const Interval* box, std::vector<Interval>& pieces) const {
  const int n = leafSize(group, leaf);
  pieces.resize(n);
  Interval m;
  for (int k = 0; k < n; ++k) {
    pieces[k] = lifted(c_->pieceBound(pairs_[group].group, sourcePiece(group, leaf, k), box));
    m = k == 0 ? pieces[k] : algebra::min(m, pieces[k]);
  }
  return m;
}

Interval PrismForm::bound(int group, int leaf, const Interval* box) const {
  std::vector<Interval> pieces;
  return leafEnclosure(group, leaf, box, pieces);
}

void PrismForm::groupBounds(int group, const Interval* box, Interval* out) const {
  std::vector<Interval> pieces;
  for (int l = 0; l < numLeaves(group); ++l) out[l] = leafEnclosure(group, l, box, pieces);
}

void PrismForm::candidatePieces(int group, int leaf, const Interval* box, std::vector<int>& out,
                                bool* degenerate) const {
  std::vector<Interval> pieces;
  const Interval m = leafEnclosure(group, leaf, box, pieces);
  candidatesFrom(group, leaf, pieces.data(), m, out, degenerate);
}

void PrismForm::candidatesFrom(int group, int leaf, const Interval* pieces, const Interval& m, std::vector<int>& out,
                               bool* degenerate, const MappedPieces* mp) const {
  out.clear();
  if (degenerate) *degenerate = false;
  const int base = pieceOffset(group, leaf);
  // The leaf is the minimum of its pieces: a piece whose lower end lies above
  // the smallest upper end is never the minimum in the box.
  const int size = leafSize(group, leaf);
  for (int k = 0; k < size; ++k) {
    if (!algebra::overlaps(pieces[k], m)) continue;
    if (pieces[k].lo() == 0.0 && pieces[k].hi() == 0.0) {
      if (degenerate) *degenerate = true;
      continue;
    }
    // Above another piece of the leaf throughout the box: never its minimum.
    if (mp) {
      bool dominated = false;
      for (int q = 0; q < size && !dominated; ++q)
        dominated = q != k && algebra::overlaps(pieces[q], m) && mp->above(base + k, base + q);
      if (dominated) continue;
    }
    if (merged_ == 0) {
      out.push_back(base + k);
      continue;
    }
    const int r = alias_[group][base + k];  // merged pieces are named by their representative
    if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
  }
}

void PrismForm::gradientBound(int group, int leaf, const Interval* box, Interval* grad) const {
  std::vector<int> cand;
  candidatePieces(group, leaf, box, cand);
  const int n = dimension();
  std::vector<Interval> g(n);
  bool any = false;
  for (int piece : cand) {
    pieceGradientBound(group, piece, box, g.data());
    for (int i = 0; i < n; ++i) grad[i] = any ? algebra::hull(grad[i], g[i]) : g[i];
    any = true;
  }
  if (!any)
    for (int i = 0; i < n; ++i) grad[i] = Interval::entire();
}

void PrismForm::hessianBound(int group, int leaf, const Interval* box, Interval* hess) const {
  std::vector<int> cand;
  bool degenerate = false;
  candidatePieces(group, leaf, box, cand, &degenerate);
  const int n = dimension();
  if (cand.size() != 1 || degenerate) {
    for (int i = 0; i < n * n; ++i) hess[i] = Interval::entire();
    return;
  }
  pieceHessianBound(group, cand[0], box, hess);
}

double PrismForm::pieceValue(int group, int piece, const double* x) const {
  return lifted(c_->pieceValue(pairs_.at(group).group, sourceIndex(group, piece), x));
}

void PrismForm::pieceGradient(int group, int piece, const double* x, double* grad) const {
  c_->pieceGradient(pairs_.at(group).group, sourceIndex(group, piece), x, grad);
}

void PrismForm::pieceHessian(int group, int piece, const double* x, double* hess) const {
  c_->pieceHessian(pairs_.at(group).group, sourceIndex(group, piece), x, hess);
}

Interval PrismForm::pieceBound(int group, int piece, const Interval* box) const {
  return lifted(c_->pieceBound(pairs_.at(group).group, sourceIndex(group, piece), box));
}

void PrismForm::pieceGradientBound(int group, int piece, const Interval* box, Interval* grad) const {
  c_->pieceGradientBound(pairs_.at(group).group, sourceIndex(group, piece), box, grad);
}

void PrismForm::pieceHessianBound(int group, int piece, const Interval* box, Interval* hess) const {
  c_->pieceHessianBound(pairs_.at(group).group, sourceIndex(group, piece), box, hess);
}

bool PrismForm::MappedPieces::above(int p, int q) const {
  if (bounds[p].lo() > bounds[q].hi()) return true;
  Interval d = centres[p] - centres[q];
  for (int j = 0; j < k; ++j)
    d = d + (slopes[p * k + j] - slopes[q * k + j]) * Interval(-radius[j], radius[j]);
  return d.certainlyPositive();
}

const PrismForm::MappedPieces* PrismForm::mappedPieces(int group, const MappedBox& b, bool compute) const {
  thread_local MappedPieces memo;
  thread_local std::vector<double> key;
  b.key(dimension(), true, key);
  if (memo.owner == instance_ && memo.group == group && memo.key == key) return &memo;
  if (!compute) return nullptr;
  memo.owner = instance_;
  memo.group = group;
  memo.key = key;
  memo.k = b.k;
  memo.radius.assign(b.radius, b.radius + b.k);
  const int np = numPieces(group);
  memo.source.resize(np);
  for (int p = 0; p < np; ++p) memo.source[p] = sourceIndex(group, p);
  memo.bounds.resize(np);
  memo.centres.resize(np);
  memo.slopes.resize(static_cast<size_t>(np) * b.k);
  c_->centredPieceBounds(pairs_[group].group, memo.source.data(), np, b, memo.bounds.data(), memo.centres.data(),
                         memo.slopes.data());
  for (auto& v : memo.bounds) v = lifted(v);
  return &memo;
}

void PrismForm::mappedRange(int group, int first, int count, const MappedBox& b, Interval* out) const {
  thread_local std::vector<int> source;
  source.resize(count);
  for (int k = 0; k < count; ++k) source[k] = sourceIndex(group, first + k);
  c_->centredPieceBounds(pairs_[group].group, source.data(), count, b, out);
  for (int k = 0; k < count; ++k) out[k] = lifted(out[k]);
}

Interval PrismForm::leafOf(int group, int leaf, const std::vector<Interval>& pieces) const {
  const int base = pieceOffset(group, leaf);
  Interval m = pieces[base];
  for (int k = 1; k < leafSize(group, leaf); ++k) m = algebra::min(m, pieces[base + k]);
  return m;
}

void PrismForm::groupBoundsMapped(int group, const MappedBox& b, Interval* out) const {
  if (!c_->hasCentredForms()) return groupBounds(group, b.hull, out);
  const std::vector<Interval>& pieces = mappedPieces(group, b)->bounds;
  for (int l = 0; l < numLeaves(group); ++l) out[l] = leafOf(group, l, pieces);
}

// A leaf or a piece alone (as the event solver asks for them) is bounded
// alone unless its group is kept for this box.
Interval PrismForm::boundMapped(int group, int leaf, const MappedBox& b) const {
  if (!c_->hasCentredForms()) return bound(group, leaf, b.hull);
  if (const MappedPieces* mp = mappedPieces(group, b, false)) return leafOf(group, leaf, mp->bounds);
  thread_local std::vector<Interval> pieces;
  const int size = leafSize(group, leaf);
  pieces.resize(size);
  mappedRange(group, pieceOffset(group, leaf), size, b, pieces.data());
  Interval m = pieces[0];
  for (int k = 1; k < size; ++k) m = algebra::min(m, pieces[k]);
  return m;
}

Interval PrismForm::pieceBoundMapped(int group, int piece, const MappedBox& b) const {
  if (!c_->hasCentredForms()) return pieceBound(group, piece, b.hull);
  if (const MappedPieces* mp = mappedPieces(group, b, false)) return mp->bounds.at(piece);
  if (piece < 0 || piece >= numPieces(group)) throw Error("PrismForm: piece " + std::to_string(piece) + " out of range");
  Interval v;
  mappedRange(group, piece, 1, b, &v);
  return v;
}

void PrismForm::candidatePiecesMapped(int group, int leaf, const MappedBox& b, std::vector<int>& out,
                                      bool* degenerate) const {
  if (!c_->hasCentredForms()) return candidatePieces(group, leaf, b.hull, out, degenerate);
  const MappedPieces& mp = *mappedPieces(group, b);
  candidatesFrom(group, leaf, mp.bounds.data() + pieceOffset(group, leaf), leafOf(group, leaf, mp.bounds), out,
                 degenerate, &mp);
}

void PrismForm::maximalLeavesMapped(int group, const MappedBox& b, std::vector<int>& leaves) const {
  if (!c_->hasCentredForms() || leaves.size() < 2) return;
  const MappedPieces& mp = *mappedPieces(group, b);
  const int nl = static_cast<int>(leaves.size());
  std::vector<std::vector<int>> cand(nl);
  std::vector<char> degenerate(nl, 0);
  for (int i = 0; i < nl; ++i) {
    const int l = leaves[i];
    bool zero = false;
    candidatesFrom(group, l, mp.bounds.data() + pieceOffset(group, l), leafOf(group, l, mp.bounds), cand[i], &zero,
                   &mp);
    degenerate[i] = zero;
  }
  // a <= p for each piece p of a; b is the minimum of its candidates (unless
  // a piece left out as identically zero may be its value).
  auto below = [&](int i, int j) {
    if (cand[j].empty() || degenerate[j]) return false;
    for (int p : cand[i]) {
      if (std::all_of(cand[j].begin(), cand[j].end(), [&](int q) { return mp.above(q, p); })) return true;
    }
    return false;
  };
  std::vector<int> kept;
  for (int i = 0; i < nl; ++i) {
    bool dominated = false;
    for (int j = 0; j < nl && !dominated; ++j) dominated = j != i && below(i, j);
    if (!dominated) kept.push_back(leaves[i]);
  }
  leaves.swap(kept);
}

bool PrismForm::canVanishTogetherMapped(int group, int p, int q, const MappedBox& b) const {
  if (!c_->hasCentredForms()) return canVanishTogether(group, p, q, b.hull);
  const MappedPieces& mp = *mappedPieces(group, b);
  return !mp.above(p, q) && !mp.above(q, p);
}

std::string PrismForm::pieceName(int group, int piece) const {
  return c_->primitiveName(pairs_.at(group).group, pieceRef(group, alias_.at(group).at(piece)));
}

void PrismForm::candidateGroups(const Interval* box, std::vector<int>& out) const {
  std::vector<int> src;
  c_->candidateGroups(box, src);
  out.clear();
  for (int g : src)
    if (fromSource_[g] >= 0) out.push_back(fromSource_[g]);
}

std::string PrismForm::leafName(int group, int leaf) const {
  const Pair& p = pairs_.at(group);
  const PairSpec& spec = c_->pairs()[p.group];
  const std::string a = c_->robotPieces()[spec.robotPiece].shape.name;
  const std::string b = spec.self ? c_->robotPieces()[spec.other].shape.name
                                  : c_->obstaclePieces()[spec.other].shape.name;
  const int nP = static_cast<int>(p.facesP.size());
  return a + " x " + b + ": side face " + std::to_string(leaf < nP ? p.facesP[leaf] : p.facesQ[leaf - nP]) +
         " of " + (leaf < nP ? a : b);
}

} // namespace canny::constraints

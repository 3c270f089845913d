#include "canny_planner/constraints/prism_form.h"

#include <array>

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

/// Bodies a and b (-1: the root) keep their relative orientation: only
/// prismatic joints on the path between them through their common ancestor.
bool constantRelativeOrientation(const cspace::RobotModel& robot, int a, int b) {
  auto up = [&](int x) { return x < 0 ? -1 : robot.bodies()[x].parent; };
  std::vector<int> aboveA;
  for (int x = a; x >= 0; x = up(x)) aboveA.push_back(x);
  int lca = b;
  while (lca >= 0 && std::find(aboveA.begin(), aboveA.end(), lca) == aboveA.end()) lca = up(lca);
  auto prismaticUpTo = [&](int x) {
    for (; x >= 0 && x != lca; x = up(x)) {
      const int j = robot.bodies()[x].joint;
      if (j >= 0 && robot.joints()[j].kind != cspace::JointKind::Prismatic) return false;
    }
    return true;
  };
  return prismaticUpTo(a) && prismaticUpTo(b);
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

/// Grid of the exact contacts (m): 2^-20, about 1 um.
constexpr double kGrid = 1.0 / 1048576.0;
/// Largest |x|, |y| (m) of a grid vertex: 2^5. A grid coordinate then has at
/// most 25 significant bits and a difference of two at most 26, so the
/// products and sums n . a of a side normal (a difference) and a vertex have
/// at most 52 bits: exact in double arithmetic.
constexpr double kGridRange = 32.0;
/// How far the sides move inward (m): four grid steps, so that rounding to
/// the grid (at most half a step per coordinate) keeps the prism inside.
constexpr double kInset = 4.0 * kGrid;
/// How far the caps move inward (m), so that the moved vertices lie inside
/// cap planes whose normals were rounded off the vertical (heights only enter
/// as constants, compared with a margin of 1e-9 m).
constexpr double kCapInset = 1.0 / 1099511627776.0;  // 2^-40

/// The two bottom-cap vertices of each vertical face, as positions in `cap`.
bool capEnds(const geometry::Polyhedron& S, const std::vector<int>& vertical, const std::vector<int>& cap,
             std::vector<std::array<int, 2>>& ends, std::string& why) {
  ends.assign(vertical.size(), {-1, -1});
  for (size_t i = 0; i < vertical.size(); ++i) {
    int k = 0;
    for (int v : S.faces[vertical[i]].vertices) {
      const auto it = std::find(cap.begin(), cap.end(), v);
      if (it == cap.end()) continue;
      if (k == 2) {
        why = "piece '" + S.name + "': side face " + std::to_string(vertical[i]) + " has more than two bottom vertices";
        return false;
      }
      ends[i][k++] = static_cast<int>(it - cap.begin());
    }
    if (k != 2) {
      why = "piece '" + S.name + "': side face " + std::to_string(vertical[i]) + " has fewer than two bottom vertices";
      return false;
    }
  }
  return true;
}

/// The inverse incidence: the two faces (positions in `vertical`) at each cap vertex.
bool facesAt(const std::vector<std::array<int, 2>>& ends, size_t numCap, std::vector<std::array<int, 2>>& at) {
  at.assign(numCap, {-1, -1});
  std::vector<int> count(numCap, 0);
  for (size_t i = 0; i < ends.size(); ++i)
    for (int v : ends[i]) {
      if (count[v] == 2) return false;
      at[v][count[v]++] = static_cast<int>(i);
    }
  return std::all_of(count.begin(), count.end(), [](int c) { return c == 2; });
}

/// The prism S moved inward onto the grid (PrismFormOptions::exactContacts):
/// each bottom vertex moves by kInset along the bisector of its two sides (so
/// both sides move inward by kInset) and is rounded to the grid, the vertex
/// above it follows, every side gets the normal (b - a) x z of its cap
/// vertices a, b and the offset n . a (both exact), caps get (0, 0, +-1).
/// False with why when S is beyond the grid's range or the moved polygon is not
/// strictly convex with the same sides (checked exactly).
bool snapInward(const geometry::Polyhedron& S, const std::vector<int>& vertical, const std::vector<int>& cap,
                geometry::Polyhedron& out, std::string& why) {
  std::vector<std::array<int, 2>> ends, at;
  if (!capEnds(S, vertical, cap, ends, why)) return false;
  if (!facesAt(ends, cap.size(), at)) {
    why = "piece '" + S.name + "': a bottom vertex is not on exactly two side faces";
    return false;
  }
  out = S;
  std::vector<Eigen::Vector2d> moved(cap.size());
  for (size_t k = 0; k < cap.size(); ++k) {
    const Eigen::Vector3d& v = S.vertices[cap[k]];
    const Eigen::Vector3d& n1 = S.faces[vertical[at[k][0]]].normal;
    const Eigen::Vector3d& n2 = S.faces[vertical[at[k][1]]].normal;
    const Eigen::Vector2d a(n1.x(), n1.y()), b(n2.x(), n2.y());
    const Eigen::Vector2d bisector = (a + b) / (1.0 + a.dot(b));
    Eigen::Vector2d p = Eigen::Vector2d(v.x(), v.y()) - kInset * bisector;
    for (int i = 0; i < 2; ++i) {
      p[i] = std::nearbyint(p[i] / kGrid) * kGrid;
      if (!(std::abs(p[i]) < kGridRange)) {
        why = "piece '" + S.name + "' reaches beyond " + std::to_string(kGridRange) + " m of its frame";
        return false;
      }
    }
    moved[k] = p;
  }
  const double zlo = S.vertices[cap.front()].z();
  for (size_t v = 0; v < S.vertices.size(); ++v) {
    for (size_t k = 0; k < cap.size(); ++k)
      if (S.vertices[v].x() == S.vertices[cap[k]].x() && S.vertices[v].y() == S.vertices[cap[k]].y()) {
        out.vertices[v].x() = moved[k].x();
        out.vertices[v].y() = moved[k].y();
      }
    out.vertices[v].z() += S.vertices[v].z() == zlo ? kCapInset : -kCapInset;
  }
  for (size_t i = 0; i < vertical.size(); ++i) {
    geometry::Face& f = out.faces[vertical[i]];
    const Eigen::Vector2d& a = moved[ends[i][0]];
    const Eigen::Vector2d& b = moved[ends[i][1]];
    Eigen::Vector3d n(b.y() - a.y(), a.x() - b.x(), 0.0);
    if (n.dot(S.faces[vertical[i]].normal) < 0.0) n = -n;
    const double c = n.x() * a.x() + n.y() * a.y();
    bool ok = n.x() * b.x() + n.y() * b.y() == c;
    for (size_t k = 0; k < cap.size() && ok; ++k)
      if (static_cast<int>(k) != ends[i][0] && static_cast<int>(k) != ends[i][1])
        ok = n.x() * moved[k].x() + n.y() * moved[k].y() < c;
    if (!ok) {
      why = "piece '" + S.name + "': moved onto the grid, side face " + std::to_string(vertical[i]) +
            " would not keep the polygon strictly convex";
      return false;
    }
    f.normal = n;
    f.offset = c;
  }
  for (size_t f = 0; f < out.faces.size(); ++f) {
    if (std::find(vertical.begin(), vertical.end(), static_cast<int>(f)) != vertical.end()) continue;
    const double z = out.vertices[out.faces[f].vertices.front()].z();
    const double sz = S.faces[f].normal.z() > 0.0 ? 1.0 : -1.0;
    out.faces[f].normal = Eigen::Vector3d(0.0, 0.0, sz);
    out.faces[f].offset = sz * z;
  }
  for (auto& e : out.edges) e.direction = (out.vertices[e.v1] - out.vertices[e.v0]).normalized();
  return true;
}

} // namespace

std::shared_ptr<const PrismForm> PrismForm::build(std::shared_ptr<const Constraints> c, std::string* why,
                                                  const PrismFormOptions& options) {
  std::string reason = "no constraints";
  std::shared_ptr<PrismForm> p(new PrismForm());
  if (!c || !p->analyse(*c, reason)) {
    if (why) *why = reason;
    return nullptr;
  }
  p->c_ = std::move(c);
  static std::atomic<std::uint64_t> instances{0};
  p->instance_ = ++instances;
  if (!options.exactContacts || !p->makeContactsExact()) p->mergeAffineDuplicates();
  return p;
}

bool PrismForm::makeContactsExact() {
  const cspace::ConfigurationSpace& space = c_->space();
  const cspace::RobotModel& robot = space.robot();
  // The identities behind contactCurves() need rigid motions in exact
  // arithmetic: joint frames turned by a signed permutation, tan-half charts
  // centred at 0, joints outside the group at 0, no mimics (their offsets and
  // cos/sin of other angles are rounded, so the rotations would not be exactly
  // orthogonal).
  if (!c_->hasCentredForms()) return false;
  for (const auto& b : robot.bodies()) {
    if (b.joint < 0) continue;
    const Eigen::Matrix3d& R = b.X_PJ.linear();
    for (int i = 0; i < 9; ++i)
      if (R(i) != 0.0 && R(i) != 1.0 && R(i) != -1.0) return false;
  }
  std::vector<bool> inGroup(robot.joints().size(), false);
  for (const auto& gj : space.groupJoints()) {
    inGroup[gj.joint] = true;
    if (gj.chart == cspace::Chart::TanHalf && gj.center != 0.0) return false;
  }
  // Joints outside the group turn by their held value (0 clamped into the
  // limits unless given): cos and sin must be exact, so 0, +-1 only.
  std::vector<double> centre;
  for (const auto& iv : space.box()) centre.push_back(iv.mid());
  std::vector<cspace::JointInput<double>> inputs;
  space.jointInputs(centre.data(), inputs);
  for (size_t j = 0; j < robot.joints().size(); ++j) {
    const cspace::JointKind kind = robot.joints()[j].kind;
    if (inGroup[j] || (kind != cspace::JointKind::Revolute && kind != cspace::JointKind::Continuous)) continue;
    const cspace::JointInput<double>& r = inputs[j];
    auto unit = [](double v) { return v == 0.0 || v == 1.0 || v == -1.0; };
    if (!unit(r.c) || !unit(r.s) || r.c * r.c + r.s * r.s != 1.0) return false;
  }
  for (const Pair& pr : pairs_) {
    const PairSpec& spec = c_->pairs()[pr.group];
    if (constantRelativeOrientation(robot, c_->robotPieces()[spec.robotPiece].body,
                                    spec.self ? c_->robotPieces()[spec.other].body : -1))
      return false;  // the pieces of such a pair repeat each other: the merge applies instead
  }
  std::string why;
  auto snapped = [&](const geometry::Polyhedron& S, geometry::Polyhedron& out) {
    std::vector<int> vertical, cap;
    double zlo = 0.0, zhi = 0.0;
    return prismFeatures(S, vertical, cap, zlo, zhi, why) && snapInward(S, vertical, cap, out, why);
  };
  std::vector<geometry::Polyhedron> robotShapes(c_->robotPieces().size()), obstacleShapes(c_->obstaclePieces().size());
  for (size_t i = 0; i < robotShapes.size(); ++i)
    if (!snapped(c_->robotPieces()[i].shape, robotShapes[i])) return false;
  for (size_t j = 0; j < obstacleShapes.size(); ++j)
    if (!snapped(c_->obstaclePieces()[j].shape, obstacleShapes[j])) return false;
  std::shared_ptr<const Constraints> exact;
  try {
    exact = c_->withInnerShapes(robotShapes, obstacleShapes);
  } catch (const Error&) {
    return false;  // a moved vertex not certified inside: the form without exact contacts
  }
  PrismForm check;
  if (!check.analyse(*exact, why)) return false;
  std::vector<Pair> pairs = check.pairs_;
  for (Pair& pr : pairs) {
    const PairSpec& spec = exact->pairs()[pr.group];
    const geometry::Polyhedron& P = exact->robotPieces()[spec.robotPiece].shape;
    const geometry::Polyhedron& Q = spec.self ? exact->robotPieces()[spec.other].shape
                                              : exact->obstaclePieces()[spec.other].shape;
    if (!capEnds(P, pr.facesP, pr.capP, pr.endsP, why) || !capEnds(Q, pr.facesQ, pr.capQ, pr.endsQ, why) ||
        !facesAt(pr.endsP, pr.capP.size(), pr.atP) || !facesAt(pr.endsQ, pr.capQ.size(), pr.atQ))
      return false;
  }
  c_ = std::move(exact);
  pairs_ = std::move(pairs);
  fromSource_ = check.fromSource_;
  dropped_ = check.dropped_;
  alias_.assign(pairs_.size(), {});
  for (size_t g = 0; g < pairs_.size(); ++g) {
    alias_[g].resize(numPieces(static_cast<int>(g)));
    for (size_t k = 0; k < alias_[g].size(); ++k) alias_[g][k] = static_cast<int>(k);
  }
  merged_ = 0;
  lift_ = 0.0;
  exact_ = true;
  return true;
}

MinMaxSet::ContactCurve PrismForm::contact(int group, std::array<int, 2> e, std::array<int, 2> b,
                                            std::array<int, 2> a, std::array<int, 2> f) const {
  const Pair& pr = pairs_[group];
  const int nQ = static_cast<int>(pr.capQ.size()), nP = static_cast<int>(pr.capP.size());
  const int nA = static_cast<int>(pr.facesP.size()) * nQ;
  ContactCurve c;
  c.p = e[0] * nQ + b[0];
  c.q = e[1] * nQ + b[1];
  c.pieces = {c.p, c.q, nA + f[0] * nP + a[0], nA + f[1] * nP + a[1]};
  return c;
}

MinMaxSet::ContactCurve PrismForm::vertexOnVertex(int group, int a, int b) const {
  // Vertex a of P (its sides e1, e2) on vertex b of Q (its sides f1, f2):
  // A(e1, b) = A(e2, b) = 0 puts b on both lines of the sides at a, which
  // meet only in a (the polygon is strictly convex); then b is a, which lies
  // on f1 and f2 exactly, so B(a, f1) = B(a, f2) = 0.
  const Pair& pr = pairs_[group];
  return contact(group, pr.atP[a], {b, b}, {a, a}, pr.atQ[b]);
}

MinMaxSet::ContactCurve PrismForm::edgeAlongEdge(int group, int e, int f) const {
  // Side e of P along side f of Q: A(e, b1) = A(e, b2) = 0 puts both ends of
  // f on the line of e, so the lines are one and both ends of e lie on f's.
  const Pair& pr = pairs_[group];
  return contact(group, {e, e}, pr.endsQ[f], pr.endsP[e], {f, f});
}

bool PrismForm::contactCurves(int group, int p, int q, std::vector<ContactCurve>& out) const {
  out.clear();
  if (!exact_ || p == q) return false;
  const Pair& pr = pairs_.at(group);
  const int nQ = static_cast<int>(pr.capQ.size()), nP = static_cast<int>(pr.capP.size());
  const int nA = static_cast<int>(pr.facesP.size()) * nQ;
  // Piece k as (side, vertex): type A is side k / nQ of P against vertex k % nQ
  // of Q; type B is vertex (k - nA) % nP of P against side (k - nA) / nP of Q.
  struct Contact {
    bool a;
    int side, vertex;
  };
  auto of = [&](int k) { return k < nA ? Contact{true, k / nQ, k % nQ} : Contact{false, (k - nA) / nP, (k - nA) % nP}; };
  auto has = [](const std::array<int, 2>& two, int x) { return two[0] == x || two[1] == x; };
  const Contact u = of(p), w = of(q);
  if (u.a == w.a) {
    const auto& ends = u.a ? pr.endsQ : pr.endsP;  // sides of the polygon the vertices belong to
    const auto& at = u.a ? pr.atP : pr.atQ;        // sides at the vertex of the polygon the sides belong to
    if (u.side == w.side) {  // one side against two vertices: an edge along an edge if they bound a side
      const auto& sidesAt = u.a ? pr.atQ : pr.atP;
      for (int s : sidesAt[u.vertex])
        if (has(ends[s], w.vertex))
          out.push_back(u.a ? edgeAlongEdge(group, u.side, s) : edgeAlongEdge(group, s, u.side));
    } else if (u.vertex == w.vertex) {  // two sides against one vertex: a vertex on a vertex if they meet
      const auto& endsOfSides = u.a ? pr.endsP : pr.endsQ;
      for (int v : endsOfSides[u.side])
        if (has(endsOfSides[w.side], v) && has(at[v], u.side) && has(at[v], w.side))
          out.push_back(u.a ? vertexOnVertex(group, v, u.vertex) : vertexOnVertex(group, u.vertex, v));
    }
  } else {
    // A(e, b) with B(a, f): b on the line of e and a on the line of f. If a
    // is an end of e and b an end of f, either a = b or both lines hold a and
    // b and are one: the union of the vertex and the edge contact.
    const Contact& A = u.a ? u : w;
    const Contact& B = u.a ? w : u;
    if (has(pr.endsP[A.side], B.vertex) && has(pr.endsQ[B.side], A.vertex)) {
      out.push_back(vertexOnVertex(group, B.vertex, A.vertex));
      out.push_back(edgeAlongEdge(group, A.side, B.side));
    }
  }
  return !out.empty();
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
  if (group < 0 || group >= numGroups() || leaf < 0 || leaf >= numLeaves(group))
    throw Error("PrismForm: leaf " + std::to_string(leaf) + " of group " + std::to_string(group) + " out of range");
  const int n = leafSize(group, leaf);
  pieces.resize(n);
  if (merged_ == 0) {  // the leaf's face once, each vertex once (merged pieces may lie in other leaves)
    const Pair& p = pairs_[group];
    const int nP = static_cast<int>(p.facesP.size());
    thread_local std::vector<int> face(1);
    static const std::vector<int> none;
    face[0] = leaf < nP ? p.facesP[leaf] : p.facesQ[leaf - nP];
    if (leaf < nP) c_->vertexFaceBounds(p.group, face, p.capQ, none, none, box, pieces.data());
    else c_->vertexFaceBounds(p.group, none, none, p.capP, face, box, pieces.data());
  } else {
    for (int k = 0; k < n; ++k) pieces[k] = c_->pieceBound(pairs_[group].group, sourcePiece(group, leaf, k), box);
  }
  Interval m;
  for (int k = 0; k < n; ++k) {
    pieces[k] = lifted(pieces[k]);
    m = k == 0 ? pieces[k] : algebra::min(m, pieces[k]);
  }
  return m;
}

Interval PrismForm::bound(int group, int leaf, const Interval* box) const {
  std::vector<Interval> pieces;
  return leafEnclosure(group, leaf, box, pieces);
}

void PrismForm::groupBounds(int group, const Interval* box, Interval* out) const {
  if (group < 0 || group >= numGroups()) throw Error("PrismForm: group " + std::to_string(group) + " out of range");
  const Pair& p = pairs_[group];
  thread_local std::vector<Interval> pieces;
  pieces.resize(numPieces(group));
  c_->vertexFaceBounds(p.group, p.facesP, p.capQ, p.capP, p.facesQ, box, pieces.data());
  // A merged piece takes its representative's enclosure (an earlier piece, its own representative).
  if (merged_ > 0)
    for (size_t k = 0; k < pieces.size(); ++k) pieces[k] = pieces[alias_[group][k]];
  for (auto& v : pieces) v = lifted(v);
  for (int l = 0; l < numLeaves(group); ++l) out[l] = leafOf(group, l, pieces);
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

bool PrismForm::pieceThirdBound(int group, int piece, const Interval* box, const Interval* dir, Interval* out) const {
  return c_->pieceThirdBound(pairs_.at(group).group, sourceIndex(group, piece), box, dir, out);
}

bool PrismForm::pieceThird(int group, int piece, const double* x, const double* dir, double* out) const {
  return c_->pieceThird(pairs_.at(group).group, sourceIndex(group, piece), x, dir, out);
}

const PrismForm::MappedPieces* PrismForm::mappedPieces(int group, const MappedBox& b, bool compute) const {
  thread_local MappedPieces memo;
  const int np = numPieces(group);
  if (memo.holds(instance_, group, b, dimension(), compute, np)) return &memo;
  if (!compute) return nullptr;
  memo.source.resize(np);
  for (int p = 0; p < np; ++p) memo.source[p] = sourceIndex(group, p);
  c_->centredPieceBounds(pairs_[group].group, memo.source.data(), np, b, memo.bounds.data(), memo.centres.data(),
                         memo.slopes.data());
  for (auto& v : memo.bounds) v = lifted(v);
  memo.owner = instance_;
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

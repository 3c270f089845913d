#include "canny_planner/planner/workspace_separation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#include "canny_planner/algebra/error.h"
#include "canny_planner/planner/cell_decomposition.h"

namespace canny::planner {

using algebra::Interval;

namespace magic {
/// Leaves a decomposition of the workspace builds per second on this
/// machine (48,224 at depth 6 of the SE(2) maze with depths 4 and 5 in
/// 0.096 s).
constexpr double kCellsPerSecond = 5e5;
/// A point that moves less than this (m) between start and goal separates nothing.
constexpr double kMinMotion = 1e-9;
} // namespace magic

const cspace::GroupJoint* floatingRootJoint(const cspace::ConfigurationSpace& space, int body) {
  const auto& bodies = space.robot().bodies();
  if (body < 0 || body >= static_cast<int>(bodies.size())) return nullptr;
  const auto& b = bodies[body];
  if (b.joint < 0 || space.robot().joints()[b.joint].kind != cspace::JointKind::Floating) return nullptr;
  if (b.parent < 0 || bodies[b.parent].parent >= 0) return nullptr;  // not from the root
  for (const cspace::GroupJoint& gj : space.groupJoints())
    if (gj.joint == b.joint && gj.chart == cspace::Chart::Floating) return &gj;
  return nullptr;
}

namespace {

/// Whether a convex piece is a rectangular box: six faces in three opposite
/// pairs of mutually orthogonal normals.
bool isBox(const geometry::Polyhedron& X) {
  if (X.faces.size() != 6) return false;
  for (const geometry::Face& f : X.faces)
    if (!(std::abs(f.normal.norm() - 1.0) < 1e-12)) return false;  // the growth is in units of the normal
  for (size_t f = 0; f < 6; ++f) {
    int opposite = 0, orthogonal = 0;
    for (size_t h = 0; h < 6; ++h) {
      if (h == f) continue;
      const double d = X.faces[f].normal.dot(X.faces[h].normal);
      if (d < -1.0 + 1e-12) ++opposite;
      else if (std::abs(d) < 1e-12) ++orthogonal;
    }
    if (opposite != 1 || orthogonal != 4) return false;
  }
  return true;
}

/// The positions a point of the robot may take at free configurations: the
/// workspace outside the convex obstacle pieces, over a box. Group k is
/// obstacle piece k, its leaves its faces' n . p - c - s (> 0 outside a
/// face). A ball of radius r about the point lies in the robot piece, so at
/// a free configuration the point is farther than r from every obstacle:
/// a box obstacle may then grow by s = r / sqrt(3) on every face (its sum
/// with the cube of its own axes and half-side s, inside the ball), which
/// closes the seams where two obstacles touch (a cell across a seam lies in
/// neither, and would stay undecided at every depth). Other pieces do not
/// grow (their face planes pushed out would take in more than the ball's
/// reach at their edges).
class ObstacleComplement final : public constraints::MinMaxSet {
public:
  ObstacleComplement(const constraints::Constraints& P, std::vector<Interval> box, double s)
      : box_(std::move(box)), s_(s) {
    for (const constraints::ObstaclePiece& o : P.obstaclePieces())
      if (o.shape.convex && !o.shape.faces.empty()) {
        pieces_.push_back(&o);
        grow_.push_back(isBox(o.shape) ? s : 0.0);
      }
  }
  int dimension() const override { return 3; }
  const std::vector<Interval>& box() const override { return box_; }
  int numGroups() const override { return static_cast<int>(pieces_.size()); }
  int numLeaves(int group) const override { return static_cast<int>(pieces_[group]->shape.faces.size()); }
  double value(int group, int leaf, const double* x) const override {
    const geometry::Face& f = pieces_[group]->shape.faces[leaf];
    return f.normal.x() * x[0] + f.normal.y() * x[1] + f.normal.z() * x[2] - f.offset - grow_[group];
  }
  void gradient(int group, int leaf, const double*, double* grad) const override {
    const geometry::Face& f = pieces_[group]->shape.faces[leaf];
    for (int i = 0; i < 3; ++i) grad[i] = f.normal[i];
  }
  void hessian(int, int, const double*, double* hess) const override { std::fill(hess, hess + 9, 0.0); }
  Interval bound(int group, int leaf, const Interval* b) const override {
    const geometry::Face& f = pieces_[group]->shape.faces[leaf];
    return b[0] * f.normal.x() + b[1] * f.normal.y() + b[2] * f.normal.z() - f.offset - grow_[group];
  }
  void gradientBound(int group, int leaf, const Interval*, Interval* grad) const override {
    const geometry::Face& f = pieces_[group]->shape.faces[leaf];
    for (int i = 0; i < 3; ++i) grad[i] = Interval(f.normal[i]);
  }
  bool providesHessianBounds() const override { return true; }
  void hessianBound(int, int, const Interval*, Interval* hess) const override { std::fill(hess, hess + 9, Interval(0.0)); }
  void candidateGroups(const Interval* b, std::vector<int>& out) const override {
    // An obstacle whose (grown) bounding box misses the box is positive on it.
    out.clear();
    for (int k = 0; k < numGroups(); ++k) {
      const constraints::Box3& a = pieces_[k]->box;
      const double g = 2.0 * grow_[k];  // a box's bounding box grows by at most sqrt(3) s per axis
      bool meets = true;
      for (int i = 0; i < 3 && meets; ++i) meets = a.lo[i] - g <= b[i].hi() && b[i].lo() <= a.hi[i] + g;
      if (meets) out.push_back(k);
    }
  }
  std::string leafName(int group, int leaf) const override {
    return "obstacle " + pieces_[group]->obstacle + " face " + std::to_string(leaf);
  }
  double growth() const { return s_; }  ///< how far box obstacles' faces move out
  /// How far x is from the nearest grown obstacle, over every obstacle
  /// (rhoAt() leaves out those whose bounding box is far, and is infinite
  /// away from all): for a box the Euclidean distance (outside, the root of
  /// the sum of its positive face values squared; inside, its largest face
  /// value), for another piece its largest face value (a lower bound). A
  /// guide's measure, not a bound the decomposition uses.
  double clearance(const double* x) const {
    double rho = HUGE_VAL;
    for (int g = 0; g < numGroups(); ++g) {
      double best = -HUGE_VAL, outside = 0.0;
      for (int l = 0; l < numLeaves(g); ++l) {
        const double v = value(g, l, x);
        best = std::max(best, v);
        if (v > 0.0) outside += v * v;
      }
      rho = std::min(rho, grow_[g] > 0.0 && best > 0.0 ? std::sqrt(outside) : best);
    }
    return rho;
  }

private:
  std::vector<Interval> box_;
  double s_ = 0.0;
  std::vector<const constraints::ObstaclePiece*> pieces_;
  std::vector<double> grow_;
};

/// Every position of a body's point c over the configuration box: the hull
/// of the interval transforms over sub-boxes. The coordinates of circles and
/// quaternions are bisected together (at most 256 sub-boxes) and sub-boxes
/// off the manifold (an equality's enclosure without 0) left out: over
/// their whole box the weight of a quaternion's transform reaches 0 and a
/// circle's rotation mixes the axes. Nothing when a sub-box's weight is not
/// positive.
std::optional<std::array<Interval, 3>> pointRange(const constraints::Constraints& P, int body, const Eigen::Vector3d& c) {
  const cspace::ConfigurationSpace& space = P.space();
  std::vector<int> axes;
  for (int k = 0; k < space.numEqualities(); ++k)
    for (int i : space.equalityCoordinates(k)) axes.push_back(i);
  std::sort(axes.begin(), axes.end());
  axes.erase(std::unique(axes.begin(), axes.end()), axes.end());
  int levels = 0;
  while (!axes.empty() && static_cast<int>(axes.size()) * (levels + 1) <= 8) ++levels;
  std::optional<std::array<Interval, 3>> hull;
  std::vector<cspace::HTransform<Interval>> X;
  std::vector<Interval> box = P.box();
  const long leaves = 1L << (axes.size() * levels);
  for (long leaf = 0; leaf < leaves; ++leaf) {
    // Leaf index: `levels` bits per axis, the dyadic piece of that axis.
    for (size_t a = 0; a < axes.size(); ++a) {
      const Interval& whole = P.box()[axes[a]];
      const long piece = (leaf >> (a * levels)) & ((1L << levels) - 1);
      const double w = whole.width() / static_cast<double>(1L << levels);
      box[axes[a]] = Interval(whole.lo() + w * static_cast<double>(piece),
                              piece + 1 == (1L << levels) ? whole.hi() : whole.lo() + w * static_cast<double>(piece + 1));
    }
    bool off = false;
    for (int k = 0; k < space.numEqualities() && !off; ++k) off = !P.equalityBound(k, box.data()).contains(0.0);
    if (off) continue;
    space.bodyTransformsAt(box.data(), X);
    const cspace::HTransform<Interval>& T = X[body];
    if (!(T.w.lo() > 0.0)) return std::nullopt;
    const cspace::Vec3<Interval> y = T.apply(c);
    const std::array<Interval, 3> p{y.x / T.w, y.y / T.w, y.z / T.w};
    if (!hull) {
      hull = p;
    } else {
      for (int i = 0; i < 3; ++i)
        (*hull)[i] = Interval(std::min((*hull)[i].lo(), p[i].lo()), std::max((*hull)[i].hi(), p[i].hi()));
    }
  }
  return hull;
}

/// The coordinates x, y, z of the floating joint that moves a body from the
/// root, when that is how the body moves.
std::optional<std::array<int, 3>> floatingRootPosition(const cspace::ConfigurationSpace& space, int body) {
  const cspace::GroupJoint* gj = floatingRootJoint(space, body);
  if (!gj) return std::nullopt;
  std::array<int, 3> out{-1, -1, -1};
  for (int k = 0; k < gj->numCoordinates; ++k) {
    const std::string& name = space.coordinates()[gj->firstCoordinate + k].name;
    for (int i = 0; i < 3; ++i)
      if (name.size() >= 2 && name.compare(name.size() - 2, 2, std::string("/") + "xyz"[i]) == 0)
        out[i] = gj->firstCoordinate + k;
  }
  if (out[0] >= 0 && out[1] >= 0 && out[2] >= 0) return out;
  return std::nullopt;
}

/// Where a body's point p (its own frame) is under the body's transform X.
Eigen::Vector3d pointAt(const cspace::HTransform<double>& X, const Eigen::Vector3d& p) {
  const cspace::Vec3<double> y = X.apply(p);
  return Eigen::Vector3d(y.x / X.w, y.y / X.w, y.z / X.w);
}

/// The vertex centroid of a convex piece when it lies strictly inside.
std::optional<Eigen::Vector3d> innerPoint(const geometry::Polyhedron& X) {
  if (!X.convex || X.vertices.empty()) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& v : X.vertices) c += v;
  c /= static_cast<double>(X.vertices.size());
  for (const geometry::Face& f : X.faces)
    if (!(f.normal.dot(c) - f.offset < -1e-9)) return std::nullopt;
  return c;
}

} // namespace

/// A robot piece's point, the box of its positions, and the deepest
/// decomposition of W built so far.
struct WorkspaceSeparator::Piece {
  int body = -1;
  std::string link;
  Eigen::Vector3d point;
  double reach = 0.0;  ///< the farthest vertex of the piece from the point
  std::shared_ptr<const ObstacleComplement> set;
  std::shared_ptr<const CellDecomposition> deepest;
  bool exhausted = false;  ///< nothing left undecided, or the deepest allowed built
  /// The deepest's leaves ordered by their clearance (passage()), made when first asked.
  std::shared_ptr<const CellDecomposition::WidthOrder> order;
};

WorkspaceSeparator::WorkspaceSeparator(std::shared_ptr<const constraints::Constraints> problem)
    : problem_(std::move(problem)) {
  if (!problem_) throw Error("WorkspaceSeparator: null problem");
  const constraints::Constraints& P = *problem_;
  for (const constraints::RobotPiece& rp : P.robotPieces()) {
    pieces_.emplace_back();
    const auto c = innerPoint(rp.shape);
    if (!c) continue;
    // Every position of the point, widened a little so that no axis is flat
    // (a planar robot's z).
    std::vector<Interval> box(3);
    if (const auto range = pointRange(P, rp.body, *c)) {
      box.assign(range->begin(), range->end());
    } else if (const auto t = floatingRootPosition(P.space(), rp.body)) {
      // A body on a floating joint from the root (whose quaternion's
      // sub-boxes keep a weight reaching 0) is at its position coordinates in
      // the joint's frame, the point within |c| of that.
      const Eigen::Isometry3d& J = P.space().robot().bodies()[rp.body].X_PJ;
      for (int i = 0; i < 3; ++i) {
        box[i] = Interval(J.translation()[i]) + Interval(-c->norm(), c->norm());
        for (int j = 0; j < 3; ++j) box[i] = box[i] + P.box()[(*t)[j]] * J.linear()(i, j);
      }
    } else {
      continue;
    }
    bool finite = true;
    for (int i = 0; i < 3; ++i) {
      finite = finite && std::isfinite(box[i].lo()) && std::isfinite(box[i].hi());
      if (finite) box[i] = Interval(box[i].lo() - 1e-3, box[i].hi() + 1e-3);
    }
    if (!finite) continue;
    auto piece = std::make_unique<Piece>();
    piece->body = rp.body;
    piece->link = rp.link;
    piece->point = *c;
    for (const auto& v : rp.shape.vertices) piece->reach = std::max(piece->reach, (v - *c).norm());
    // The ball about the point inside the piece: its distance to the nearest
    // face plane (unit normals), a little less for rounding.
    double r = HUGE_VAL;
    for (const geometry::Face& f : rp.shape.faces) r = std::min(r, (f.offset - f.normal.dot(*c)) / f.normal.norm());
    piece->set = std::make_shared<const ObstacleComplement>(P, std::move(box), 0.999 * r / std::sqrt(3.0));
    if (piece->set->numGroups() == 0) continue;  // no obstacle: nothing separates
    pieces_.back() = std::move(piece);
  }
}

WorkspaceSeparator::~WorkspaceSeparator() = default;

std::vector<WorkspaceSeparator::Moving> WorkspaceSeparator::movingPoints(const std::vector<double>& start,
                                                                         const std::vector<double>& goal,
                                                                         const char* who) const {
  const constraints::Constraints& P = *problem_;
  const int n = P.dimension();
  if (static_cast<int>(start.size()) != n || static_cast<int>(goal.size()) != n)
    throw Error(std::string("WorkspaceSeparator::") + who + ": expected " + std::to_string(n) +
                " coordinates for start and goal");
  std::vector<cspace::HTransform<double>> Xs, Xg;
  P.space().bodyTransformsAt(start.data(), Xs);
  P.space().bodyTransformsAt(goal.data(), Xg);
  // A piece's body and point never change after construction: read without the lock.
  std::vector<Moving> out;
  for (int i = 0; i < static_cast<int>(pieces_.size()); ++i) {
    if (!pieces_[i]) continue;
    const Eigen::Vector3d a = pointAt(Xs[pieces_[i]->body], pieces_[i]->point);
    const Eigen::Vector3d b = pointAt(Xg[pieces_[i]->body], pieces_[i]->point);
    const double moved = (b - a).norm();
    if (moved > magic::kMinMotion) out.push_back({i, moved, a, b});
  }
  std::stable_sort(out.begin(), out.end(), [](const Moving& x, const Moving& y) { return x.moved > y.moved; });
  return out;
}

std::optional<WorkspaceSeparation> WorkspaceSeparator::separate(const std::vector<double>& start,
                                                                const std::vector<double>& goal,
                                                                const WorkspaceSeparationOptions& opt) const {
  const std::vector<Moving> order = movingPoints(start, goal, "separate");
  const auto t0 = std::chrono::steady_clock::now();
  auto spent = [&] {
    return (opt.cancel && opt.cancel->load()) ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > opt.maxSeconds;
  };
  std::lock_guard<std::mutex> lock(mutex_);
  for (const Moving& o : order) {
    Piece& k = *pieces_[o.piece];
    const std::vector<double> a{o.a.x(), o.a.y(), o.a.z()}, b{o.b.x(), o.b.y(), o.b.z()};
    for (;;) {
      if (k.deepest) {
        const int ca = k.deepest->openComponent(a), cb = k.deepest->openComponent(b);
        if (ca >= 0 && cb >= 0 && ca != cb) {
          WorkspaceSeparation r;
          r.link = k.link;
          r.point = k.point;
          r.atStart = Eigen::Vector3d(a[0], a[1], a[2]);
          r.atGoal = Eigen::Vector3d(b[0], b[1], b[2]);
          r.depth = k.deepest->maxDepth();
          const CellStats& st = k.deepest->stats();
          r.cells = st.freeCells + st.blockedCells + st.undecidedCells;
          return r;
        }
      }
      if (spent() || !deepen(k, opt, opt.maxSeconds)) break;
    }
    if (spent()) break;
  }
  return std::nullopt;
}

bool WorkspaceSeparator::deepen(Piece& k, const WorkspaceSeparationOptions& opt, double secondsLeft) const {
  if (k.exhausted) return false;
  // The next depth only when it fits the budget: about four times the
  // cells of the last (the obstacles' surfaces are refined), at the rate
  // measured on the bench's scenes.
  const long last = k.deepest ? k.deepest->stats().freeCells + k.deepest->stats().blockedCells +
                                    k.deepest->stats().undecidedCells
                              : 0;
  if (last > 0 && 4.0 * static_cast<double>(last) > magic::kCellsPerSecond * secondsLeft) return false;
  CellOptions co;
  co.maxDepth = k.deepest ? k.deepest->maxDepth() + 1 : opt.minDepth;
  co.cancel = opt.cancel;
  auto cd = CellDecomposition::buildSet(k.set, co);
  if (cd->stats().cancelled) return false;
  k.exhausted = cd->stats().undecidedCells == 0 || co.maxDepth >= opt.maxDepth;
  k.deepest = std::move(cd);
  return true;
}

std::optional<WorkspacePassage> WorkspaceSeparator::passage(const std::vector<double>& start,
                                                            const std::vector<double>& goal, int depth,
                                                            const WorkspaceSeparationOptions& opt) const {
  const constraints::Constraints& P = *problem_;
  const std::vector<Moving> moving = movingPoints(start, goal, "passage");
  const auto t0 = std::chrono::steady_clock::now();
  // The farthest-moving point of a body whose position is its coordinates.
  const auto it = std::find_if(moving.begin(), moving.end(),
                               [&](const Moving& m) { return floatingRootJoint(P.space(), pieces_[m.piece]->body); });
  if (it == moving.end()) return std::nullopt;
  const int best = it->piece;
  const Eigen::Vector3d a = it->a, b = it->b;
  std::shared_ptr<const ObstacleComplement> W;
  std::shared_ptr<const CellDecomposition> cd;
  std::shared_ptr<const CellDecomposition::WidthOrder> order;
  WorkspacePassage r;
  double reach = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Piece& k = *pieces_[best];
    while (!k.deepest || k.deepest->maxDepth() < depth) {
      const double left =
          opt.maxSeconds - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if ((opt.cancel && opt.cancel->load()) || left <= 0.0 || !deepen(k, opt, left)) break;
    }
    if (!k.deepest) return std::nullopt;
    W = k.set;
    cd = k.deepest;
    if (k.order && k.order->owner == cd->id()) order = k.order;
    r.body = k.body;
    r.link = k.link;
    r.point = k.point;
    reach = k.reach;
  }
  if (!order) {  // made outside the lock, kept if the decomposition is still the deepest
    order = cd->widthOrder([&](const std::vector<double>& x) { return W->clearance(x.data()); });
    std::lock_guard<std::mutex> lock(mutex_);
    if (pieces_[best]->deepest == cd) pieces_[best]->order = order;
  }
  // Narrow places within twice the piece's reach of an end (where the piece
  // at that end may be) are the end's own surroundings: a wall beside the
  // start, the hole a leg starts in.
  const auto at = cd->widestPassage({a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, *order, 2.0 * reach);
  if (!at) return std::nullopt;
  r.at = Eigen::Vector3d((*at)[0], (*at)[1], (*at)[2]);
  r.clearance = W->clearance(at->data());
  // As wide as the piece's reach: the piece turns freely there, no passage.
  if (!(r.clearance < reach)) return std::nullopt;
  r.depth = cd->maxDepth();
  // Samples a tenth of the growth apart, at least 16 and at most 4096: a guide's test.
  const double steps = std::clamp(std::ceil((b - a).norm() / (0.1 * W->growth())), 16.0, 4096.0);
  for (int s = 0; s <= static_cast<int>(steps) && !r.straightBlocked; ++s) {
    const Eigen::Vector3d x = a + (b - a) * (s / steps);
    r.straightBlocked = !(W->clearance(x.data()) > 0.0);
  }
  return r;
}

std::optional<WorkspaceSeparation> findWorkspaceSeparation(std::shared_ptr<const constraints::Constraints> problem,
                                                           const std::vector<double>& start,
                                                           const std::vector<double>& goal,
                                                           const WorkspaceSeparationOptions& opt) {
  return WorkspaceSeparator(std::move(problem)).separate(start, goal, opt);
}

} // namespace canny::planner

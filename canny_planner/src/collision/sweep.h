#pragma once
/// \file
/// \brief (private) The certified sweep both interpolations go through: an
/// adaptive bisection of [0, 1] shared by all pairs, driven by bounds, in
/// increasing s (depth first, left first).
///
/// At a node [a, b] with midpoint m and half-width h the chain is evaluated
/// once, at s = m, in ball arithmetic (ball.h), and every piece gets a motion
/// bound delta = h * V: V bounds the speed |dp/ds| of any point p of the piece
/// over [a, b] (sum over the joints above it of angular rate times the
/// distance from the joint's axis, plus linear rates; SegmentMotion::rates).
/// Every point of the piece at any s in [a, b] is thus within delta of where
/// its material point is at m. A self pair uses the motion relative to the
/// frame of the two bodies' common ancestor: the sum over the joints below it.
/// Per pair still active at the node:
///   * free on [a, b] when the bounding spheres (sphere/box for obstacles)
///     are apart by more than the deltas, or when a plane separates the
///     pieces at m by more than the deltas (the plane last found for the
///     pair first, then a separating-axis search at m over face normals and
///     edge-edge cross products);
///   * colliding on all of [a, b] when a point x lies inside both pieces at
///     m deeper than their deltas (x: centroid of the points of P and Q inside
///     the other, and of the parts of their edges clipped to the other);
///   * otherwise passed to both halves. At width <= leafWidth the pair goes
///     to the caller's leaf test (the exact polynomial step of §2.4 for
///     algebraic segments, the interval wedge test (2.13) for joint-linear
///     ones).
/// Every comparison carries the rounding of its own double evaluation and
/// the radii of the ball poses (see the .cpp), so each decision is proven.

#include <functional>
#include <memory>
#include <vector>

#include "canny_planner/collision/interval_list.h"
#include "canny_planner/collision/path_checker.h"
#include "pair_exact.h"
#include "segment_motion.h"

namespace canny::collision::detail {

/// Primitive id of spans that the sweep itself proved (no single primitive):
/// their contacts are named by evaluating the constraints at a proven point.
inline constexpr std::int64_t kSweepTag = 0xffffffffLL;

/// Static data of the sweep for one Constraints object (built once per checker).
struct SweepModel {
  struct Piece {
    int body = 0;
    const geometry::Polyhedron* shape = nullptr;
    Eigen::Vector3d center;  ///< bounding sphere, body frame
    double radius = 0;
    double norm1 = 0;        ///< max |vertex|_1 (body frame)
    std::vector<Eigen::Vector3d> edgeDirs;  ///< pairwise non-parallel edge directions
    std::vector<int> axisFaces;  ///< faces with pairwise non-parallel normals
    /// (robot joint, distance bound from the joint's origin to any point of the
    /// piece), from the piece's own body up to the root
    std::vector<std::pair<int, double>> lever;
    /// Per lever entry: the body the joint moves and its rotation axis in that
    /// body's frame (through the body's origin); zero for a free rotation
    /// (floating joint), whose lever is the distance from the origin.
    struct Axis {
      int body = 0;
      Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    };
    std::vector<Axis> axes;
    double faceSlack = 0;    ///< bound on |n . v - c| over the faces' vertices (rounding of the model)
  };
  struct Obstacle {
    const geometry::Polyhedron* shape = nullptr;
    constraints::Box3 box;
    double maxAbs = 0;       ///< max |coordinate| of a vertex
    std::vector<Eigen::Vector3d> edgeDirs;
    std::vector<int> axisFaces;
    double faceSlack = 0;
  };
  struct Pair {
    int piece = 0;
    int other = 0;   ///< obstacle index, or robot piece when self
    bool self = false;
    /// Lever entries (from each piece's own body up) that move the pieces
    /// relative to each other: all of the piece's for an obstacle pair; for a
    /// self pair those below the bodies' common ancestor (the joints above it
    /// move both pieces rigidly, which neither the distance of their
    /// bounding spheres nor a separating plane fixed in the ancestor's frame
    /// sees).
    int leversP = 0, leversQ = 0;
  };
  std::vector<Piece> pieces;
  std::vector<Obstacle> obstacles;
  std::vector<Pair> pairs;
  std::vector<PairGeometry> geometry;  ///< per pair, for the leaf tests
  int numBodies = 0;
  const constraints::Constraints* constraints = nullptr;

  explicit SweepModel(const constraints::Constraints& c);
};

struct SweepOptions {
  double leafWidth = 1e-9;
  /// stopAtFirstCollision: parameters probed first (bisection order) with the
  /// constraints' double predicate; a collision it sees is then proven at that
  /// parameter with the sweep's own certificate (the probe only guides).
  int probes = 15;
  long maxNodes = 2000000;  ///< pair x node tests
  bool stopAtFirstCollision = false;
};

/// Truth set of one pair on a finest node [a, b].
using LeafTest = std::function<TruthSet(int pair, double a, double b)>;

/// \brief Result of a sweep: per pair, the truth set of "the pair overlaps"
/// (outer / inner / unresolved); spans proven by the sweep carry kSweepTag.
struct SweepResult {
  std::vector<TruthSet> perPair;
  /// stopAtFirstCollision: a collision was proven at `provenAt`; everything
  /// before `freeUntil` is proven free (freeUntil <= provenAt).
  bool stopped = false;
  double provenAt = 0.0, freeUntil = 0.0;
  int provenPair = -1;
};

/// \brief The sweep's motion bound of a robot piece over [a, b]: no point of
/// the piece is farther than this from where its material point is at
/// s = (a + b) / 2, for any s in [a, b]. With levers >= 0, the bound from the
/// joints of the first `levers` lever entries only: the motion relative to
/// the body above them (a self pair's leversP / leversQ: relative to the
/// common ancestor).
double motionBound(const SweepModel& model, const SegmentMotion& motion, int piece, double a, double b,
                   int levers = -1);

/// \brief Runs the sweep over [0, 1]. `leaf` is called in increasing s per pair.
SweepResult sweep(const SweepModel& model, const SegmentMotion& motion, const SweepOptions& options,
                  const LeafTest& leaf, PathCheckStats& stats);

} // namespace canny::collision::detail

#pragma once
/// \file
/// \brief Exact collision detection along configuration-space segments
/// (thesis §2.4-2.5), and a certified check of what a controller executes
/// (DESIGN.md §6).
///
/// Algebraic segments (Interpolation::Algebraic). Every coordinate of the
/// group's charts moves linearly in s in [0, 1]: tan-half coordinates u, the
/// quaternion of a floating joint (the straight line in R^4 of §2.4, so the
/// constraints are the cubics of (2.31) against fixed obstacles), positions
/// and prismatic displacements. Circle charts (continuous joints, planar
/// rotations) move linearly in the homogeneous half-angle pair (v, u) of
/// (2.45) between the unit vectors of the end angles (short way), which is a
/// tan-half chart about the start angle. The chain is substituted with
/// polynomial scalars (algebra::UPoly<Interval>: coefficients computed in
/// floating point are enclosures), so each primitive predicate of
/// constraints/primitive_forms.h becomes one univariate polynomial in s,
/// obtained by polynomial arithmetic through the A-matrices (never by
/// sampling or fitting). Its roots in [0, 1] are isolated with certified
/// root isolation (algebra/root_isolation.h), and the true-intervals are
/// merged through the wedge AND-OR predicate (2.13) of every pair with the
/// interval lists of interval_list.h in divide-and-conquer order.
/// Pruning (both interpolations): a certified sweep over s (sweep.h in the
/// sources) bisects [0, 1] adaptively for all pairs at once; at each node the
/// chain is evaluated once at the midpoint in ball arithmetic and each piece
/// gets a bound on how far its points move over the node, so a pair is
/// proven free by bounding spheres or a separating plane with a margin above
/// that bound, or proven colliding by a point deep inside both pieces. Only
/// the s-ranges where a pair changes state reach the exact step. Self-collision (§2.5): link-link pairs of
/// the Constraints object use the generalized two-body forms.
///
/// Joint-linear segments (Interpolation::JointLinear) are what controllers
/// execute: joint angles linear in s (floating joints: position linear,
/// rotation by slerp). They are not polynomial in s; they are checked by the
/// same certified sweep down to `jointLinearMinWidth`, where the interval
/// wedge predicate (2.13) over the subinterval (intervals of cos/sin of each
/// joint angle) decides what is left.
///
/// **Which one the planner uses:** every segment the planner returns is
/// executed joint-linearly, so it must pass checkJointValues(...,
/// Interpolation::JointLinear) (or checkPolyline with JointLinear) with
/// `colliding == false && certified == true`. The algebraic check is the
/// thesis' exact method for the roadmap's own straight segments.
///
/// Certification: a report is certified when nothing stayed undecided
/// (root isolation, signs, bisection budget) and every reported collision
/// interval contains a proven collision; an uncertified report is to be
/// treated as possibly colliding. Touching counts as collision (the
/// primitives of (2.3), (2.7) are strict).

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canny_planner/constraints/constraints.h"

namespace canny::collision {

namespace detail {
struct SweepModel;
}

/// Tunable parameters with their ranges (one place, for the node's rosparams).
struct PathCheckOptions {
  /// Algebraic segments: the certified sweep bisects a pair that it cannot
  /// decide by bounds down to s-ranges of width 2^-broadPhaseDepth, which are
  /// then solved exactly (polynomials, root isolation), [0, 20].
  int broadPhaseDepth = 10;
  /// Roots are refined to this width in s, [1e-15, 1e-3].
  double rootWidth = 1e-12;
  /// Joint-linear: subintervals narrower than this stay undecided, [1e-14, 1e-2].
  double jointLinearMinWidth = 1e-9;
  /// Both interpolations: pair x subinterval tests per segment before giving up
  /// (what is left is undecided), [100, 1e8].
  long jointLinearMaxNodes = 2000000;
  /// Root isolation subdivision budget per polynomial, [100, 1e8].
  long maxRootNodes = 200000;
  /// Answer "free or not" only: stop at the first proven collision (in
  /// increasing s). The report then holds one interval [first, 1] where
  /// `first` is a lower bound of the first contact (everything before it is
  /// proven free) and the rest of the segment is not examined; its contact
  /// carries the proven colliding point as `s`. The s-range is explored
  /// breadth first (coarse midpoints first), so a collision anywhere is
  /// found early.
  bool stopAtFirstCollision = false;
};

enum class Interpolation { Algebraic, JointLinear };

/// Contact types of §2.2; Static: a root-body piece overlapping an obstacle
/// (independent of the configuration).
enum class ContactType { A, B, C, Static };
const char* contactTypeName(ContactType t);

/// \brief Where a collision interval starts (figure 2.3).
struct Contact {
  double s = 0.0;
  ContactType type = ContactType::A;
  std::string link;      ///< robot link of the first piece
  std::string obstacle;  ///< obstacle id, or the second link for self-collision
  bool selfCollision = false;
  int featureRobot = -1; ///< A: face, B: vertex, C: edge of the robot piece
  int featureOther = -1; ///< A: vertex, B: face, C: edge of the other piece
  std::string features;  ///< human-readable, e.g. "type A face 2 of ..., vertex 5 of ..."
};

struct PathCheckStats {
  long pairsConsidered = 0;     ///< pair x sweep node tests
  long pairsExact = 0;          ///< pair runs solved with polynomials
  long literalsByInterval = 0;  ///< primitives decided by an enclosure
  long literalsByPolynomial = 0;///< primitives solved as polynomials
  long nodes = 0;               ///< s-subintervals visited
};

/// \brief The report of one segment (figure 2.3).
struct SegmentReport {
  bool colliding = false;
  bool certified = true;
  std::optional<double> firstContact;
  /// Collision intervals in s (closed, sorted, disjoint; points are grazing contacts).
  std::vector<std::pair<double, double>> intervals;
  /// One per interval, at its start.
  std::vector<Contact> contacts;
  /// Pieces of s that could not be decided (inside `intervals`).
  std::vector<std::pair<double, double>> undecided;
  PathCheckStats stats;
};

/// \brief Exact path checker over a built Constraints object. Immutable and
/// thread-safe; every check allocates its own scratch space.
class PathChecker {
public:
  explicit PathChecker(std::shared_ptr<const constraints::Constraints> constraints,
                       const PathCheckOptions& options = {});

  const constraints::Constraints& constraints() const { return *constraints_; }

  /// \brief Algebraic segment between two coordinate vectors (dimension() each).
  /// \throws canny::Error for a wrong size or a non-finite entry (naming it).
  SegmentReport checkCoordinates(const std::vector<double>& c0, const std::vector<double>& c1) const;

  /// \brief Segment between joint values (group order, radians/metres).
  /// \throws canny::Error for a wrong count, NaN, a value outside the limits.
  SegmentReport checkJointValues(const std::vector<double>& q0, const std::vector<double>& q1,
                                 Interpolation interpolation) const;

  /// \brief Every segment of a polyline of joint values (>= 2 waypoints).
  std::vector<SegmentReport> checkPolyline(const std::vector<std::vector<double>>& waypoints,
                                           Interpolation interpolation) const;
  /// \brief Every segment of a polyline of coordinates (algebraic segments).
  std::vector<SegmentReport> checkCoordinatePolyline(const std::vector<std::vector<double>>& waypoints) const;
  /// \brief The planner's question about a segment between joint values: is
  /// it certified free? `!colliding && certified` of checkJointValues(),
  /// always taken as with `stopAtFirstCollision` (whatever the options say):
  /// a colliding segment ends at its first proven collision. True only when
  /// the segment is proven free; on a hard segment it may be undecided
  /// (false) where a full report decides, or the other way round (the two
  /// modes visit the s-range in different orders).
  bool certifiedFree(const std::vector<double>& q0, const std::vector<double>& q1, Interpolation interpolation) const;
  /// \brief certifiedFree() for the algebraic segment between two coordinate vectors.
  bool certifiedFreeCoordinates(const std::vector<double>& c0, const std::vector<double>& c1) const;

private:
  SegmentReport checkJointLinear(const std::vector<double>& q0, const std::vector<double>& q1,
                                 const PathCheckOptions& options) const;
  SegmentReport checkCoordinates(const std::vector<double>& c0, const std::vector<double>& c1,
                                 const PathCheckOptions& options) const;
  SegmentReport checkJointValues(const std::vector<double>& q0, const std::vector<double>& q1,
                                 Interpolation interpolation, const PathCheckOptions& options) const;

  std::shared_ptr<const constraints::Constraints> constraints_;
  PathCheckOptions options_;
  std::shared_ptr<const detail::SweepModel> model_;  ///< static data of the sweep
};

} // namespace canny::collision

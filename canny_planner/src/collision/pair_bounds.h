#pragma once
/// \file
/// \brief (private) Interval placement of pieces over an s-range and the
/// certified tests the path checker bisects with: bounding volumes apart,
/// a separating face plane, and the three-valued wedge predicate (2.13).

#include <vector>

#include "canny_planner/constraints/constraints.h"
#include "segment_motion.h"

namespace canny::collision::detail {

/// Vertex positions, face normals / offsets, edge directions enclosed over an s-range.
struct IntervalPiece {
  const geometry::Polyhedron* shape = nullptr;
  std::vector<cspace::Vec3<Interval>> vertices, normals, directions;
  std::vector<Interval> offsets;
  Interval lo[3], hi[3];  ///< bounding box of the vertex enclosures (as intervals of bounds)
  void place(const geometry::Polyhedron& body, const HTI& X);
};

/// Kleene truth values: and = min, or = max, not = 2 - v.
enum Truth : int { kFalse = 0, kUnknown = 1, kTrue = 2 };

/// Bounding sphere of a robot piece (body frame center, radius) against an
/// axis-aligned box or another sphere, with the body poses enclosed:
/// true if certainly apart.
bool sphereBoxApart(const Eigen::Vector3d& c, double r, const HTI& X, const constraints::Box3& box);
bool spheresApart(const Eigen::Vector3d& c1, double r1, const HTI& X1, const Eigen::Vector3d& c2, double r2,
                  const HTI& X2);

/// True if some face plane of one piece has every vertex of the other
/// certainly strictly outside (a proof of separation for convex pieces).
bool separatedByFace(const IntervalPiece& P, const IntervalPiece& Q);

/// Three-valued overlap of two convex pieces by (2.13) with primitive enclosures.
Truth wedgeOverlap(const IntervalPiece& P, const IntervalPiece& Q);

/// Truth of "value > 0" for an enclosure.
inline Truth positive(const Interval& v) {
  if (v.certainlyPositive()) return kTrue;
  if (v.certainlyNonPositive()) return kFalse;
  return kUnknown;
}

} // namespace canny::collision::detail

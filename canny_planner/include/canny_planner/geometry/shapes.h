#pragma once
/// \file
/// \brief Primitive solids as polyhedra. A box is exact; a cylinder and a
/// sphere are *circumscribed* (every face plane touches or lies outside the
/// true solid) and carry `conservative = true`, so a collision-free answer
/// against them is also collision-free against the true solid.

#include <string>

#include <Eigen/Core>

#include "canny_planner/geometry/polyhedron.h"

namespace canny::geometry {

/// Default facet counts of the circumscribed primitives.
namespace magic {
inline constexpr int kCylinderFacets = 16;
inline constexpr int kSphereSegments = 16; ///< around the z axis
inline constexpr int kSphereRings = 8;     ///< pole to pole
/// Relative outward margin added to circumscribed shapes so that rounding
/// cannot leave a point of the true solid outside a face plane.
inline constexpr double kCircumscribeMargin = 1e-12;
} // namespace magic

/// \brief Box with edge lengths `size` (x, y, z), centred at the origin. Exact.
/// \throws canny::Error if a size is not positive and finite (names `name` and the axis).
Polyhedron makeBox(const Eigen::Vector3d& size, const std::string& name = "box");

/// \brief Right prism circumscribed about the cylinder of the given radius and
/// length, axis z, centred at the origin (as a URDF <cylinder>): a regular
/// `facets`-gon of inradius `radius`. Volume ratio to the true cylinder:
/// (facets / pi) tan(pi / facets).
/// \throws canny::Error for non-positive sizes or facets < 3.
Polyhedron makeCylinder(double radius, double length, int facets = magic::kCylinderFacets,
                        const std::string& name = "cylinder");

/// \brief Convex polyhedron circumscribed about the sphere of the given radius
/// centred at the origin: a latitude/longitude polyhedron (quads between
/// rings, triangles at the poles) scaled until its smallest face-plane
/// distance from the centre equals the radius.
/// \throws canny::Error for a non-positive radius, segments < 3 or rings < 2.
Polyhedron makeSphere(double radius, int segments = magic::kSphereSegments,
                      int rings = magic::kSphereRings, const std::string& name = "sphere");

} // namespace canny::geometry

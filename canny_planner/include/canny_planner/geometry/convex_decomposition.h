#pragma once
/// \file
/// \brief Exact convex decomposition of a non-convex closed polyhedron (thesis
/// §2.1 needs convex pieces for the conjunctive predicate; a convex hull would
/// fill the cavities of a mesh and turn a solvable problem into a false "no path").

#include <vector>

#include "canny_planner/geometry/polyhedron.h"

namespace canny::geometry {

/// \brief Splits a closed, consistently oriented polyhedron into convex pieces
/// whose union is its solid. The solid is built as a Nef polyhedron in exact
/// rational arithmetic from the (exactly representable) double vertices, cut
/// by CGAL's convex_decomposition_3 along its reflex edges, and every convex
/// part is returned as the hull of its vertices rounded to double (each
/// coordinate within half an ulp of the exact one: the union matches the solid
/// to rounding). Parts are named "<name>/part<k>" and keep `conservative`.
/// A convex input is returned as it is.
/// \throws canny::Error naming the body when its faces do not bound a solid.
std::vector<Polyhedron> convexDecomposition(const Polyhedron& body);

} // namespace canny::geometry

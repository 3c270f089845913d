#pragma once
/// \file
/// \brief The disjunctive overlap predicate of thesis §2.1.1, (2.1)-(2.8),
/// for arbitrary (convex or not) polyhedra with convex faces, evaluated with
/// certified primitive signs.
///
/// O(P, Q) = inside(p_P, Q) or inside(p_Q, P) or some edge of P pierces a
/// face of Q or some edge of Q pierces a face of P (Lemma 2.1.1). A pierce
/// is (2.4)-(2.6): the edge's endpoints lie strictly on opposite sides of
/// the face plane and the crossing lies strictly inside the face, decided by
/// the type C signs (2.7) against the face's ccw boundary edges. Containment
/// uses (2.2) for a convex container and, for a non-convex one, ray parity
/// (2.8) over seven fixed generic rays with a four-of-seven consensus.
///
/// Every primitive sign is computed in interval arithmetic from the placed
/// features, so a sign that rounding cannot decide makes the affected test
/// undecided; the predicate is Proven (overlap), Refuted (apart) or
/// Undecided (a degenerate placement: touching, or features coplanar).
/// The reference points p_P, p_Q are the vertex centroids for convex pieces
/// (interior points, so fewer degenerate placements than a vertex) and the
/// first vertex otherwise.

#include "canny_planner/algebra/certainty.h"
#include "canny_planner/constraints/wedge_form.h"

namespace canny::constraints {

/// \brief Overlap of two placed polyhedra (same frame). Proven = overlap.
Certainty overlapDisjunctive(const PlacedPiece& P, const PlacedPiece& Q);

/// \brief Point containment: Proven inside, Refuted outside, Undecided.
Certainty pointInside(const Eigen::Vector3d& p, const PlacedPiece& Q);

} // namespace canny::constraints

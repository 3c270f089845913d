#pragma once
/// \file
/// \brief The conjunctive (wedge) overlap predicate of thesis §2.1.2,
/// (2.9)-(2.13), evaluated as the min-max tree of (5.3) on two convex
/// polyhedra placed in a common frame.
///
/// For convex P and Q, non-overlap is (2.9): some wedge (of an edge of P or
/// of Q) has every edge of the other polyhedron outside it. Each
/// edge-outside-wedge test is (2.12), a conjunction of four disjunctions of
/// primitives; with min for AND and max for OR:
///
///   F(wedge e, edge g) = min( max(A_HL, A_HR), max(A_TL, A_TR),
///                             max(A_HL, A_TR, -C), max(A_HR, A_TL, C) )
///   wedge value w_e   = min over edges g of F(e, g)
///   pair value        = max over wedges e of w_e      (> 0: apart, < 0: overlap)
///
/// A_XY = n_Y . X - c_Y is the signed distance (m) of vertex X (head H = v1
/// or tail T = v0 of g) from the plane of face Y (L = geometry::Edge's
/// leftFace, R = rightFace of e), the type A / B primitive (2.3). With this
/// orientation of L and R the thesis's C+ is our -C (checked against a
/// separating-axis oracle in the tests). C is the type C
/// primitive (2.7): (q_g - q_e) . (d_e x d_g) for unit edge directions,
/// i.e. a distance times the sine of the edge angle (left unnormalized, as
/// §5.1 recommends). C is shared by the wedge of e against g and the wedge
/// of g against e.

#include <vector>

#include <Eigen/Core>

#include "canny_planner/geometry/polyhedron.h"

namespace canny::constraints {

/// Kinds of primitive (thesis §2.2). A: face of the first piece (the robot
/// link), vertex of the second (thesis (2.22)); B: vertex of the first, face
/// of the second ((2.23)); C: edge of each ((2.7), (2.26)).
enum class PrimitiveType { A, B, C };
const char* primitiveTypeName(PrimitiveType t);

/// \brief One primitive of a pair: for A `face` of P and `vertex` of Q; for
/// B `vertex` of P and `face` of Q; for C `edgeP` and `edgeQ`. `sign` is -1
/// where the tree uses -C.
struct PrimitiveRef {
  PrimitiveType type = PrimitiveType::A;
  int a = -1; ///< A: face of P; B: vertex of P; C: edge of P
  int b = -1; ///< A: vertex of Q; B: face of Q; C: edge of Q
  int sign = 1;
};

/// \brief Features of a polyhedron placed in the common frame.
struct PlacedPiece {
  const geometry::Polyhedron* shape = nullptr; ///< topology (edges, faces)
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  Eigen::Vector3d lo, hi; ///< axis-aligned bounds of the placed vertices
  Eigen::Matrix3d rotation; ///< R of the placement
  void place(const geometry::Polyhedron& body, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
  /// Edge e's direction in the common frame, R d, turned when first asked
  /// for: the type C primitives that read them are computed only where a
  /// wedge needs them, so most placements turn none. Not for use by two
  /// threads at once (a piece belongs to one workspace).
  const Eigen::Vector3d& direction(int e) const {
    if (!turned_[e]) {
      directions_[e] = rotation * shape->edges[e].direction;
      turned_[e] = 1;
    }
    return directions_[e];
  }

private:
  mutable std::vector<Eigen::Vector3d> directions_;
  mutable std::vector<char> turned_;
};

/// \brief Scratch tables of one pair evaluation (A values of both kinds).
struct WedgeWorkspace {
  std::vector<double> aQP; ///< vertex of Q vs face of P, [v * nFacesP + f]
  std::vector<double> aPQ; ///< vertex of P vs face of Q, [v * nFacesQ + f]
  /// pairSeparated()'s lazily filled A values, face-major ([f * nVerticesQ + v]
  /// and [f * nVerticesP + v]), with flags for the entries computed so far.
  std::vector<double> lazyQP, lazyPQ;
  std::vector<char> knownQP, knownPQ;
  int killer = 0; ///< edge that last showed a wedge non-positive (scan starts there)
  /// Values with type C primitives normalized (normalizedTypeC(), thesis
  /// §5.1; ConstraintsOptions::normalizeTypeC). Signs, and so
  /// pairSeparated(), do not depend on it.
  bool normalizeC = false;
};

/// Number of leaves (wedges) of a pair: edges of P plus edges of Q.
inline int numWedges(const geometry::Polyhedron& P, const geometry::Polyhedron& Q) {
  return static_cast<int>(P.edges.size() + Q.edges.size());
}

/// \brief Fills the A tables of the pair.
void fillVertexFaceTables(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws);

/// \brief Value of wedge `leaf` (0 .. E_P-1: edges of P, then edges of Q),
/// with the primitive that decides it ((5.4) restricted to the leaf) in
/// `critical` when non-null. Tables must be filled.
double wedgeValue(const PlacedPiece& P, const PlacedPiece& Q, const WedgeWorkspace& ws, int leaf,
                  PrimitiveRef* critical = nullptr);

/// \brief Pair value max over wedges; `bestLeaf` receives the arg max.
double pairValue(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, int* bestLeaf = nullptr);

/// \brief pairValue() when it is below `ceiling`; otherwise some value at or
/// above `ceiling` and at most pairValue() (the wedge of leaf `*hint`, tried
/// first: the pair value is the maximum over the wedges). `*hint` (a leaf,
/// or -1) becomes the arg max whenever the whole maximum is taken. The
/// tables of `ws` are left partly filled.
double pairValueBelow(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, double ceiling, int* hint);

/// \brief Sign-only test with early exits: true iff pairValue() > 0.
///
/// A face of one piece with every vertex of the other strictly outside makes
/// each wedge of its edges positive; otherwise wedges are tried in turn, each
/// abandoned at the first edge whose F of (2.12) is <= 0. A values are
/// computed only when a test reads them, with the same expression as
/// fillVertexFaceTables(), so the answer is the sign of pairValue() exactly.
/// \param[in,out] hint when non-null: a witness of an earlier call (face of P
///   0 .. F_P-1, face of Q F_P .. F_P+F_Q-1, wedge F_P+F_Q+leaf, -1 none) tried
///   first; receives the witness found. Any value is safe; it only orders work.
/// Leaves aQP / aPQ unspecified.
bool pairSeparated(const PlacedPiece& P, const PlacedPiece& Q, WedgeWorkspace& ws, int* hint = nullptr);
/// \brief pairSeparated() with Q taken as placed in its own frame (a static
/// obstacle piece stored in the common frame), without copying it.
bool pairSeparated(const PlacedPiece& P, const geometry::Polyhedron& Q, WedgeWorkspace& ws, int* hint = nullptr);

/// \brief Type C value of edges eP of P and eQ of Q; divided by the sine of
/// the edges' angle when `normalized` (normalizedTypeC()).
double typeC(const PlacedPiece& P, int eP, const PlacedPiece& Q, int eQ, bool normalized = false);

} // namespace canny::constraints

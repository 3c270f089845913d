#pragma once
/// \file
/// \brief (private) The exact step of §2.4 for one pair on one s-range:
/// primitives as polynomials in s, certified roots, truth sets merged
/// through the wedge predicate (2.13).

#include <cstdint>

#include "canny_planner/collision/interval_list.h"
#include "canny_planner/collision/path_checker.h"
#include "pair_bounds.h"

namespace canny::collision::detail {

/// One pair of the Constraints object, resolved to shapes and bodies.
struct PairGeometry {
  const geometry::Polyhedron* P = nullptr;
  const geometry::Polyhedron* Q = nullptr;
  int bodyP = 0, bodyQ = -1;  ///< bodyQ = -1: a fixed obstacle (identity pose)
  Eigen::Vector3d centerP, centerQ;
  double radiusP = 0, radiusQ = 0;
  constraints::Box3 boxQ;
  bool self = false;
};

std::vector<PairGeometry> pairGeometries(const constraints::Constraints& c);

/// Primitive id within a pair (A, then B, then C) and back.
std::int64_t primitiveId(const PairGeometry& g, const constraints::PrimitiveRef& r);
constraints::PrimitiveRef primitiveOf(const PairGeometry& g, std::int64_t id);
inline std::int64_t makeTag(int pair, std::int64_t id) { return (static_cast<std::int64_t>(pair) << 32) | id; }
inline int tagPair(std::int64_t tag) { return static_cast<int>(tag >> 32); }
inline std::int64_t tagPrimitive(std::int64_t tag) { return tag & 0xffffffffLL; }

/// \brief The truth set of "the pair overlaps" on [a, b] (the pair is
/// certified apart outside the ranges the broad phase hands in).
TruthSet exactPairOverlap(int pairIndex, const PairGeometry& g, const std::vector<HTP>& X, double a, double b,
                          const PathCheckOptions& options, PathCheckStats& stats);

/// Root enclosures are first refined to this width; reported ends to options.rootWidth.
inline constexpr double kCoarseRootWidth = 1e-7;

/// \brief Narrows a reported interval end s (lower or upper) that came from
/// a root of `primitive`: the root in [s, s + 2 kCoarseRootWidth] (lower) or
/// [s - 2 kCoarseRootWidth, s] (upper) refined to options.rootWidth; s itself
/// when no single root is certified there.
double refineEndpoint(const PairGeometry& g, const std::vector<HTP>& X, std::int64_t primitive, double s, bool lower,
                      const PathCheckOptions& options);

/// \brief Truth sets {p <= 0} and {p >= 0} on [a, b] from certified root isolation.
void signSets(const PolyI& p, double a, double b, std::int64_t tag, const PathCheckOptions& options,
              TruthSet& le, TruthSet& ge);

} // namespace canny::collision::detail

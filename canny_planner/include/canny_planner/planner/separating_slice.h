#pragma once
/// \file
/// \brief A certificate that no path joins two configurations: a coordinate
/// hyperplane x_i = c, strictly between them in coordinate i, that lies
/// entirely inside the configuration obstacle.
///
/// On a space without equality constraints the coordinates range over a box
/// and every path from x_i < c to x_i > c meets x_i = c (intermediate
/// values), for every axis but a periodic one (MinMaxSet::periodic: a path
/// may go round through the seam), which is never tried. If rho < 0 on the whole slice {x in box, x_i = c}, no free path
/// crosses it, so start and goal lie in different components of free space.
/// The slice is proven blocked by bisecting it (the other d - 1 coordinates)
/// into boxes, each with some group whose every leaf has an upper bound
/// below 0 (the classification of the certified cell decomposition, on a
/// box that is thin in x_i; a box passes its undecided pairs to its halves).
/// A free point found on the slice ends the attempt at once. Candidate
/// values c are dyadic points of [start_i, goal_i], coarse first, for every
/// coordinate; each is sampled on a lattice first (a free sample refutes it,
/// the others are ordered deepest in the obstacle first), then the
/// candidates are tried dovetailed, each later try of one doubling its box
/// allowance, so that no candidate refuted only deep in its subdivision holds
/// up the one that is blocked.
///
/// This complements the roadmap and the cell decomposition: a thin wall of
/// C-obstacle (a link that cannot pass an obstacle beside the base) separates
/// free space long before either resolves everything around it.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "canny_planner/constraints/min_max_set.h"

namespace canny::planner {

struct SliceSearchOptions {
  int levels = 6;          ///< dyadic levels of candidate values per coordinate (2^levels - 1 values) [1, 12]
  int maxDepth = 12;       ///< bisections of one slice box at most [0, 30]
  long maxBoxes = 20000;   ///< box classifications over the whole search [1, 1e8]
  /// Wall-clock cap of the whole search (s): spent, the search stops without
  /// a certificate. Only whether one is found can depend on it, never its
  /// truth [0.001, 3600].
  double maxSeconds = 0.1;
  const std::atomic<bool>* cancel = nullptr;
};

struct SeparatingSlice {
  int axis = -1;      ///< coordinate index
  double value = 0.0; ///< c, in the set's coordinates
  long boxes = 0;     ///< boxes of the slice proven blocked
};

/// \brief Whether the slice x_axis = c of `set` is proven inside the obstacle
/// (rho < 0 everywhere on it). Spends at most `budget` boxes (decremented);
/// false when a free point is found, the depth or budget runs out, or on cancel.
bool sliceBlocked(const constraints::MinMaxSet& set, int axis, double c, const SliceSearchOptions& opt,
                  long& budget, long* boxes = nullptr);

/// \brief A certified separating slice between start and goal (coordinates of
/// `set`), or nothing. Nothing also when the set has equality constraints
/// (circle or quaternion charts: a coordinate hyperplane need not separate).
std::optional<SeparatingSlice> findSeparatingSlice(const constraints::MinMaxSet& set,
                                                   const std::vector<double>& start,
                                                   const std::vector<double>& goal,
                                                   const SliceSearchOptions& opt = {});

} // namespace canny::planner

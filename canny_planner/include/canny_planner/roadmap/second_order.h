#pragma once
/// \file
/// \brief Optional second-order enclosures for a MinMaxSet.
///
/// The silhouette Σ(π12|U) of a surface stratum is cut out by first partial
/// derivatives of its leaves (§4.4), so a Krawczyk proof of an event on it needs
/// an enclosure of the leaves' Hessians over a box. constraints::MinMaxSet only
/// promises point Hessians; a set that can also bound them implements this
/// interface next to MinMaxSet. The roadmap finds it with dynamic_cast; without
/// it, events that need it are located numerically and reported Undecided.

#include "canny_planner/algebra/interval.h"

namespace canny::roadmap {

class HessianBounds {
public:
  virtual ~HessianBounds() = default;
  /// Certified enclosure of the Hessian of leaf (group, leaf) over box
  /// (dimension() intervals) into hess, row-major dimension() x dimension().
  virtual void hessianBound(int group, int leaf, const algebra::Interval* box,
                            algebra::Interval* hess) const = 0;
};

} // namespace canny::roadmap

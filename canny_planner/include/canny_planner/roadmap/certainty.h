#pragma once
/// \file
/// \brief Three-valued results of certified decisions (DESIGN.md §4): the
/// roadmap uses canny::Certainty of algebra/certainty.h; LeafId names a leaf.

#include "canny_planner/algebra/certainty.h"

namespace canny::roadmap {

using ::canny::Certainty;
using ::canny::toString;

/// A leaf of the min-max tree: (group, leaf).
struct LeafId {
  int group = -1;
  int leaf = -1;
  bool valid() const { return group >= 0; }
  friend bool operator==(const LeafId& a, const LeafId& b) { return a.group == b.group && a.leaf == b.leaf; }
  friend bool operator!=(const LeafId& a, const LeafId& b) { return !(a == b); }
  friend bool operator<(const LeafId& a, const LeafId& b) {
    return a.group < b.group || (a.group == b.group && a.leaf < b.leaf);
  }
};

} // namespace canny::roadmap

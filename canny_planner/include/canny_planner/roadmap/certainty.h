#pragma once
/// \file
/// \brief Three-valued results of certified decisions (DESIGN.md §4).

#include <string>

namespace canny::roadmap {

enum class Certainty { Proven, Refuted, Undecided };

inline const char* toString(Certainty c) {
  return c == Certainty::Proven ? "proven" : (c == Certainty::Refuted ? "refuted" : "undecided");
}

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

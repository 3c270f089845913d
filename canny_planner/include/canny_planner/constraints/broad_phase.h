#pragma once
/// \file
/// \brief Broad phase: a static bounding-volume tree (axis-aligned boxes,
/// median split) over the obstacle pieces, so a query costs O(log n + k)
/// for k nearby pieces instead of O(n).

#include <vector>

#include <Eigen/Core>

namespace canny::constraints {

/// \brief An axis-aligned box.
struct Box3 {
  Eigen::Vector3d lo, hi;
  bool overlaps(const Box3& o) const {
    return (lo.array() <= o.hi.array()).all() && (o.lo.array() <= hi.array()).all();
  }
};

/// \brief Static AABB tree. Immutable after construction; queries are const
/// and thread-safe.
class AabbTree {
public:
  AabbTree() = default;
  explicit AabbTree(const std::vector<Box3>& boxes);
  /// Appends to `out` the indices of every box that overlaps `query`.
  void query(const Box3& query, std::vector<int>& out) const;
  int size() const { return static_cast<int>(boxes_.size()); }

private:
  struct Node {
    Box3 box;
    int left = -1, right = -1; ///< children, or -1 for a leaf
    int first = 0, count = 0;  ///< leaf range in order_
  };
  int build(int first, int count);
  std::vector<Box3> boxes_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

} // namespace canny::constraints

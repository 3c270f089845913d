#include "canny_planner/constraints/broad_phase.h"

#include <algorithm>

namespace canny::constraints {
namespace {
constexpr int kLeafSize = 4;
}

AabbTree::AabbTree(const std::vector<Box3>& boxes) : boxes_(boxes) {
  order_.resize(boxes_.size());
  for (size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  if (!boxes_.empty()) build(0, static_cast<int>(boxes_.size()));
}

int AabbTree::build(int first, int count) {
  Node n;
  n.box = boxes_[order_[first]];
  for (int i = first + 1; i < first + count; ++i) {
    n.box.lo = n.box.lo.cwiseMin(boxes_[order_[i]].lo);
    n.box.hi = n.box.hi.cwiseMax(boxes_[order_[i]].hi);
  }
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(n);
  if (count <= kLeafSize) {
    nodes_[id].first = first;
    nodes_[id].count = count;
    return id;
  }
  int axis = 0;
  (n.box.hi - n.box.lo).maxCoeff(&axis);
  auto begin = order_.begin() + first;
  std::nth_element(begin, begin + count / 2, begin + count, [&](int a, int b) {
    return boxes_[a].lo[axis] + boxes_[a].hi[axis] < boxes_[b].lo[axis] + boxes_[b].hi[axis];
  });
  const int l = build(first, count / 2);
  const int r = build(first + count / 2, count - count / 2);
  nodes_[id].left = l;
  nodes_[id].right = r;
  return id;
}

void AabbTree::query(const Box3& q, std::vector<int>& out) const {
  if (nodes_.empty()) return;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!n.box.overlaps(q)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i)
        if (boxes_[order_[i]].overlaps(q)) out.push_back(order_[i]);
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
}

} // namespace canny::constraints

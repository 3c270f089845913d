#include <gtest/gtest.h>

#include "canny_planner/collision/interval_list.h"

namespace canny::collision {
namespace {

IntervalList L(std::initializer_list<std::pair<double, double>> v) {
  IntervalList r;
  for (auto [a, b] : v) r.push_back({a, b, 1, 2});
  return r;
}

bool same(const IntervalList& a, std::initializer_list<std::pair<double, double>> v) {
  if (a.size() != v.size()) return false;
  size_t k = 0;
  for (auto [lo, hi] : v) {
    if (a[k].lo != lo || a[k].hi != hi) return false;
    ++k;
  }
  return true;
}

TEST(IntervalList, IntersectAsInTheThesis) {
  EXPECT_TRUE(same(intersectLists(L({{0, 0.3}, {0.5, 0.9}}), L({{0.2, 0.6}, {0.8, 1}})),
                   {{0.2, 0.3}, {0.5, 0.6}, {0.8, 0.9}}));
  EXPECT_TRUE(same(intersectLists(L({{0, 0.5}}), L({{0.5, 1}})), {{0.5, 0.5}}));  // touching -> point
  EXPECT_TRUE(intersectLists(L({{0, 0.4}}), L({{0.5, 1}})).empty());
}

TEST(IntervalList, UnionCoalesces) {
  EXPECT_TRUE(same(uniteLists(L({{0, 0.3}, {0.7, 0.8}}), L({{0.3, 0.5}, {0.9, 1}})), {{0, 0.5}, {0.7, 0.8}, {0.9, 1}}));
}

TEST(IntervalList, SubtractKeepsClosedRemainders) {
  EXPECT_TRUE(same(subtractInteriors(L({{0, 1}}), L({{0.2, 0.4}})), {{0, 0.2}, {0.4, 1}}));
  EXPECT_TRUE(same(subtractInteriors(L({{0.2, 0.4}}), L({{0, 1}})), {}));
}

TEST(TruthSet, KleeneMergesAndDivideAndConquer) {
  TruthSet a = TruthSet::full(0, 0.6, 7), b = TruthSet::full(0.4, 1, 8);
  b.unresolved = L({{0.4, 0.45}});
  const TruthSet x = andSets(a, b);
  EXPECT_TRUE(same(x.outer, {{0.4, 0.6}}));
  EXPECT_TRUE(same(x.unresolved, {{0.4, 0.45}}));
  EXPECT_EQ(x.outer[0].tagLo, 8);  // the later start decides the AND
  const TruthSet y = orSets(TruthSet::full(0, 1, 1), b);
  EXPECT_TRUE(y.unresolved.empty());  // masked by a proven-true operand
  std::vector<TruthSet> many;
  for (int k = 0; k < 9; ++k) many.push_back(TruthSet::full(0.1 * k, 0.1 * k + 0.05, k));
  EXPECT_EQ(orAll(many).outer.size(), 9u);
  EXPECT_TRUE(andAll(many).outer.empty());
}

} // namespace
} // namespace canny::collision

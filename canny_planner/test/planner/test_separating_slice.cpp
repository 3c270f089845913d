// Separating slices: a coordinate hyperplane of C-obstacle between start and
// goal certifies that no path exists. Oracles: a brute-force flood fill of the
// 2R arm's joint grid (a slice is found only between different components),
// and dense sampling of every certified slice (each sample in collision).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/planner/separating_slice.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

using namespace fixtures;

/// Every one of `samples` random points of the slice is in collision (exact evaluation).
void expectSliceInCollision(const constraints::Constraints& P, const SeparatingSlice& cut, int samples) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  const auto& box = P.box();
  int inCollision = 0;
  for (int s = 0; s < samples; ++s) {
    std::vector<double> x(P.dimension());
    for (int i = 0; i < P.dimension(); ++i) x[i] = box[i].lo() + box[i].width() * U(rng);
    x[cut.axis] = cut.value;
    inCollision += !P.evaluate(x).free;
  }
  EXPECT_EQ(inCollision, samples) << "slice at coordinate " << cut.axis << " = " << cut.value;
}

// Brute-force components of the 2R trap on a 160 x 160 grid of joint values;
// for random pairs of free grid points a slice is certified only when the
// flood fill puts them in different components, and it is found for pairs on
// either side of the east box.
TEST(SeparatingSlice, Trapped2rOnlyBetweenFloodFillComponents) {
  auto P = trap2r();
  auto set = roadmapSet(P);
  ASSERT_TRUE(constraints::PrismForm::applies(*P));
  const int n = 160;
  const Grid g = floodFill(*P, {-3.0, -2.9}, {3.0, 2.9}, n);
  ASSERT_EQ(g.components, 2);
  const auto& label = g.label;
  const auto& q = g.joints;
  auto freeCell = [&](int k) { return label[k] >= 0; };

  std::mt19937 rng(17);
  std::uniform_int_distribution<int> C(0, n * n - 1);
  int apart = 0, found = 0, together = 0;
  for (int it = 0; it < 60; ++it) {
    int a = C(rng), b = C(rng);
    while (!freeCell(a)) a = C(rng);
    while (!freeCell(b)) b = C(rng);
    const auto xa = P->space().toCoordinates(q[a]), xb = P->space().toCoordinates(q[b]);
    SliceSearchOptions generous;  // the outcome must not depend on the machine's speed
    generous.maxSeconds = 60;
    const auto cut = findSeparatingSlice(*set, xa, xb, generous);
    if (label[a] == label[b]) {
      EXPECT_FALSE(cut.has_value()) << "slice certified between points of one component";
      ++together;
    } else {
      ++apart;
      if (cut) {
        ++found;
        EXPECT_EQ(cut->axis, 0);
        expectSliceInCollision(*P, *cut, 400);
      }
    }
  }
  EXPECT_GT(together, 10);
  EXPECT_GT(apart, 10);
  EXPECT_EQ(found, apart);  // the east box blocks joint1 near 0 for every joint2
}

// The default robot among six_obstacles.yaml: the walls beside the base split
// joint1; the planner answers the former demo infeasible query with a certified
// NO_PATH_EXISTS from the cell decomposition (too coarse to separate the
// rooms itself) and the slice, and still finds the feasible one.
TEST(SeparatingSlice, DefaultArmDemoQueriesThroughThePlanner) {
  auto P = loadProblem("default_arm.urdf", "six_obstacles.yaml");
  RoadmapServiceOptions o;
  o.planner = "cells";
  o.cacheDir.clear();
  const RoadmapHandle h = obtainRoadmap(P, o);
  ASSERT_TRUE(h.set);
  collision::PathChecker checker(P);
  PlanOptions po;
  po.sliceSearchSeconds = 60;  // the outcome must not depend on the machine's speed
  const PlanResult none = plan(*P, h, checker, {1.2, 0.3, -0.4}, {-1.57, 0.0, 0.0}, po);
  EXPECT_EQ(none.status, PlanStatus::NoPathExists) << none.message;
  EXPECT_TRUE(none.certified);
  EXPECT_NE(none.message.find("joint1"), std::string::npos) << none.message;
  const auto cut = findSeparatingSlice(*h.set, P->space().toCoordinates({1.2, 0.3, -0.4}),
                                       P->space().toCoordinates({-1.57, 0.0, 0.0}));
  ASSERT_TRUE(cut.has_value());
  EXPECT_EQ(cut->axis, 0);
  expectSliceInCollision(*P, *cut, 5000);

  // Same room: no certificate, and the planner finds a certified path.
  EXPECT_FALSE(findSeparatingSlice(*h.set, P->space().toCoordinates({1.2, 0.3, -0.4}),
                                   P->space().toCoordinates({0.8, 0.6, -0.6}))
                   .has_value());
  const PlanResult path = plan(*P, h, checker, {1.2, 0.3, -0.4}, {0.8, 0.6, -0.6});
  EXPECT_EQ(path.status, PlanStatus::Success) << path.message;
  EXPECT_TRUE(path.certified);
}

// The Puma among boxes (the benchmark scene): across the base column that
// splits joint2, a slice is found within the default box budget (candidates
// sampled first, then tried dovetailed) and every dense sample of it is in
// collision; the same search between two configurations a free joint-linear
// segment joins finds none. rhoAt, which the sampling uses, is the min-max of
// the leaf values.
TEST(SeparatingSlice, Puma3BaseColumnSeparatesJoint2) {
  const auto P = loadProblem("puma3.urdf", "bench/puma3_boxes.yaml");
  collision::PathChecker checker(P);
  const auto s = P->space().toCoordinates({1.472101, -3.427301, 3.069365});
  const auto g = P->space().toCoordinates({-0.699200, -0.167139, 1.406711});
  ASSERT_TRUE(P->evaluate(s).free);
  ASSERT_TRUE(P->evaluate(g).free);
  SliceSearchOptions o;
  o.maxSeconds = 60.0;  // the box budget decides, not the machine
  const auto cut = findSeparatingSlice(*P, s, g, o);
  ASSERT_TRUE(cut.has_value());
  EXPECT_GT(cut->boxes, 0);
  EXPECT_GT(cut->value, std::min(s[cut->axis], g[cut->axis]));
  EXPECT_LT(cut->value, std::max(s[cut->axis], g[cut->axis]));
  expectSliceInCollision(*P, *cut, 4000);

  std::mt19937 rng(5);
  std::vector<double> x(P->dimension());
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < P->dimension(); ++i)
      x[i] = std::uniform_real_distribution<double>(P->box()[i].lo(), P->box()[i].hi())(rng);
    double rho = HUGE_VAL;
    for (int q = 0; q < P->numGroups(); ++q) {
      double best = -HUGE_VAL;
      for (int l = 0; l < P->numLeaves(q); ++l) best = std::max(best, P->value(q, l, x.data()));
      rho = std::min(rho, best);
    }
    EXPECT_NEAR(P->rhoAt(x.data()), rho, 1e-12 * (1 + std::fabs(rho)));
  }
  const auto a = P->space().toCoordinates({1.0, -0.3, 0.5}), b = P->space().toCoordinates({1.1, -0.35, 0.6});
  ASSERT_TRUE(P->evaluate(a).free && P->evaluate(b).free);
  ASSERT_FALSE(checker.checkCoordinates(a, b).colliding);
  EXPECT_FALSE(findSeparatingSlice(*P, a, b, o).has_value());
}

// A slice through free space is refuted (a free point), whatever the budget;
// an exhausted budget proves nothing.
TEST(SeparatingSlice, FreeSliceAndExhaustedBudgetProveNothing) {
  auto P = loadProblem("default_arm.urdf", "two_rooms.yaml");
  auto set = roadmapSet(P);
  SliceSearchOptions o;
  long budget = 1000000;
  const double u = P->space().toCoordinates({1.0, 0.0, 0.0})[0];
  EXPECT_FALSE(sliceBlocked(*set, 0, u, o, budget));
  EXPECT_GT(budget, 1000000 - 100);  // refuted at once
  const double wall = P->space().toCoordinates({0.0, 0.0, 0.0})[0];
  budget = 1000000;
  long boxes = 0;
  EXPECT_TRUE(sliceBlocked(*set, 0, wall, o, budget, &boxes));
  EXPECT_GE(boxes, 1);
  budget = 0;
  EXPECT_FALSE(sliceBlocked(*set, 0, wall, o, budget));
  EXPECT_THROW(sliceBlocked(*set, 3, wall, o, budget), Error);
}

// Circle charts (equality constraints): a coordinate hyperplane need not
// separate, so no certificate is attempted.
TEST(SeparatingSlice, NoCertificateOnSpacesWithEqualities) {
  auto P = loadProblem("se2_polygon.urdf", "empty.yaml");
  ASSERT_GT(P->numEqualities(), 0);
  const auto x = P->space().toCoordinates({0.1, 0.2, 0.3}), y = P->space().toCoordinates({0.5, -0.2, -1.0});
  EXPECT_FALSE(findSeparatingSlice(*P, x, y).has_value());
}

} // namespace
} // namespace canny::planner

// The high-DOF mode (freeway_planner.h): a 6-DOF arm among boxes and a free
// box through a hole in a wall, planned through the facade; every returned
// segment replayed by the exact checker and, independently, by dense samples of
// the static predicate; no claim of "no path" from a failed trace.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../constraints/oracle_scene.h"
#include "canny_planner/algebra/error.h"
#include "canny_planner/planner/freeway_planner.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/roadmap_service.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

using fixtures::kSrc;

// The arm sweeps its pan joint from +1 to -1 rad; the pillar stands in the way.
const char* kArmScene = R"(
frame: world
objects:
  - {id: pillar, type: box, dimensions: [0.12, 0.12, 0.9], position: [-0.55, 0.0, 0.35]}
  - {id: floor, type: box, dimensions: [2.0, 2.0, 0.05], position: [0, 0, -0.2]}
  - {id: shelf, type: box, dimensions: [0.3, 0.5, 0.04], position: [-0.5, 0.5, 0.9]}
  - {id: block, type: box, dimensions: [0.2, 0.2, 0.2], position: [0.0, -0.55, 0.1]}
)";

/// A wall across the free box's workspace (x = 0, 0.1 thick) with a square
/// hole of side `side` centred at (0, hy, hz): four boxes around it.
std::shared_ptr<const constraints::Constraints> wallWithHole(double hy, double hz, double side) {
  const double h = side / 2;
  char yaml[1200];
  std::snprintf(yaml, sizeof yaml, R"(
frame: world
objects:
  - {id: below, type: box, dimensions: [0.1, 3.0, %.6f], position: [0, 0, %.6f]}
  - {id: above, type: box, dimensions: [0.1, 3.0, %.6f], position: [0, 0, %.6f]}
  - {id: left, type: box, dimensions: [0.1, %.6f, %.6f], position: [0, %.6f, %.6f]}
  - {id: right, type: box, dimensions: [0.1, %.6f, %.6f], position: [0, %.6f, %.6f]}
)",
                hz - h, (hz - h) / 2, 1.5 - hz - h, (1.5 + hz + h) / 2, 1.5 - hy - h, side, (1.5 + hy + h) / 2, hz,
                hy - h + 1.5, side, (hy - h - 1.5) / 2, hz);
  return fixtures::problemWithScene("free_box.urdf", yaml, kSrc + "/config/scenes", "wall");
}

PlanResult planWith(std::shared_ptr<const constraints::Constraints> P, const std::vector<double>& qs,
                    const std::vector<double>& qg) {
  RoadmapServiceOptions so;
  so.cacheDir.clear();
  so.planner = "roadmap";  // more than three coordinates: the freeway planner
  const RoadmapHandle h = obtainRoadmap(P, so);
  EXPECT_TRUE(h.freeways);
  EXPECT_FALSE(h.certified());
  collision::PathCheckOptions po;
  po.stopAtFirstCollision = true;
  const collision::PathChecker checker(P, po);
  const PlanResult r = plan(*P, h, checker, qs, qg);
  if (r.status == PlanStatus::Success) {
    fixtures::expectExecutedSegmentsFree(checker, r.waypoints, "freeway path");
    fixtures::expectSampledFree(*P, r.waypoints, "freeway path");
    EXPECT_EQ(r.waypoints.front(), qs);
    EXPECT_EQ(r.waypoints.back(), qg);
  }
  return r;
}

TEST(FreewayPlanner, SixJointArmAroundAPillar) {
  auto P = fixtures::problemWithScene("ur5_like.urdf", kArmScene, kSrc + "/config/scenes", "arm");
  const std::vector<double> qs{1.0, -1.2, 1.0, -0.5, 1.2, 0.0}, qg{-1.0, -1.2, 1.0, -0.5, 1.2, 0.0};
  const collision::PathChecker checker(P);
  ASSERT_TRUE(checker.checkJointValues(qs, qg, collision::Interpolation::JointLinear).colliding)
      << "the direct motion must be blocked";
  const PlanResult r = planWith(P, qs, qg);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
  EXPECT_TRUE(r.certified);
  EXPECT_NE(r.message.find("not complete"), std::string::npos) << r.message;
  EXPECT_GE(r.waypoints.size(), 3u);
  // The continuous wrist beyond pi: the path starts and ends at exactly the
  // requested values (no other winding), every segment certified from them.
  std::vector<double> qs2 = qs, qg2 = qg;
  qs2[5] = 4.0;
  qg2[5] = -2.0;
  const PlanResult r2 = planWith(P, qs2, qg2);
  ASSERT_EQ(r2.status, PlanStatus::Success) << r2.message;
  for (size_t i = 0; i + 1 < r2.waypoints.size(); ++i)
    EXPECT_LE(std::fabs(r2.waypoints[i + 1][5] - r2.waypoints[i][5]), 6.0 + 1e-9) << "segment " << i;
}

/// Five seeded holes and free end poses, one on each side of the wall (the
/// straight motion blocked): every one planned.
TEST(FreewayPlanner, FreeBoxThroughAHoleInAWall) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(0, 1);
  int planned = 0;
  for (int t = 0; t < 5; ++t) {
    const double hy = -0.8 + 1.6 * U(rng), hz = 0.45 + 0.6 * U(rng);
    auto P = wallWithHole(hy, hz, 0.4);
    const collision::PathChecker checker(P);
    std::string why;
    auto pose = [&](double side) {
      for (;;) {
        const auto q = canny::fixtures::randomQuaternion(rng);
        std::vector<double> v{side * (0.3 + 1.0 * U(rng)), -1.2 + 2.4 * U(rng), 0.2 + 1.1 * U(rng),
                              q.x(), q.y(), q.z(), q.w()};
        if (validateState(*P, v, "state", why) == PlanStatus::Success) return v;
      }
    };
    const auto qs = pose(-1.0), qg = pose(1.0);
    ASSERT_TRUE(checker.checkJointValues(qs, qg, collision::Interpolation::JointLinear).colliding) << "case " << t;
    const PlanResult r = planWith(P, qs, qg);
    EXPECT_EQ(r.status, PlanStatus::Success) << "hole at y " << hy << ", z " << hz << ": " << r.message;
    if (r.status != PlanStatus::Success) continue;
    ++planned;
    // It went through the hole: where the path crosses the wall's middle
    // plane, the box's centre lies inside the hole's square.
    for (size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
      const auto &a = r.waypoints[i], &b = r.waypoints[i + 1];
      if ((a[0] < 0) == (b[0] < 0)) continue;
      const double s = a[0] / (a[0] - b[0]);
      const auto q = collision::testing::jointLinearPoint(P->space(), a, b, s);
      EXPECT_LT(std::fabs(q[1] - hy), 0.2) << "case " << t;
      EXPECT_LT(std::fabs(q[2] - hz), 0.2) << "case " << t;
    }
  }
  EXPECT_EQ(planned, 5);
}

/// A goal sealed inside a closed box of walls: the trace gives up within its
/// budget, and a failed trace is never "no path exists" by itself.
TEST(FreewayPlanner, FailureIsNotACertificate) {
  auto P = fixtures::problemWithScene("free_box.urdf", R"(
frame: world
objects:
  - {id: floor, type: box, dimensions: [1.0, 1.0, 0.05], position: [0.8, 0.8, 0.3]}
  - {id: roof, type: box, dimensions: [1.0, 1.0, 0.05], position: [0.8, 0.8, 1.2]}
  - {id: west, type: box, dimensions: [0.05, 1.0, 1.0], position: [0.3, 0.8, 0.75]}
  - {id: east, type: box, dimensions: [0.05, 1.0, 1.0], position: [1.3, 0.8, 0.75]}
  - {id: south, type: box, dimensions: [1.0, 0.05, 1.0], position: [0.8, 0.3, 0.75]}
  - {id: north, type: box, dimensions: [1.0, 0.05, 1.0], position: [0.8, 1.3, 0.75]}
)",
                                      kSrc + "/config/scenes", "sealed");
  const std::vector<double> qs{-0.8, -0.8, 0.6, 0, 0, 0, 1}, qg{0.8, 0.8, 0.75, 0, 0, 0, 1};
  FreewayOptions fo;
  fo.maxChecks = 800;
  const FreewayPlanner fp(P, fo);
  const collision::PathChecker checker(P);
  const FreewayResult r = fp.query(qs, qg, checker);
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_LE(r.stats.checks, fo.maxChecks);
  EXPECT_GE(r.stats.sweeps, 1);
}

TEST(FreewayPlanner, IsReproducible) {
  auto P = wallWithHole(0.3, 0.8, 0.4);
  const collision::PathChecker checker(P);
  const std::vector<double> qs{-0.8, -0.5, 0.5, 0, 0, 0, 1}, qg{0.8, 0.6, 1.0, 0, 0, 0.3826834, 0.9238795};
  const FreewayPlanner fp(P);
  const FreewayResult a = fp.query(qs, qg, checker), b = fp.query(qs, qg, checker);
  ASSERT_TRUE(a.found) << a.reason;
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.stats.checks, b.stats.checks);
}

TEST(FreewayPlanner, RejectsBadInput) {
  auto P = wallWithHole(0.0, 0.75, 0.4);
  const collision::PathChecker checker(P);
  const FreewayPlanner fp(P);
  EXPECT_THROW(fp.query({0, 0, 0.5}, {0, 0, 0.5, 0, 0, 0, 1}, checker), Error);
  FreewayOptions bad;
  bad.step = 0.0;
  EXPECT_THROW(FreewayPlanner(P, bad), Error);
  bad = FreewayOptions();
  bad.sweeps = 0;
  EXPECT_THROW(FreewayPlanner(P, bad), Error);
  EXPECT_THROW(FreewayPlanner(nullptr), Error);
}

TEST(FreewayPlanner, ChosenForSpacesOfMoreThanThreeCoordinates) {
  EXPECT_TRUE(knownPlanner("freeways"));
  const auto arm = fixtures::loadProblem("ur5_like.urdf", "empty.yaml");
  const auto planar = fixtures::loadProblem("planar_2r.urdf", "empty.yaml");
  EXPECT_EQ(effectivePlanner(*arm, "roadmap"), "freeways");
  EXPECT_EQ(effectivePlanner(*arm, "cells"), "freeways");
  EXPECT_EQ(effectivePlanner(*arm, "voronoi"), "voronoi");
  EXPECT_EQ(effectivePlanner(*planar, "roadmap"), "roadmap");
  EXPECT_EQ(effectivePlanner(*planar, "cells"), "cells");
}

} // namespace
} // namespace canny::planner

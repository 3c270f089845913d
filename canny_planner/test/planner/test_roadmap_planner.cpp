// Plans from the silhouette roadmap on a robot configuration space (the 2R
// arm among an upright pillar, built on the exact prism form), checked
// against a flood fill of free space and re-checked segment by segment by an
// independent exact path check and by dense sampling.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/planner/roadmap_service.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

const std::string kSrc = CANNY_SOURCE_DIR;

// One pillar in reach of link 2 only: free space is one component.
std::shared_ptr<const constraints::Constraints> pillar2r() {
  return buildProblem(loadProblemFiles(kSrc + "/config/robots/planar_2r.urdf",
                                       kSrc + "/config/scenes/planar_2r_pillar.yaml"));
}

/// Free joint values of the 2R arm drawn at random (rejection on rho > 1 cm).
std::vector<std::vector<double>> freeStates(const constraints::Constraints& P, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> J1(-2.9, 2.9), J2(-2.8, 2.8);
  std::vector<std::vector<double>> out;
  while (static_cast<int>(out.size()) < count) {
    const std::vector<double> q{J1(rng), J2(rng)};
    if (P.evaluate(P.space().toCoordinates(q)).rho > 0.01) out.push_back(q);
  }
  return out;
}

/// The silhouette roadmap of P, built without the cache, expected certified.
RoadmapHandle certifiedRoadmap(std::shared_ptr<const constraints::Constraints> P) {
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  opt.planner = "roadmap";
  RoadmapHandle h = obtainRoadmap(P, opt);
  if (h.roadmap) {
    EXPECT_TRUE(h.roadmap->certified()) << h.roadmap->stats().firstUndecided();
  }
  return h;
}

}  // namespace

TEST(RoadmapPlanner, Planar2RPillarPathsAreCertifiedAndRecheck) {
  auto P = pillar2r();
  ASSERT_TRUE(constraints::PrismForm::applies(*P));
  const RoadmapHandle h = certifiedRoadmap(P);
  ASSERT_TRUE(h.roadmap);
  EXPECT_EQ(h.roadmap->numComponents(), 1);

  collision::PathChecker checker(P);
  const auto states = freeStates(*P, 12, 3);
  constraints::EvaluationWorkspace ws;
  int found = 0;
  for (size_t k = 0; k + 1 < states.size(); k += 2) {
    SCOPED_TRACE("query " + std::to_string(k / 2));
    const PlanResult r = plan(*P, h, checker, states[k], states[k + 1], PlanOptions{});
    // One component: never "no path".
    ASSERT_NE(r.status, PlanStatus::NoPathExists) << r.message;
    if (r.status != PlanStatus::Success) continue;
    ++found;
    EXPECT_TRUE(r.certified);
    ASSERT_GE(r.waypoints.size(), 2u);
    EXPECT_EQ(r.waypoints.front(), states[k]);
    EXPECT_EQ(r.waypoints.back(), states[k + 1]);
    for (size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
      const auto& a = r.waypoints[i];
      const auto& b = r.waypoints[i + 1];
      const auto rep = checker.checkJointValues(a, b, collision::Interpolation::JointLinear);
      EXPECT_TRUE(!rep.colliding && rep.certified) << "segment " << i;
      // Dense sampling of the executed (joint-linear) motion.
      for (int s = 0; s <= 2000; ++s) {
        const double t = s / 2000.0;
        const std::vector<double> q{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
        const auto x = P->space().toCoordinates(q);
        ASSERT_TRUE(P->isFree(x.data(), ws)) << "segment " << i << " at t = " << t;
      }
    }
  }
  // The roadmap answers most queries (a path along the pillar's boundary that
  // cannot be pushed 2 mm inside within the bisection budget is "not found").
  EXPECT_GE(found, 5);
}

// Queries link their points to the roadmap by a segment proven inside S to a
// nearby node where they can (else by the slice through the point): on the
// 2R arm trapped between two boxes (two components), the answer for pairs of
// clear grid cells is the flood fill's: a path within a component, a
// certified "no path" across.
TEST(RoadmapPlanner, TrappedArmQueriesAnswerAsTheFloodFillLabels) {
  auto P = fixtures::trap2r();
  const RoadmapHandle h = certifiedRoadmap(P);
  ASSERT_TRUE(h.roadmap);
  const fixtures::Grid g = fixtures::floodFill(*P, {-3.0, -2.8}, {3.0, 2.8}, 60);
  ASSERT_EQ(g.components, 2);
  EXPECT_EQ(h.roadmap->numComponents(), 2);
  std::vector<int> clear;
  for (int k : fixtures::freeCells(g))
    if (P->evaluate(P->space().toCoordinates(g.joints[k])).rho > 0.02) clear.push_back(k);
  std::mt19937 rng(7);
  std::uniform_int_distribution<size_t> pick(0, clear.size() - 1);
  int across = 0, within = 0;
  for (int t = 0; t < 40; ++t) {
    const int a = clear[pick(rng)], b = clear[pick(rng)];
    const auto& qa = g.joints[a];
    const auto& qb = g.joints[b];
    const auto xa = P->space().toCoordinates(qa), xb = P->space().toCoordinates(qb);
    const roadmap::QueryResult r =
        h.roadmap->query(Eigen::Map<const Eigen::VectorXd>(xa.data(), 2), Eigen::Map<const Eigen::VectorXd>(xb.data(), 2),
                         false);
    if (g.label[a] == g.label[b]) {
      ++within;
      EXPECT_EQ(r.status, roadmap::QueryStatus::PathFound) << r.reason << " query " << t;
      ASSERT_GE(r.path.size(), 2u);
      EXPECT_LE((r.path.front() - Eigen::Map<const Eigen::VectorXd>(xa.data(), 2)).norm(), 1e-12);
      EXPECT_LE((r.path.back() - Eigen::Map<const Eigen::VectorXd>(xb.data(), 2)).norm(), 1e-12);
    } else {
      ++across;
      EXPECT_EQ(r.status, roadmap::QueryStatus::ProvenNoPath) << r.reason << " query " << t;
    }
  }
  EXPECT_GE(across, 8);
  EXPECT_GE(within, 8);
}

// The roadmap's curves run along the C-obstacle boundary, and greedy
// shortcuts end where a chord touches it, so unraised paths graze the
// obstacles. With the clearance target the planner pushes the lowest points
// of its path up the gradient of rho, keeping only moves whose segments
// certify as executed. Measured here independently: rho densely sampled
// along every executed segment (2,000 points each, the planner samples 33).
TEST(RoadmapPlanner, Planar2RPillarPathsAreRaisedOffTheBoundary) {
  auto P = pillar2r();
  const RoadmapHandle h = certifiedRoadmap(P);
  ASSERT_TRUE(h.roadmap);
  collision::PathChecker checker(P);
  constraints::EvaluationWorkspace ws;
  std::vector<double> values;
  auto denseClearance = [&](const std::vector<std::vector<double>>& w) {
    double low = 1e9;
    for (size_t i = 0; i + 1 < w.size(); ++i)
      for (int s = 0; s <= 2000; ++s) {
        const double t = s / 2000.0;
        const std::vector<double> q{w[i][0] + t * (w[i + 1][0] - w[i][0]), w[i][1] + t * (w[i + 1][1] - w[i][1])};
        const auto x = P->space().toCoordinates(q);
        P->groupValues(x.data(), values, ws);
        for (double v : values) low = std::min(low, v);
      }
    return low;
  };
  PlanOptions flat;
  flat.clearanceTarget = 0.0;
  const PlanOptions raised;  // the default target
  ASSERT_GT(raised.clearanceTarget, 0.0);
  const auto states = freeStates(*P, 40, 11);
  int compared = 0, grazing = 0, cleared = 0;
  for (size_t k = 0; k + 1 < states.size(); k += 2) {
    SCOPED_TRACE("query " + std::to_string(k / 2));
    const PlanResult a = plan(*P, h, checker, states[k], states[k + 1], flat);
    const PlanResult b = plan(*P, h, checker, states[k], states[k + 1], raised);
    ASSERT_EQ(a.status, b.status) << b.message;
    if (b.status != PlanStatus::Success) continue;
    EXPECT_TRUE(b.certified);
    fixtures::expectExecutedSegmentsFree(checker, b.waypoints, "raised");
    EXPECT_EQ(b.waypoints.front(), states[k]);
    EXPECT_EQ(b.waypoints.back(), states[k + 1]);
    const double ca = denseClearance(a.waypoints), cb = denseClearance(b.waypoints);
    std::printf("query %zu: clearance %.3g -> %.3g (reported %.3g), length %.3f -> %.3f, %zu -> %zu waypoints\n", k / 2,
                ca, cb, b.clearance, a.length, b.length, a.waypoints.size(), b.waypoints.size());
    // The raising never lowers the clearance (to the sampling's resolution).
    EXPECT_GE(cb, ca - 1e-4);
    if (a.waypoints.size() == 2) continue;  // the direct segment: nothing to raise
    ++compared;
    if (ca < 1e-3) ++grazing;
    // The states clear by 1 cm; the pillar leaves room for more.
    if (cb >= 0.5 * std::min(0.01, raised.clearanceTarget)) ++cleared;
  }
  // Among the paths through the roadmap: without the target most graze; with
  // it, most keep half a centimetre.
  ASSERT_GE(compared, 6);
  EXPECT_GE(grazing, compared / 2);
  EXPECT_GE(cleared, compared - compared / 4);
}

// The translating triangle among five rotated boxes (config/scenes/polygons.yaml):
// its vertical edge is parallel to the sides of the axis-aligned post, so
// pieces of that pair are the same affine function and are merged by the
// planar form. The roadmap is then certified, has the flood fill's
// components, and joins every pair of free grid cells by a certified path.
TEST(RoadmapPlanner, TranslatingTriangleAmongPolygonsMatchesTheFloodFill) {
  auto P = fixtures::loadProblem("planar_slider.urdf", "polygons.yaml");
  auto form = constraints::PrismForm::build(P);
  ASSERT_TRUE(form);
  EXPECT_GE(form->numMergedPieces(), 3);
  EXPECT_LE(form->lift(), 1e-12);
  const RoadmapHandle h = certifiedRoadmap(P);
  ASSERT_TRUE(h.roadmap);
  const fixtures::Grid g = fixtures::floodFill(*P, {-2.0, -2.0}, {2.0, 2.0}, 80);
  EXPECT_EQ(h.roadmap->numComponents(), g.components);
  collision::PathChecker checker(P);
  const std::vector<int> freeCells = fixtures::freeCells(g);
  std::mt19937 rng(5);
  std::uniform_int_distribution<size_t> pick(0, freeCells.size() - 1);
  PlanOptions po;
  po.sliceSearch = false;  // the roadmap's own answer
  for (int t = 0; t < 20; ++t) {
    const auto& a = g.joints[freeCells[pick(rng)]];
    const auto& b = g.joints[freeCells[pick(rng)]];
    const PlanResult r = plan(*P, h, checker, a, b, po);
    ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
    EXPECT_TRUE(r.certified);
    fixtures::expectExecutedSegmentsFree(checker, r.waypoints, "query " + std::to_string(t));
  }
}

// An axis-aligned wall across the plane (its end faces parallel to the
// triangle's vertical edge, so pieces are merged there too): two components,
// and a certified "no path" from one side to the other.
TEST(RoadmapPlanner, TranslatingTriangleBehindAWallHasACertifiedNoPath) {
  auto P = fixtures::problemWithScene("planar_slider.urdf", R"(
frame: world
objects:
  - id: wall
    type: box
    dimensions: [4.6, 0.1, 0.3]
    position: [0, 0.2, 0.15]
  - id: post
    type: box
    dimensions: [0.3, 0.3, 0.3]
    position: [0.8, -0.9, 0.15]
)", kSrc + "/config/scenes", "wall");
  auto form = constraints::PrismForm::build(P);
  ASSERT_TRUE(form);
  EXPECT_GE(form->numMergedPieces(), 1);
  const RoadmapHandle h = certifiedRoadmap(P);
  ASSERT_TRUE(h.roadmap);
  const fixtures::Grid g = fixtures::floodFill(*P, {-2.0, -2.0}, {2.0, 2.0}, 60);
  EXPECT_EQ(g.components, 2);
  EXPECT_EQ(h.roadmap->numComponents(), 2);
  collision::PathChecker checker(P);
  PlanOptions po;
  po.sliceSearch = false;
  const PlanResult across = plan(*P, h, checker, {0.0, -1.0}, {-0.5, 1.2}, po);
  EXPECT_EQ(across.status, PlanStatus::NoPathExists) << across.message;
  EXPECT_TRUE(across.certified);
  const PlanResult around = plan(*P, h, checker, {1.5, -1.5}, {-1.5, -0.5}, po);
  EXPECT_EQ(around.status, PlanStatus::Success) << around.message;
  EXPECT_TRUE(around.certified);
}

// A U-shaped mesh channel (one non-convex piece, kept exact by its convex
// decomposition): the triangle fits in its slot. Its hull would fill the slot
// and leave those configurations blocked; here they are free, and the cell
// planner joins the slot to the outside with a certified path. (The
// silhouette roadmap does not certify this scene yet: neighbouring parts of a
// decomposition share a face, and pieces of two groups that are one function
// leave their vertex systems undecided; docs/roadmap.md.)
TEST(RoadmapPlanner, TranslatingTriangleEntersTheSlotOfAMeshChannel) {
  auto P = fixtures::problemWithScene("planar_slider.urdf", R"(
frame: world
objects:
  - id: channel
    type: mesh
    mesh: u_channel.obj
    scale: [2, 2, 1]
    position: [-1, -1, 0]
)", kSrc + "/canny_planner/test/geometry/data", "channel");
  EXPECT_EQ(P->obstaclePieces().size(), 3u);  // the channel's convex parts
  const std::vector<double> inSlot{0.0, 0.3}, inWall{0.0, -0.8}, outside{1.6, 1.6};
  EXPECT_TRUE(P->evaluate(P->space().toCoordinates(inSlot)).free);
  EXPECT_FALSE(P->evaluate(P->space().toCoordinates(inWall)).free);
  const fixtures::Grid g = fixtures::floodFill(*P, {-2.0, -2.0}, {2.0, 2.0}, 80);
  EXPECT_EQ(g.components, 1);
  const RoadmapHandle h = fixtures::handleFor(P, "cells");
  ASSERT_TRUE(h.cells);
  collision::PathChecker checker(P);
  const PlanResult r = plan(*P, h, checker, inSlot, outside, PlanOptions{});
  ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
  EXPECT_TRUE(r.certified);
  fixtures::expectExecutedSegmentsFree(checker, r.waypoints, "slot to outside");
}

}  // namespace canny::planner

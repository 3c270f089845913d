// The Voronoi planner on 2-DOF spaces (a translating triangle among polygons,
// the 2R arm trapped between two boxes): its diagram joins start and goal
// exactly when the brute-force flood fill of the joint grid does, and every
// returned path is certified as executed.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/roadmap_service.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

using fixtures::Grid;

RoadmapHandle voronoiOf(std::shared_ptr<const constraints::Constraints> P) {
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  opt.planner = "voronoi";
  return obtainRoadmap(P, opt);
}

/// The key voronoiOf() gives the problem's diagram.
std::string voronoiKey(std::shared_ptr<const constraints::Constraints> P) {
  RoadmapServiceOptions opt;
  opt.planner = "voronoi";
  return roadmapKey(*P, opt);
}

/// Random pairs of free grid cells; each plan is checked against the flood fill.
void expectFloodFillAgreement(std::shared_ptr<const constraints::Constraints> P, const RoadmapHandle& h,
                              const Grid& g, int pairs, int* connected, int* apart) {
  ASSERT_TRUE(h.voronoi);
  collision::PathChecker checker(P);
  const std::vector<int> freeCells = fixtures::freeCells(g);
  std::mt19937 rng(7);
  std::uniform_int_distribution<size_t> pick(0, freeCells.size() - 1);
  PlanOptions po;
  po.sliceSearch = false;  // the diagram's own answer
  for (int t = 0; t < pairs; ++t) {
    const int a = freeCells[pick(rng)], b = freeCells[pick(rng)];
    const auto& qa = g.joints[a];
    const auto& qb = g.joints[b];
    std::string why;
    if (validateState(*P, qa, "start", why) != PlanStatus::Success ||
        validateState(*P, qb, "goal", why) != PlanStatus::Success)
      continue;
    const PlanResult r = plan(*P, h, checker, qa, qb, po);
    const bool same = g.label[a] == g.label[b];
    if (same) {
      ++*connected;
      EXPECT_EQ(r.status, PlanStatus::Success) << "cells " << a << " -> " << b << ": " << r.message;
      if (r.status == PlanStatus::Success) {
        EXPECT_TRUE(r.certified);
        for (size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
          const auto rep = checker.checkJointValues(r.waypoints[i], r.waypoints[i + 1],
                                                    collision::Interpolation::JointLinear);
          EXPECT_FALSE(rep.colliding);
        }
      }
    } else {
      ++*apart;
      EXPECT_NE(r.status, PlanStatus::Success) << "a path between flood-fill components: " << r.message;
    }
  }
}

/// The 2R arm over its full ranges (+-3.0, +-2.9 rad; the diagram is built
/// in quarter angles, RoadmapHandle::voronoiChart) against the flood fill of
/// 60 cells per axis, which finds `components` components.
void expectTwoRAgreesWithTheFloodFill(std::shared_ptr<const constraints::Constraints> P, int components) {
  const Grid g = fixtures::floodFill(*P, {-3.0, -2.9}, {3.0, 2.9}, 60);
  ASSERT_EQ(g.components, components);
  const RoadmapHandle h = voronoiOf(P);
  ASSERT_TRUE(h.voronoi);
  EXPECT_TRUE(h.voronoiChart);
  EXPECT_FALSE(h.voronoi->stats().budgetSpent);
  // The chart's round trip, and a wrong size refused.
  for (const std::vector<double>& q : {std::vector<double>{-2.9, 0.3}, {0.0, 0.0}, {2.99, -2.89}}) {
    const std::vector<double> u = P->space().toCoordinates(q), v = h.toDiagram(u), back = h.fromDiagram(v);
    EXPECT_LT(std::abs(v[0]), 1.0);
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(back[k], u[k], 1e-12 * (1.0 + std::abs(u[k])));
  }
  EXPECT_THROW(h.toDiagram({0.0, 0.0, 0.0}), Error);
  int connected = 0, apart = 0;
  expectFloodFillAgreement(P, h, g, 60, &connected, &apart);
  EXPECT_GT(connected, 10);
  EXPECT_GT(apart, 10);
}

TEST(VoronoiPlanner, TrapComponentsAgreeWithTheFloodFill) { expectTwoRAgreesWithTheFloodFill(fixtures::trap2r(), 2); }

// The bench scene whose two posts cut joint1 into three components.
TEST(VoronoiPlanner, BenchThreeComponentsAgreeWithTheFloodFill) {
  expectTwoRAgreesWithTheFloodFill(fixtures::loadProblem("planar_2r.urdf", "bench/planar_2r_infeasible.yaml"), 3);
}

// The bench scene with a slot 0.11 m wide in an arc wall, link2 0.07 m wide:
// the configurations with link2 through the slot reach the others only by
// sliding it out, a passage narrower than the grid a flood fill could
// afford. The oracle is the certified silhouette roadmap: on random pairs
// (and on pairs from a configuration through the slot) the diagram finds a
// path exactly where the roadmap does.
TEST(VoronoiPlanner, NarrowSlotJoinedWhereTheSilhouetteRoadmapJoins) {
  auto P = fixtures::loadProblem("planar_2r.urdf", "bench/planar_2r_narrow.yaml");
  const RoadmapHandle vor = voronoiOf(P);
  ASSERT_TRUE(vor.voronoi);
  EXPECT_FALSE(vor.voronoi->stats().budgetSpent);
  RoadmapServiceOptions ro;
  ro.cacheDir.clear();
  const RoadmapHandle rm = obtainRoadmap(P, ro);
  ASSERT_TRUE(rm.roadmap);
  ASSERT_TRUE(rm.certified());
  collision::PathChecker checker(P);
  PlanOptions po;
  po.sliceSearch = false;
  const std::vector<double> slot{0.0, 0.0};  // the arm straight out, link2 through the slot
  std::string why;
  ASSERT_EQ(validateState(*P, slot, "start", why), PlanStatus::Success) << why;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U1(-3.0, 3.0), U2(-2.9, 2.9);
  int compared = 0, fromSlot = 0;
  for (int t = 0; t < 80 && compared < 30; ++t) {
    const std::vector<double> a = t % 2 == 0 ? slot : std::vector<double>{U1(rng), U2(rng)};
    const std::vector<double> b{U1(rng), U2(rng)};
    if (validateState(*P, a, "start", why) != PlanStatus::Success ||
        validateState(*P, b, "goal", why) != PlanStatus::Success)
      continue;
    const PlanResult rr = plan(*P, rm, checker, a, b, po);
    ASSERT_TRUE(rr.status == PlanStatus::Success || rr.status == PlanStatus::NoPathExists) << rr.message;
    const PlanResult rv = plan(*P, vor, checker, a, b, po);
    ++compared;
    fromSlot += a == slot;
    EXPECT_EQ(rv.status == PlanStatus::Success, rr.status == PlanStatus::Success)
        << "query " << t << ": roadmap " << rr.message << "; Voronoi " << rv.message;
    if (rv.status != PlanStatus::Success) continue;
    fixtures::expectExecutedSegmentsFree(checker, rv.waypoints, "query " + std::to_string(t));
  }
  EXPECT_GE(compared, 20);
  EXPECT_GE(fromSlot, 8);
}

TEST(VoronoiPlanner, TranslatingTriangleAgreesWithTheFloodFill) {
  auto P = fixtures::loadProblem("planar_slider.urdf", "polygons.yaml");
  const Grid g = fixtures::floodFill(*P, {-2.0, -2.0}, {2.0, 2.0}, 80);
  int connected = 0, apart = 0;
  expectFloodFillAgreement(P, voronoiOf(P), g, 80, &connected, &apart);
  EXPECT_GT(connected, 40);
}

/// The diagram's generalized distance (its walls included, as the thesis
/// assumes) at the lowest of 51 samples per joint-linear segment of w.
double diagramClearance(const constraints::Constraints& P, const RoadmapHandle& vor,
                        const std::vector<std::vector<double>>& w) {
  double m = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < w.size(); ++i)
    for (int k = 0; k <= 50; ++k) {
      const double t = k / 50.0;
      std::vector<double> q(w[i].size());
      for (size_t j = 0; j < q.size(); ++j) q[j] = w[i][j] + t * (w[i + 1][j] - w[i][j]);
      const std::vector<double> x = vor.toDiagram(P.space().toCoordinates(q));
      m = std::min(m, vor.voronoi->rho(x.data()));
    }
  return m;
}

// The acceptance comparison of thesis ch. 5: on the same queries the
// Voronoi paths keep at least the clearance of the silhouette roadmap's
// (whose curves follow the obstacle boundaries; the planner raises those
// paths towards its clearance target, PlanOptions::clearanceTarget, and the
// diagram's paths still keep at least as much). Clearance is the diagram's
// generalized distance (the workspace walls included, as the thesis
// assumes), taken densely along each returned path. Returns the number of
// queries compared and, in *strictlyMore, those where the diagram's is higher.
int expectClearanceAtLeastTheRoadmaps(std::shared_ptr<const constraints::Constraints> P, const RoadmapHandle& vor,
                                      const std::vector<double>& lo, const std::vector<double>& hi, int* strictlyMore) {
  RoadmapServiceOptions ro;
  ro.cacheDir.clear();
  ro.planner = "roadmap";
  const RoadmapHandle rm = obtainRoadmap(P, ro);
  EXPECT_TRUE(vor.voronoi);
  EXPECT_TRUE(rm.roadmap);
  if (!vor.voronoi || !rm.roadmap) return 0;
  collision::PathChecker checker(P);
  auto clearance = [&](const PlanResult& r) { return diagramClearance(*P, vor, r.waypoints); };
  std::mt19937 rng(11);
  auto draw = [&] {
    std::vector<double> q(lo.size());
    for (size_t j = 0; j < q.size(); ++j) q[j] = std::uniform_real_distribution<double>(lo[j], hi[j])(rng);
    return q;
  };
  int compared = 0;
  *strictlyMore = 0;
  for (int t = 0; t < 60 && compared < 25; ++t) {
    const std::vector<double> a = draw(), b = draw();
    std::string why;
    if (validateState(*P, a, "start", why) != PlanStatus::Success ||
        validateState(*P, b, "goal", why) != PlanStatus::Success)
      continue;
    const PlanResult rv = plan(*P, vor, checker, a, b);
    const PlanResult rr = plan(*P, rm, checker, a, b);
    if (rv.status != PlanStatus::Success || rr.status != PlanStatus::Success) continue;
    ++compared;
    const double cv = clearance(rv), cr = clearance(rr);
    EXPECT_GE(cv, cr - 1e-9) << "query " << t << ": Voronoi " << cv << " < roadmap " << cr << " (" << rv.message << ")";
    *strictlyMore += cv > cr + 1e-3;
  }
  EXPECT_GE(compared, 15);
  ::testing::Test::RecordProperty("compared", compared);
  ::testing::Test::RecordProperty("strictly_more", *strictlyMore);
  return compared;
}

// The translating triangle among the five polygons of config/scenes/polygons.yaml.
TEST(VoronoiPlanner, ClearanceAtLeastTheSilhouetteRoadmapsOnTheSameQueries) {
  auto P = fixtures::loadProblem("planar_slider.urdf", "polygons.yaml");
  int more = 0;
  const int compared = expectClearanceAtLeastTheRoadmaps(P, voronoiOf(P), {-1.9, -1.9}, {1.9, 1.9}, &more);
  // Often both are limited by the start or goal themselves; where they are
  // not, the diagram's path is clearer (15 of 25 queries when measured).
  EXPECT_GE(more, compared / 4);
}

// The 2R arm among a block and a post (the bench scene planar_2r_open), over
// its full ranges. The straight segment replaces the diagram's path only
// where it is clearer: on a bench query whose diagram path dips below its
// start (0.448 against the start's 0.470), and not on one whose straight
// segment is certified free but passes the post at 0.053 where the
// diagram's path keeps 0.19.
TEST(VoronoiPlanner, ClearanceAtLeastTheSilhouetteRoadmapsOnATwoJointArm) {
  auto P = fixtures::loadProblem("planar_2r.urdf", "bench/planar_2r_open.yaml");
  const RoadmapHandle vor = voronoiOf(P);
  int more = 0;
  const int compared = expectClearanceAtLeastTheRoadmaps(P, vor, {-3.0, -2.9}, {3.0, 2.9}, &more);
  EXPECT_GE(more, compared / 4);

  collision::PathChecker checker(P);
  const std::vector<double> s1{-1.484569, 0.738687}, g1{-0.353892, -1.014783};
  const PlanResult dips = plan(*P, vor, checker, s1, g1);
  ASSERT_EQ(dips.status, PlanStatus::Success) << dips.message;
  EXPECT_EQ(dips.waypoints.size(), 2u);
  EXPECT_EQ(dips.roadmapSegments, 0);
  EXPECT_NE(dips.message.find("clearer than the path"), std::string::npos) << dips.message;
  fixtures::expectExecutedSegmentsFree(checker, dips.waypoints, "straight answer");

  const std::vector<double> s2{2.096111, -1.570347}, g2{-1.004906, -1.473658};  // straight: 0.053, diagram: 0.19
  ASSERT_TRUE(checker.certifiedFree(s2, g2, collision::Interpolation::JointLinear));
  const PlanResult kept = plan(*P, vor, checker, s2, g2);
  ASSERT_EQ(kept.status, PlanStatus::Success) << kept.message;
  EXPECT_GT(kept.waypoints.size(), 2u);
  EXPECT_EQ(kept.message.find("direct segment"), std::string::npos) << kept.message;
  EXPECT_GE(diagramClearance(*P, vor, kept.waypoints), diagramClearance(*P, vor, {s2, g2}) - 1e-9);
  fixtures::expectExecutedSegmentsFree(checker, kept.waypoints, "diagram path");
}

/// The gantry's cube in a scene: its problem, the flood fill of its joint box
/// (20 cells per axis) and its diagram.
struct Gantry {
  std::shared_ptr<const constraints::Constraints> P;
  Grid g;
  RoadmapHandle h;
};
Gantry gantryIn(const std::string& scene) {
  Gantry c;
  c.P = fixtures::loadProblem("gantry_box.urdf", scene);
  c.g = fixtures::floodFill(*c.P, {-1.0, -1.0, 0.2}, {1.0, 1.0, 1.2}, 20);
  c.h = voronoiOf(c.P);
  return c;
}

// The gantry's cube (three prismatic joints: the diagram is a surface, built
// by the octree) and a wall with a window (config/scenes/gantry_window.yaml):
// the flood fill's one component, and from one side to the other the path
// goes through the window keeping nearly its half gap (0.125 m) from the
// frame, where the straight line would pass through the wall.
TEST(VoronoiPlanner, GantryCubeThroughAWindowAgreesWithTheFloodFill) {
  const auto [P, g, h] = gantryIn("gantry_window.yaml");
  ASSERT_EQ(g.components, 1);
  ASSERT_TRUE(h.voronoi);
  EXPECT_FALSE(h.voronoiChart);
  EXPECT_EQ(h.voronoi->dimension(), 3);
  EXPECT_FALSE(h.voronoi->stats().budgetSpent);
  EXPECT_EQ(h.voronoi->stats().components, 1);
  EXPECT_GT(h.voronoi->stats().resolvedArcs, 1000);
  int connected = 0, apart = 0;
  expectFloodFillAgreement(P, h, g, 12, &connected, &apart);
  EXPECT_GT(connected, 8);

  collision::PathChecker checker(P);
  const std::vector<double> s{-0.7, 0.6, 0.5}, t{0.7, -0.6, 0.9};
  ASSERT_FALSE(checker.certifiedFree(s, t, collision::Interpolation::JointLinear));
  const PlanResult r = plan(*P, h, checker, s, t);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
  EXPECT_TRUE(r.certified);
  fixtures::expectExecutedSegmentsFree(checker, r.waypoints, "through the window");
  // Where the path crosses the wall's plane it is inside the window.
  int crossings = 0;
  for (size_t i = 0; i + 1 < r.waypoints.size(); ++i) {
    const auto &p = r.waypoints[i], &q = r.waypoints[i + 1];
    if ((p[0] < 0.0) == (q[0] < 0.0)) continue;
    const double u = -p[0] / (q[0] - p[0]);
    ++crossings;
    EXPECT_LT(std::abs(p[1] + u * (q[1] - p[1]) - 0.3), 0.125);
    EXPECT_LT(std::abs(p[2] + u * (q[2] - p[2]) - 0.75), 0.125);
  }
  EXPECT_EQ(crossings, 1);
  EXPECT_GT(diagramClearance(*P, h, r.waypoints), 0.1);
  EXPECT_LE(diagramClearance(*P, h, r.waypoints), 0.125 + 1e-9);
}

// The same wall without its window: two components, and the diagram joins
// no query across them.
TEST(VoronoiPlanner, GantryCubeBesideAWallAgreesWithTheFloodFill) {
  const auto [P, g, h] = gantryIn("gantry_wall.yaml");
  ASSERT_EQ(g.components, 2);
  ASSERT_TRUE(h.voronoi);
  EXPECT_FALSE(h.voronoi->stats().budgetSpent);
  // Edge pairs taken with the sign their leaves give them (-C is then the
  // same constraint as a face's): 9,005 resolved discs, 5,805 with +C only.
  EXPECT_GT(h.voronoi->stats().resolvedArcs, 7000);
  int connected = 0, apart = 0;
  expectFloodFillAgreement(P, h, g, 12, &connected, &apart);
  EXPECT_GT(connected, 3);
  EXPECT_GT(apart, 3);
}

// Type C constraints normalized (RoadmapServiceOptions::normalizeTypeC,
// thesis §5.1) around a block turned about two axes
// (config/scenes/gantry_tilted.yaml), none of whose edges is parallel or
// perpendicular to the cube's: the diagram is built on the normalized set and
// joins every pair the flood fill joins (one component). Normalization keeps
// every sign, so a path between components stays impossible for the exact
// checker either way; what it could lose is connectivity.
TEST(VoronoiPlanner, TypeCNormalizedGantryDiagramAgreesWithTheFloodFill) {
  auto P = fixtures::loadProblem("gantry_box.urdf", "gantry_tilted.yaml");
  const Grid g = fixtures::floodFill(*P, {-1.0, -1.0, 0.2}, {1.0, 1.0, 1.2}, 20);
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  opt.planner = "voronoi";
  opt.normalizeTypeC = true;
  const RoadmapHandle h = obtainRoadmap(P, opt);
  ASSERT_TRUE(h.voronoi);
  auto set = std::dynamic_pointer_cast<const constraints::Constraints>(h.set);
  ASSERT_TRUE(set);
  EXPECT_TRUE(set->typeCNormalized());
  EXPECT_FALSE(P->typeCNormalized());  // the problem itself is untouched
  EXPECT_NE(h.key, voronoiKey(P));
  EXPECT_FALSE(h.voronoi->stats().budgetSpent);
  EXPECT_EQ(h.voronoi->stats().components, g.components);
  int connected = 0, apart = 0;
  expectFloodFillAgreement(P, h, g, 12, &connected, &apart);
  EXPECT_EQ(g.components, 1);
  EXPECT_GT(connected, 8);
  std::printf("gantry_tilted, type C normalized: %ld boxes, %ld resolved discs, %ld junctions, %.1f s\n",
              static_cast<long>(h.voronoi->stats().boxes), static_cast<long>(h.voronoi->stats().resolvedArcs),
              static_cast<long>(h.voronoi->stats().junctions), h.voronoi->stats().seconds);
}

// Three coordinates with a revolute joint: refused, naming the joint.
TEST(VoronoiPlanner, ThreeJointArmRefusedNamingTheRevoluteJoint) {
  auto P = fixtures::loadProblem("planar_3r.urdf", "bench/planar_3r_open.yaml");
  try {
    voronoiOf(P);
    FAIL() << "a three-joint revolute arm was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("revolute"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace canny::planner

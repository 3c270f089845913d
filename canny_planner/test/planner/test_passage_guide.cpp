// The freeway tracer guided through the workspace's narrowest passage
// (passage_guide.h): where the passage lies, the configuration put there,
// and the planner's paths through it, replayed exact and by dense samples.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "canny_planner/planner/passage_guide.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/planner/workspace_separation.h"
#include "../constraints/oracle_scene.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

using Query = std::pair<std::vector<double>, std::vector<double>>;

// Three queries of the bench's free_box_hole across its wall that the tracer
// alone did not solve within their 1.5 s (60 events spent each).
const std::vector<Query> kAcrossTheWall{
    {{-0.441433, -0.520887, 0.978546, -0.076899, -0.184025, 0.973801, 0.109236},
     {1.081694, 0.564124, 1.041196, -0.728967, -0.565234, 0.333497, -0.194671}},
    {{-1.216656, -0.462121, 0.344090, 0.022826, 0.579037, -0.070739, -0.811906},
     {0.309110, -1.016157, 0.203477, 0.252389, -0.064722, 0.866546, 0.425687}},
    {{-0.806781, 1.433325, 1.226486, 0.238194, -0.573309, 0.770559, 0.144287},
     {0.843924, 1.392683, 0.483058, -0.067990, 0.973790, 0.215773, -0.023499}}};

// The decompositions' budget decides, not the machine's speed.
WorkspaceSeparationOptions generous() {
  WorkspaceSeparationOptions o;
  o.maxSeconds = 60;
  return o;
}

/// plan() with time for the tracer: a path whose message names the passage
/// (`says`), replayed exact and by dense samples, from exactly qs to qg.
PlanResult guidedPlan(const std::shared_ptr<const constraints::Constraints>& P, const RoadmapHandle& h,
                      const collision::PathChecker& checker, const std::vector<double>& qs,
                      const std::vector<double>& qg, const std::string& says) {
  PlanOptions po;
  po.freewaySeconds = 30;
  const PlanResult r = plan(*P, h, checker, qs, qg, po);
  EXPECT_EQ(r.status, PlanStatus::Success) << r.message;
  EXPECT_NE(r.message.find(says), std::string::npos) << r.message;
  fixtures::expectExecutedSegmentsFree(checker, r.waypoints, "guided path");
  fixtures::expectSampledFree(*P, r.waypoints, "guided path");
  if (!r.waypoints.empty()) {
    EXPECT_EQ(r.waypoints.front(), qs);
    EXPECT_EQ(r.waypoints.back(), qg);
  }
  return r;
}

/// The passage and the configuration put there lie in the bench's 0.32 m
/// hole (config/scenes/bench/free_box_hole.yaml); through the planner every
/// query gets a path by way of it.
TEST(PassageGuide, FreeBoxThroughTheBenchHole) {
  const auto P = fixtures::loadProblem("free_box.urdf", "bench/free_box_hole.yaml");
  const WorkspaceSeparator separator(P);
  const RoadmapHandle h = fixtures::handleFor(P);
  ASSERT_TRUE(h.freeways);
  const collision::PathChecker checker(P);
  for (const auto& [qs, qg] : kAcrossTheWall) {
    const auto passage =
        separator.passage(P->space().toCoordinates(qs), P->space().toCoordinates(qg), 7, generous());
    ASSERT_TRUE(passage.has_value());
    EXPECT_EQ(passage->depth, 7);
    EXPECT_EQ(passage->link, "body");
    EXPECT_TRUE(passage->straightBlocked);
    // Within the hole's square (|y|, |z - 0.75| < 0.16), at the wall (its
    // faces at x = +-0.03, grown by less than 0.03).
    EXPECT_LT(std::fabs(passage->at.x()), 0.07);
    EXPECT_LT(std::fabs(passage->at.y()), 0.16);
    EXPECT_LT(std::fabs(passage->at.z() - 0.75), 0.16);
    EXPECT_GT(passage->clearance, 0.0);
    const auto via = passageConfiguration(*P, *passage, qs, qg);
    ASSERT_TRUE(via.has_value());
    std::string why;
    EXPECT_EQ(validateState(*P, *via, "via", why), PlanStatus::Success) << why;
    const auto poses = P->space().bodyPoses(P->space().toCoordinates(*via));
    EXPECT_LT((poses.back().translation() - passage->at).norm(), 1e-9);  // the box's centre
    double dot = 0.0;  // the quaternion on the start's side
    for (int i = 3; i < 7; ++i) dot += (*via)[i] * qs[i];
    EXPECT_GE(dot, 0.0);
    guidedPlan(P, h, checker, qs, qg, "narrowest passage: body at");
  }
}

// Two walls across the free box's workspace, at x = -0.5 and x = 0.5, each
// with a 0.32 m hole, the holes far apart (y 0.5, z 0.5 and y -0.5, z 1.0).
const char* kTwoWalls = R"(
frame: world
objects:
  - {id: wa_s, type: box, dimensions: [0.06, 2.04, 1.9], position: [-0.5, -0.68, 0.75]}
  - {id: wa_n, type: box, dimensions: [0.06, 1.04, 1.9], position: [-0.5, 1.18, 0.75]}
  - {id: wa_b, type: box, dimensions: [0.06, 0.32, 0.54], position: [-0.5, 0.5, 0.07]}
  - {id: wa_a, type: box, dimensions: [0.06, 0.32, 1.04], position: [-0.5, 0.5, 1.18]}
  - {id: wb_s, type: box, dimensions: [0.06, 1.04, 1.9], position: [0.5, -1.18, 0.75]}
  - {id: wb_n, type: box, dimensions: [0.06, 2.04, 1.9], position: [0.5, 0.68, 0.75]}
  - {id: wb_b, type: box, dimensions: [0.06, 0.32, 1.04], position: [0.5, -0.5, 0.32]}
  - {id: wb_a, type: box, dimensions: [0.06, 0.32, 0.54], position: [0.5, -0.5, 1.43]}
)";

/// Seeded free poses west of the first wall and east of the second: the way
/// passes both holes, and each side of the first passage is guided again.
/// The guided query's passages are one in each hole, in order (the tracer
/// with one passage alone solved 5 of 12 such queries within 3 s in a
/// driver's run); through the planner the path is certified and names both.
TEST(PassageGuide, FreeBoxThroughTwoWallsOneHoleAfterTheOther) {
  const auto P = fixtures::problemWithScene("free_box.urdf", kTwoWalls, fixtures::kSrc + "/config/scenes", "walls");
  const RoadmapHandle h = fixtures::handleFor(P);
  ASSERT_TRUE(h.freeways && h.workspaceSeparator);
  const collision::PathChecker checker(P);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(0, 1);
  int both = 0;
  for (int n = 0; n < 4;) {
    const auto a = canny::fixtures::randomQuaternion(rng), b = canny::fixtures::randomQuaternion(rng);
    const std::vector<double> qs{-1.3 + 0.6 * U(rng), -1.2 + 2.4 * U(rng), 0.2 + 1.1 * U(rng), a.x(), a.y(), a.z(), a.w()};
    const std::vector<double> qg{0.7 + 0.6 * U(rng), -1.2 + 2.4 * U(rng), 0.2 + 1.1 * U(rng), b.x(), b.y(), b.z(), b.w()};
    std::string why;
    if (validateState(*P, qs, "start", why) != PlanStatus::Success ||
        validateState(*P, qg, "goal", why) != PlanStatus::Success)
      continue;
    SCOPED_TRACE("query " + std::to_string(n++));
    const GuidedFreeway g = guidedFreewayQuery(*h.freeways, h.workspaceSeparator.get(), *P, qs, qg, checker, nullptr, 30);
    ASSERT_TRUE(g.result.found) << g.result.reason;
    // Each passage in one of the holes, at most one per hole, west to east
    // (a leg the tracer solves alone needs none).
    ASSERT_GE(g.passages.size(), 1u);
    ASSERT_LE(g.passages.size(), 2u);
    const std::array<std::array<double, 3>, 2> holes{{{-0.5, 0.5, 0.5}, {0.5, -0.5, 1.0}}};
    int last = -1;
    for (const WorkspacePassage& p : g.passages) {
      int in = -1;
      for (int k = 0; k < 2; ++k)
        if (std::fabs(p.at.x() - holes[k][0]) < 0.07 && std::fabs(p.at.y() - holes[k][1]) < 0.16 &&
            std::fabs(p.at.z() - holes[k][2]) < 0.16)
          in = k;
      EXPECT_GT(in, last) << "passage at " << p.at.transpose();
      last = in;
    }
    both += g.passages.size() == 2;
    guidedPlan(P, h, checker, qs, qg, "narrowest passage");
  }
  EXPECT_GE(both, 2) << "of 4 queries through both passages";
}

/// A passage point beyond the floating joint's box (its position limits)
/// gives no configuration; an arm, whose link positions are no coordinates,
/// is not searched at all.
TEST(PassageGuide, OnlyFreeBodiesWithinTheirBox) {
  const auto P = fixtures::loadProblem("free_box.urdf", "bench/free_box_hole.yaml");
  const WorkspaceSeparator separator(P);
  const auto& [qs, qg] = kAcrossTheWall.front();
  auto passage = separator.passage(P->space().toCoordinates(qs), P->space().toCoordinates(qg), 7, generous());
  ASSERT_TRUE(passage.has_value());
  passage->at.x() = 5.0;
  EXPECT_FALSE(passageConfiguration(*P, *passage, qs, qg).has_value());
  const auto arm = fixtures::loadProblem("ur5_like.urdf", "bench/ur5_like_boxes.yaml");
  const std::vector<double> a{1.0, -1.2, 1.0, -0.5, 1.2, 0.0}, b{-1.0, -1.2, 1.0, -0.5, 1.2, 0.0};
  EXPECT_FALSE(WorkspaceSeparator(arm)
                   .passage(arm->space().toCoordinates(a), arm->space().toCoordinates(b), 7, generous())
                   .has_value());
  EXPECT_EQ(floatingRootJoint(arm->space(), 1), nullptr);
}

} // namespace
} // namespace canny::planner

// Plans from the silhouette roadmap on a robot configuration space (the 2R
// arm among an upright pillar, built on the exact prism form), checked
// against a flood fill of free space and re-checked segment by segment by an
// independent exact path check and by dense sampling.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/planner/roadmap_service.h"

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

}  // namespace

TEST(RoadmapPlanner, Planar2RPillarPathsAreCertifiedAndRecheck) {
  auto P = pillar2r();
  ASSERT_TRUE(constraints::PrismForm::applies(*P));
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  opt.planner = "roadmap";
  const RoadmapHandle h = obtainRoadmap(P, opt);
  ASSERT_TRUE(h.roadmap);
  EXPECT_TRUE(h.roadmap->certified()) << (h.roadmap->stats().notes.empty() ? "" : h.roadmap->stats().notes[0]);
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

}  // namespace canny::planner

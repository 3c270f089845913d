#pragma once
// Shared fixtures of the planner tests: problems from config/, the 2R arm
// trapped between two boxes, and a brute-force flood fill of a 2-DOF joint grid.
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../collision/path_fixtures.h"
#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/planner/roadmap_service.h"

namespace canny::planner::fixtures {

inline const std::string kSrc = CANNY_SOURCE_DIR;

inline std::shared_ptr<const constraints::Constraints> loadProblem(const std::string& robot, const std::string& scene) {
  return buildProblem(loadProblemFiles(kSrc + "/config/robots/" + robot, kSrc + "/config/scenes/" + scene));
}

// Two boxes beside the base of the 2R arm, on +x and -x, through its layer
// (z 0.10-0.20): link1 (x in [-0.04, 0.54] along itself) overlaps the east box
// at joint1 = 0 whatever joint2 does, and the west one near joint1 = +-pi,
// beyond the limits +-3.0 -- so joint1 is trapped on one side.
inline const char* kTrapScene = R"(
frame: world
objects:
  - id: east
    type: box
    dimensions: [0.12, 0.14, 0.4]
    position: [0.33, 0, 0.2]
  - id: west
    type: box
    dimensions: [0.12, 0.14, 0.4]
    position: [-0.33, 0, 0.2]
)";

/// A robot of config/robots among a scene given as YAML text (mesh paths relative to baseDir).
inline std::shared_ptr<const constraints::Constraints> problemWithScene(const std::string& robot, const char* yaml,
                                                                        const std::string& baseDir,
                                                                        const std::string& name) {
  ProblemSpec spec = loadProblemFiles(kSrc + "/config/robots/" + robot, "");
  spec.scene = geometry::loadSceneString(yaml, baseDir, name);
  return buildProblem(spec);
}

inline std::shared_ptr<const constraints::Constraints> trap2r() {
  return problemWithScene("planar_2r.urdf", kTrapScene, kSrc + "/config/scenes", "trap");
}

/// The structure a planner builds for P, nothing cached.
inline RoadmapHandle handleFor(const std::shared_ptr<const constraints::Constraints>& P,
                               const std::string& planner = "roadmap") {
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  opt.planner = planner;
  return obtainRoadmap(P, opt);
}

/// Every segment of a returned path, replayed as executed (joint-linear) by
/// the exact checker: proven free.
inline void expectExecutedSegmentsFree(const collision::PathChecker& checker,
                                       const std::vector<std::vector<double>>& waypoints, const std::string& what) {
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const auto rep = checker.checkJointValues(waypoints[i], waypoints[i + 1], collision::Interpolation::JointLinear);
    EXPECT_TRUE(!rep.colliding && rep.certified) << what << " segment " << i;
  }
}

/// Dense samples of every joint-linear segment (step 1e-3 of the segment)
/// under the static predicate: an oracle independent of the path checker.
inline void expectSampledFree(const constraints::Constraints& P, const std::vector<std::vector<double>>& w,
                              const std::string& what) {
  constraints::EvaluationWorkspace ws;
  for (size_t i = 0; i + 1 < w.size(); ++i)
    for (int k = 0; k <= 1000; ++k) {
      const auto q = collision::testing::jointLinearPoint(P.space(), w[i], w[i + 1], k / 1000.0);
      const auto x = P.space().toCoordinates(q);
      ASSERT_TRUE(P.isFree(x.data(), ws)) << what << ": segment " << i << " collides at s = " << k / 1000.0;
    }
}

/// Brute-force components of a grid of joint values (flood fill over the
/// cells whose centre is free, neighbours across faces: 4 in two joints, 6
/// in three; across [lo, hi] on the axes marked `periodic`, a whole turn);
/// labels per cell, -1 when not free. Cells are numbered with the last joint
/// fastest.
struct Grid {
  int n = 0;
  std::vector<std::vector<double>> joints;  // per cell
  std::vector<int> label;
  int components = 0;
};

inline Grid floodFill(const constraints::Constraints& P, const std::vector<double>& lo, const std::vector<double>& hi, int n,
                      const std::vector<bool>& periodic = {}) {
  const int d = static_cast<int>(lo.size());
  int cells = 1;
  for (int k = 0; k < d; ++k) cells *= n;
  Grid g;
  g.n = n;
  g.joints.resize(cells);
  g.label.assign(cells, -1);
  std::vector<char> free(cells, 0);
  constraints::EvaluationWorkspace ws;
  for (int c = 0; c < cells; ++c) {
    std::vector<double> q(d);
    for (int k = d - 1, r = c; k >= 0; --k, r /= n) q[k] = lo[k] + (hi[k] - lo[k]) * (r % n + 0.5) / n;
    g.joints[c] = q;
    const std::vector<double> x = P.space().toCoordinates(q);
    free[c] = P.isFree(x.data(), ws);
  }
  for (int s = 0; s < cells; ++s) {
    if (!free[s] || g.label[s] >= 0) continue;
    std::vector<int> stack{s};
    g.label[s] = g.components;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      for (int k = 0, stride = cells / n; k < d; ++k, stride /= n) {
        const int at = c / stride % n;
        const bool wraps = k < static_cast<int>(periodic.size()) && periodic[k];
        for (int step : {-1, 1}) {
          int to = at + step;
          if (wraps) to = (to + n) % n;
          if (to < 0 || to >= n) continue;
          const int nb = c + (to - at) * stride;
          if (free[nb] && g.label[nb] < 0) {
            g.label[nb] = g.components;
            stack.push_back(nb);
          }
        }
      }
    }
    ++g.components;
  }
  return g;
}

/// Indices of the grid's free cells.
inline std::vector<int> freeCells(const Grid& g) {
  std::vector<int> out;
  for (size_t k = 0; k < g.label.size(); ++k)
    if (g.label[k] >= 0) out.push_back(static_cast<int>(k));
  return out;
}

/// Queries through the planner between random free cells of every pair of
/// the grid's components (a component with itself included): a certified
/// path inside one, replayed as executed; a certified NO_PATH_EXISTS across.
/// `also` runs first on each query's coordinates (same: one component), for
/// a caller's checks of a planner's own answer.
inline void expectPlansFollowFloodFill(
    const std::shared_ptr<const constraints::Constraints>& P, const RoadmapHandle& h, const Grid& g,
    const std::string& what, int queriesPerPair, unsigned seed, const PlanOptions& po = {},
    const std::function<void(const std::vector<double>&, const std::vector<double>&, bool)>& also = {}) {
  collision::PathChecker checker(P);
  std::mt19937 rng(seed);
  std::vector<std::vector<int>> of(g.components);
  for (int c : freeCells(g)) of[g.label[c]].push_back(c);
  auto any = [&](const std::vector<int>& from) {
    return from[std::uniform_int_distribution<size_t>(0, from.size() - 1)(rng)];
  };
  for (int i = 0; i < g.components; ++i)
    for (int j = i; j < g.components; ++j)
      for (int k = 0; k < queriesPerPair; ++k) {
        const int a = any(of[i]), b = any(of[j]);
        SCOPED_TRACE(what + ": components " + std::to_string(i) + " and " + std::to_string(j) + ", query " +
                     std::to_string(k));
        if (also) also(P->space().toCoordinates(g.joints[a]), P->space().toCoordinates(g.joints[b]), i == j);
        const PlanResult pr = plan(*P, h, checker, g.joints[a], g.joints[b], po);
        if (i != j) {
          EXPECT_EQ(pr.status, PlanStatus::NoPathExists) << pr.message;
          EXPECT_TRUE(pr.certified) << pr.message;
          continue;
        }
        ASSERT_EQ(pr.status, PlanStatus::Success) << pr.message;
        EXPECT_TRUE(pr.certified);
        expectExecutedSegmentsFree(checker, pr.waypoints, what);
      }
}

} // namespace canny::planner::fixtures

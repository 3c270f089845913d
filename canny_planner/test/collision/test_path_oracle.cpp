// Oracle test: the exact checker against dense sampling with the constraints
// layer's static overlap predicate (Constraints::isFree), on random segments
// of every robot in config/robots among random boxes. A sample found in
// collision outside every reported interval is a false negative (must be 0).
// Default: 1-12 segments per robot and interpolation (ur5_like: 1, its
// cluttered segments take seconds each), step 1e-3. CANNY_FULL=1:
// 100000 segments, step 1e-4 (see docs/path_checking.md);
// CANNY_ORACLE_SEGMENTS=N overrides the segment count (e.g. for a robot
// whose 100000 do not fit the time at hand). Each robot prints one summary
// line: segments, samples, false negatives, false positives (reported
// collisions that no sample sees: contacts shorter than the step, or
// touching), uncertified reports, and the checker's own time.

#include <gtest/gtest.h>

#include <chrono>
#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "path_fixtures.h"

namespace canny::collision {
namespace {

bool full() {
  const char* f = std::getenv("CANNY_FULL");
  return f && std::string(f) == "1";
}

geometry::Scene randomBoxes(std::mt19937& rng, double extent, int count) {
  geometry::Scene scene;
  std::uniform_real_distribution<double> pos(-extent, extent), z(0.0, 0.5), size(0.05, 0.35), ang(-3.14, 3.14);
  for (int k = 0; k < count; ++k) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(ang(rng), Eigen::Vector3d::UnitZ()));
    scene.obstacles.push_back(testing::boxObstacle("box" + std::to_string(k), {size(rng), size(rng), size(rng)},
                                                   {pos(rng), pos(rng), z(rng)}, q));
  }
  return scene;
}

struct Case {
  const char* robot;
  double extent;
  int segments;  ///< default run; CANNY_FULL=1 runs 100000
};

class PathOracle : public ::testing::TestWithParam<Case> {};

TEST_P(PathOracle, NoFalseNegatives) {
  std::mt19937 rng(20260613);
  const Case c = GetParam();
  auto cons = testing::buildFromConfig(c.robot, randomBoxes(rng, c.extent, 8));
  const PathChecker checker(cons);
  const auto& space = cons->space();
  int segments = full() ? 100000 : c.segments;
  if (const char* n = std::getenv("CANNY_ORACLE_SEGMENTS")) segments = std::max(1, std::atoi(n));
  const double step = full() ? 1e-4 : 1e-3;
  constexpr double kTol = 1e-9;
  long misses = 0, samples = 0, colliding = 0, uncertified = 0, falsePositives = 0;
  double checkSeconds = 0;
  constraints::EvaluationWorkspace ws;
  for (int k = 0; k < segments; ++k) {
    const auto q0 = testing::randomJointValues(space, rng), q1 = testing::randomJointValues(space, rng);
    for (Interpolation in : {Interpolation::Algebraic, Interpolation::JointLinear}) {
      if (std::getenv("CANNY_DEBUG")) std::cerr << "segment " << k << " interp " << int(in) << std::endl;
      const auto t0 = std::chrono::steady_clock::now();
      const SegmentReport r = checker.checkJointValues(q0, q1, in);
      checkSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (std::getenv("CANNY_DEBUG")) {
        std::cerr << "ms " << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::cerr << "interp " << int(in) << " colliding " << r.colliding << " cert " << r.certified << ":";
        for (auto& iv : r.intervals) std::cerr << " [" << iv.first << "," << iv.second << "]";
        std::cerr << " nodes " << r.stats.nodes << " exact " << r.stats.pairsExact << " poly " << r.stats.literalsByPolynomial << "\n";
      }
      colliding += r.colliding;
      uncertified += !r.certified;
      const auto c0 = space.toCoordinates(q0), c1 = space.toCoordinates(q1);
      const int n = static_cast<int>(std::lround(1.0 / step));
      bool anySample = false;
      for (int i = 0; i <= n; ++i) {
        const double s = i * step;
        const auto x = in == Interpolation::Algebraic ? testing::algebraicPoint(space, c0, c1, s)
                                                      : space.toCoordinates(testing::jointLinearPoint(space, q0, q1, s));
        ++samples;
        if (cons->isFree(x.data(), ws)) continue;
        anySample = true;
        bool covered = false;
        for (const auto& iv : r.intervals) covered |= (iv.first - kTol <= s && s <= iv.second + kTol);
        if (!covered) {
          ++misses;
          ADD_FAILURE() << c.robot << " segment " << k << (in == Interpolation::Algebraic ? " algebraic" : " joint-linear")
                        << ": sample s=" << s << " collides but is not reported";
        }
      }
      falsePositives += r.colliding && !anySample;
    }
  }
  std::cout << "oracle " << c.robot << ": segments " << segments << " x 2 interpolations, step " << step
            << ", samples " << samples << ", false negatives " << misses << ", false positives " << falsePositives
            << ", colliding " << colliding << ", uncertified " << uncertified << ", checker " << checkSeconds
            << " s" << std::endl;
  RecordProperty("samples", std::to_string(samples));
  RecordProperty("colliding_segments", std::to_string(colliding));
  RecordProperty("uncertified_segments", std::to_string(uncertified));
  EXPECT_EQ(misses, 0);
  EXPECT_GT(colliding, 0);  // the scenes do get in the way
}

INSTANTIATE_TEST_SUITE_P(Robots, PathOracle,
                         ::testing::Values(Case{"planar_2r", 1.0, 12}, Case{"planar_3r", 1.0, 8},
                                           Case{"ur5_like", 0.8, 1}, Case{"free_box", 1.2, 12},
                                           Case{"se2_polygon", 1.5, 12}),
                         [](const auto& info) { return std::string(info.param.robot); });

} // namespace
} // namespace canny::collision

// Oracle test: the exact checker against dense sampling with the constraints
// layer's static overlap predicate (Constraints::isFree), on random segments
// between free configurations of every robot in config/robots among random
// boxes. A grid sample in
// collision outside every reported interval is a false negative (must be 0).
//
// The grid is i * step for i = 0..1/step. A grid point is either sampled
// (isFree) or skipped because it is proven free by conservative advancement,
// computed here and independent of the checker: at a free sample every pair
// the predicate tests (robot piece against obstacle piece or robot piece) is
// at least d apart, measured between the piece's bounding sphere (radius
// recomputed from its vertices) and the obstacle's vertex box or the other
// piece's sphere; every point of a piece moves at most V per unit s (a bound
// from the chain: per joint, the largest rate of its angle or displacement
// along the segment, times the largest distance from its axis to the piece,
// summed up the chain); so the pair cannot meet before s + d / V (two moving
// pieces: d / (V_a + V_b)), and the grid points before that are free. The
// result is the one of sampling every grid point, at a fraction of the cost.
// Grid points inside a reported interval are not evidence of a miss; they are
// sampled until one collides, and an interval that no grid point sees
// colliding (shorter than the step) is checked at its midpoint: a false
// positive is a certified interval (or decide mode's proven point) that the
// static predicate finds free there (touching, or a wrong report).
// Uncertified reports (treated as colliding by the planner) are counted
// apart and are never false positives.
//
// Two checker modes per segment: "decide" (stopAtFirstCollision, what the
// planner asks: the report claims [0, first) free and carries a proven
// colliding point, which must collide) and "full" (every interval).
// Default: a few segments per robot, step 1e-3, both modes. CANNY_FULL=1:
// 100000 segments at step 1e-4, decide mode on every segment and the full
// report on every 50th (CANNY_ORACLE_FULL_EVERY=N overrides); full reports of
// long colliding segments take up to a second each on ur5_like (see
// docs/path_checking.md). CANNY_ORACLE_SEGMENTS=N overrides the segment count.
// Each robot prints one summary line per mode.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>

#include "path_fixtures.h"

namespace canny::collision {
namespace {

bool full() {
  const char* f = std::getenv("CANNY_FULL");
  return f && std::string(f) == "1";
}

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::max(1, std::atoi(v)) : fallback;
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

/// Conservative advancement for the oracle's grid (see the file comment).
class Advancement {
public:
  explicit Advancement(const constraints::Constraints& cons) : cons_(cons) {
    const auto& space = cons.space();
    const auto& robot = space.robot();
    // Largest displacement of each joint's own translation (for the lever arms below it).
    std::vector<double> shift(robot.joints().size(), 0.0);
    for (size_t j = 0; j < robot.joints().size(); ++j) {
      const auto& J = robot.joints()[j];
      if (J.kind != cspace::JointKind::Prismatic) continue;
      const auto& L = J.mimicOf.empty() ? J : robot.joints()[robot.jointIndex(J.mimicOf)];
      shift[j] = std::max(std::abs(L.lower), std::abs(L.upper)) + (J.mimicOf.empty() ? 0.0 : std::abs(J.mimicOffset));
    }
    for (const auto& gj : space.groupJoints()) {
      const auto kind = robot.joints()[gj.joint].kind;
      if (kind != cspace::JointKind::Planar && kind != cspace::JointKind::Floating) continue;
      const int nT = kind == cspace::JointKind::Planar ? 2 : 3;
      double s2 = 0;
      for (int k = 0; k < nT; ++k) {
        const auto& b = space.box()[gj.firstCoordinate + k];
        s2 += std::pow(std::max(std::abs(b.lo()), std::abs(b.hi())), 2);
      }
      shift[gj.joint] = std::sqrt(s2);
    }
    for (const auto& P : cons.robotPieces()) {
      double r = 0;
      for (const auto& v : P.shape.vertices) r = std::max(r, (v - P.center).norm());
      radius_.push_back(r * (1 + 1e-12) + 1e-12);
      // Lever arms: joint of each body up the chain, with the distance bound
      // from its body's origin to any point of the piece.
      std::vector<std::pair<int, double>> arms;
      double below = P.center.norm() + radius_.back();
      for (int b = P.body; b >= 0 && robot.bodies()[b].joint >= 0; b = robot.bodies()[b].parent) {
        const int j = robot.bodies()[b].joint;
        arms.emplace_back(j, below);
        below += robot.bodies()[b].X_PJ.translation().norm() + shift[j];
      }
      arms_.push_back(arms);
    }
    for (const auto& O : cons.obstaclePieces()) {
      constraints::Box3 b{O.shape.vertices[0], O.shape.vertices[0]};
      for (const auto& v : O.shape.vertices) b.lo = b.lo.cwiseMin(v), b.hi = b.hi.cwiseMax(v);
      boxes_.push_back(b);
    }
  }

  /// Per-piece speed bounds of the segment (m per unit s).
  void setSegment(const std::vector<double>& q0, const std::vector<double>& q1, Interpolation in) {
    const auto& space = cons_.space();
    const auto& robot = space.robot();
    const auto c0 = space.toCoordinates(q0), c1 = space.toCoordinates(q1);
    // Per joint of the model: rate of rotation (rad per unit s) and of translation (m per unit s).
    std::vector<double> omega(robot.joints().size(), 0.0), vel(robot.joints().size(), 0.0);
    for (const auto& gj : space.groupJoints()) {
      const int c = gj.firstCoordinate, v = gj.firstValue;
      auto circleRate = [&](int ci, int vi) {
        if (in == Interpolation::JointLinear) return std::abs(q1[vi] - q0[vi]);
        // Half-angle vectors h0, h1 (dot >= 0), interpolated linearly: the
        // angle's rate is 2 |h0 x h1| / |h(s)|^2 and |h(s)|^2 >= (1 + h0.h1) / 2.
        const double d = std::atan2(c1[ci + 1], c1[ci]) - std::atan2(c0[ci + 1], c0[ci]);
        return 4 * std::abs(std::sin(d / 2)) / (1 + std::abs(std::cos(d / 2)));
      };
      switch (gj.chart) {
        case cspace::Chart::TanHalf:
          omega[gj.joint] = in == Interpolation::JointLinear ? std::abs(q1[v] - q0[v]) : 2 * std::abs(c1[c] - c0[c]);
          break;
        case cspace::Chart::Circle: omega[gj.joint] = circleRate(c, v); break;
        case cspace::Chart::Linear: vel[gj.joint] = std::abs(q1[v] - q0[v]); break;
        case cspace::Chart::Planar:
          vel[gj.joint] = std::hypot(q1[v] - q0[v], q1[v + 1] - q0[v + 1]);
          omega[gj.joint] = circleRate(c + 2, v + 2);
          break;
        case cspace::Chart::Floating: {
          vel[gj.joint] = std::sqrt(std::pow(q1[v] - q0[v], 2) + std::pow(q1[v + 1] - q0[v + 1], 2) +
                                    std::pow(q1[v + 2] - q0[v + 2], 2));
          double d = 0, diff2 = 0;
          for (int i = 0; i < 4; ++i) d += c0[c + 3 + i] * c1[c + 3 + i];
          const double sg = d < 0 ? -1.0 : 1.0;
          for (int i = 0; i < 4; ++i) diff2 += std::pow(sg * c1[c + 3 + i] - c0[c + 3 + i], 2);
          // Slerp turns at the constant rate 2 acos|d|; the normalized linear
          // quaternion at most 2 |q1 - q0| / min |q(s)|, min |q(s)|^2 = (1 + |d|) / 2.
          omega[gj.joint] = in == Interpolation::JointLinear ? 2 * std::acos(std::min(1.0, std::abs(d)))
                                                             : 2 * std::sqrt(diff2) / std::sqrt((1 + std::abs(d)) / 2);
          break;
        }
      }
    }
    for (size_t j = 0; j < robot.joints().size(); ++j) {
      const auto& J = robot.joints()[j];
      if (J.mimicOf.empty()) continue;
      const int src = robot.jointIndex(J.mimicOf);
      omega[j] = omega[src], vel[j] = vel[src];  // multiplier +-1
    }
    speed_.assign(arms_.size(), 0.0);
    for (size_t i = 0; i < arms_.size(); ++i)
      for (const auto& [j, arm] : arms_[i]) speed_[i] += vel[j] + omega[j] * arm;
    for (double& v : speed_) v = v * (1 + 1e-9) + 1e-12;
  }

  /// After isFree(x, ws) returned true at s: how far in s every pair is
  /// proven apart.
  double freeReach(const constraints::EvaluationWorkspace& ws) const {
    const auto& pieces = cons_.robotPieces();
    centers_.resize(pieces.size());
    for (size_t i = 0; i < pieces.size(); ++i) {
      const auto c = ws.X[pieces[i].body].apply(pieces[i].center);
      centers_[i] = Eigen::Vector3d(c.x, c.y, c.z);
    }
    double reach = std::numeric_limits<double>::infinity();
    for (const auto& p : cons_.pairs()) {
      const int a = p.robotPiece;
      double gap, closing;
      if (p.self) {
        gap = (centers_[a] - centers_[p.other]).norm() - radius_[a] - radius_[p.other];
        closing = speed_[a] + speed_[p.other];
      } else {
        const auto& b = boxes_[p.other];
        gap = (b.lo - centers_[a]).cwiseMax(centers_[a] - b.hi).cwiseMax(0.0).norm() - radius_[a];
        closing = speed_[a];
      }
      if (!(gap > 0)) return 0.0;  // NaN included
      if (closing > 0) reach = std::min(reach, gap / closing);
    }
    return std::min(reach * (1 - 1e-9), 2.0);  // no pairs: past the segment
  }

private:
  const constraints::Constraints& cons_;
  std::vector<double> radius_, speed_;
  std::vector<std::vector<std::pair<int, double>>> arms_;
  std::vector<constraints::Box3> boxes_;
  mutable std::vector<Eigen::Vector3d> centers_;
};

struct Case {
  const char* robot;
  double extent;
  int segments;  ///< default run; CANNY_FULL=1 runs 100000
};

struct Tally {
  long segments = 0, checked = 0, grid = 0, misses = 0, colliding = 0, uncertified = 0, falsePositives = 0;
  double checkSeconds = 0;
};

class PathOracle : public ::testing::TestWithParam<Case> {};

TEST_P(PathOracle, NoFalseNegatives) {
  std::mt19937 rng(20260613);
  const Case c = GetParam();
  auto cons = testing::buildFromConfig(c.robot, randomBoxes(rng, c.extent, 8));
  const auto& space = cons->space();
  PathCheckOptions decideOptions;
  decideOptions.stopAtFirstCollision = true;
  const PathChecker fullChecker(cons), decideChecker(cons, decideOptions);
  const int segments = envInt("CANNY_ORACLE_SEGMENTS", full() ? 100000 : c.segments);
  const int fullEvery = envInt("CANNY_ORACLE_FULL_EVERY", full() ? 50 : 1);
  const double step = full() ? 1e-4 : 1e-3;
  const long n = std::lround(1.0 / step);
  constexpr double kTol = 1e-9;
  Advancement advance(*cons);
  constraints::EvaluationWorkspace ws;
  Tally tally[2];  // decide, full
  for (int k = 0; k < segments; ++k) {
    // End points free, as the planner's segments are (a segment from a
    // colliding start only tells that it starts in collision).
    auto freeValues = [&] {
      for (;;) {
        auto q = testing::randomJointValues(space, rng);
        if (cons->isFree(space.toCoordinates(q).data(), ws)) return q;
      }
    };
    const auto q0 = freeValues(), q1 = freeValues();
    const auto c0 = space.toCoordinates(q0), c1 = space.toCoordinates(q1);
    for (Interpolation in : {Interpolation::Algebraic, Interpolation::JointLinear}) {
      auto pointAt = [&](double s) {
        return in == Interpolation::Algebraic ? testing::algebraicPoint(space, c0, c1, s)
                                              : space.toCoordinates(testing::jointLinearPoint(space, q0, q1, s));
      };
      advance.setSegment(q0, q1, in);
      bool decideFree = false;  // the decision mode's answer
      for (int mode = 0; mode < 2; ++mode) {
        if (mode == 1 && k % fullEvery != 0) continue;
        Tally& t = tally[mode];
        const auto t0 = std::chrono::steady_clock::now();
        const SegmentReport r = (mode == 0 ? decideChecker : fullChecker).checkJointValues(q0, q1, in);
        t.checkSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (mode == 0) decideFree = !r.colliding && r.certified;
        ++t.segments;
        t.colliding += r.colliding;
        t.uncertified += !r.certified;
        t.grid += n + 1;
        const char* what = mode == 0 ? " decide" : " full";
        const char* interp = in == Interpolation::Algebraic ? " algebraic" : " joint-linear";
        // Per reported interval: a grid point inside it was seen colliding.
        std::vector<char> seen(r.intervals.size(), 0);
        for (long i = 0; i <= n;) {
          const double s = i * step;
          const auto cover = std::find_if(r.intervals.begin(), r.intervals.end(), [&](const auto& iv) {
            return iv.first - kTol <= s && s <= iv.second + kTol;
          });
          const size_t ci = static_cast<size_t>(cover - r.intervals.begin());
          if (cover != r.intervals.end() && (mode == 0 || seen[ci])) {
            i = std::max(i + 1, static_cast<long>(std::floor((cover->second + kTol) / step)) + 1);
            continue;
          }
          const auto x = pointAt(s);
          ++t.checked;
          if (!cons->isFree(x.data(), ws)) {
            if (cover != r.intervals.end()) {
              seen[ci] = 1;
            } else {
              ++t.misses;
              ADD_FAILURE() << c.robot << " segment " << k << interp << what << ": sample s=" << s
                            << " collides but is not reported";
            }
            ++i;
            continue;
          }
          i += static_cast<long>(std::floor(advance.freeReach(ws) / step)) + 1;
        }
        // A certified collision must collide: decide mode at its proven point;
        // the full report in every interval (one no grid point saw colliding,
        // e.g. shorter than the step, at its midpoint).
        std::vector<double> claims;
        if (mode == 0 && r.colliding) {
          claims.push_back(r.contacts.empty() ? r.intervals.front().first : r.contacts.front().s);
        } else if (mode == 1) {
          for (size_t ci = 0; ci < r.intervals.size(); ++ci)
            if (!seen[ci]) claims.push_back(0.5 * (r.intervals[ci].first + r.intervals[ci].second));
        }
        for (double s : claims) {
          const auto x = pointAt(s);
          const bool fp = r.certified && cons->isFree(x.data(), ws);
          t.falsePositives += fp;
          if (fp) std::cout << c.robot << " segment " << k << interp << what << ": reported collision at s=" << s
                            << " is free by the static predicate" << std::endl;
        }
      }
      // certifiedFree(), the planner's question, asked of the full-report
      // checker, decides as the decision mode does (the mode it forces; its
      // "free" is then checked against the samples above with mode 0).
      EXPECT_EQ(fullChecker.certifiedFree(q0, q1, in), decideFree) << c.robot << " segment " << k;
    }
  }
  for (int mode = 0; mode < 2; ++mode) {
    const Tally& t = tally[mode];
    std::cout << "oracle " << c.robot << (mode == 0 ? " decide" : " full") << ": segments " << t.segments
              << " (both interpolations counted), step " << step << ", grid points " << t.grid << ", sampled "
              << t.checked << ", false negatives " << t.misses << ", false positives " << t.falsePositives
              << ", colliding " << t.colliding << ", uncertified " << t.uncertified << ", checker " << t.checkSeconds
              << " s" << std::endl;
    EXPECT_EQ(t.misses, 0);
    EXPECT_GT(t.colliding, 0);  // the scenes do get in the way
  }
  RecordProperty("grid_points", std::to_string(tally[0].grid + tally[1].grid));
  RecordProperty("colliding_segments", std::to_string(tally[0].colliding + tally[1].colliding));
  RecordProperty("uncertified_segments", std::to_string(tally[0].uncertified + tally[1].uncertified));
}

INSTANTIATE_TEST_SUITE_P(Robots, PathOracle,
                         ::testing::Values(Case{"planar_2r", 1.0, 12}, Case{"planar_3r", 1.0, 8},
                                           Case{"ur5_like", 0.8, 1}, Case{"free_box", 1.2, 12},
                                           Case{"se2_polygon", 1.5, 12}),
                         [](const auto& info) { return std::string(info.param.robot); });

} // namespace
} // namespace canny::collision

// The certified sweep's ingredients: ball arithmetic encloses the exact
// result, ball poses enclose the chain, motion bounds hold on sampled paths,
// and the "free or not" mode agrees with the full report.

#include <gtest/gtest.h>

#include <random>

#include "../../src/collision/ball.h"
#include "../../src/collision/sweep.h"
#include "path_fixtures.h"

namespace canny::collision {
namespace {

using detail::Ball;

TEST(Ball, EnclosesLongDoubleChains) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int t = 0; t < 2000; ++t) {
    Ball b(u(rng));
    long double x = b.m;
    for (int k = 0; k < 30; ++k) {
      const double c = u(rng);
      switch (k % 4) {
        case 0: b = b * Ball(c), x *= c; break;
        case 1: b = b + Ball(c), x += c; break;
        case 2: b = b - Ball(c) * Ball(c), x -= static_cast<long double>(c) * c; break;
        default: b = b * 0.37, x *= 0.37L; break;
      }
    }
    // long double carries 11 more bits than the radii account for.
    ASSERT_LE(static_cast<long double>(b.lo()), x) << t;
    ASSERT_GE(static_cast<long double>(b.hi()), x) << t;
  }
}

TEST(Ball, ChainEnclosesLongDoublePoses) {
  auto cons = testing::buildFromConfig("ur5_like", geometry::Scene{});
  const auto& space = cons->space();
  std::mt19937 rng(5);
  for (int t = 0; t < 200; ++t) {
    const auto c = space.toCoordinates(testing::randomJointValues(space, rng));
    std::vector<cspace::JointInput<long double>> inL;
    std::vector<cspace::JointInput<Ball>> inB;
    std::vector<long double> cl(c.begin(), c.end());
    space.jointInputs(cl.data(), inL);
    std::vector<Ball> cb(c.begin(), c.end());
    space.jointInputs(cb.data(), inB);
    std::vector<cspace::HTransform<long double>> XL;
    std::vector<cspace::HTransform<Ball>> XB;
    space.bodyTransforms(inL, XL);
    space.bodyTransforms(inB, XB);
    for (size_t k = 0; k < XL.size(); ++k)
      for (int i = 0; i < 9; ++i) {
        ASSERT_LE(static_cast<long double>(XB[k].m[i].lo()), XL[k].m[i]);
        ASSERT_GE(static_cast<long double>(XB[k].m[i].hi()), XL[k].m[i]);
      }
  }
}

/// |v(s) - v(m)| <= motionBound for every vertex, on sampled s, both interpolations.
TEST(Sweep, MotionBoundsHoldOnSampledPaths) {
  for (const char* robot : {"ur5_like", "free_box", "se2_polygon", "planar_3r"}) {
    auto cons = testing::buildFromConfig(robot, geometry::Scene{});
    const auto& space = cons->space();
    const detail::SweepModel model(*cons);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> U(0, 1);
    double worst = 0;
    for (int t = 0; t < 40; ++t) {
      const auto q0 = testing::randomJointValues(space, rng), q1 = testing::randomJointValues(space, rng);
      const auto c0 = space.toCoordinates(q0), c1 = space.toCoordinates(q1);
      const detail::JointLinearMotion jl(space, q0, q1);
      const detail::AlgebraicMotion alg(space, c0, c1);
      for (int node = 0; node < 4; ++node) {
        const double w = std::ldexp(1.0, -node * 3), a = U(rng) * (1 - w), b = a + w, m = 0.5 * (a + b);
        for (int which = 0; which < 2; ++which) {
          const detail::SegmentMotion& mo = which ? static_cast<const detail::SegmentMotion&>(jl) : alg;
          auto posesAt = [&](double s) {
            std::vector<cspace::HTransform<double>> X;
            const auto x = which ? space.toCoordinates(testing::jointLinearPoint(space, q0, q1, s))
                                 : testing::algebraicPoint(space, c0, c1, s);
            space.bodyTransformsAt(x.data(), X);
            return X;
          };
          const auto Xm = posesAt(m);
          for (int i = 0; i <= 16; ++i) {
            const auto Xs = posesAt(a + (b - a) * i / 16.0);
            for (size_t p = 0; p < model.pieces.size(); ++p) {
              const double bound = detail::motionBound(model, mo, static_cast<int>(p), a, b);
              const auto& sp = model.pieces[p];
              for (const auto& v : sp.shape->vertices) {
                auto at = [&](const cspace::HTransform<double>& X) {
                  return Eigen::Vector3d(X.m[0] * v.x() + X.m[1] * v.y() + X.m[2] * v.z() + X.t.x,
                                         X.m[3] * v.x() + X.m[4] * v.y() + X.m[5] * v.z() + X.t.y,
                                         X.m[6] * v.x() + X.m[7] * v.y() + X.m[8] * v.z() + X.t.z);
                };
                const double moved = (at(Xs[sp.body]) - at(Xm[sp.body])).norm();
                ASSERT_LE(moved, bound + 1e-12) << robot << " piece " << p << (which ? " joint-linear" : " algebraic");
                if (bound > 1e-9) worst = std::max(worst, moved / bound);
              }
            }
          }
        }
      }
    }
    EXPECT_GT(worst, 0.05) << robot << ": the bound should not be vacuous";
  }
}

/// A self pair's relative bounds: the vertices of each piece, seen from the
/// two bodies' common ancestor (found here from the body tree), move no more
/// than motionBound over the lever entries the model keeps for the pair.
TEST(Sweep, SelfPairRelativeMotionBoundsHold) {
  for (const char* robot : {"ur5_like", "planar_3r"}) {
    auto cons = testing::buildFromConfig(robot, geometry::Scene{});
    const auto& space = cons->space();
    const auto& bodies = space.robot().bodies();
    const detail::SweepModel model(*cons);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(0, 1);
    int selfPairs = 0, shorter = 0;
    double worst = 0;
    for (const auto& pr : model.pairs) {
      if (!pr.self) continue;
      ++selfPairs;
      const int bp = model.pieces[pr.piece].body, bq = model.pieces[pr.other].body;
      std::vector<int> upP;
      for (int b = bp;; b = bodies[b].parent) {
        upP.push_back(b);
        if (b == 0) break;
      }
      int anc = bq;
      while (std::find(upP.begin(), upP.end(), anc) == upP.end()) anc = bodies[anc].parent;
      shorter += pr.leversP < static_cast<int>(model.pieces[pr.piece].lever.size());
      for (int t = 0; t < 6; ++t) {
        const auto q0 = testing::randomJointValues(space, rng), q1 = testing::randomJointValues(space, rng);
        const detail::JointLinearMotion jl(space, q0, q1);
        const double w = std::ldexp(1.0, -2 * (t % 3)), a = U(rng) * (1 - w), b = a + w, m = 0.5 * (a + b);
        auto local = [&](double s, int piece, const Eigen::Vector3d& v) {
          std::vector<cspace::HTransform<double>> X;
          const auto x = space.toCoordinates(testing::jointLinearPoint(space, q0, q1, s));
          space.bodyTransformsAt(x.data(), X);
          auto world = [&](const cspace::HTransform<double>& T, const Eigen::Vector3d& y) {
            return Eigen::Vector3d(T.m[0] * y.x() + T.m[1] * y.y() + T.m[2] * y.z() + T.t.x,
                                   T.m[3] * y.x() + T.m[4] * y.y() + T.m[5] * y.z() + T.t.y,
                                   T.m[6] * y.x() + T.m[7] * y.y() + T.m[8] * y.z() + T.t.z);
          };
          const Eigen::Vector3d p = world(X[model.pieces[piece].body], v);
          const auto& A = X[anc];
          const Eigen::Vector3d r = p - Eigen::Vector3d(A.t.x, A.t.y, A.t.z);
          // The ancestor's rotation is orthonormal: its transpose inverts it.
          return Eigen::Vector3d(A.m[0] * r.x() + A.m[3] * r.y() + A.m[6] * r.z(),
                                 A.m[1] * r.x() + A.m[4] * r.y() + A.m[7] * r.z(),
                                 A.m[2] * r.x() + A.m[5] * r.y() + A.m[8] * r.z());
        };
        for (const auto& [piece, levers] : {std::pair{pr.piece, pr.leversP}, std::pair{pr.other, pr.leversQ}}) {
          const double bound = detail::motionBound(model, jl, piece, a, b, levers);
          for (const auto& v : model.pieces[piece].shape->vertices) {
            const Eigen::Vector3d at = local(m, piece, v);
            for (int i = 0; i <= 8; ++i) {
              const double moved = (local(a + (b - a) * i / 8.0, piece, v) - at).norm();
              ASSERT_LE(moved, bound + 1e-12) << robot << " pieces " << pr.piece << "/" << pr.other;
              if (bound > 1e-9) worst = std::max(worst, moved / bound);
            }
          }
        }
      }
    }
    EXPECT_GT(selfPairs, 0) << robot;
    EXPECT_GT(shorter, 0) << robot << ": no self pair has a common ancestor below the root";
    EXPECT_GT(worst, 0.05) << robot << ": the bound should not be vacuous";
  }
}

TEST(Sweep, DecisionModeFindsTheThinWall) {
  geometry::Scene scene;
  scene.obstacles.push_back(testing::boxObstacle("wall", {0.002, 2.0, 2.0}, {0, 0, 0}));
  const std::string urdf = R"(<robot name="cube"><link name="world"/>
    <joint name="free" type="floating"><parent link="world"/><child link="cube"/></joint>
    <link name="cube"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link></robot>)";
  auto robot = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfString(urdf));
  cspace::GroupSpec g;
  g.joints = {"free"};
  g.hasWorkspace = true;
  g.workspace.lo = Eigen::Vector3d(-1, -1, -1);
  g.workspace.hi = Eigen::Vector3d(1, 1, 1);
  PathCheckOptions o;
  o.stopAtFirstCollision = true;
  const PathChecker checker(testing::build(robot, g, scene), o);
  for (Interpolation in : {Interpolation::Algebraic, Interpolation::JointLinear}) {
    const SegmentReport r = checker.checkJointValues({-0.5, 0.1, 0.2, 0, 0, 0, 1}, {0.5, 0.1, 0.2, 0, 0, 0, 1}, in);
    ASSERT_TRUE(r.colliding);
    EXPECT_TRUE(r.certified);
    ASSERT_EQ(r.intervals.size(), 1u);
    EXPECT_LE(*r.firstContact, 0.449 + 1e-9);
    EXPECT_EQ(r.intervals[0].second, 1.0);
    ASSERT_EQ(r.contacts.size(), 1u);
    EXPECT_EQ(r.contacts[0].obstacle, "wall");
    const SegmentReport f = checker.checkJointValues({-0.5, 1.5, 0.2, 0, 0, 0, 1}, {0.5, 1.5, 0.2, 0, 0, 0, 1}, in);
    EXPECT_FALSE(f.colliding);
    EXPECT_TRUE(f.certified);
  }
}

/// On random ur5_like segments among boxes, the decision agrees with the full
/// report, and its proven point lies in a reported interval.
TEST(Sweep, DecisionModeAgreesWithFullReport) {
  std::mt19937 rng(17);
  geometry::Scene scene;
  std::uniform_real_distribution<double> pos(-0.7, 0.7), z(0.0, 0.6), size(0.05, 0.2);
  for (int k = 0; k < 10; ++k)
    scene.obstacles.push_back(testing::boxObstacle("b" + std::to_string(k), {size(rng), size(rng), size(rng)},
                                                   {pos(rng), pos(rng), z(rng)}));
  auto cons = testing::buildFromConfig("ur5_like", scene);
  PathCheckOptions o;
  o.stopAtFirstCollision = true;
  const PathChecker decide(cons, o), full(cons);
  int colliding = 0;
  for (int t = 0; t < 8; ++t) {
    const auto q0 = testing::randomJointValues(cons->space(), rng);
    auto q1 = testing::randomJointValues(cons->space(), rng);
    q1 = testing::jointLinearPoint(cons->space(), q0, q1, 0.3);
    for (Interpolation in : {Interpolation::Algebraic, Interpolation::JointLinear}) {
      const SegmentReport d = decide.checkJointValues(q0, q1, in), f = full.checkJointValues(q0, q1, in);
      if (!d.certified || !f.certified) continue;
      ASSERT_EQ(d.colliding, f.colliding) << "segment " << t;
      if (!d.colliding) continue;
      ++colliding;
      const double s = d.contacts.at(0).s;
      bool inside = false;
      for (const auto& iv : f.intervals) inside |= iv.first - 1e-9 <= s && s <= iv.second + 1e-9;
      EXPECT_TRUE(inside) << "segment " << t << " proven point " << s;
    }
  }
  EXPECT_GT(colliding, 0);
}

} // namespace
} // namespace canny::collision

#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "canny_planner/algebra/dual.h"
#include "canny_planner/algebra/error.h"
#include "canny_planner/cspace/configuration_space.h"

using namespace canny;
using namespace canny::cspace;

namespace {

std::string robotPath(const std::string& name) {
  return std::string(CANNY_SOURCE_DIR) + "/config/robots/" + name;
}

ConfigurationSpace load(const std::string& name) {
  auto robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(robotPath(name + ".urdf")));
  return ConfigurationSpace(robot, loadGroupSpecFile(robotPath(name + ".yaml")));
}

std::vector<double> randomJointValues(const ConfigurationSpace& cs, std::mt19937& rng) {
  std::vector<double> v;
  std::uniform_real_distribution<double> U(0, 1);
  for (const auto& gj : cs.groupJoints()) {
    const JointModel& jm = cs.robot().joints()[gj.joint];
    switch (gj.chart) {
      case Chart::TanHalf:
      case Chart::Linear:
        v.push_back(jm.lower + (jm.upper - jm.lower) * U(rng));
        break;
      case Chart::Circle:
        v.push_back(jm.hasLimits ? jm.lower + (jm.upper - jm.lower) * U(rng) : -M_PI + 2 * M_PI * U(rng));
        break;
      case Chart::Planar:
        v.push_back(-1 + 2 * U(rng));
        v.push_back(-1 + 2 * U(rng));
        v.push_back(-M_PI + 2 * M_PI * U(rng));
        break;
      case Chart::Floating: {
        for (int i = 0; i < 3; ++i) v.push_back(0.2 + U(rng));
        Eigen::Quaterniond q = Eigen::Quaterniond::UnitRandom();
        v.push_back(q.x());
        v.push_back(q.y());
        v.push_back(q.z());
        v.push_back(q.w());
        break;
      }
    }
  }
  return v;
}

} // namespace

struct RobotCase {
  const char* name;
  int dimension;
  int values;
  int equalities;
};

class RobotTable : public ::testing::TestWithParam<RobotCase> {};

TEST_P(RobotTable, DimensionsAndRoundTrip) {
  const RobotCase rc = GetParam();
  ConfigurationSpace cs = load(rc.name);
  EXPECT_EQ(cs.dimension(), rc.dimension);
  EXPECT_EQ(cs.numJointValues(), rc.values);
  EXPECT_EQ(cs.numEqualities(), rc.equalities);
  std::mt19937 rng(7);
  for (int it = 0; it < 200; ++it) {
    auto v = randomJointValues(cs, rng);
    auto x = cs.toCoordinates(v);
    for (int i = 0; i < cs.dimension(); ++i) {
      EXPECT_GE(x[i], cs.box()[i].lo() - 1e-12);
      EXPECT_LE(x[i], cs.box()[i].hi() + 1e-12);
    }
    for (int k = 0; k < cs.numEqualities(); ++k) EXPECT_NEAR(cs.equality(k, x.data()), 0.0, 1e-12);
    auto v2 = cs.toJointValues(x);
    auto x2 = cs.toCoordinates(v2);
    for (int i = 0; i < cs.dimension(); ++i) EXPECT_NEAR(x[i], x2[i], 1e-9);
  }
}

TEST_P(RobotTable, OneDistinctNamePerJointValue) {
  // What a sensor_msgs/JointState names: every value of a planar or floating
  // joint by its own name, in the order toCoordinates() reads them.
  const ConfigurationSpace cs = load(GetParam().name);
  const std::vector<std::string> names = cs.valueNames();
  ASSERT_EQ(static_cast<int>(names.size()), cs.numJointValues());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const auto& gj : cs.groupJoints()) {
    const std::string& joint = cs.robot().joints()[gj.joint].name;
    const std::string first = names[gj.firstValue];
    if (gj.chart == Chart::Planar) {
      EXPECT_EQ(first, joint + "/x");
      EXPECT_EQ(names[gj.firstValue + 2], joint + "/theta");
    } else if (gj.chart == Chart::Floating) {
      EXPECT_EQ(first, joint + "/x");
      EXPECT_EQ(names[gj.firstValue + 3], joint + "/qx");
      EXPECT_EQ(names[gj.firstValue + 6], joint + "/qw");
    } else {
      EXPECT_EQ(first, joint);
    }
  }
}

TEST_P(RobotTable, HomogeneousChainMatchesNormalizedChain) {
  // The interval chain (denominators kept) must enclose the double chain.
  ConfigurationSpace cs = load(GetParam().name);
  std::mt19937 rng(3);
  for (int it = 0; it < 50; ++it) {
    auto x = cs.toCoordinates(randomJointValues(cs, rng));
    std::vector<HTransform<double>> Xd;
    cs.bodyTransformsAt(x.data(), Xd);
    std::vector<algebra::Interval> xi(x.begin(), x.end());
    std::vector<HTransform<algebra::Interval>> Xi;
    cs.bodyTransformsAt(xi.data(), Xi);
    for (size_t b = 0; b < Xd.size(); ++b) {
      for (int k = 0; k < 9; ++k) {
        algebra::Interval r = Xi[b].m[k] / Xi[b].w;
        EXPECT_TRUE(r.contains(Xd[b].m[k]) || std::fabs(r.mid() - Xd[b].m[k]) < 1e-13);
      }
      // Rotation part is orthonormal.
      auto P = cs.bodyPoses(x)[b];
      EXPECT_NEAR((P.linear() * P.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    }
  }
}

TEST_P(RobotTable, BoxTransformsEncloseEveryConfigurationOfTheBox) {
  // Over a coordinate box the interval chain (tan-half joints as cos/sin of
  // their angle ranges) encloses the chain at sampled configurations inside.
  ConfigurationSpace cs = load(GetParam().name);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  for (int it = 0; it < 30; ++it) {
    auto x = cs.toCoordinates(randomJointValues(cs, rng));
    std::vector<algebra::Interval> box(x.size());
    for (size_t i = 0; i < x.size(); ++i) {
      const double w = 0.001 + 0.2 * U(rng);
      box[i] = algebra::Interval(x[i] - w, x[i] + w);
    }
    std::vector<HTransform<algebra::Interval>> Xi;
    cs.bodyTransformsAt(box.data(), Xi);
    for (int s = 0; s < 20; ++s) {
      std::vector<double> y(x.size());
      for (size_t i = 0; i < y.size(); ++i) y[i] = box[i].lo() + box[i].width() * U(rng);
      std::vector<HTransform<double>> Xd;
      cs.bodyTransformsAt(y.data(), Xd);  // normalized (w = 1)
      for (size_t b = 0; b < Xd.size(); ++b) {
        for (int k = 0; k < 9; ++k) EXPECT_TRUE((Xi[b].m[k] / Xi[b].w).contains(Xd[b].m[k])) << "body " << b;
        for (int k = 0; k < 3; ++k) EXPECT_TRUE((Xi[b].t[k] / Xi[b].w).contains(Xd[b].t[k])) << "body " << b;
      }
    }
  }
}

TEST(ConfigurationSpace, BoxTransformsStayTightAtLargeTanHalfValues) {
  // Puma joint 1 near 160 deg (u about 5.4), a u interval 0.05 wide: the
  // rotation entries are enclosed to the width of the angle range (about
  // 3 mrad), not to the few per cent of the rational form's numerator and
  // denominator enclosed apart.
  ConfigurationSpace cs = load("puma3");
  const double u = std::tan(0.5 * 2.7), h = 0.025;
  std::vector<algebra::Interval> box{algebra::Interval(u - h, u + h), algebra::Interval(0.1, 0.1001),
                                     algebra::Interval(0.2, 0.2001)};
  std::vector<HTransform<algebra::Interval>> Xi;
  cs.bodyTransformsAt(box.data(), Xi);
  const double angleWidth = 2 * (std::atan(u + h) - std::atan(u - h));
  for (int k = 0; k < 9; ++k) EXPECT_LT((Xi[1].m[k] / Xi[1].w).width(), 1.5 * angleWidth + 1e-9) << k;
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotTable,
                         ::testing::Values(RobotCase{"default_arm", 3, 3, 0}, RobotCase{"planar_2r", 2, 2, 0},
                                           RobotCase{"planar_3r", 3, 3, 0}, RobotCase{"ur5_like", 7, 6, 1},
                                           RobotCase{"puma3", 3, 3, 0}, RobotCase{"free_box", 7, 7, 1},
                                           RobotCase{"se2_polygon", 4, 3, 1}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ConfigurationSpace, ForwardKinematicsOfDefaultArm) {
  ConfigurationSpace cs = load("default_arm");
  auto x = cs.toCoordinates({M_PI / 2, -M_PI / 2, 0.0});
  auto P = cs.bodyPoses(x);
  // link3 frame: joint1 turns +90 deg (x -> y), link1 reaches (0, 0.5), joint2
  // turns back, link2 reaches (0.4, 0.5).
  EXPECT_NEAR(P[3].translation().x(), 0.4, 1e-12);
  EXPECT_NEAR(P[3].translation().y(), 0.5, 1e-12);
  EXPECT_NEAR(P[3].translation().z(), 0.0, 1e-12);
}

TEST(ConfigurationSpace, Ur5LikeMatchesDenavitHartenberg) {
  ConfigurationSpace cs = load("ur5_like");
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double al[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int it = 0; it < 20; ++it) {
    std::vector<double> q(6);
    for (auto& v : q) v = U(rng);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 0; i < 6; ++i) {
      T = T * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(a[i], 0, d[i]) *
          Eigen::AngleAxisd(al[i], Eigen::Vector3d::UnitX());
    }
    auto P = cs.bodyPoses(cs.toCoordinates(q));
    Eigen::Isometry3d tool = P.back() * cs.robot().linkInBody("tool0");
    EXPECT_NEAR((tool.translation() - T.translation()).norm(), 0, 1e-9);
  }
}

TEST(ConfigurationSpace, GradientOfChainByDualNumbers) {
  ConfigurationSpace cs = load("puma3");
  using D = algebra::Dual<double, Eigen::Dynamic>;
  std::vector<double> x = cs.toCoordinates({0.3, -1.0, 1.2});
  std::vector<D> xd;
  for (int i = 0; i < 3; ++i) xd.push_back(D::variable(x[i], i, 3));
  std::vector<HTransform<D>> X;
  cs.bodyTransformsAt(xd.data(), X);
  const auto& T = X.back();
  D px = T.t.x / T.w;
  for (int i = 0; i < 3; ++i) {
    auto xp = x, xm = x;
    const double h = 1e-6;
    xp[i] += h;
    xm[i] -= h;
    double fd = (cs.bodyPoses(xp).back().translation().x() - cs.bodyPoses(xm).back().translation().x()) / (2 * h);
    EXPECT_NEAR(px.grad(i), fd, 1e-6);
  }
}

// Angles of circles wound by whole turns towards a reference: the same
// configuration, the short way from the reference; other joints untouched.
TEST_P(RobotTable, WindNearKeepsTheConfigurationAndTurnsTheShortWay) {
  const ConfigurationSpace cs = load(GetParam().name);
  std::mt19937 rng(5);
  for (int k = 0; k < 50; ++k) {
    const std::vector<double> q = randomJointValues(cs, rng), ref = randomJointValues(cs, rng);
    std::vector<double> shifted = ref;
    for (double& v : shifted) v += 2 * M_PI * ((k % 5) - 2);  // the reference wound on by whole turns
    const std::vector<double> x = cs.toCoordinates(q);
    const std::vector<double> w = cs.toJointValuesNear(x, shifted);
    ASSERT_EQ(w, cs.windNear(cs.toJointValues(x), shifted));
    const std::vector<double> y = cs.toCoordinates(w);
    for (size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(y[i], x[i], 1e-9) << i;
    const std::vector<double> plain = cs.toJointValues(x);
    for (const auto& gj : cs.groupJoints()) {
      const JointModel& jm = cs.robot().joints()[gj.joint];
      const bool circle = gj.chart == Chart::Circle || gj.chart == Chart::Planar;
      const int j = gj.firstValue + (gj.chart == Chart::Planar ? 2 : 0);
      for (int v = gj.firstValue; v < gj.firstValue + gj.numValues; ++v)
        if (!circle || v != j) EXPECT_EQ(w[v], plain[v]) << "value " << v;
      if (circle && !(jm.hasLimits && gj.chart == Chart::Circle)) {
        EXPECT_LE(std::fabs(w[j] - shifted[j]), M_PI + 1e-9) << "value " << j;
        EXPECT_NEAR(std::remainder(w[j] - plain[j], 2 * M_PI), 0.0, 1e-9);
      }
    }
  }
  EXPECT_THROW(cs.windNear({}, {}), Error);
}

TEST(ConfigurationSpace, BadInput) {
  auto robot = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(robotPath("default_arm.urdf")));
  GroupSpec g;
  g.joints = {"joint1", "nonexistent"};
  try {
    ConfigurationSpace cs(robot, g);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nonexistent"), std::string::npos);
  }
  ConfigurationSpace cs(robot, GroupSpec{});
  EXPECT_THROW(cs.toCoordinates({0, 0}), Error);
  try {
    cs.toCoordinates({0, 3.0, 0});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("joint2"), std::string::npos);
  }
  EXPECT_THROW(cs.toCoordinates({0, std::nan(""), 0}), Error);
  auto free = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(robotPath("free_box.urdf")));
  try {
    ConfigurationSpace c2(free, GroupSpec{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("free"), std::string::npos);
  }
}

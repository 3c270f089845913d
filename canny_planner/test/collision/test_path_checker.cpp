// Exact cases of the path checker (thesis §2.4): tunnelling through a thin
// wall, contacts exactly at s = 0 and s = 1, grazing (double root), sliding
// contact, self-collision, input errors.

#include <gtest/gtest.h>

#include "path_fixtures.h"

namespace canny::collision {
namespace {

using testing::boxObstacle;

/// A floating cube of edge `edge` (metres) in the workspace [-1, 1]^3.
std::shared_ptr<const cspace::RobotModel> floatingCube(double edge) {
  const std::string e = std::to_string(edge);
  const std::string urdf = R"(<robot name="cube"><link name="world"/>
    <joint name="free" type="floating"><parent link="world"/><child link="cube"/></joint>
    <link name="cube"><collision><geometry><box size=")" + e + " " + e + " " + e +
                           R"("/></geometry></collision></link></robot>)";
  return std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfString(urdf));
}

cspace::GroupSpec floatingGroup() {
  cspace::GroupSpec g;
  g.joints = {"free"};
  g.hasWorkspace = true;
  g.workspace.lo = Eigen::Vector3d(-1, -1, -1);
  g.workspace.hi = Eigen::Vector3d(1, 1, 1);
  return g;
}

/// Coordinates (x, y, z, qw, qx, qy, qz) of the floating chart.
std::vector<double> at(double x, double y, double z) { return {x, y, z, 1, 0, 0, 0}; }

TEST(PathChecker, ThinWallIsNotTunnelled) {
  geometry::Scene scene;
  scene.obstacles.push_back(boxObstacle("wall", {0.002, 2.0, 2.0}, {0, 0, 0}));
  const PathChecker checker(testing::build(floatingCube(0.1), floatingGroup(), scene));
  const SegmentReport r = checker.checkCoordinates(at(-0.5, 0.1, 0.2), at(0.5, 0.1, 0.2));
  ASSERT_TRUE(r.colliding);
  EXPECT_TRUE(r.certified);
  ASSERT_EQ(r.intervals.size(), 1u);
  // Front face x + 0.05 reaches -0.001 at s = 0.449; back face leaves +0.001 at s = 0.551.
  EXPECT_NEAR(r.intervals[0].first, 0.449, 1e-9);
  EXPECT_NEAR(r.intervals[0].second, 0.551, 1e-9);
  ASSERT_TRUE(r.firstContact.has_value());
  EXPECT_NEAR(*r.firstContact, 0.449, 1e-9);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].obstacle, "wall");
  EXPECT_EQ(r.contacts[0].link, "cube");
  EXPECT_FALSE(r.contacts[0].features.empty());
  // A discrete checker at 0.5 % steps would see it here too; at 20 % it would not:
  // the exact result is independent of any step.
  const SegmentReport miss = checker.checkCoordinates(at(-0.5, 1.5, 0.2), at(0.5, 1.5, 0.2));
  EXPECT_TRUE(miss.colliding == false && miss.certified);
}

TEST(PathChecker, CertifiedFreeOnlyWhenProvenFree) {
  // certifiedFree(), the planner's question: false through the wall, true
  // beside it, and false where the sweep runs out of its budget on a segment
  // that is free but passes 1e-4 from the wall (the full report of that
  // checker is then uncertified; with the default budget it is proven free).
  geometry::Scene scene;
  scene.obstacles.push_back(boxObstacle("wall", {0.002, 2.0, 2.0}, {0, 0, 0}));
  const auto con = testing::build(floatingCube(0.1), floatingGroup(), scene);
  const auto& space = con->space();
  const PathChecker checker(con);
  PathCheckOptions tight;
  tight.jointLinearMaxNodes = 100;
  const PathChecker starved(con, tight);
  for (Interpolation in : {Interpolation::Algebraic, Interpolation::JointLinear}) {
    const auto through0 = space.toJointValues(at(-0.5, 0.1, 0.2)), through1 = space.toJointValues(at(0.5, 0.1, 0.2));
    EXPECT_FALSE(checker.certifiedFree(through0, through1, in));
    const auto beside0 = space.toJointValues(at(-0.5, 1.5, 0.2)), beside1 = space.toJointValues(at(0.5, 1.5, 0.2));
    EXPECT_TRUE(checker.certifiedFree(beside0, beside1, in));
  }
  EXPECT_FALSE(checker.certifiedFreeCoordinates(at(-0.5, 0.1, 0.2), at(0.5, 0.1, 0.2)));
  EXPECT_TRUE(checker.certifiedFreeCoordinates(at(-0.5, 1.5, 0.2), at(0.5, 1.5, 0.2)));
  // Along the wall's face x = -0.001, the cube's face 1e-4 away.
  const double x = -0.001 - 0.05 - 1e-4;
  const auto near0 = space.toJointValues(at(x, -0.9, 0.2)), near1 = space.toJointValues(at(x, 0.9, 0.2));
  const SegmentReport full = checker.checkJointValues(near0, near1, Interpolation::JointLinear);
  ASSERT_TRUE(!full.colliding && full.certified);
  EXPECT_TRUE(checker.certifiedFree(near0, near1, Interpolation::JointLinear));
  const SegmentReport cut = starved.checkJointValues(near0, near1, Interpolation::JointLinear);
  ASSERT_FALSE(cut.certified) << "the budget was enough: the case is not exercised";
  EXPECT_FALSE(starved.certifiedFree(near0, near1, Interpolation::JointLinear));
}

// Dyadic sizes make every coefficient exact, so endpoint roots are exact.
constexpr double kHalf = 0.0625;          // cube edge 0.125
constexpr double kWall = 0.0009765625;    // wall half thickness 2^-10
constexpr double kTouch = -(kHalf + kWall);

class ExactContact : public ::testing::Test {
protected:
  void SetUp() override {
    geometry::Scene scene;
    scene.obstacles.push_back(boxObstacle("wall", {2 * kWall, 2.0, 2.0}, {0, 0, 0}));
    checker_ = std::make_unique<PathChecker>(testing::build(floatingCube(2 * kHalf), floatingGroup(), scene));
  }
  std::unique_ptr<PathChecker> checker_;
};

TEST_F(ExactContact, ContactExactlyAtEnd) {
  const SegmentReport r = checker_->checkCoordinates(at(-0.5, 0, 0), at(kTouch, 0, 0));
  ASSERT_TRUE(r.colliding);
  ASSERT_EQ(r.intervals.size(), 1u);
  EXPECT_EQ(r.intervals[0].first, 1.0);
  EXPECT_EQ(r.intervals[0].second, 1.0);
  EXPECT_EQ(*r.firstContact, 1.0);
  EXPECT_TRUE(r.certified);
}

TEST_F(ExactContact, ContactExactlyAtStart) {
  const SegmentReport r = checker_->checkCoordinates(at(kTouch, 0, 0), at(-0.5, 0, 0));
  ASSERT_TRUE(r.colliding);
  ASSERT_EQ(r.intervals.size(), 1u);
  EXPECT_EQ(r.intervals[0].first, 0.0);
  EXPECT_EQ(r.intervals[0].second, 0.0);
  EXPECT_TRUE(r.certified);
}

TEST_F(ExactContact, StopsJustShortOfTheWall) {
  const SegmentReport r = checker_->checkCoordinates(at(-0.5, 0, 0), at(kTouch - 1.0 / 1024, 0, 0));
  EXPECT_FALSE(r.colliding);
  EXPECT_TRUE(r.certified);
}

TEST_F(ExactContact, SlidingAlongTheWallTouchesThroughout) {
  const SegmentReport r = checker_->checkCoordinates(at(kTouch, -0.5, 0), at(kTouch, 0.5, 0));
  ASSERT_TRUE(r.colliding);
  ASSERT_EQ(r.intervals.size(), 1u);
  EXPECT_EQ(r.intervals[0].first, 0.0);
  EXPECT_EQ(r.intervals[0].second, 1.0);
}

/// One revolute joint about z carrying a 0.75 x 1.0 box centred on the axis:
/// its corner (0.375, 0.5) sweeps the circle of radius 0.625; a wall face at
/// x = 0.625 is touched exactly once, at u = tan(theta/2) = -1/2.
std::shared_ptr<const constraints::Constraints> sweepingArm(double wallX) {
  const std::string urdf = R"(<robot name="sweep"><link name="base"/>
    <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
      <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <link name="arm"><collision><geometry><box size="0.75 1.0 0.125"/></geometry></collision></link></robot>)";
  auto robot = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfString(urdf));
  cspace::GroupSpec g;
  g.joints = {"j"};
  geometry::Scene scene;
  scene.obstacles.push_back(boxObstacle("wall", {0.25, 4.0, 1.0}, {wallX + 0.125, 0, 0}));
  return testing::build(robot, g, scene);
}

TEST(PathChecker, GrazingDoubleRootIsAContact) {
  const PathChecker checker(sweepingArm(0.625));
  // u from -1 to 0: the touch u = -1/2 is at s = 1/2; the constraint is (u + 1/2)^2.
  const SegmentReport r = checker.checkCoordinates({-1.0}, {0.0});
  ASSERT_TRUE(r.colliding);
  ASSERT_EQ(r.intervals.size(), 1u);
  EXPECT_NEAR(r.intervals[0].first, 0.5, 1e-9);
  EXPECT_NEAR(r.intervals[0].second, 0.5, 1e-9);
  EXPECT_TRUE(r.certified);
  ASSERT_EQ(r.contacts.size(), 1u);
  // The corner's vertical edge touches the wall face: its vertices (type A)
  // and the edge against the face's edges' lines (type C) vanish together.
  EXPECT_NE(r.contacts[0].type, ContactType::B);
  EXPECT_NE(r.contacts[0].type, ContactType::Static);
}

TEST(PathChecker, GrazingMissIsFree) {
  const PathChecker checker(sweepingArm(0.625 + 1.0 / 1024));
  const SegmentReport r = checker.checkCoordinates({-1.0}, {0.0});
  EXPECT_FALSE(r.colliding);
  EXPECT_TRUE(r.certified);
}

TEST(PathChecker, JointLinearSegmentFindsTheWall) {
  geometry::Scene scene;
  scene.obstacles.push_back(boxObstacle("wall", {0.002, 2.0, 2.0}, {0, 0, 0}));
  const PathChecker checker(testing::build(floatingCube(0.1), floatingGroup(), scene));
  const std::vector<double> q0{-0.5, 0.1, 0.2, 0, 0, 0, 1}, q1{0.5, 0.1, 0.2, 0, 0, 0, 1};
  const SegmentReport r = checker.checkJointValues(q0, q1, Interpolation::JointLinear);
  ASSERT_TRUE(r.colliding);
  ASSERT_EQ(r.intervals.size(), 1u);
  EXPECT_NEAR(r.intervals[0].first, 0.449, 1e-8);
  EXPECT_NEAR(r.intervals[0].second, 0.551, 1e-8);
  EXPECT_TRUE(r.certified);
}

TEST(PathChecker, PolylineReportsPerSegment) {
  geometry::Scene scene;
  scene.obstacles.push_back(boxObstacle("wall", {0.002, 2.0, 2.0}, {0, 0, 0}));
  const PathChecker checker(testing::build(floatingCube(0.1), floatingGroup(), scene));
  const std::vector<std::vector<double>> way{
      {-0.5, 0.1, 0.2, 0, 0, 0, 1}, {-0.5, 0.9, 0.2, 0, 0, 0, 1}, {0.5, 0.9, 0.2, 0, 0, 0, 1}};
  for (Interpolation in : {Interpolation::Algebraic, Interpolation::JointLinear}) {
    const auto reps = checker.checkPolyline(way, in);
    ASSERT_EQ(reps.size(), 2u);
    EXPECT_FALSE(reps[0].colliding);
    EXPECT_TRUE(reps[1].colliding);
  }
  EXPECT_THROW(checker.checkPolyline({way[0]}, Interpolation::Algebraic), Error);
}

TEST(PathChecker, BadInputThrowsNamingIt) {
  geometry::Scene scene;
  const PathChecker checker(testing::build(floatingCube(0.1), floatingGroup(), scene));
  EXPECT_THROW(checker.checkCoordinates({0, 0}, at(0, 0, 0)), Error);
  try {
    checker.checkCoordinates(at(0, std::nan(""), 0), at(0, 0, 0));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("free/y"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace canny::collision

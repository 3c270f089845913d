// URDF loading: fixed-joint merging, mimic joints, and bad input naming the element.
#include <cmath>

#include <gtest/gtest.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/cspace/configuration_space.h"

using namespace canny;
using namespace canny::cspace;

namespace {

std::string urdf(const std::string& body) { return "<?xml version=\"1.0\"?><robot name=\"t\">" + body + "</robot>"; }

const std::string kBase =
    "<link name=\"base\"><collision><geometry><box size=\"0.1 0.1 0.1\"/></geometry></collision></link>"
    "<link name=\"a\"><collision><origin xyz=\"0.2 0 0\"/><geometry><box size=\"0.3 0.05 0.05\"/></geometry></collision></link>";

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"1\"/>" + extra + "</joint>";
}

void expectErrorNaming(const std::string& xml, const std::string& what) {
  try {
    RobotModel::fromUrdfString(xml, CANNY_SOURCE_DIR);
    FAIL() << "no error for " << what;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

} // namespace

TEST(RobotModel, FixedJointsMergeIntoBodies) {
  const std::string xml = urdf(kBase + revolute("j1", "base", "a") +
                               "<link name=\"tip\"><collision><geometry><sphere radius=\"0.02\"/></geometry></collision></link>"
                               "<joint name=\"fix\" type=\"fixed\"><parent link=\"a\"/><child link=\"tip\"/><origin xyz=\"0.4 0 0\"/></joint>");
  RobotModel m = RobotModel::fromUrdfString(xml);
  ASSERT_EQ(m.bodies().size(), 2u);
  EXPECT_EQ(m.bodies()[1].links.size(), 2u);
  EXPECT_EQ(m.bodyOfLink("tip"), 1);
  EXPECT_NEAR(m.linkInBody("tip").translation().x(), 0.4, 1e-15);
  EXPECT_EQ(m.numPieces(), 3);
}

TEST(RobotModel, MimicJointFollowsWithSignAndOffset) {
  const std::string xml =
      urdf(kBase + revolute("j1", "base", "a") + "<link name=\"b\"/>" +
           revolute("j2", "a", "b", "<mimic joint=\"j1\" multiplier=\"-1\" offset=\"0.25\"/>"));
  auto m = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(xml));
  ConfigurationSpace cs(m, GroupSpec{});
  ASSERT_EQ(cs.dimension(), 1);
  auto P = cs.bodyPoses(cs.toCoordinates({0.7}));
  const Eigen::Matrix3d R = P[2].linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.7 + (-0.7 + 0.25), 1e-12);
  GroupSpec g;
  g.joints = {"j2"};
  EXPECT_THROW(ConfigurationSpace(m, g), Error);
}

TEST(RobotModel, BadInputNamesTheElement) {
  expectErrorNaming("<robot name=\"x\"><link name=\"a\">", "URDF");
  expectErrorNaming(urdf(kBase + "<joint name=\"weird\" type=\"screw\"><parent link=\"base\"/><child link=\"a\"/></joint>"),
                    "weird");
  expectErrorNaming(urdf(kBase + "<link name=\"b\"/>" + revolute("j1", "base", "a") +
                         revolute("j2", "a", "b", "<mimic joint=\"j1\" multiplier=\"2\"/>")),
                    "j2");
  expectErrorNaming(urdf(kBase + "<link name=\"b\"/>" + revolute("j1", "base", "a") +
                         revolute("j2", "a", "b", "<mimic joint=\"nope\"/>")),
                    "nope");
  expectErrorNaming(urdf("<link name=\"base\"/><link name=\"m\"><collision><geometry><mesh filename=\"missing.stl\"/>"
                         "</geometry></collision></link>" + revolute("j", "base", "m")),
                    "missing.stl");
  expectErrorNaming(urdf("<link name=\"base\"/><link name=\"flat\"><collision><geometry><box size=\"0.1 0 0.1\"/>"
                         "</geometry></collision></link>" + revolute("j", "base", "flat")),
                    "flat");
  expectErrorNaming(urdf(kBase + "<joint name=\"nanj\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>"
                                 "<origin xyz=\"nan 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"),
                    "nanj");
  expectErrorNaming(urdf(kBase + "<joint name=\"nolim\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>"
                                 "<axis xyz=\"0 0 1\"/></joint>"),
                    "nolim");
}

TEST(RobotModel, EmptyMeshIsAnError) {
  const std::string dir = ::testing::TempDir();
  const std::string file = dir + "/canny_empty_mesh.obj";
  FILE* f = std::fopen(file.c_str(), "w");
  std::fputs("# no triangles\nv 0 0 0\n", f);
  std::fclose(f);
  expectErrorNaming(urdf("<link name=\"base\"/><link name=\"hollow\"><collision><geometry><mesh filename=\"" + file +
                         "\"/></geometry></collision></link>" + revolute("j", "base", "hollow")),
                    "hollow");
}

TEST(GroupSpec, ParsesAndRejects) {
  GroupSpec g = parseGroupSpec("group: [a, b]\nworkspace: {min: [-1, -1, 0], max: [1, 1, 1]}\n"
                               "allowed_collisions: [[x, y]]\n");
  EXPECT_EQ(g.joints.size(), 2u);
  EXPECT_TRUE(g.hasWorkspace);
  EXPECT_EQ(g.allowedCollisions.size(), 1u);
  EXPECT_THROW(parseGroupSpec("colour: red\n", "f.yaml"), Error);
  EXPECT_THROW(parseGroupSpec("workspace: {min: [1, 1, 1], max: [0, 0, 0]}\n"), Error);
  EXPECT_THROW(parseGroupSpec("group: [a\n"), Error);
}

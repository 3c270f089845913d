#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "group_joints.h"

using canny_rviz::groupJointLimits;
using canny_rviz::JointLimits;

namespace {
std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kMixed = R"(<robot name="mixed">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="spin" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/>
    <limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="copy" type="revolute"><parent link="b"/><child link="c"/><mimic joint="spin"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="c"/><child link="d"/></joint>
</robot>)";
} // namespace

TEST(GroupJoints, Planar2RLimitsInGroupOrder) {
  std::vector<JointLimits> out;
  std::string error;
  std::string urdf = readFile(std::string(CANNY_CONFIG_DIR) + "/robots/planar_2r.urdf");
  ASSERT_TRUE(groupJointLimits(urdf, {"joint2", "joint1"}, out, error)) << error;
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].name, "joint2");
  EXPECT_DOUBLE_EQ(out[0].lower, -2.9);
  EXPECT_DOUBLE_EQ(out[0].upper, 2.9);
  EXPECT_EQ(out[1].name, "joint1");
  EXPECT_DOUBLE_EQ(out[1].upper, 3.0);
}

TEST(GroupJoints, EmptyGroupTakesMovableNonMimicJointsInTreeOrder) {
  std::vector<JointLimits> out;
  std::string error;
  ASSERT_TRUE(groupJointLimits(kMixed, {}, out, error)) << error;
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].name, "spin");
  EXPECT_NEAR(out[0].upper, 3.14159265358979, 1e-12);
  EXPECT_EQ(out[1].name, "slide");
  EXPECT_DOUBLE_EQ(out[1].lower, -0.2);
}

TEST(GroupJoints, ErrorsNameTheProblem) {
  std::vector<JointLimits> out;
  std::string error;
  EXPECT_FALSE(groupJointLimits("", {}, out, error));
  EXPECT_NE(error.find("empty"), std::string::npos);
  EXPECT_FALSE(groupJointLimits("<robot", {}, out, error));
  EXPECT_NE(error.find("does not parse"), std::string::npos);
  EXPECT_FALSE(groupJointLimits(kMixed, {"elbow"}, out, error));
  EXPECT_NE(error.find("'elbow'"), std::string::npos);
  EXPECT_FALSE(groupJointLimits(kMixed, {"weld"}, out, error));
  EXPECT_NE(error.find("fixed"), std::string::npos);
}

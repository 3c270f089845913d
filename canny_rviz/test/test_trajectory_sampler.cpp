#include <gtest/gtest.h>

#include "trajectory_sampler.h"

using canny_rviz::TrajectorySampler;

TEST(TrajectorySampler, InterpolatesLinearlyBetweenWaypoints) {
  TrajectorySampler s;
  std::string error;
  ASSERT_TRUE(s.reset({0.0, 1.0, 3.0}, {{0.0, 1.0}, {1.0, -1.0}, {2.0, 0.0}}, error)) << error;
  EXPECT_DOUBLE_EQ(s.duration(), 3.0);
  auto a = s.at(0.5);
  EXPECT_DOUBLE_EQ(a[0], 0.5);
  EXPECT_DOUBLE_EQ(a[1], 0.0);
  auto b = s.at(2.0);
  EXPECT_DOUBLE_EQ(b[0], 1.5);
  EXPECT_DOUBLE_EQ(b[1], -0.5);
  auto w = s.at(1.0);  // exactly on a waypoint
  EXPECT_DOUBLE_EQ(w[0], 1.0);
  EXPECT_DOUBLE_EQ(w[1], -1.0);
}

TEST(TrajectorySampler, HoldsEndsOutsideTheTimeRange) {
  TrajectorySampler s;
  std::string error;
  ASSERT_TRUE(s.reset({0.5, 1.0}, {{-2.0}, {4.0}}, error));
  EXPECT_DOUBLE_EQ(s.at(-1.0)[0], -2.0);
  EXPECT_DOUBLE_EQ(s.at(0.0)[0], -2.0);
  EXPECT_DOUBLE_EQ(s.at(7.0)[0], 4.0);
}

TEST(TrajectorySampler, RepeatedTimeJumpsToTheLaterWaypoint) {
  TrajectorySampler s;
  std::string error;
  ASSERT_TRUE(s.reset({0.0, 1.0, 1.0, 2.0}, {{0.0}, {1.0}, {5.0}, {6.0}}, error));
  EXPECT_DOUBLE_EQ(s.at(1.5)[0], 5.5);
}

TEST(TrajectorySampler, RejectsMalformedTrajectories) {
  TrajectorySampler s;
  std::string error;
  EXPECT_FALSE(s.reset({}, {}, error));
  EXPECT_FALSE(s.reset({0.0, 1.0}, {{0.0}}, error));
  EXPECT_NE(error.find("1 waypoints"), std::string::npos) << error;
  EXPECT_FALSE(s.reset({0.0, 1.0}, {{0.0}, {1.0, 2.0}}, error));
  EXPECT_NE(error.find("waypoint 1"), std::string::npos) << error;
  EXPECT_FALSE(s.reset({1.0, 0.5}, {{0.0}, {1.0}}, error));
  EXPECT_NE(error.find("decreases"), std::string::npos) << error;
  EXPECT_TRUE(s.empty());
}

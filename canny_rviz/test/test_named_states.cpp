#include <gtest/gtest.h>

#include "named_states.h"

using canny_rviz::NamedStates;

TEST(NamedStates, SerializeParseRoundTrip) {
  NamedStates n;
  n.set("home", {0.0, -1.25, 0.1});
  n.set("stretched", {3.0000000000000004, 1e-17});
  std::vector<std::string> skipped;
  NamedStates back = NamedStates::parse(n.serialize(), &skipped);
  EXPECT_TRUE(skipped.empty());
  ASSERT_EQ(back.names(), (std::vector<std::string>{"home", "stretched"}));
  EXPECT_EQ(*back.find("home"), (std::vector<double>{0.0, -1.25, 0.1}));
  EXPECT_EQ(*back.find("stretched"), (std::vector<double>{3.0000000000000004, 1e-17}));
}

TEST(NamedStates, MalformedEntriesAreSkippedAndNamed) {
  std::vector<std::string> skipped;
  NamedStates n = NamedStates::parse("a=1,2;=3;b=x,1;c;d=nan;e=;f=-0.5", &skipped);
  EXPECT_EQ(n.names(), (std::vector<std::string>{"a", "f"}));
  EXPECT_EQ(skipped, (std::vector<std::string>{"=3", "b=x,1", "c", "d=nan", "e="}));
}

TEST(NamedStates, ParseValuesLeavesTheTargetOnFailure) {
  std::vector<double> v{7.0};
  EXPECT_FALSE(NamedStates::parseValues("1,2,zz", v));
  EXPECT_EQ(v, std::vector<double>{7.0});
  EXPECT_TRUE(NamedStates::parseValues("-1.2,0.4", v));
  EXPECT_EQ(v, (std::vector<double>{-1.2, 0.4}));
}

TEST(NamedStates, SetReplacesAndRemoveReports) {
  NamedStates n;
  n.set("a", {1.0});
  n.set("a", {2.0});
  EXPECT_EQ(*n.find("a"), std::vector<double>{2.0});
  EXPECT_TRUE(n.remove("a"));
  EXPECT_FALSE(n.remove("a"));
  EXPECT_TRUE(n.empty());
  EXPECT_EQ(n.find("a"), nullptr);
}

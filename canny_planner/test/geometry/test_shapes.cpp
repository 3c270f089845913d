#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/shapes.h"
#include "polyhedron_checks.h"

namespace canny::geometry {
namespace {

/// True when p satisfies every face inequality n . p <= c.
bool inside(const Polyhedron& poly, const Eigen::Vector3d& p) {
  for (const auto& f : poly.faces)
    if (faceDistance(f, p) > 0.0) return false;
  return true;
}

TEST(Shapes, BoxIsExact) {
  const Polyhedron b = makeBox({0.4, 0.2, 1.0});
  test::expectConsistent(b);
  EXPECT_EQ(b.vertices.size(), 8u);
  EXPECT_EQ(b.edges.size(), 12u);
  EXPECT_EQ(b.faces.size(), 6u);
  EXPECT_TRUE(b.convex);
  EXPECT_FALSE(b.conservative);
  EXPECT_NEAR(volume(b), 0.08, 1e-15);
  for (const auto& f : b.faces) {
    // Each face normal is an axis, offset the half size along it.
    int axis = 0;
    f.normal.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(std::abs(f.normal[axis]), 1.0, 0.0);
    EXPECT_NEAR(f.offset, 0.5 * Eigen::Vector3d(0.4, 0.2, 1.0)[axis], 1e-16);
  }
}

struct CircumscribedCase {
  const char* name;
  int facets;
};

class CylinderTest : public ::testing::TestWithParam<CircumscribedCase> {};

TEST_P(CylinderTest, ContainsTrueCylinder) {
  const int n = GetParam().facets;
  const double r = 0.25, len = 0.8;
  const Polyhedron c = makeCylinder(r, len, n);
  test::expectConsistent(c);
  EXPECT_TRUE(c.conservative);
  EXPECT_TRUE(c.convex);
  EXPECT_EQ(c.faces.size(), static_cast<std::size_t>(n + 2));
  EXPECT_NEAR(volume(c), n * std::tan(M_PI / n) * r * r * len, 1e-9);
  // Boundary points of the true solid: rims, side and caps.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double a = 2 * M_PI * u(rng);
    const double z = len * (u(rng) - 0.5);
    const double rho = (i % 2 == 0) ? r : r * std::sqrt(u(rng));
    EXPECT_TRUE(inside(c, {rho * std::cos(a), rho * std::sin(a), i % 3 == 0 ? len / 2 : z}));
  }
  // Tight: the face midpoints touch the true cylinder.
  for (const auto& f : c.faces) EXPECT_NEAR(f.offset, std::abs(f.normal.z()) > 0.5 ? len / 2 : r, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Facets, CylinderTest,
                         ::testing::Values(CircumscribedCase{"triangle", 3}, CircumscribedCase{"default", 16},
                                           CircumscribedCase{"fine", 37}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Shapes, SphereContainsTrueSphere) {
  for (const auto& [seg, rings] : std::vector<std::pair<int, int>>{{16, 8}, {3, 2}, {24, 13}}) {
    SCOPED_TRACE(std::to_string(seg) + "x" + std::to_string(rings));
    const double r = 0.7;
    const Polyhedron s = makeSphere(r, seg, rings);
    test::expectConsistent(s);
    EXPECT_TRUE(s.conservative);
    EXPECT_TRUE(s.convex);
    EXPECT_GT(volume(s), 4.0 / 3.0 * M_PI * r * r * r);
    std::mt19937 rng(5);
    std::normal_distribution<double> g;
    for (int i = 0; i < 2000; ++i) {
      const Eigen::Vector3d p = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * r;
      EXPECT_TRUE(inside(s, p));
    }
    double minOffset = 1e9;
    for (const auto& f : s.faces) minOffset = std::min(minOffset, f.offset);
    EXPECT_NEAR(minOffset, r, 1e-9); // tangent, not loose
  }
}

TEST(Shapes, DefaultSphereIsReasonablyTight) {
  const Polyhedron s = makeSphere(1.0);
  EXPECT_LT(volume(s), 1.15 * 4.0 / 3.0 * M_PI);
}

TEST(Shapes, BadSizesNameShapeAndField) {
  auto expectError = [](auto&& make, const std::string& field) {
    try {
      make();
      ADD_FAILURE() << "no error for " << field;
    } catch (const canny::Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("thing"), std::string::npos) << msg;
      EXPECT_NE(msg.find(field), std::string::npos) << msg;
    }
  };
  expectError([] { makeBox({1, 0, 1}, "thing"); }, "size y");
  expectError([] { makeBox({1, 1, -2}, "thing"); }, "size z");
  expectError([] { makeBox({std::nan(""), 1, 1}, "thing"); }, "size x");
  expectError([] { makeCylinder(-1, 1, 16, "thing"); }, "radius");
  expectError([] { makeCylinder(1, 0, 16, "thing"); }, "length");
  expectError([] { makeCylinder(1, 1, 2, "thing"); }, "facets");
  expectError([] { makeSphere(0, 16, 8, "thing"); }, "radius");
  expectError([] { makeSphere(1, 2, 8, "thing"); }, "segments");
  expectError([] { makeSphere(1, 8, 1, "thing"); }, "rings");
}

} // namespace
} // namespace canny::geometry

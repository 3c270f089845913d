#include <random>

#include <gtest/gtest.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/convex_hull.h"
#include "polyhedron_checks.h"

namespace canny::geometry {
namespace {

void expectContains(const Polyhedron& hull, const std::vector<Eigen::Vector3d>& pts, double tol) {
  for (const auto& f : hull.faces)
    for (const auto& p : pts) ASSERT_LE(faceDistance(f, p), tol);
}

TEST(ConvexHull, RandomPointsInBallAreContained) {
  std::mt19937 rng(42);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < 400; ++i)
      pts.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * std::cbrt(u(rng)));
    const Polyhedron h = convexHull(pts, "ball");
    test::expectConsistent(h, true, 1e-8);
    EXPECT_TRUE(h.convex);
    expectContains(h, pts, 1e-8);
    // Every hull vertex is an input point.
    for (const auto& v : h.vertices) {
      bool found = false;
      for (const auto& p : pts) found = found || (p - v).norm() == 0.0;
      EXPECT_TRUE(found);
    }
  }
}

TEST(ConvexHull, PointsOnSphereAreAllVertices) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 200; ++i) pts.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  const Polyhedron h = convexHull(pts);
  EXPECT_EQ(h.vertices.size(), 200u);
  test::expectConsistent(h, true, 1e-8);
}

TEST(ConvexHull, CoplanarPointsMergeIntoPlanarFaces) {
  // 3 x 3 x 3 grid plus points on face diagonals: the hull is the cube.
  std::vector<Eigen::Vector3d> pts;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z) pts.emplace_back(0.5 * x, 0.5 * y, 0.5 * z);
  for (int k = 1; k < 10; ++k) pts.emplace_back(0.1 * k, 0.1 * k, 1.0);
  const Polyhedron h = convexHull(pts, "grid");
  EXPECT_EQ(h.vertices.size(), 8u);
  EXPECT_EQ(h.faces.size(), 6u);
  EXPECT_EQ(h.edges.size(), 12u);
  EXPECT_NEAR(volume(h), 1.0, 1e-12);
  test::expectConsistent(h);
  expectContains(h, pts, 1e-12);
}

TEST(ConvexHull, PrismFromRegularPolygons) {
  std::vector<Eigen::Vector3d> pts;
  const int n = 12;
  for (int k = 0; k < n; ++k)
    for (double z : {-1.0, 0.0, 1.0})
      pts.emplace_back(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n), z);
  const Polyhedron h = convexHull(pts);
  EXPECT_EQ(h.faces.size(), static_cast<std::size_t>(n + 2));
  EXPECT_EQ(h.vertices.size(), static_cast<std::size_t>(2 * n)); // z = 0 ring is not extreme
  test::expectConsistent(h);
}

TEST(ConvexHull, DegenerateInputIsRejectedByName) {
  std::vector<Eigen::Vector3d> flat;
  for (int i = 0; i < 10; ++i) flat.emplace_back(i % 3, i / 3, 0.0);
  try {
    convexHull(flat, "sheet");
    ADD_FAILURE();
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("sheet"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("coplanar"), std::string::npos);
  }
  EXPECT_THROW(convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "few"), canny::Error);
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 5; ++i) line.emplace_back(i, 2 * i, 0);
  EXPECT_THROW(convexHull(line, "line"), canny::Error);
}

TEST(ConvexHull, ConservativeFlagIsCarried) {
  std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.1, 0.1, 0.1}};
  EXPECT_TRUE(convexHull(pts, "h", true).conservative);
  EXPECT_FALSE(convexHull(pts, "h", false).conservative);
  EXPECT_EQ(convexHull(pts).vertices.size(), 4u);
}

} // namespace
} // namespace canny::geometry

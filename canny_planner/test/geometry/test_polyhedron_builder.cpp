#include <gtest/gtest.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_builder.h"
#include "polyhedron_checks.h"

namespace canny::geometry {
namespace {

std::vector<Eigen::Vector3d> tetraVertices() {
  return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
}
std::vector<std::vector<int>> tetraFaces() { return {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}; }

/// Expects buildPolyhedron to throw canny::Error whose message contains every word.
void expectBuildError(const std::vector<Eigen::Vector3d>& v, const std::vector<std::vector<int>>& f,
                      const std::vector<std::string>& words) {
  try {
    buildPolyhedron("probe", v, f);
    ADD_FAILURE() << "no error thrown";
  } catch (const canny::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("probe"), std::string::npos) << msg;
    for (const auto& w : words) EXPECT_NE(msg.find(w), std::string::npos) << msg << " lacks " << w;
  }
}

TEST(PolyhedronBuilder, TetrahedronFeatures) {
  const Polyhedron p = buildPolyhedron("tetra", tetraVertices(), tetraFaces());
  EXPECT_EQ(p.vertices.size(), 4u);
  EXPECT_EQ(p.edges.size(), 6u);
  EXPECT_EQ(p.faces.size(), 4u);
  EXPECT_TRUE(p.convex);
  EXPECT_FALSE(p.conservative);
  EXPECT_NEAR(volume(p), 1.0 / 6.0, 1e-15);
  test::expectConsistent(p);
  for (const auto& e : p.edges) EXPECT_LT(e.v0, e.v1);
  // The slanted face x + y + z = 1 has normal (1,1,1)/sqrt 3 and offset 1/sqrt 3.
  EXPECT_LT((p.faces[2].normal - Eigen::Vector3d::Ones().normalized()).norm(), 1e-15);
  EXPECT_NEAR(p.faces[2].offset, 1.0 / std::sqrt(3.0), 1e-15);
}

TEST(PolyhedronBuilder, NonConvexLShapeIsMarkedNonConvex) {
  // L-shaped prism: the footprint (0,0) (2,0) (2,1) (1,1) (1,2) (0,2), height 1,
  // top face split into two convex quads along x = 1.
  const std::vector<Eigen::Vector2d> foot = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}, {1, 0}};
  std::vector<Eigen::Vector3d> v;
  for (const auto& q : foot) v.emplace_back(q.x(), q.y(), 0.0);
  for (const auto& q : foot) v.emplace_back(q.x(), q.y(), 1.0);
  // Bottom loops are reversed (seen from below); vertex 6 = (1,0) splits the edge 0-1.
  const std::vector<std::vector<int>> f = {
      {0, 5, 4, 3, 6}, {6, 3, 2, 1},            // bottom, two convex pieces
      {7, 13, 10, 11, 12}, {13, 8, 9, 10},      // top
      {0, 6, 13, 7}, {6, 1, 8, 13}, {1, 2, 9, 8}, {2, 3, 10, 9},
      {3, 4, 11, 10}, {4, 5, 12, 11}, {5, 0, 7, 12}};
  const Polyhedron p = buildPolyhedron("L", v, f);
  EXPECT_FALSE(p.convex);
  EXPECT_NEAR(volume(p), 3.0, 1e-12);
  test::expectConsistent(p);
}

TEST(PolyhedronBuilder, ErrorsNameTheElement) {
  auto f = tetraFaces();
  f[1] = {0, 1, 7};
  expectBuildError(tetraVertices(), f, {"face 1", "vertex 7"});

  f = tetraFaces();
  f[2] = {1, 3, 2}; // flipped face: edge traversed twice in one direction
  expectBuildError(tetraVertices(), f, {"edge", "same direction"});

  f = tetraFaces();
  f.pop_back();
  f.push_back({0, 3, 1}); // duplicate direction of face 1's edges
  expectBuildError(tetraVertices(), f, {"edge (3, 1)", "face 2", "face 3"});

  auto v = tetraVertices();
  v[3] = {0.5, 0.5, 0.0}; // flat: every face degenerate or no volume
  expectBuildError(v, tetraFaces(), {"face"});

  f = tetraFaces();
  f[0] = {0, 2, 2};
  expectBuildError(tetraVertices(), f, {"face 0", "repeats vertex 2"});

  // All faces reversed: closed and consistent, but inward.
  f = tetraFaces();
  for (auto& loop : f) std::reverse(loop.begin(), loop.end());
  expectBuildError(tetraVertices(), f, {"inward"});

  v = tetraVertices();
  v[2].x() = std::nan("");
  expectBuildError(v, tetraFaces(), {"vertex 2", "not finite"});

  v = tetraVertices();
  v.emplace_back(5, 5, 5);
  expectBuildError(v, tetraFaces(), {"vertex 4", "no face"});
}

TEST(PolyhedronBuilder, OpenAndNonPlanarAreRejected) {
  // A cube with one face missing is not closed.
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  std::vector<std::vector<int>> f = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  EXPECT_NO_THROW(buildPolyhedron("cube", v, f));
  auto open = f;
  open.pop_back();
  expectBuildError(v, open, {"no opposite face"});
  auto bent = v;
  bent[7].z() = 1.01; // +z (face 5) bends; +x and +y stay planar
  expectBuildError(bent, f, {"face 5", "not planar"});
}

TEST(PolyhedronBuilder, TwoShellsAreRejected) {
  auto v = tetraVertices();
  auto f = tetraFaces();
  for (int i = 0; i < 4; ++i) v.push_back(v[i] + Eigen::Vector3d(3, 0, 0));
  for (int i = 0; i < 4; ++i) {
    auto loop = f[i];
    for (int& k : loop) k += 4;
    f.push_back(loop);
  }
  expectBuildError(v, f, {"several shells"});
}

} // namespace
} // namespace canny::geometry

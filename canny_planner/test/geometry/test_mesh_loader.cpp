#include <fstream>

#include <functional>

#include <gtest/gtest.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/mesh_loader.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "polyhedron_checks.h"

namespace canny::geometry {
namespace {

const std::string kData = std::string(CANNY_SOURCE_DIR) + "/canny_planner/test/geometry/data/";
const std::string kMeshes = std::string(CANNY_SOURCE_DIR) + "/config/scenes/meshes/";

/// Triangle soup of an axis-aligned box (no shared vertices, as in STL).
void appendBoxSoup(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                   std::vector<Eigen::Vector3d>& v, std::vector<std::array<int, 3>>& t) {
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  auto corner = [&](int i) {
    return Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                           (i & 4) ? hi.z() : lo.z());
  };
  for (const auto& q : quads) {
    for (const auto& tri : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      const int base = static_cast<int>(v.size());
      for (int i : tri) v.push_back(corner(i));
      t.push_back({base, base + 1, base + 2});
    }
  }
}

void expectErrorNames(const std::function<void()>& f, const std::vector<std::string>& words) {
  try {
    f();
    ADD_FAILURE() << "no error thrown";
  } catch (const canny::Error& e) {
    for (const auto& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what() << " lacks " << w;
  }
}

TEST(MeshLoader, SoupIsWeldedMergedAndConvex) {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  appendBoxSoup({0, 0, 0}, {1, 2, 3}, v, t);
  const auto pieces = polyhedraFromTriangles(v, t, "soup");
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].name, "soup/piece0");
  EXPECT_EQ(pieces[0].vertices.size(), 8u);
  EXPECT_EQ(pieces[0].faces.size(), 6u); // coplanar triangle pairs merged
  EXPECT_TRUE(pieces[0].convex);
  EXPECT_FALSE(pieces[0].conservative);
  EXPECT_NEAR(volume(pieces[0]), 6.0, 1e-12);
  test::expectConsistent(pieces[0]);
}

// Regression (found by fuzz_collision_object): welding a mesh of tiny extent
// (the weld tolerance underflows to 0) converted infinite cell coordinates to
// integers (undefined behaviour, reported under make sanitize). Such a mesh
// either welds or is rejected with an error naming it.
TEST(MeshLoader, ExtremeExtentsWeldWithoutOverflow) {
  for (double s : {1e-320, 1e-300, 1.0}) {  // 1e-320: denormal, the weld tolerance is 0
    std::vector<Eigen::Vector3d> v;
    std::vector<std::array<int, 3>> t;
    appendBoxSoup({0, 0, 0}, {s, 2 * s, 3 * s}, v, t);
    try {
      const auto pieces = polyhedraFromTriangles(v, t, "tiny");
      ASSERT_EQ(pieces.size(), 1u) << s;
      EXPECT_EQ(pieces[0].vertices.size(), 8u) << s;
    } catch (const canny::Error& e) {
      EXPECT_NE(std::string(e.what()).find("tiny"), std::string::npos) << e.what();
    }
  }
}

TEST(MeshLoader, InsideOutAndMixedOrientationIsRepaired) {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  appendBoxSoup({0, 0, 0}, {1, 1, 1}, v, t);
  for (auto& tri : t) std::swap(tri[1], tri[2]); // all inward
  std::swap(t[3][1], t[3][2]);                   // one outward again
  const auto pieces = polyhedraFromTriangles(v, t, "flipped");
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_NEAR(volume(pieces[0]), 1.0, 1e-12);
  test::expectConsistent(pieces[0]);
}

TEST(MeshLoader, ComponentsBecomeSeparatePieces) {
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  appendBoxSoup({0, 0, 0}, {1, 1, 1}, v, t);
  appendBoxSoup({2, 0, 0}, {3, 1, 1}, v, t);
  appendBoxSoup({5, 5, 5}, {6, 7, 8}, v, t);
  const auto pieces = polyhedraFromTriangles(v, t, "three");
  ASSERT_EQ(pieces.size(), 3u);
  EXPECT_NEAR(volume(pieces[0]) + volume(pieces[1]) + volume(pieces[2]), 8.0, 1e-12);
  for (const auto& p : pieces) {
    EXPECT_TRUE(p.convex);
    test::expectConsistent(p);
  }
  EXPECT_EQ(pieces[2].name, "three/piece2");
}

TEST(MeshLoader, BoxesSharingAFaceAreReportedNonManifold) {
  // Every edge of the shared face has 4 triangles: not a 2-manifold. Reported,
  // not guessed (the pairing of such sheets is ambiguous in general).
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  appendBoxSoup({0, 0, 0}, {1, 1, 1}, v, t);
  appendBoxSoup({1, 0, 0}, {2, 1, 1}, v, t);
  try {
    polyhedraFromTriangles(v, t, "glued");
    ADD_FAILURE();
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("glued"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not manifold"), std::string::npos);
  }
}

TEST(MeshLoader, SubdividedFaceMergesAndDropsInteriorVertex) {
  // A unit cube whose top face is a fan of 4 triangles around its centre.
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  v.emplace_back(0.5, 0.5, 1.0); // 8: centre of the top
  std::vector<std::array<int, 3>> t = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5},
                                       {0, 5, 4}, {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1},
                                       {4, 5, 8}, {5, 7, 8}, {7, 6, 8}, {6, 4, 8}};
  const auto pieces = polyhedraFromTriangles(v, t, "fan");
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].vertices.size(), 8u);
  EXPECT_EQ(pieces[0].faces.size(), 6u);
  test::expectConsistent(pieces[0]);
}

TEST(MeshLoader, NonConvexObjStaysExactUnlessHullAsked) {
  const auto exact = loadMeshFile(kMeshes + "l_block.obj");
  ASSERT_EQ(exact.size(), 1u);
  EXPECT_FALSE(exact[0].convex);
  EXPECT_FALSE(exact[0].conservative);
  EXPECT_NEAR(volume(exact[0]), 0.036, 1e-8); // OBJ coordinates are read as floats
  test::expectConsistent(exact[0]);
  // The L-shaped top and bottom are split into convex faces: 2 + 2 + 6 sides.
  EXPECT_EQ(exact[0].faces.size(), 10u);
  for (const auto& f : exact[0].faces) {
    for (std::size_t i = 0; i < f.vertices.size(); ++i) {
      const auto& a = exact[0].vertices[f.vertices[i]];
      const auto& b = exact[0].vertices[f.vertices[(i + 1) % f.vertices.size()]];
      const auto& c = exact[0].vertices[f.vertices[(i + 2) % f.vertices.size()]];
      EXPECT_GE((b - a).cross(c - b).dot(f.normal), -1e-12) << "face is not convex";
    }
  }
  MeshOptions hull;
  hull.convexHull = true;
  hull.scale = Eigen::Vector3d(2.0, 1.0, 1.0);
  const auto hulled = loadMeshFile(kMeshes + "l_block.obj", hull);
  ASSERT_EQ(hulled.size(), 1u);
  EXPECT_TRUE(hulled[0].convex);
  EXPECT_TRUE(hulled[0].conservative);
  // Hull of the scaled L: the footprint pentagon has area 0.14 before scaling.
  EXPECT_NEAR(volume(hulled[0]), 2.0 * 0.14 * 0.3, 2e-8);
}

TEST(MeshLoader, StlCubeWithScale) {
  MeshOptions opt;
  opt.scale = Eigen::Vector3d(1.0, 2.0, 0.5);
  const auto pieces = loadMeshFile(kData + "cube.stl", opt);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_TRUE(pieces[0].convex);
  EXPECT_NEAR(volume(pieces[0]), 0.008, 1e-9);
  EXPECT_LT((centroid(pieces[0]) - Eigen::Vector3d(0.5, 0.0, 0.05)).norm(), 1e-7);
}

TEST(MeshLoader, ColladaNodeTransformsAreApplied) {
  const auto pieces = loadMeshFile(kData + "two_slabs.dae");
  ASSERT_EQ(pieces.size(), 2u);
  // Parent lifts by 0.5; node a shifts to x = 1; node b turns 90 deg about z and shifts to y = 2.
  bool sawA = false, sawB = false;
  for (const auto& p : pieces) {
    EXPECT_TRUE(p.convex);
    EXPECT_NEAR(volume(p), 0.2 * 0.1 * 0.05, 1e-9);
    test::expectConsistent(p, true, 1e-7);
    const Eigen::Vector3d c = centroid(p);
    const Aabb box = boundingBox(p);
    const Eigen::Vector3d ext = box.max - box.min;
    if ((c - Eigen::Vector3d(1, 0, 0.5)).norm() < 1e-6) {
      sawA = true;
      EXPECT_LT((ext - Eigen::Vector3d(0.2, 0.1, 0.05)).norm(), 1e-6);
    } else if ((c - Eigen::Vector3d(0, 2, 0.5)).norm() < 1e-6) {
      sawB = true;
      EXPECT_LT((ext - Eigen::Vector3d(0.1, 0.2, 0.05)).norm(), 1e-6);
    }
  }
  EXPECT_TRUE(sawA);
  EXPECT_TRUE(sawB);
}

TEST(MeshLoader, ErrorsNameTheMesh) {
  expectErrorNames([] { loadMeshFile(kData + "no_such.stl"); }, {"no_such.stl", "does not exist"});
  expectErrorNames([] { polyhedraFromTriangles({}, {}, "empty"); }, {"empty", "no triangles"});
  expectErrorNames(
      [] {
        polyhedraFromTriangles({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 1, 2}, {2, 1, 0}}, "flat");
      },
      {"flat", "degenerate"});
  std::vector<Eigen::Vector3d> v;
  std::vector<std::array<int, 3>> t;
  appendBoxSoup({0, 0, 0}, {1, 1, 1}, v, t);
  t.pop_back();
  expectErrorNames([&] { polyhedraFromTriangles(v, t, "open"); }, {"open", "not closed", "edge"});
  MeshOptions hull;
  hull.convexHull = true;
  const auto closedByHull = polyhedraFromTriangles(v, t, "open", hull);
  ASSERT_EQ(closedByHull.size(), 1u);
  EXPECT_TRUE(closedByHull[0].conservative);
  expectErrorNames([&] { polyhedraFromTriangles(v, {{0, 1, 99}}, "bad"); }, {"bad", "vertex 99"});
  // A file that exists but is not a mesh.
  const std::string junk = ::testing::TempDir() + "junk.stl";
  std::ofstream(junk) << "this is not a mesh\n";
  expectErrorNames([&] { loadMeshFile(junk); }, {"junk.stl"});
}

} // namespace
} // namespace canny::geometry

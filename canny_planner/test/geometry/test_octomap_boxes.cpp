#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/octomap_boxes.h"
#include "octree_fixture.h"
#include "polyhedron_checks.h"

namespace canny::geometry {
namespace {

const std::string kBt = std::string(CANNY_SOURCE_DIR) + "/config/scenes/mesh_and_octree.bt";

long long cellCount(const CellBox& b) {
  return 1LL * (b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]);
}

bool inBox(const CellBox& b, const octomap::OcTreeKey& k) {
  for (int a = 0; a < 3; ++a)
    if (static_cast<int>(k[a]) < b.lo[a] || static_cast<int>(k[a]) >= b.hi[a]) return false;
  return true;
}

/// Exact cover: every cell of every box is occupied, the boxes are disjoint,
/// and together they hold as many cells as the tree has occupied finest cells.
void expectExactCover(const octomap::OcTree& tree, const std::vector<CellBox>& boxes) {
  long long occupied = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const long long s = 1LL << (tree.getTreeDepth() - it.getDepth());
    occupied += s * s * s;
  }
  long long covered = 0;
  for (const auto& b : boxes) {
    covered += cellCount(b);
    for (int x = b.lo[0]; x < b.hi[0]; ++x)
      for (int y = b.lo[1]; y < b.hi[1]; ++y)
        for (int z = b.lo[2]; z < b.hi[2]; ++z) {
          const octomap::OcTreeKey k(x, y, z);
          const octomap::OcTreeNode* n = tree.search(k);
          ASSERT_NE(n, nullptr);
          ASSERT_TRUE(tree.isNodeOccupied(n));
        }
  }
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      bool apart = false;
      for (int a = 0; a < 3; ++a)
        apart = apart || boxes[i].hi[a] <= boxes[j].lo[a] || boxes[j].hi[a] <= boxes[i].lo[a];
      ASSERT_TRUE(apart) << "boxes " << i << " and " << j << " overlap";
    }
  EXPECT_EQ(covered, occupied);
}

TEST(OctomapBoxes, FixtureMergesIntoFewExactBoxes) {
  octomap::OcTree tree(0.05);
  test::fillSceneOctree(tree);
  const auto boxes = mergeOccupiedCells(tree);
  expectExactCover(tree, boxes);
  long long cells = 0;
  for (const auto& b : boxes) cells += cellCount(b);
  EXPECT_EQ(cells, test::kSceneOctreeCells);
  // Greedy x-y-z merge: x-runs join cube and column where both exist
  // (y < 2, z < 8), leaving the rest of the cube and the column's top.
  EXPECT_EQ(boxes.size(), 3u);
}

TEST(OctomapBoxes, RandomCloudIsCoveredExactly) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> cell(-12, 11);
  std::bernoulli_distribution occ(0.7);
  octomap::OcTree tree(0.1);
  for (int i = 0; i < 3000; ++i)
    tree.updateNode((cell(rng) + 0.5) * 0.1, (cell(rng) + 0.5) * 0.1, (cell(rng) + 0.5) * 0.1, occ(rng));
  tree.updateInnerOccupancy();
  tree.prune();
  const auto boxes = mergeOccupiedCells(tree);
  expectExactCover(tree, boxes);
  // Sampled cell centres: occupied exactly when some box holds them.
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  for (int i = 0; i < 3000; ++i) {
    const octomap::OcTreeKey k = tree.coordToKey(u(rng), u(rng), u(rng));
    const octomap::OcTreeNode* n = tree.search(k);
    const bool occupied = n && tree.isNodeOccupied(n);
    bool boxed = false;
    for (const auto& b : boxes) boxed = boxed || inBox(b, k);
    ASSERT_EQ(occupied, boxed);
  }
}

TEST(OctomapBoxes, PolyhedraCarryThePose) {
  octomap::OcTree tree(0.05);
  test::fillSceneOctree(tree);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(1.0, 0.0, 0.2);
  const auto pieces = octreeBoxes(tree, X, "shelf");
  ASSERT_EQ(pieces.size(), 3u);
  double vol = 0.0;
  Aabb all{Eigen::Vector3d::Constant(1e9), Eigen::Vector3d::Constant(-1e9)};
  for (const auto& p : pieces) {
    test::expectConsistent(p);
    EXPECT_EQ(p.name.rfind("shelf/box", 0), 0u);
    vol += volume(p);
    all.min = all.min.cwiseMin(boundingBox(p).min);
    all.max = all.max.cwiseMax(boundingBox(p).max);
  }
  EXPECT_NEAR(vol, test::kSceneOctreeCells * std::pow(0.05, 3), 1e-12);
  // The occupied region [0, 0.5) x [0, 0.4) x [0, 0.5), turned by 90 deg about z and moved.
  EXPECT_LT((all.min - Eigen::Vector3d(0.6, 0.0, 0.2)).norm(), 1e-9);
  EXPECT_LT((all.max - Eigen::Vector3d(1.0, 0.5, 0.7)).norm(), 1e-9);
}

TEST(OctomapBoxes, CommittedFileMatchesFixture) {
  const auto fromFile = loadOctomapFile(kBt, Eigen::Isometry3d::Identity());
  octomap::OcTree tree(0.05);
  test::fillSceneOctree(tree);
  const auto fromFixture = octreeBoxes(tree, Eigen::Isometry3d::Identity());
  ASSERT_EQ(fromFile.size(), fromFixture.size());
  for (std::size_t i = 0; i < fromFile.size(); ++i) {
    const Aabb a = boundingBox(fromFile[i]);
    const Aabb b = boundingBox(fromFixture[i]);
    EXPECT_LT((a.min - b.min).norm() + (a.max - b.max).norm(), 1e-12);
  }
}

TEST(OctomapBoxes, MissingFileIsNamed) {
  try {
    loadOctomapFile("/nonexistent/map.bt", Eigen::Isometry3d::Identity());
    ADD_FAILURE();
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/map.bt"), std::string::npos);
  }
}

std::string encoded(const octomap::OcTree& tree, bool binary) {
  std::stringstream ss;
  if (binary)
    tree.writeBinaryData(ss);
  else
    tree.writeData(ss);
  return ss.str();
}

TEST(OctomapBoxes, CheckOctreeDataAcceptsWhatOctomapWrites) {
  octomap::OcTree tree(0.05);
  test::fillSceneOctree(tree);
  for (bool binary : {true, false}) {
    const std::string data = encoded(tree, binary);
    EXPECT_NO_THROW(checkOctreeData(data, binary, "fixture")) << binary;
  }
}

TEST(OctomapBoxes, CheckOctreeDataRejectsTruncationAndTrailingBytes) {
  octomap::OcTree tree(0.05);
  test::fillSceneOctree(tree);
  for (bool binary : {true, false}) {
    const std::string data = encoded(tree, binary);
    for (size_t n = 0; n < data.size(); ++n)
      EXPECT_THROW(checkOctreeData(data.substr(0, n), binary, "cut"), canny::Error) << n;
    EXPECT_THROW(checkOctreeData(data + '\0', binary, "long"), canny::Error);
  }
}

// Found by fuzz_octomap: child codes "inner" all the way down. octomap's
// reader recursed past the tree depth and past the end of the data, without
// bound; the check rejects it at once.
TEST(OctomapBoxes, CheckOctreeDataRejectsNodesBelowTheTreeDepth) {
  const std::string fuzzed("\x00\xc0\x03\x03\x03\x00\x03\x00\x03\x00\x73\x03\x00\x03\x00\x03\x00\x03\x00\x03"
                           "\xff\x00\xf7\xf7\xf7\xf7\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff\xff"
                           "\xff\xff\x72\xf7\xf7\xf7\xf7\xf7\xff\x00\x00\x55\x00\xff", 54);
  EXPECT_THROW(checkOctreeData(fuzzed, true, "fuzzed"), canny::Error);
  // A chain of single inner children: 15 levels are fine, 16 are not.
  std::string chain;
  for (int d = 0; d < 15; ++d) chain += std::string("\x03\x00", 2);
  EXPECT_NO_THROW(checkOctreeData(chain + std::string("\x01\x00", 2), true, "chain"));
  EXPECT_THROW(checkOctreeData(chain + std::string("\x03\x00", 2) + std::string("\x01\x00", 2), true, "deep"),
               canny::Error);
  EXPECT_THROW(checkOctreeData(std::string(4096, '\xff'), true, "all inner"), canny::Error);
  EXPECT_THROW(checkOctreeData(std::string(4096, '\xff'), false, "all children"), canny::Error);
}

} // namespace
} // namespace canny::geometry

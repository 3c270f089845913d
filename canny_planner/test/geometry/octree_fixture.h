#pragma once
// The small occupancy octree of config/scenes/mesh_and_octree.bt, built with
// octomap's API. Shared by test_octomap_boxes.cpp (which checks the committed
// file against it) and generate_scene_octree.cpp (which writes the file).

#include <octomap/OcTree.h>

namespace canny::geometry::test {

/// Resolution 0.05 m. Occupied: a cube [0, 0.4)^3 (aligned, so octomap prunes
/// it into one leaf of depth 13) and a column [0.4, 0.5) x [0, 0.1) x [0, 0.5);
/// free: a layer of cells above the cube (known free, not obstacles).
inline void fillSceneOctree(octomap::OcTree& tree) {
  const double r = tree.getResolution();
  auto centre = [r](int i) { return (i + 0.5) * r; };
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y)
      for (int z = 0; z < 8; ++z) tree.updateNode(centre(x), centre(y), centre(z), true);
  for (int x = 8; x < 10; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 10; ++z) tree.updateNode(centre(x), centre(y), centre(z), true);
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y) tree.updateNode(centre(x), centre(y), centre(8), false);
  tree.updateInnerOccupancy();
  tree.prune();
}

/// Number of occupied finest cells in fillSceneOctree().
inline constexpr long long kSceneOctreeCells = 8 * 8 * 8 + 2 * 2 * 10;

} // namespace canny::geometry::test

// Writes config/scenes/mesh_and_octree.bt from octree_fixture.h. Not part of
// the test build (test_octomap_boxes.cpp checks the committed file against
// the fixture instead). Regenerate with:
//   g++ -std=c++17 -O1 canny_planner/test/geometry/generate_scene_octree.cpp \
//       -loctomap -loctomath -o /tmp/generate_scene_octree &&
//   /tmp/generate_scene_octree config/scenes/mesh_and_octree.bt

#include <iostream>

#include "octree_fixture.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " <output.bt>\n";
    return 2;
  }
  octomap::OcTree tree(0.05);
  canny::geometry::test::fillSceneOctree(tree);
  if (!tree.writeBinary(argv[1])) {
    std::cerr << "cannot write " << argv[1] << "\n";
    return 1;
  }
  std::cout << "wrote " << argv[1] << ": " << tree.getNumLeafNodes() << " leaves\n";
  return 0;
}

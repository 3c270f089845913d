#include "canny_planner/geometry/octomap_boxes.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <tuple>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/shapes.h"

namespace canny::geometry {
namespace {

/// Merges boxes that abut along `axis` and have the same extent on the two
/// other axes. Keeps the boxes disjoint and their union unchanged.
std::vector<CellBox> mergeAlong(std::vector<CellBox> boxes, int axis) {
  const int u = (axis + 1) % 3;
  const int w = (axis + 2) % 3;
  auto crossSection = [&](const CellBox& b) {
    return std::make_tuple(b.lo[u], b.hi[u], b.lo[w], b.hi[w]);
  };
  std::sort(boxes.begin(), boxes.end(), [&](const CellBox& a, const CellBox& b) {
    const auto ka = crossSection(a);
    const auto kb = crossSection(b);
    return ka != kb ? ka < kb : a.lo[axis] < b.lo[axis];
  });
  std::vector<CellBox> out;
  for (const auto& b : boxes) {
    if (!out.empty() && crossSection(out.back()) == crossSection(b) &&
        out.back().hi[axis] == b.lo[axis]) {
      out.back().hi[axis] = b.hi[axis];
    } else {
      out.push_back(b);
    }
  }
  return out;
}

} // namespace

std::vector<CellBox> mergeOccupiedCells(const octomap::OcTree& tree) {
  const unsigned maxDepth = tree.getTreeDepth();
  std::vector<CellBox> leaves;
  long long cells = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const int size = 1 << (maxDepth - it.getDepth());
    CellBox b;
    for (int k = 0; k < 3; ++k) {
      // A leaf of depth d is an aligned block of 2^(maxDepth - d) finest keys.
      b.lo[k] = static_cast<int>(it.getKey()[k]) & ~(size - 1);
      b.hi[k] = b.lo[k] + size;
    }
    leaves.push_back(b);
    cells += static_cast<long long>(size) * size * size;
  }
  if (cells <= magic::kOctreeCellBudget) {
    // Finest cells merge better than mixed leaf sizes.
    std::vector<CellBox> unit;
    unit.reserve(static_cast<std::size_t>(cells));
    for (const auto& b : leaves)
      for (int x = b.lo[0]; x < b.hi[0]; ++x)
        for (int y = b.lo[1]; y < b.hi[1]; ++y)
          for (int z = b.lo[2]; z < b.hi[2]; ++z) unit.push_back({{x, y, z}, {x + 1, y + 1, z + 1}});
    leaves = std::move(unit);
  }
  for (int axis = 0; axis < 3; ++axis) leaves = mergeAlong(std::move(leaves), axis);
  std::sort(leaves.begin(), leaves.end(), [](const CellBox& a, const CellBox& b) {
    return std::tie(a.lo[2], a.lo[1], a.lo[0]) < std::tie(b.lo[2], b.lo[1], b.lo[0]);
  });
  return leaves;
}

std::vector<Polyhedron> octreeBoxes(const octomap::OcTree& tree, const Eigen::Isometry3d& X_SO,
                                    const std::string& name) {
  const double res = tree.getResolution();
  // Key k's cell spans [(k - c) res, (k - c + 1) res] with c the key of the
  // tree's centre (2^(depth-1)).
  const int centreKey = 1 << (tree.getTreeDepth() - 1);
  std::vector<Polyhedron> out;
  for (const auto& b : mergeOccupiedCells(tree)) {
    Eigen::Vector3d size, centre;
    for (int k = 0; k < 3; ++k) {
      size[k] = (b.hi[k] - b.lo[k]) * res;
      centre[k] = (0.5 * (b.lo[k] + b.hi[k]) - centreKey) * res;
    }
    const std::string boxName = name + "/box" + std::to_string(out.size());
    Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
    X_OB.translation() = centre;
    out.push_back(transformed(makeBox(size, boxName), X_SO * X_OB));
  }
  return out;
}

std::vector<Polyhedron> loadOctomapFile(const std::string& path, const Eigen::Isometry3d& X_SO,
                                        const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw canny::Error("octomap file '" + path + "' does not exist or is not a file");
  if (std::filesystem::path(path).extension() == ".ot") {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
    const auto* tree = dynamic_cast<const octomap::OcTree*>(any.get());
    if (!tree) throw canny::Error("octomap file '" + path + "' is not a readable OcTree");
    return octreeBoxes(*tree, X_SO, name);
  }
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(path))
    throw canny::Error("octomap file '" + path + "' cannot be read as a binary OcTree (.bt)");
  return octreeBoxes(tree, X_SO, name);
}

void checkOctreeData(const std::string& data, bool binary, const std::string& name) {
  // The streams are depth-first: every node's record, then its children's.
  // Walking the child codes with a stack of depths gives each record's offset
  // and depth without building the tree.
  constexpr int kTreeDepth = 16;
  const size_t record = binary ? 2 : sizeof(float) + 1;
  std::vector<int> pending{0};
  size_t pos = 0;
  while (!pending.empty()) {
    const int depth = pending.back();
    pending.pop_back();
    if (data.size() - pos < record)
      throw canny::Error("octomap '" + name + "': data ends inside the node record at byte " +
                         std::to_string(pos) + " of " + std::to_string(data.size()));
    int children = 0;
    if (binary) {
      for (size_t b = 0; b < 2; ++b) {
        const auto codes = static_cast<unsigned char>(data[pos + b]);
        for (int i = 0; i < 4; ++i) children += ((codes >> (2 * i)) & 3u) == 3u;
      }
    } else {
      const auto mask = static_cast<unsigned char>(data[pos + sizeof(float)]);
      for (int i = 0; i < 8; ++i) children += (mask >> i) & 1u;
    }
    if (children > 0 && depth + 1 > (binary ? kTreeDepth - 1 : kTreeDepth))
      throw canny::Error("octomap '" + name + "': the node at byte " + std::to_string(pos) +
                         " has children below the tree depth " + std::to_string(kTreeDepth));
    pending.insert(pending.end(), children, depth + 1);
    pos += record;
  }
  if (pos != data.size())
    throw canny::Error("octomap '" + name + "': " + std::to_string(data.size() - pos) +
                       " bytes after the end of the tree");
}

} // namespace canny::geometry

#pragma once
/// \file
/// \brief An occupancy octree as a set of disjoint axis-aligned boxes that
/// cover exactly its occupied cells, each a box Polyhedron.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "canny_planner/geometry/polyhedron.h"

namespace octomap {
class OcTree;
}

namespace canny::geometry {

/// \brief A box of cells in octree key coordinates: cells k with lo <= k < hi
/// on each axis (keys at the tree's finest depth).
struct CellBox {
  std::array<int, 3> lo{};
  std::array<int, 3> hi{};
};

/// Above this many finest cells, occupied leaves are merged as they are
/// instead of being split into finest cells first (fewer merges, bounded memory).
namespace magic {
inline constexpr long long kOctreeCellBudget = 1LL << 22;
}

/// \brief Occupied leaves merged greedily into boxes: runs along x, then
/// equal runs stacked along y, then equal rectangles stacked along z. The
/// boxes are disjoint and their union is exactly the occupied region.
std::vector<CellBox> mergeOccupiedCells(const octomap::OcTree& tree);

/// \brief The merged boxes as box polyhedra in the scene frame.
/// \param[in] X_SO pose of the octree's frame in the scene frame
/// \param[in] name pieces are named `<name>/box<i>`
std::vector<Polyhedron> octreeBoxes(const octomap::OcTree& tree, const Eigen::Isometry3d& X_SO,
                                    const std::string& name = "octomap");

/// \brief Checks that `data` is exactly one OcTree in octomap's binary encoding
/// (`binary`: 2 bytes of child codes per inner node) or its full encoding (a
/// float and a child mask per node), with no node below the tree depth 16.
/// octomap's readers check neither the stream state nor the depth: on a
/// truncated or crafted stream they recurse without bound (a hang that eats
/// memory), so untrusted data (OctoMap messages) goes through this first.
/// \throws canny::Error naming `name` and the byte offset at fault.
void checkOctreeData(const std::string& data, bool binary, const std::string& name);

/// \brief Reads a binary octree (.bt) and calls octreeBoxes().
/// \throws canny::Error naming the file if it is missing or unreadable.
std::vector<Polyhedron> loadOctomapFile(const std::string& path, const Eigen::Isometry3d& X_SO,
                                        const std::string& name = "octomap");

} // namespace canny::geometry

#include "canny_planner/geometry/mesh_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <unordered_map>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/convex_hull.h"
#include "canny_planner/geometry/face_merging.h"
#include "canny_planner/geometry/polyhedron_builder.h"

namespace canny::geometry {
namespace {

using Tri = std::array<int, 3>;

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw canny::Error("mesh '" + name + "': " + what);
}

std::uint64_t key(int a, int b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

/// Welds vertices closer than tol: a hash grid of cell size tol, each new
/// vertex compared with the representatives in the 27 surrounding cells.
std::vector<int> weld(const std::vector<Eigen::Vector3d>& in, double tol,
                      std::vector<Eigen::Vector3d>& out) {
  struct CellHash {
    std::size_t operator()(const std::array<long long, 3>& c) const {
      // Unsigned: wraps instead of overflowing for far cells.
      const auto u = [](long long v) { return static_cast<unsigned long long>(v); };
      return std::hash<unsigned long long>()(u(c[0]) * 73856093ULL ^ u(c[1]) * 19349663ULL ^ u(c[2]) * 83492791ULL);
    }
  };
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid;
  std::vector<int> map(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    std::array<long long, 3> c;
    // Saturated: a tolerance that underflows to 0 (a mesh of ~1e-300 m) or a
    // vertex ~1e18 tolerances away would overflow the conversion (found by
    // fuzz_collision_object).
    constexpr double kCellLimit = 4.0e18;
    for (int k = 0; k < 3; ++k) {
      const double q = std::floor(in[i][k] / tol);
      c[k] = std::isnan(q) ? 0 : static_cast<long long>(std::clamp(q, -kCellLimit, kCellLimit));
    }
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx)
      for (int dy = -1; dy <= 1 && found < 0; ++dy)
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int j : it->second)
            if ((out[j] - in[i]).norm() <= tol) {
              found = j;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(out.size());
      out.push_back(in[i]);
      grid[c].push_back(found);
    }
    map[i] = found;
  }
  return map;
}

/// Orients the triangles of one edge-connected component consistently
/// (breadth-first across shared edges), then outward by the volume's sign.
void orient(const std::vector<Eigen::Vector3d>& v, std::vector<Tri>& tris,
            const std::string& name) {
  std::unordered_map<std::uint64_t, std::vector<int>> byEdge; // undirected edge -> triangles
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      byEdge[key(std::min(a, b), std::max(a, b))].push_back(t);
    }
  auto runsForward = [&](int t, int a, int b) {
    for (int k = 0; k < 3; ++k)
      if (tris[t][k] == a && tris[t][(k + 1) % 3] == b) return true;
    return false;
  };
  std::vector<char> done(tris.size(), 0);
  std::vector<int> queue{0};
  done[0] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const int t = queue[q];
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      for (int g : byEdge[key(std::min(a, b), std::max(a, b))]) {
        if (g == t) continue;
        const bool forward = runsForward(g, a, b);
        if (done[g]) {
          if (forward)
            fail(name, "not orientable: triangles " + std::to_string(t) + " and " +
                           std::to_string(g) + " disagree across edge (" + std::to_string(a) +
                           ", " + std::to_string(b) + ")");
          continue;
        }
        if (forward) std::swap(tris[g][1], tris[g][2]);
        done[g] = 1;
        queue.push_back(g);
      }
    }
  }
  double six = 0.0;
  for (const auto& t : tris) six += v[t[0]].dot(v[t[1]].cross(v[t[2]]));
  if (six < 0.0)
    for (auto& t : tris) std::swap(t[1], t[2]);
}

} // namespace

std::vector<Polyhedron> polyhedraFromTriangles(const std::vector<Eigen::Vector3d>& vertices,
                                               const std::vector<std::array<int, 3>>& triangles,
                                               const std::string& name,
                                               const MeshOptions& options) {
  if (triangles.empty()) fail(name, "has no triangles (empty mesh)");
  if (!options.scale.allFinite() || (options.scale.array() <= 0.0).any())
    fail(name, "scale must be positive and finite");
  std::vector<Eigen::Vector3d> scaled(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) fail(name, "vertex " + std::to_string(i) + " is not finite");
    scaled[i] = vertices[i].cwiseProduct(options.scale);
  }
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles[t][k] < 0 || triangles[t][k] >= static_cast<int>(vertices.size()))
        fail(name, "triangle " + std::to_string(t) + " refers to vertex " +
                       std::to_string(triangles[t][k]) + ", which does not exist");

  const double scale = geometricScale(scaled);
  std::vector<Eigen::Vector3d> welded;
  const std::vector<int> map = weld(scaled, tolerance::kWeld * scale, welded);
  std::vector<Tri> tris;
  for (const auto& t : triangles) {
    const Tri w{map[t[0]], map[t[1]], map[t[2]]};
    const double area =
        0.5 * (welded[w[1]] - welded[w[0]]).cross(welded[w[2]] - welded[w[0]]).norm();
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) continue;
    if (!(area > tolerance::kDegenerateArea * scale * scale)) continue;
    tris.push_back(w);
  }
  if (tris.empty())
    fail(name, "is degenerate: all " + std::to_string(triangles.size()) +
                   " triangles have zero area");

  // Edge-connected components; count the triangles on each undirected edge.
  std::unordered_map<std::uint64_t, std::vector<int>> byEdge;
  for (int t = 0; t < static_cast<int>(tris.size()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = tris[t][k], b = tris[t][(k + 1) % 3];
      byEdge[key(std::min(a, b), std::max(a, b))].push_back(t);
    }
  std::vector<int> parent(tris.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  std::map<int, std::string> defect; // component root -> first defect
  for (const auto& [k, ts] : byEdge) {
    for (std::size_t i = 1; i < ts.size(); ++i) parent[findRoot(parent, ts[i])] = findRoot(parent, ts[0]);
  }
  for (const auto& [k, ts] : byEdge) {
    if (ts.size() == 2) continue;
    const int root = findRoot(parent, ts[0]);
    const std::string edge = "edge (" + std::to_string(k >> 32) + ", " +
                             std::to_string(k & 0xffffffffu) + ")";
    if (!defect.count(root))
      defect[root] = ts.size() == 1 ? "is not closed: " + edge + " belongs to one triangle only"
                                    : "is not manifold: " + edge + " belongs to " +
                                          std::to_string(ts.size()) + " triangles";
  }
  std::map<int, std::vector<int>> components; // root -> triangles, ordered by first triangle
  for (int t = 0; t < static_cast<int>(tris.size()); ++t) components[findRoot(parent, t)].push_back(t);

  std::vector<Polyhedron> pieces;
  for (const auto& [root, members] : components) {
    const std::string pieceName = name + "/piece" + std::to_string(pieces.size());
    // Local vertex numbering of the component.
    std::vector<int> local(welded.size(), -1);
    std::vector<Eigen::Vector3d> pv;
    std::vector<Tri> pt;
    for (int t : members) {
      Tri lt;
      for (int k = 0; k < 3; ++k) {
        int& l = local[tris[t][k]];
        if (l < 0) {
          l = static_cast<int>(pv.size());
          pv.push_back(welded[tris[t][k]]);
        }
        lt[k] = l;
      }
      pt.push_back(lt);
    }
    const auto bad = defect.find(root);
    if (bad != defect.end()) {
      if (!options.convexHull) fail(name, "component " + std::to_string(pieces.size()) + " " + bad->second);
      pieces.push_back(convexHull(pv, pieceName, true));
      continue;
    }
    orient(pv, pt, name);
    const double tol = tolerance::kPlanarity * geometricScale(pv);
    const std::vector<std::vector<int>> loops = mergeCoplanarTriangles(pv, pt, tol);
    // Drop vertices that ended up inside merged faces.
    std::vector<int> renum(pv.size(), -1);
    std::vector<Eigen::Vector3d> used;
    std::vector<std::vector<int>> faces = loops;
    for (auto& loop : faces)
      for (int& i : loop) {
        if (renum[i] < 0) {
          renum[i] = static_cast<int>(used.size());
          used.push_back(pv[i]);
        }
        i = renum[i];
      }
    BuildOptions opt;
    opt.planarityTolerance = 4.0 * tolerance::kPlanarity;
    Polyhedron piece = buildPolyhedron(pieceName, std::move(used), faces, opt);
    if (!piece.convex && options.convexHull) piece = convexHull(piece.vertices, pieceName, true);
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

std::vector<Polyhedron> loadMeshFile(const std::string& path, const MeshOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw canny::Error("mesh file '" + path + "' does not exist or is not a file");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode)
    throw canny::Error("mesh file '" + path + "' cannot be read: " + importer.GetErrorString());

  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  // Depth-first over the node tree with the accumulated node transform.
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene->mRootNode, scene->mRootNode->mTransformation}};
  while (!stack.empty()) {
    const auto [node, X] = stack.back();
    stack.pop_back();
    for (unsigned m = 0; m < node->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
      const int base = static_cast<int>(vertices.size());
      for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
        const aiVector3D p = X * mesh->mVertices[i];
        vertices.emplace_back(p.x, p.y, p.z);
      }
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const aiFace& face = mesh->mFaces[f];
        if (face.mNumIndices != 3) continue;
        triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                             base + static_cast<int>(face.mIndices[1]),
                             base + static_cast<int>(face.mIndices[2])});
      }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
      stack.emplace_back(node->mChildren[c], X * node->mChildren[c]->mTransformation);
  }
  if (triangles.empty()) throw canny::Error("mesh file '" + path + "' has no triangles (empty mesh)");
  return polyhedraFromTriangles(vertices, triangles, path, options);
}

} // namespace canny::geometry

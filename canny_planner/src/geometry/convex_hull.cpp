#include "canny_planner/geometry/convex_hull.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <unordered_map>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_builder.h"
#include "canny_planner/geometry/polyhedron_ops.h"

namespace canny::geometry {
namespace {

/// Fixed seed of the insertion order: the hull is reproducible run to run.
constexpr std::uint32_t kInsertionSeed = 0x5eed1988u;

struct Tri {
  int v[3];
  Eigen::Vector3d n; ///< unit outward normal
  double c = 0.0;    ///< n . v[0]
  bool alive = true;
};

class HullBuilder {
public:
  HullBuilder(const std::vector<Eigen::Vector3d>& p, double eps, const std::string& name)
      : p_(p), eps_(eps), name_(name) {}

  void addTriangle(int a, int b, int c) {
    Tri t{{a, b, c}, Eigen::Vector3d::Zero(), 0.0, true};
    const Eigen::Vector3d n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    t.n = n / n.norm();
    t.c = t.n.dot(p_[a]);
    const int id = static_cast<int>(tris_.size());
    tris_.push_back(t);
    for (int k = 0; k < 3; ++k) {
      if (!edges_.emplace(key(t.v[k], t.v[(k + 1) % 3]), id).second) numericalFailure();
    }
  }

  double dist(int tri, int point) const { return tris_[tri].n.dot(p_[point]) - tris_[tri].c; }

  /// Adds point i; returns false when it is inside (within eps of) the hull.
  bool insert(int i) {
    int seed = -1;
    double best = eps_;
    for (int t = 0; t < static_cast<int>(tris_.size()); ++t) {
      if (!tris_[t].alive) continue;
      const double d = dist(t, i);
      if (d > best) {
        best = d;
        seed = t;
      }
    }
    if (seed < 0) return false;
    // Visible region: faces seeing i, connected to the most visible one.
    std::vector<char> visible(tris_.size(), 0);
    std::vector<int> stack{seed}, region;
    visible[seed] = 1;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      region.push_back(t);
      for (int k = 0; k < 3; ++k) {
        const int g = neighbour(t, k);
        if (!visible[g] && dist(g, i) > eps_) {
          visible[g] = 1;
          stack.push_back(g);
        }
      }
    }
    // A face enclosed by visible faces would leave a hole in the horizon.
    for (std::size_t r = 0; r < region.size(); ++r) {
      for (int k = 0; k < 3; ++k) {
        const int g = neighbour(region[r], k);
        if (visible[g]) continue;
        bool enclosed = true;
        for (int m = 0; m < 3; ++m) enclosed = enclosed && visible[neighbour(g, m)];
        if (enclosed) {
          visible[g] = 1;
          region.push_back(g);
        }
      }
    }
    std::vector<std::pair<int, int>> horizon;
    for (int t : region) {
      for (int k = 0; k < 3; ++k) {
        if (!visible[neighbour(t, k)]) horizon.emplace_back(tris_[t].v[k], tris_[t].v[(k + 1) % 3]);
      }
    }
    for (int t : region) {
      tris_[t].alive = false;
      for (int k = 0; k < 3; ++k) edges_.erase(key(tris_[t].v[k], tris_[t].v[(k + 1) % 3]));
    }
    for (const auto& [a, b] : horizon) addTriangle(a, b, i);
    return true;
  }

  const std::vector<Tri>& triangles() const { return tris_; }
  int neighbour(int t, int k) const {
    const auto it = edges_.find(key(tris_[t].v[(k + 1) % 3], tris_[t].v[k]));
    if (it == edges_.end()) numericalFailure();
    return it->second;
  }

  [[noreturn]] void numericalFailure() const {
    throw canny::Error("convex hull '" + name_ +
                       "': inconsistent topology from near-degenerate input (numerical failure)");
  }

private:
  std::uint64_t key(int a, int b) const {
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  }
  const std::vector<Eigen::Vector3d>& p_;
  double eps_;
  std::string name_;
  std::vector<Tri> tris_;
  std::unordered_map<std::uint64_t, int> edges_;
};

} // namespace

Polyhedron convexHull(const std::vector<Eigen::Vector3d>& points, const std::string& name,
                      bool conservative) {
  const int n = static_cast<int>(points.size());
  if (n < 4)
    throw canny::Error("convex hull '" + name + "': needs at least 4 points, got " +
                       std::to_string(n));
  for (int i = 0; i < n; ++i) {
    if (!points[i].allFinite())
      throw canny::Error("convex hull '" + name + "': point " + std::to_string(i) +
                         " is not finite");
  }
  const double eps = tolerance::kConvexity * geometricScale(points);

  // Initial tetrahedron from extreme points.
  int i0 = 0;
  for (int i = 1; i < n; ++i)
    if (points[i].x() < points[i0].x()) i0 = i;
  int i1 = i0;
  for (int i = 0; i < n; ++i)
    if ((points[i] - points[i0]).norm() > (points[i1] - points[i0]).norm()) i1 = i;
  const Eigen::Vector3d axis = (points[i1] - points[i0]).normalized();
  auto lineDist = [&](int i) {
    const Eigen::Vector3d d = points[i] - points[i0];
    return (d - d.dot(axis) * axis).norm();
  };
  int i2 = i0;
  for (int i = 0; i < n; ++i)
    if (lineDist(i) > lineDist(i2)) i2 = i;
  if (!(lineDist(i2) > eps))
    throw canny::Error("convex hull '" + name + "': all points are collinear (no volume)");
  const Eigen::Vector3d normal =
      (points[i1] - points[i0]).cross(points[i2] - points[i0]).normalized();
  int i3 = i0;
  for (int i = 0; i < n; ++i)
    if (std::abs(normal.dot(points[i] - points[i0])) > std::abs(normal.dot(points[i3] - points[i0])))
      i3 = i;
  const double h = normal.dot(points[i3] - points[i0]);
  if (!(std::abs(h) > eps))
    throw canny::Error("convex hull '" + name + "': all points are coplanar (no volume)");
  if (h > 0.0) std::swap(i1, i2);

  HullBuilder hull(points, eps, name);
  hull.addTriangle(i0, i1, i2);
  hull.addTriangle(i0, i3, i1);
  hull.addTriangle(i1, i3, i2);
  hull.addTriangle(i2, i3, i0);

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(kInsertionSeed));
  for (int i : order) {
    if (i == i0 || i == i1 || i == i2 || i == i3) continue;
    hull.insert(i);
  }

  // Merge coplanar triangles: grow regions from a seed triangle, admitting a
  // neighbour when all its vertices lie within eps of the seed's plane.
  const auto& tris = hull.triangles();
  std::vector<int> region(tris.size(), -1);
  std::vector<std::vector<int>> loops;
  for (int s = 0; s < static_cast<int>(tris.size()); ++s) {
    if (!tris[s].alive || region[s] >= 0) continue;
    const int rid = static_cast<int>(loops.size());
    std::vector<int> stack{s}, members;
    region[s] = rid;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      members.push_back(t);
      for (int k = 0; k < 3; ++k) {
        const int g = hull.neighbour(t, k);
        if (region[g] >= 0) continue;
        bool flat = true;
        for (int m = 0; m < 3; ++m)
          flat = flat && std::abs(tris[s].n.dot(points[tris[g].v[m]]) - tris[s].c) <= eps;
        if (flat) {
          region[g] = rid;
          stack.push_back(g);
        }
      }
    }
    // Boundary loop of the region.
    std::map<int, int> next;
    for (int t : members) {
      for (int k = 0; k < 3; ++k) {
        if (region[hull.neighbour(t, k)] != rid) {
          if (!next.emplace(tris[t].v[k], tris[t].v[(k + 1) % 3]).second) hull.numericalFailure();
        }
      }
    }
    std::vector<int> loop{next.begin()->first};
    while (true) {
      const int b = next.at(loop.back());
      if (b == loop.front()) break;
      loop.push_back(b);
      if (loop.size() > next.size()) hull.numericalFailure();
    }
    if (loop.size() != next.size()) hull.numericalFailure(); // region with a hole
    loops.push_back(std::move(loop));
  }

  // Vertices on fewer than three faces lie inside an edge: not extreme.
  std::vector<int> faceCount(n, 0);
  for (const auto& loop : loops)
    for (int v : loop) ++faceCount[v];
  std::vector<int> newIndex(n, -1);
  std::vector<Eigen::Vector3d> vertices;
  for (auto& loop : loops) {
    loop.erase(std::remove_if(loop.begin(), loop.end(), [&](int v) { return faceCount[v] < 3; }),
               loop.end());
    for (int& v : loop) {
      if (newIndex[v] < 0) {
        newIndex[v] = static_cast<int>(vertices.size());
        vertices.push_back(points[v]);
      }
      v = newIndex[v];
    }
  }
  BuildOptions opt;
  opt.conservative = conservative;
  opt.planarityTolerance = 4.0 * tolerance::kConvexity;
  opt.convexityTolerance = 4.0 * tolerance::kConvexity;
  Polyhedron poly = buildPolyhedron(name, std::move(vertices), loops, opt);
  if (!poly.convex) hull.numericalFailure();
  return poly;
}

} // namespace canny::geometry

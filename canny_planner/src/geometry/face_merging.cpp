#include "canny_planner/geometry/face_merging.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>

namespace canny::geometry {
namespace {

/// Turns smaller than this (sine of the angle) count as straight.
constexpr double kStraightTurn = 1e-9;

std::uint64_t key(int a, int b) {
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

/// Single boundary loop of a set of triangles, or empty when the boundary is
/// not one simple loop.
std::vector<int> boundaryLoop(const std::vector<std::array<int, 3>>& triangles,
                              const std::vector<int>& members,
                              const std::unordered_map<std::uint64_t, int>& edgeTri,
                              const std::vector<int>& region, int rid) {
  std::map<int, int> next;
  for (int t : members) {
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[t][k];
      const int b = triangles[t][(k + 1) % 3];
      const auto twin = edgeTri.find(key(b, a));
      if (twin != edgeTri.end() && region[twin->second] == rid) continue;
      if (!next.emplace(a, b).second) return {};
    }
  }
  if (next.empty()) return {};
  std::vector<int> loop{next.begin()->first};
  while (true) {
    const auto it = next.find(loop.back());
    if (it == next.end()) return {};
    if (it->second == loop.front()) break;
    loop.push_back(it->second);
    if (loop.size() > next.size()) return {};
  }
  if (loop.size() != next.size()) return {};
  return loop;
}

} // namespace

bool isConvexLoop(const std::vector<Eigen::Vector3d>& v, const std::vector<int>& loop,
                  const Eigen::Vector3d& normal) {
  const std::size_t n = loop.size();
  if (n < 3) return false;
  double turning = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d0 = v[loop[(i + 1) % n]] - v[loop[i]];
    const Eigen::Vector3d d1 = v[loop[(i + 2) % n]] - v[loop[(i + 1) % n]];
    const double l0 = d0.norm();
    const double l1 = d1.norm();
    if (!(l0 > 0.0) || !(l1 > 0.0)) return false;
    const double s = d0.cross(d1).dot(normal) / (l0 * l1);
    const double c = d0.dot(d1) / (l0 * l1);
    if (s < -kStraightTurn) return false;
    turning += std::atan2(s, c);
  }
  return std::abs(turning - 2.0 * M_PI) < 1e-6;
}

std::vector<std::vector<int>> mergeCoplanarTriangles(
    const std::vector<Eigen::Vector3d>& v, const std::vector<std::array<int, 3>>& triangles,
    double planeTolerance) {
  const int nt = static_cast<int>(triangles.size());
  std::unordered_map<std::uint64_t, int> edgeTri;
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) edgeTri[key(triangles[t][k], triangles[t][(k + 1) % 3])] = t;
  auto across = [&](int a, int b) {
    const auto it = edgeTri.find(key(b, a));
    return it == edgeTri.end() ? -1 : it->second;
  };

  std::vector<int> region(nt, -1);
  std::vector<std::vector<int>> faces;
  int rid = 0;
  for (int s = 0; s < nt; ++s, ++rid) {
    if (region[s] >= 0) {
      --rid;
      continue;
    }
    const auto& ts = triangles[s];
    const Eigen::Vector3d n = (v[ts[1]] - v[ts[0]]).cross(v[ts[2]] - v[ts[0]]).normalized();
    const double c = n.dot(v[ts[0]]);
    std::vector<int> stack{s}, members;
    region[s] = rid;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      members.push_back(t);
      for (int k = 0; k < 3; ++k) {
        const int g = across(triangles[t][k], triangles[t][(k + 1) % 3]);
        if (g < 0 || region[g] >= 0) continue;
        const auto& tg = triangles[g];
        const Eigen::Vector3d ng = (v[tg[1]] - v[tg[0]]).cross(v[tg[2]] - v[tg[0]]);
        if (ng.dot(n) <= 0.0) continue; // same plane, opposite side
        bool flat = true;
        for (int m = 0; m < 3; ++m) flat = flat && std::abs(n.dot(v[tg[m]]) - c) <= planeTolerance;
        if (flat) {
          region[g] = rid;
          stack.push_back(g);
        }
      }
    }
    if (members.size() == 1) {
      faces.push_back({ts[0], ts[1], ts[2]});
      continue;
    }
    std::vector<int> loop = boundaryLoop(triangles, members, edgeTri, region, rid);
    if (!loop.empty() && isConvexLoop(v, loop, n)) {
      faces.push_back(std::move(loop));
      continue;
    }
    // Greedy convex pieces: grow a polygon across its edges while convex.
    std::vector<char> taken(nt, 0);
    for (int seed : members) {
      if (taken[seed]) continue;
      taken[seed] = 1;
      std::vector<int> poly(triangles[seed].begin(), triangles[seed].end());
      bool grown = true;
      while (grown) {
        grown = false;
        for (std::size_t i = 0; i < poly.size() && !grown; ++i) {
          const int a = poly[i];
          const int b = poly[(i + 1) % poly.size()];
          const int g = across(a, b);
          if (g < 0 || taken[g] || region[g] != rid) continue;
          int apex = -1;
          for (int m = 0; m < 3; ++m)
            if (triangles[g][m] != a && triangles[g][m] != b) apex = triangles[g][m];
          if (std::find(poly.begin(), poly.end(), apex) != poly.end()) continue;
          std::vector<int> candidate = poly;
          candidate.insert(candidate.begin() + static_cast<long>(i) + 1, apex);
          if (!isConvexLoop(v, candidate, n)) continue;
          poly = std::move(candidate);
          taken[g] = 1;
          grown = true;
        }
      }
      faces.push_back(std::move(poly));
    }
  }
  return faces;
}

} // namespace canny::geometry

#include "canny_planner/geometry/shapes.h"

#include <cmath>
#include <limits>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_builder.h"

namespace canny::geometry {
namespace {

void requirePositive(double value, const std::string& name, const std::string& what) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw canny::Error("shape '" + name + "': " + what + " must be positive and finite, got " +
                       std::to_string(value));
  }
}

} // namespace

Polyhedron makeBox(const Eigen::Vector3d& size, const std::string& name) {
  const char* axes[3] = {"size x", "size y", "size z"};
  for (int i = 0; i < 3; ++i) requirePositive(size[i], name, axes[i]);
  const Eigen::Vector3d h = 0.5 * size;
  std::vector<Eigen::Vector3d> v;
  v.reserve(8);
  // Vertex i has coordinate signs from bits (x: bit 0, y: bit 1, z: bit 2).
  for (int i = 0; i < 8; ++i) {
    v.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  const std::vector<std::vector<int>> faces = {
      {0, 4, 6, 2}, // -x
      {1, 3, 7, 5}, // +x
      {0, 1, 5, 4}, // -y
      {2, 6, 7, 3}, // +y
      {0, 2, 3, 1}, // -z
      {4, 5, 7, 6}, // +z
  };
  return buildPolyhedron(name, std::move(v), faces);
}

Polyhedron makeCylinder(double radius, double length, int facets, const std::string& name) {
  requirePositive(radius, name, "radius");
  requirePositive(length, name, "length");
  if (facets < 3)
    throw canny::Error("shape '" + name + "': facets must be at least 3, got " +
                       std::to_string(facets));
  // A regular polygon with inradius r has circumradius r / cos(pi / n).
  const double circum =
      radius / std::cos(M_PI / facets) * (1.0 + magic::kCircumscribeMargin);
  const double hz = 0.5 * length * (1.0 + magic::kCircumscribeMargin);
  std::vector<Eigen::Vector3d> v;
  v.reserve(2 * facets);
  for (int k = 0; k < facets; ++k) {
    // Offset by half a step so that face normals (not vertices) lie on the axes.
    const double a = 2.0 * M_PI * (k + 0.5) / facets;
    v.emplace_back(circum * std::cos(a), circum * std::sin(a), -hz);
  }
  for (int k = 0; k < facets; ++k) v.emplace_back(v[k].x(), v[k].y(), hz);
  std::vector<std::vector<int>> faces;
  std::vector<int> bottom, top;
  for (int k = 0; k < facets; ++k) {
    top.push_back(facets + k);
    bottom.push_back(facets - 1 - k);
    const int k1 = (k + 1) % facets;
    faces.push_back({k, k1, facets + k1, facets + k});
  }
  faces.push_back(bottom);
  faces.push_back(top);
  BuildOptions opt;
  opt.conservative = true;
  return buildPolyhedron(name, std::move(v), faces, opt);
}

Polyhedron makeSphere(double radius, int segments, int rings, const std::string& name) {
  requirePositive(radius, name, "radius");
  if (segments < 3)
    throw canny::Error("shape '" + name + "': segments must be at least 3, got " +
                       std::to_string(segments));
  if (rings < 2)
    throw canny::Error("shape '" + name + "': rings must be at least 2, got " +
                       std::to_string(rings));
  // Unit latitude/longitude polyhedron: poles 0 and 1, then rings-1 circles.
  // Quads between two circles are isosceles trapezoids, hence planar.
  std::vector<Eigen::Vector3d> v = {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 1)};
  for (int i = 1; i < rings; ++i) {
    const double polar = M_PI * i / rings; // from the south pole
    const double z = -std::cos(polar);
    const double rho = std::sin(polar);
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * M_PI * k / segments;
      v.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
    }
  }
  auto at = [&](int ring, int k) { return 2 + (ring - 1) * segments + (k % segments); };
  std::vector<std::vector<int>> faces;
  for (int k = 0; k < segments; ++k) {
    faces.push_back({0, at(1, k + 1), at(1, k)});
    for (int i = 1; i + 1 < rings; ++i) faces.push_back({at(i, k), at(i, k + 1), at(i + 1, k + 1), at(i + 1, k)});
    faces.push_back({1, at(rings - 1, k), at(rings - 1, k + 1)});
  }
  const Polyhedron unit = buildPolyhedron(name, v, faces);
  double inradius = std::numeric_limits<double>::infinity();
  for (const auto& f : unit.faces) inradius = std::min(inradius, f.offset);
  const double s = radius / inradius * (1.0 + magic::kCircumscribeMargin);
  for (auto& p : v) p *= s;
  BuildOptions opt;
  opt.conservative = true;
  return buildPolyhedron(name, std::move(v), faces, opt);
}

} // namespace canny::geometry

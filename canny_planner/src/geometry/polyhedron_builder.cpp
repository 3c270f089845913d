#include "canny_planner/geometry/polyhedron_builder.h"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_ops.h"

namespace canny::geometry {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw canny::Error("polyhedron '" + name + "': " + what);
}

std::string edgeText(int a, int b) {
  return "edge (" + std::to_string(a) + ", " + std::to_string(b) + ")";
}

/// Newell's normal: twice the vector area of the loop, exact for planar loops.
Eigen::Vector3d newellNormal(const std::vector<Eigen::Vector3d>& v, const std::vector<int>& loop) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Eigen::Vector3d& a = v[loop[i]];
    const Eigen::Vector3d& b = v[loop[(i + 1) % loop.size()]];
    n += a.cross(b);
  }
  return n;
}

/// Union-find over faces, to check the shell is one piece.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

} // namespace

double geometricScale(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 1.0;
  Eigen::Vector3d lo = points.front();
  Eigen::Vector3d hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double d = (hi - lo).norm();
  return (d > 0.0 && std::isfinite(d)) ? d : 1.0;
}

Polyhedron buildPolyhedron(const std::string& name, std::vector<Eigen::Vector3d> vertices,
                           const std::vector<std::vector<int>>& faceLoops,
                           const BuildOptions& options) {
  const int nv = static_cast<int>(vertices.size());
  if (nv < 4) fail(name, "needs at least 4 vertices, got " + std::to_string(nv));
  if (faceLoops.size() < 4)
    fail(name, "needs at least 4 faces, got " + std::to_string(faceLoops.size()));
  for (int i = 0; i < nv; ++i) {
    if (!vertices[i].allFinite()) fail(name, "vertex " + std::to_string(i) + " is not finite");
  }
  const double scale = geometricScale(vertices);

  Polyhedron poly;
  poly.name = name;
  poly.conservative = options.conservative;
  poly.faces.reserve(faceLoops.size());

  // Directed edge -> face using it; each may occur once only.
  std::map<std::pair<int, int>, int> directed;
  std::vector<int> used(nv, 0);
  for (std::size_t fi = 0; fi < faceLoops.size(); ++fi) {
    const auto& loop = faceLoops[fi];
    const std::string faceName = "face " + std::to_string(fi);
    if (loop.size() < 3)
      fail(name, faceName + " has " + std::to_string(loop.size()) + " vertices, needs at least 3");
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k];
      if (a < 0 || a >= nv)
        fail(name, faceName + " refers to vertex " + std::to_string(a) + ", which does not exist");
      for (std::size_t m = k + 1; m < loop.size(); ++m) {
        if (loop[m] == a) fail(name, faceName + " repeats vertex " + std::to_string(a));
      }
      used[a] = 1;
    }
    const Eigen::Vector3d area2 = newellNormal(vertices, loop);
    const double area = 0.5 * area2.norm();
    if (!(area > options.degenerateAreaTolerance * scale * scale))
      fail(name, faceName + " is degenerate (area " + std::to_string(area) + ")");
    Face face;
    face.normal = area2 / area2.norm();
    double sum = 0.0;
    for (int a : loop) sum += face.normal.dot(vertices[a]);
    face.offset = sum / static_cast<double>(loop.size());
    for (int a : loop) {
      const double dev = std::abs(face.normal.dot(vertices[a]) - face.offset);
      if (dev > options.planarityTolerance * scale) {
        std::ostringstream os;
        os << faceName << " is not planar: vertex " << a << " is " << dev
           << " from its plane (tolerance " << options.planarityTolerance * scale << ")";
        fail(name, os.str());
      }
    }
    face.vertices = loop;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k];
      const int b = loop[(k + 1) % loop.size()];
      const auto inserted = directed.emplace(std::make_pair(a, b), static_cast<int>(fi));
      if (!inserted.second) {
        fail(name, edgeText(a, b) + " is traversed in the same direction by face " +
                       std::to_string(inserted.first->second) + " and " + faceName +
                       " (inconsistent orientation or non-manifold)");
      }
    }
    poly.faces.push_back(std::move(face));
  }
  for (int i = 0; i < nv; ++i) {
    if (!used[i]) fail(name, "vertex " + std::to_string(i) + " belongs to no face");
  }

  std::vector<int> parent(poly.faces.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  for (const auto& [ab, face] : directed) {
    const auto twin = directed.find({ab.second, ab.first});
    if (twin == directed.end()) {
      fail(name, edgeText(ab.first, ab.second) + " of face " + std::to_string(face) +
                     " has no opposite face (not closed, or orientation flips there)");
    }
    if (ab.first < ab.second) {
      Edge e;
      e.v0 = ab.first;
      e.v1 = ab.second;
      e.leftFace = face;
      e.rightFace = twin->second;
      if (e.leftFace == e.rightFace)
        fail(name, edgeText(e.v0, e.v1) + " has face " + std::to_string(face) + " on both sides");
      const Eigen::Vector3d d = vertices[e.v1] - vertices[e.v0];
      e.direction = d / d.norm();
      poly.edges.push_back(e);
      parent[findRoot(parent, e.leftFace)] = findRoot(parent, e.rightFace);
    }
  }
  for (std::size_t i = 1; i < parent.size(); ++i) {
    if (findRoot(parent, static_cast<int>(i)) != findRoot(parent, 0))
      fail(name, "face " + std::to_string(i) + " is not connected to face 0 (several shells)");
  }

  poly.vertices = std::move(vertices);
  const double vol = volume(poly);
  if (!(vol > options.degenerateAreaTolerance * scale * scale * scale)) {
    fail(name, vol < 0.0 ? "faces are oriented inward (negative volume " + std::to_string(vol) + ")"
                         : "encloses no volume");
  }
  poly.convex = isConvex(poly, options.convexityTolerance);
  return poly;
}

} // namespace canny::geometry

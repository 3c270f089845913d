#pragma once
// Shared property checks for geometry tests: the feature conventions of
// polyhedron.h that the predicates of thesis §2.1 rely on.

#include <string>

#include <gtest/gtest.h>

#include "canny_planner/geometry/polyhedron.h"
#include "canny_planner/geometry/polyhedron_ops.h"

namespace canny::geometry::test {

/// Position of b right after a in the loop, or false.
inline bool loopHas(const std::vector<int>& loop, int a, int b) {
  for (std::size_t i = 0; i < loop.size(); ++i)
    if (loop[i] == a && loop[(i + 1) % loop.size()] == b) return true;
  return false;
}

/// Checks edges, faces and (for convex pieces) outward normals.
/// \param genus0 expect Euler characteristic 2
inline void expectConsistent(const Polyhedron& p, bool genus0 = true, double tol = 1e-9) {
  SCOPED_TRACE("polyhedron " + p.name);
  if (genus0) {
    EXPECT_EQ(eulerCharacteristic(p), 2);
  }
  int incidences = 0;
  for (const auto& f : p.faces) {
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
    incidences += static_cast<int>(f.vertices.size());
    for (int v : f.vertices) EXPECT_NEAR(faceDistance(f, p.vertices[v]), 0.0, tol);
  }
  EXPECT_EQ(incidences, 2 * static_cast<int>(p.edges.size()));
  for (const auto& e : p.edges) {
    ASSERT_GE(e.leftFace, 0);
    ASSERT_GE(e.rightFace, 0);
    EXPECT_TRUE(loopHas(p.faces[e.leftFace].vertices, e.v0, e.v1));
    EXPECT_TRUE(loopHas(p.faces[e.rightFace].vertices, e.v1, e.v0));
    const Eigen::Vector3d d = (p.vertices[e.v1] - p.vertices[e.v0]).normalized();
    EXPECT_LT((d - e.direction).norm(), 1e-12);
    // Both endpoints lie on both faces' planes.
    for (int v : {e.v0, e.v1}) {
      EXPECT_NEAR(faceDistance(p.faces[e.leftFace], p.vertices[v]), 0.0, tol);
      EXPECT_NEAR(faceDistance(p.faces[e.rightFace], p.vertices[v]), 0.0, tol);
    }
  }
  EXPECT_GT(volume(p), 0.0);
  if (p.convex) {
    const Eigen::Vector3d c = centroid(p);
    for (const auto& f : p.faces) {
      for (const auto& v : p.vertices) EXPECT_LE(faceDistance(f, v), tol);
      EXPECT_LT(faceDistance(f, c), 0.0);
    }
  }
}

} // namespace canny::geometry::test

#include <random>

#include <gtest/gtest.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/shapes.h"
#include "polyhedron_checks.h"

namespace canny::geometry {
namespace {

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(g(rng), g(rng), g(rng));
  return X;
}

TEST(PolyhedronOps, TransformedKeepsFeaturesConsistent) {
  std::mt19937 rng(7);
  const Polyhedron box = makeBox({1.0, 2.0, 0.5});
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d X = randomPose(rng);
    const Polyhedron moved = transformed(box, X);
    test::expectConsistent(moved);
    EXPECT_NEAR(volume(moved), 1.0, 1e-12);
    EXPECT_LT((centroid(moved) - X.translation()).norm(), 1e-12);
    for (std::size_t i = 0; i < box.vertices.size(); ++i)
      EXPECT_LT((moved.vertices[i] - X * box.vertices[i]).norm(), 1e-12);
  }
}

TEST(PolyhedronOps, TransformedRejectsNonRigidPose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() *= 2.0;
  const Polyhedron box = makeBox({1, 1, 1}, "crate");
  try {
    transformed(box, X);
    ADD_FAILURE();
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("crate"), std::string::npos);
  }
}

TEST(PolyhedronOps, BoundsContainVertices) {
  std::mt19937 rng(11);
  const Polyhedron c = transformed(makeCylinder(0.3, 1.0), randomPose(rng));
  const Aabb box = boundingBox(c);
  const BoundingSphere s = boundingSphere(c);
  for (const auto& v : c.vertices) {
    EXPECT_TRUE((v.array() >= box.min.array()).all() && (v.array() <= box.max.array()).all());
    EXPECT_LE((v - s.center).norm(), s.radius);
  }
  // The sphere is not absurdly loose: at most the box half-diagonal.
  EXPECT_LE(s.radius, 0.5 * (box.max - box.min).norm() * (1 + 1e-12));
}

} // namespace
} // namespace canny::geometry

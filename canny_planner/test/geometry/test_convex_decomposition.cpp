// Exact convex decomposition of a non-convex mesh: convex parts whose union
// is the solid (volumes, and a point-in-solid oracle at random points).
#include <gtest/gtest.h>

#include <random>

#include "canny_planner/geometry/convex_decomposition.h"
#include "canny_planner/geometry/mesh_loader.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/shapes.h"

using namespace canny::geometry;

namespace {

const std::string kData = std::string(CANNY_SOURCE_DIR) + "/canny_planner/test/geometry/data/";

bool insideConvex(const Polyhedron& p, const Eigen::Vector3d& x) {
  for (const auto& f : p.faces)
    if (f.normal.dot(x) > f.offset) return false;
  return true;
}

}  // namespace

// u_channel.obj: the unit square minus the slot x in (0.35, 0.65), y > 0.3,
// extruded over z in [0, 0.3].
TEST(ConvexDecomposition, UChannelPartsAreConvexAndFillTheSolid) {
  const std::vector<Polyhedron> pieces = loadMeshFile(kData + "u_channel.obj");
  ASSERT_EQ(pieces.size(), 1u);
  ASSERT_FALSE(pieces[0].convex);
  const std::vector<Polyhedron> parts = convexDecomposition(pieces[0]);
  ASSERT_GE(parts.size(), 3u);  // at least both arms and the base
  double sum = 0.0;
  for (const auto& p : parts) {
    EXPECT_TRUE(isConvex(p)) << p.name;
    EXPECT_GT(volume(p), 0.0) << p.name;
    sum += volume(p);
  }
  EXPECT_NEAR(sum, volume(pieces[0]), 1e-12);
  EXPECT_NEAR(sum, 0.237, 1e-6);  // 1 x 1 x 0.3 minus the slot 0.3 x 0.7 x 0.3 (float file)
  // Oracle: the channel's analytic solid, away from its boundary.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> X(-0.2, 1.2), Z(-0.1, 0.4);
  int in = 0, out = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d x(X(rng), X(rng), Z(rng));
    auto near = [](double v, double a) { return std::abs(v - a) < 1e-6; };
    if (near(x.x(), 0) || near(x.x(), 1) || near(x.y(), 0) || near(x.y(), 1) || near(x.z(), 0) || near(x.z(), 0.3) ||
        near(x.x(), 0.35) || near(x.x(), 0.65) || near(x.y(), 0.3))
      continue;
    const bool solid = x.x() > 0 && x.x() < 1 && x.y() > 0 && x.y() < 1 && x.z() > 0 && x.z() < 0.3 &&
                       !(x.x() > 0.35 && x.x() < 0.65 && x.y() > 0.3);
    bool covered = false;
    for (const auto& p : parts) covered = covered || insideConvex(p, x);
    ASSERT_EQ(covered, solid) << "at " << x.transpose();
    (solid ? in : out)++;
  }
  EXPECT_GT(in, 1000);
  EXPECT_GT(out, 1000);
}

TEST(ConvexDecomposition, ConvexInputIsReturnedAsItIs) {
  const Polyhedron box = makeBox(Eigen::Vector3d(1, 2, 3), "box");
  const std::vector<Polyhedron> parts = convexDecomposition(box);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].name, "box");
  EXPECT_EQ(parts[0].vertices.size(), box.vertices.size());
}

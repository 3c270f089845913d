#include <gtest/gtest.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/scene_builder.h"
#include "canny_planner/geometry/scene_loader.h"
#include "polyhedron_checks.h"

namespace canny::geometry {
namespace {

const std::string kScenes = std::string(CANNY_SOURCE_DIR) + "/config/scenes/";

const Obstacle& find(const Scene& s, const std::string& id) {
  for (const auto& o : s.obstacles)
    if (o.id == id) return o;
  throw std::runtime_error("no obstacle " + id);
}

TEST(SceneLoader, ExampleScenesLoad) {
  const Scene d = loadSceneFile(kScenes + "six_obstacles.yaml");
  EXPECT_EQ(d.frame, "world");
  // Four obstacles around the arm plus the two walls beside the base that
  // split its free space into two rooms (as in two_rooms.yaml).
  ASSERT_EQ(d.obstacles.size(), 6u);
  for (const auto& o : d.obstacles) {
    const bool wall = o.id == "east_wall" || o.id == "west_wall";
    ASSERT_EQ(o.pieces.size(), 1u);
    test::expectConsistent(o.pieces[0]);
    // Every obstacle spans z 0..0.5 and keeps clear of the folded arm.
    const Aabb box = boundingBox(o.pieces[0]);
    EXPECT_NEAR(box.min.z(), 0.0, 1e-9);
    EXPECT_NEAR(box.max.z(), 0.5, 1e-9);
    if (!wall) {
      for (const auto& v : o.pieces[0].vertices) EXPECT_GT(v.head<2>().norm(), 0.6);
    }
  }
  EXPECT_TRUE(find(d, "post_south").pieces[0].conservative);
  EXPECT_EQ(find(d, "post_south").pieces[0].name, "post_south/cylinder");

  EXPECT_TRUE(loadSceneFile(kScenes + "empty.yaml").obstacles.empty());

  // The default scene: the two walls and the east pillar of six_obstacles.yaml, unchanged.
  const Scene def = loadSceneFile(kScenes + "default.yaml");
  ASSERT_EQ(def.obstacles.size(), 3u);
  for (const char* id : {"east_wall", "west_wall", "pillar_east"}) {
    const Aabb a = boundingBox(find(def, id).pieces[0]), b = boundingBox(find(d, id).pieces[0]);
    EXPECT_TRUE(a.min.isApprox(b.min, 1e-12) && a.max.isApprox(b.max, 1e-12)) << id;
  }

  const Scene two = loadSceneFile(kScenes + "two_rooms.yaml");
  ASSERT_EQ(two.obstacles.size(), 2u);
  // east_wall blocks link1 (x in [-0.04, 0.54], |y| <= 0.04, z 0.1..0.2) at joint1 = 0.
  const Aabb east = boundingBox(find(two, "east_wall").pieces[0]);
  EXPECT_LT(east.min.x(), 0.54);
  EXPECT_LT(east.min.y(), -0.04);
  EXPECT_GT(east.max.y(), 0.04);

  const Scene mo = loadSceneFile(kScenes + "mesh_and_octree.yaml");
  const Obstacle& l = find(mo, "l_block");
  ASSERT_EQ(l.pieces.size(), 1u);
  EXPECT_FALSE(l.pieces[0].convex);
  EXPECT_EQ(l.pieces[0].name, "l_block/piece0");
  EXPECT_NEAR(volume(l.pieces[0]), 0.036 * 1.7, 1e-7);
  EXPECT_NEAR(boundingBox(l.pieces[0]).min.x(), -0.95, 1e-7);
  const Obstacle& hull = find(mo, "l_block_hull");
  EXPECT_TRUE(hull.pieces[0].convex);
  EXPECT_TRUE(hull.pieces[0].conservative);
  const Obstacle& oct = find(mo, "octomap");
  ASSERT_EQ(oct.pieces.size(), 3u);
  double vol = 0.0;
  for (const auto& p : oct.pieces) vol += volume(p);
  EXPECT_NEAR(vol, (512 + 40) * 0.05 * 0.05 * 0.05, 1e-12);
  EXPECT_NEAR(boundingBox(oct.pieces[0]).min.x(), 0.55, 1e-9);
}

TEST(SceneLoader, PoseAndScaleAreApplied) {
  const Scene s = loadSceneString(R"(
frame: link0
objects:
  - id: turned
    type: box
    dimensions: [2, 1, 1]
    position: [1, 2, 3]
    orientation: [0, 0, 2, 2]   # not normalized: 90 deg about z
)", ".");
  EXPECT_EQ(s.frame, "link0");
  const Aabb b = boundingBox(s.obstacles[0].pieces[0]);
  EXPECT_LT((b.min - Eigen::Vector3d(0.5, 1.0, 2.5)).norm(), 1e-12);
  EXPECT_LT((b.max - Eigen::Vector3d(1.5, 3.0, 3.5)).norm(), 1e-12);
}

struct ErrorCase {
  const char* name;
  const char* yaml;
  std::vector<std::string> words; ///< all must appear in the message
};

class SceneErrors : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(SceneErrors, MessageNamesElementAndField) {
  const ErrorCase& c = GetParam();
  try {
    loadSceneString(c.yaml, kScenes, "probe.yaml");
    ADD_FAILURE() << "no error";
  } catch (const canny::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("probe.yaml"), std::string::npos) << msg;
    for (const auto& w : c.words) EXPECT_NE(msg.find(w), std::string::npos) << msg << " lacks " << w;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SceneErrors,
    ::testing::Values(
        ErrorCase{"UnknownType", "objects: [{id: a, type: cone, dimensions: [1, 1]}]", {"'a'", "type", "cone"}},
        ErrorCase{"BoxDimensionCount", "objects: [{id: b, type: box, dimensions: [1, 1]}]",
                  {"'b'", "dimensions", "expected 3"}},
        ErrorCase{"CylinderDimensionCount", "objects: [{id: c, type: cylinder, dimensions: [1]}]",
                  {"'c'", "dimensions", "expected 2"}},
        ErrorCase{"SphereDimensionCount", "objects: [{id: s, type: sphere, dimensions: [1, 2]}]",
                  {"'s'", "dimensions", "expected 1"}},
        ErrorCase{"NegativeSize", "objects: [{id: n, type: box, dimensions: [1, -1, 1]}]",
                  {"'n'", "dimensions", "positive"}},
        ErrorCase{"ZeroRadius", "objects: [{id: z, type: sphere, dimensions: [0]}]", {"'z'", "dimensions"}},
        ErrorCase{"NaNPosition", "objects: [{id: q, type: box, dimensions: [1, 1, 1], position: [0, .nan, 0]}]",
                  {"'q'", "position[1]", "not finite"}},
        ErrorCase{"NotANumber", "objects: [{id: w, type: box, dimensions: [1, one, 1]}]",
                  {"'w'", "dimensions[1]", "not a number"}},
        ErrorCase{"ZeroQuaternion",
                  "objects: [{id: r, type: box, dimensions: [1, 1, 1], orientation: [0, 0, 0, 0]}]",
                  {"'r'", "orientation", "zero norm"}},
        ErrorCase{"QuaternionCount", "objects: [{id: r3, type: box, dimensions: [1, 1, 1], orientation: [0, 0, 1]}]",
                  {"'r3'", "orientation", "expected 4"}},
        ErrorCase{"DuplicateId",
                  "objects: [{id: d, type: sphere, dimensions: [1]}, {id: d, type: sphere, dimensions: [2]}]",
                  {"'d'", "objects[1]", "duplicate"}},
        ErrorCase{"MissingId", "objects: [{type: sphere, dimensions: [1]}, {type: box}]",
                  {"objects[0]", "id", "missing"}},
        ErrorCase{"MissingType", "objects: [{id: t}]", {"'t'", "type", "missing"}},
        ErrorCase{"MissingMeshFile", "objects: [{id: m, type: mesh, mesh: meshes/nope.stl}]",
                  {"'m'", "mesh", "nope.stl", "does not exist"}},
        ErrorCase{"MeshWithoutFile", "objects: [{id: m2, type: mesh}]", {"'m2'", "mesh", "missing"}},
        ErrorCase{"PackageUrl", "objects: [{id: p, type: mesh, mesh: 'package://x/y.stl'}]",
                  {"'p'", "mesh", "package://"}},
        ErrorCase{"BadScale", "objects: [{id: sc, type: mesh, mesh: meshes/l_block.obj, scale: [1, 0, 1]}]",
                  {"'sc'", "scale", "positive"}},
        ErrorCase{"ScaleOnBox", "objects: [{id: sb, type: box, dimensions: [1, 1, 1], scale: 2}]",
                  {"'sb'", "scale", "mesh"}},
        ErrorCase{"UnknownField", "objects: [{id: u, type: box, dimension: [1, 1, 1]}]",
                  {"'u'", "dimension", "unknown field"}},
        ErrorCase{"UnknownTopLevel", "frame: world\nobstacles: []", {"obstacles", "unknown field"}},
        ErrorCase{"BadFacets", "objects: [{id: f, type: cylinder, dimensions: [1, 1], facets: 2}]",
                  {"'f'", "facets"}},
        ErrorCase{"OctomapMissingFile", "octomap: {file: nope.bt}", {"octomap", "file", "nope.bt"}},
        ErrorCase{"OctomapDuplicateId",
                  "objects: [{id: octomap, type: sphere, dimensions: [1]}]\noctomap: {file: mesh_and_octree.bt}",
                  {"octomap", "duplicate"}},
        ErrorCase{"BadYaml", "objects: [{id: a, type: box", {"YAML", "line"}},
        ErrorCase{"ObjectsNotAList", "objects: {id: a}", {"objects", "list"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SceneLoader, MissingSceneFileIsNamed) {
  try {
    loadSceneFile(kScenes + "no_such_scene.yaml");
    ADD_FAILURE();
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_scene.yaml"), std::string::npos);
  }
}

TEST(SceneBuilder, ObstaclesFromMessages) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 1);
  const Obstacle cyl = makePrimitiveObstacle("can", PrimitiveType::Cylinder, {0.4, 0.1}, X);
  ASSERT_EQ(cyl.pieces.size(), 1u);
  const Aabb b = boundingBox(cyl.pieces[0]);
  EXPECT_NEAR(b.max.z() - b.min.z(), 0.4, 1e-9); // SolidPrimitive order: height first
  EXPECT_GE(b.max.x(), 0.1);
  EXPECT_THROW(makePrimitiveObstacle("can", PrimitiveType::Box, {1, 1}, X), canny::Error);
  EXPECT_EQ(parsePrimitiveType("sphere", "ctx"), PrimitiveType::Sphere);
  try {
    parsePrimitiveType("cone", "object 'k'");
    ADD_FAILURE();
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("object 'k'"), std::string::npos);
  }

  // A tetrahedron mesh in memory.
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::array<int, 3>> t = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const Obstacle mesh = makeMeshObstacle("tet", v, t, X);
  ASSERT_EQ(mesh.pieces.size(), 1u);
  EXPECT_EQ(mesh.pieces[0].name, "tet/piece0");
  EXPECT_NEAR(boundingBox(mesh.pieces[0]).min.z(), 1.0, 1e-15);
  try {
    makeMeshObstacle("holey", v, {t[0], t[1], t[2]}, X);
    ADD_FAILURE();
  } catch (const canny::Error& e) {
    EXPECT_NE(std::string(e.what()).find("holey"), std::string::npos);
  }
  EXPECT_THROW(makePose({0, 0, 0}, {0, 0, 0, 0}, "ctx"), canny::Error);
}

} // namespace
} // namespace canny::geometry

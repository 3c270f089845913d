// canny_msgs/CollisionObject through the node's SceneManager: a few messages
// in a row (ADD, APPEND, MOVE, REMOVE, unknown operations) with fuzzed ids,
// frames, poses, primitives and meshes (vertex indices out of range included),
// each followed by the problem rebuild the node runs after an accepted update.
// A rejected message must leave the scene unchanged (same version and size).
#include <cstdint>
#include <string>

#include <shape_msgs/SolidPrimitive.h>

#include "fuzz_msg_common.h"

namespace {

canny_msgs::CollisionObject fuzzObject(FuzzedDataProvider& in) {
  static const char* kIds[] = {"a", "b", "block", ""};
  static const char* kFrames[] = {"world", "", "nowhere"};
  canny_msgs::CollisionObject m;
  m.operation = in.ConsumeIntegralInRange<std::uint8_t>(0, 4);
  m.id = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? in.ConsumeRandomLengthString(12)
                                                   : kIds[in.ConsumeIntegralInRange<size_t>(0, 3)];
  m.header.frame_id = kFrames[in.ConsumeIntegralInRange<int>(0, 9) == 0 ? in.ConsumeIntegralInRange<int>(1, 2) : 0];
  canny::fuzz::fuzzPose(in, m.pose);
  const int primitives = in.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < primitives; ++i) {
    shape_msgs::SolidPrimitive p;
    p.type = in.ConsumeIntegralInRange<std::uint8_t>(0, 5);
    const int dims = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? in.ConsumeIntegralInRange<int>(0, 4)
                     : p.type == shape_msgs::SolidPrimitive::BOX ? 3
                     : p.type == shape_msgs::SolidPrimitive::SPHERE ? 1 : 2;
    for (int k = 0; k < dims; ++k) p.dimensions.push_back(canny::fuzz::fuzzDouble(in, 0.01, 0.5));
    m.primitives.push_back(p);
  }
  int poses = primitives;
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0) poses = in.ConsumeIntegralInRange<int>(0, 3);
  m.primitive_poses.resize(poses);
  for (auto& p : m.primitive_poses) canny::fuzz::fuzzPose(in, p);
  const int meshes = in.ConsumeIntegralInRange<int>(0, 3) == 0 ? in.ConsumeIntegralInRange<int>(1, 2) : 0;
  for (int i = 0; i < meshes; ++i) {
    shape_msgs::Mesh mesh;
    const int nv = in.ConsumeIntegralInRange<int>(0, 12);
    for (int k = 0; k < nv; ++k) {
      geometry_msgs::Point v;
      v.x = canny::fuzz::fuzzDouble(in, -0.3, 0.3);
      v.y = canny::fuzz::fuzzDouble(in, -0.3, 0.3);
      v.z = canny::fuzz::fuzzDouble(in, -0.3, 0.3);
      mesh.vertices.push_back(v);
    }
    const int nt = in.ConsumeIntegralInRange<int>(0, 20);
    for (int k = 0; k < nt; ++k) {
      shape_msgs::MeshTriangle t;
      for (auto& idx : t.vertex_indices)
        idx = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? in.ConsumeIntegral<std::uint32_t>()
                                                         : in.ConsumeIntegralInRange<std::uint32_t>(0, nv);
      mesh.triangles.push_back(t);
    }
    m.meshes.push_back(mesh);
  }
  int meshPoses = meshes;
  if (in.ConsumeIntegralInRange<int>(0, 15) == 0) meshPoses = in.ConsumeIntegralInRange<int>(0, 2);
  m.mesh_poses.resize(meshPoses);
  for (auto& p : m.mesh_poses) canny::fuzz::fuzzPose(in, p);
  return m;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  canny::ros_glue::SceneManager scene = canny::fuzz::makeSceneManager();
  const int messages = in.ConsumeIntegralInRange<int>(1, 4);
  for (int i = 0; i < messages && in.remaining_bytes() > 0; ++i) {
    const canny_msgs::CollisionObject m = fuzzObject(in);
    const long version = scene.version();
    const size_t obstacles = scene.size();
    std::string error;
    if (scene.apply(m, error)) {
      CANNY_FUZZ_REQUIRE(scene.version() > version, "an accepted update bumps the version");
      canny::fuzz::rebuildProblem(scene);
    } else {
      CANNY_FUZZ_REQUIRE(!error.empty(), "a rejected update says why");
      CANNY_FUZZ_REQUIRE(scene.version() == version && scene.size() == obstacles,
                         "a rejected update leaves the scene unchanged");
    }
  }
  return 0;
}

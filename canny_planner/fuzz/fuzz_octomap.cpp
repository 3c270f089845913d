// canny_msgs/Octomap through the node's SceneManager. The first bytes choose
// the header fields (tree class, binary or full encoding, resolution, origin);
// the rest is the tree data as octomap_msgs lays it out. Accepted maps are
// followed by the problem rebuild the node runs after every update.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "fuzz_msg_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 3) return 0;
  static const char* kIds[] = {"OcTree", "OcTree", "OcTree", "ColorOcTree", "", "OcTreeStamped"};
  static const double kResolution[] = {0.05, 0.1, 0.2, 0.02, 1.0, 0.0, -0.05,
                                       std::numeric_limits<double>::quiet_NaN(), 1e-4, 10.0};
  canny_msgs::Octomap m;
  m.header.frame_id = (data[0] & 0x80) ? "nowhere" : "world";
  m.binary = (data[0] & 1) != 0;
  m.id = kIds[(data[0] >> 1) % std::size(kIds)];
  m.object_id = (data[0] & 0x40) ? "" : "fuzz_octree";
  m.resolution = kResolution[data[1] % std::size(kResolution)];
  m.origin.orientation.w = 1.0;
  switch (data[2] % 4) {
    case 1: m.origin.position.x = -0.2; m.origin.position.y = 0.5; break;
    case 2: m.origin.orientation.w = 0.0; break;  // all-zero quaternion: identity
    case 3: m.origin.position.z = std::numeric_limits<double>::quiet_NaN(); break;
    default: break;
  }
  m.data.assign(reinterpret_cast<const std::int8_t*>(data) + 3, reinterpret_cast<const std::int8_t*>(data) + size);
  canny::ros_glue::SceneManager scene = canny::fuzz::makeSceneManager();
  const long version = scene.version();
  const size_t obstacles = scene.size();
  std::string error;
  if (scene.apply(m, error)) {
    canny::fuzz::rebuildProblem(scene);
  } else {
    CANNY_FUZZ_REQUIRE(!error.empty(), "a rejected map says why");
    CANNY_FUZZ_REQUIRE(scene.version() == version && scene.size() == obstacles,
                       "a rejected map leaves the scene unchanged");
  }
  return 0;
}

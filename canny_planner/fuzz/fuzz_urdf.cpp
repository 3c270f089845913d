// URDF ingestion: text from the fuzzer as robot_description. Parsing, the
// kinematic tree, collision shapes and the configuration space built from it
// (buildProblem), as the node does for every robot_description it reads.
// Bad input may only throw canny::Error or std::invalid_argument.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "canny_planner/algebra/error.h"
#include "canny_planner/cspace/robot_model.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size > canny::fuzz::kMaxText) return 0;
  const std::string xml(reinterpret_cast<const char*>(data), size);
  // Mesh paths resolve against the robots folder: the committed meshes load,
  // anything else is a missing file.
  const std::string baseDir = canny::fuzz::sourceDir() + "/config/robots";
  try {
    canny::cspace::RobotModel::fromUrdfString(xml, baseDir);
  } catch (const canny::Error&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }
  canny::planner::ProblemSpec spec;
  spec.urdfXml = xml;
  spec.urdfBaseDir = baseDir;
  try {
    auto problem = canny::planner::buildProblem(spec);
    CANNY_FUZZ_REQUIRE(problem != nullptr, "buildProblem returned null without throwing");
  } catch (const canny::Error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

// Scene-file ingestion: YAML text from the fuzzer through loadSceneString,
// then the constraint set of planar_2r in that scene (what the node builds
// from its scene_file) and one state evaluation against every obstacle.
// Bad input may only throw canny::Error or std::invalid_argument.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/geometry/scene_loader.h"
#include "fuzz_common.h"

namespace {
const canny::planner::ProblemSpec& robot() {
  static const canny::planner::ProblemSpec spec = canny::fuzz::planar2rSpec("");
  return spec;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size > canny::fuzz::kMaxText) return 0;
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  // Relative mesh and octomap paths resolve against the committed scenes.
  const std::string baseDir = canny::fuzz::sourceDir() + "/config/scenes";
  canny::planner::ProblemSpec spec = robot();
  try {
    spec.scene = canny::geometry::loadSceneString(yaml, baseDir, "<fuzz>");
  } catch (const canny::Error&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }
  spec.scene.frame = "world";
  try {
    auto problem = canny::planner::buildProblem(spec);
    const auto ev = problem->evaluate(problem->space().toCoordinates({0.3, -0.4}));
    CANNY_FUZZ_REQUIRE(ev.rho == ev.rho, "rho is NaN at a finite state");
  } catch (const canny::Error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

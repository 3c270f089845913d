#pragma once
/// \file
/// \brief Helpers of the message targets: a SceneManager as the node builds
/// it (the scene file as base, a frame resolver that knows "world" only), and
/// the problem the node derives from every accepted update.

#include <cmath>
#include <limits>
#include <string>

#include <fuzzer/FuzzedDataProvider.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/ros/scene_manager.h"
#include "fuzz_common.h"

namespace canny::fuzz {

inline ros_glue::SceneManager makeSceneManager() {
  static const geometry::Scene base = geometry::loadSceneFile(sourceDir() + "/test/data/one_box.yaml");
  return ros_glue::SceneManager(base, [](const std::string& frame, const ros::Time&, Eigen::Isometry3d& X,
                                         std::string& error) {
    if (frame.empty() || frame == "world") {
      X = Eigen::Isometry3d::Identity();
      return true;
    }
    error = "unknown frame '" + frame + "'";
    return false;
  });
}

/// A double that is mostly a plausible coordinate and sometimes not a number at all.
inline double fuzzDouble(FuzzedDataProvider& in, double lo, double hi) {
  static const double kSpecial[] = {std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(),
                                    std::numeric_limits<double>::max(), 0.0, -1.0, 1e-12, 1e12};
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: return kSpecial[in.ConsumeIntegralInRange<size_t>(0, std::size(kSpecial) - 1)];
    case 1: return in.ConsumeFloatingPoint<double>();
    default: return in.ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

inline void fuzzPose(FuzzedDataProvider& in, geometry_msgs::Pose& p) {
  if (in.ConsumeBool()) {  // identity, the common case
    p.orientation.w = 1.0;
    return;
  }
  p.position.x = fuzzDouble(in, -1.5, 1.5);
  p.position.y = fuzzDouble(in, -1.5, 1.5);
  p.position.z = fuzzDouble(in, -0.5, 1.0);
  p.orientation.x = fuzzDouble(in, -1, 1);
  p.orientation.y = fuzzDouble(in, -1, 1);
  p.orientation.z = fuzzDouble(in, -1, 1);
  p.orientation.w = fuzzDouble(in, -1, 1);
}

/// What the node does after an accepted update: the constraint set of the
/// robot in the new scene, and one state evaluated against it.
inline void rebuildProblem(const ros_glue::SceneManager& scene) {
  static const planner::ProblemSpec robot = planar2rSpec("");
  planner::ProblemSpec spec = robot;
  spec.scene = scene.snapshot();
  try {
    auto problem = planner::buildProblem(spec);
    problem->evaluate(problem->space().toCoordinates({1.2, 0.4}));
  } catch (const Error&) {
    // The node answers "scene rejected" and keeps serving.
  }
}

} // namespace canny::fuzz

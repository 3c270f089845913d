#pragma once
// The scenes of bench_planners (robots from config/robots, scene files from
// config/scenes/bench) and how their queries are drawn: which configurations
// lie in which designed component of the free space (regions), and which
// starts or goals are the hard ones (inside a narrow passage, a trap, on the
// far side of a wall). The labels "feasible"/"infeasible" come from this
// design; the harness checks them (samples on the separating band, certified
// answers, verified paths) and reports every conflict.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "canny_planner/cspace/configuration_space.h"

namespace canny::bench {

using JointValues = std::vector<double>;

/// The free space split by cuts of one joint value (joint limits keep the
/// parts apart): region = number of cuts below the value; within `band` of
/// a cut the configuration lies on the separator (every one in collision by
/// design, which the harness checks by sampling).
struct JointSplit {
  int value = -1;
  std::vector<double> cuts;
  double band = 0;
};

/// A sealed box of positions (values `first`, `first + 1`, ...): region 1
/// inside, 0 outside.
struct SealedBox {
  int first = -1;
  std::vector<double> lo, hi;
};

/// A point of a link (link frame) whose xy radius exceeds `minRadius` within
/// `maxAzimuth` of the x axis: the tip beyond an arc wall.
struct TipBeyond {
  std::string link;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double minRadius = 0, maxAzimuth = 0;
};

/// A position value inside [lo, hi] (value index per coordinate).
struct PositionBox {
  int first = -1;
  std::vector<double> lo, hi;
};

struct SceneDef {
  std::string name, robot, sceneFile, description;
  double budget = 1.0;       ///< per-query time budget (s)
  bool quick = false;        ///< part of --quick
  std::vector<JointSplit> splits;  ///< regions: the product of the splits
  SealedBox sealed;
  /// Hard starts / goals (any of them may be unset).
  TipBeyond tipGoal;
  PositionBox startBox, goalBox;
  int replayCap = 0;         ///< paths per planner replayed through the exact checker (0 = all)
};

inline bool inBox(const JointValues& q, int first, const std::vector<double>& lo, const std::vector<double>& hi) {
  for (size_t k = 0; k < lo.size(); ++k)
    if (q[first + k] < lo[k] || q[first + k] > hi[k]) return false;
  return true;
}

inline int numRegions(const SceneDef& s) {
  int n = 1;
  for (const JointSplit& j : s.splits) n *= static_cast<int>(j.cuts.size()) + 1;
  return s.sealed.first >= 0 ? 2 * n : n;
}

/// Region of a configuration (-1 on a separating band).
inline int regionOf(const SceneDef& s, const JointValues& q) {
  int region = 0;
  for (const JointSplit& j : s.splits) {
    int r = 0;
    for (double c : j.cuts) {
      if (std::abs(q[j.value] - c) < j.band) return -1;
      r += q[j.value] > c;
    }
    region = region * (static_cast<int>(j.cuts.size()) + 1) + r;
  }
  if (s.sealed.first >= 0) region = 2 * region + (inBox(q, s.sealed.first, s.sealed.lo, s.sealed.hi) ? 1 : 0);
  return region;
}

inline bool tipBeyond(const TipBeyond& t, const cspace::ConfigurationSpace& cs, const JointValues& q) {
  const int body = cs.robot().bodyOfLink(t.link);
  const Eigen::Vector3d p = cs.bodyPoses(cs.toCoordinates(q))[body] * t.point;
  return std::hypot(p.x(), p.y()) > t.minRadius && std::abs(std::atan2(p.y(), p.x())) < t.maxAzimuth;
}

inline bool hardStart(const SceneDef& s, const JointValues& q) {
  return s.startBox.first < 0 || inBox(q, s.startBox.first, s.startBox.lo, s.startBox.hi);
}
inline bool hardGoal(const SceneDef& s, const cspace::ConfigurationSpace& cs, const JointValues& q) {
  if (!s.tipGoal.link.empty() && !tipBeyond(s.tipGoal, cs, q)) return false;
  return s.goalBox.first < 0 || inBox(q, s.goalBox.first, s.goalBox.lo, s.goalBox.hi);
}
inline bool hasHardQueries(const SceneDef& s) {
  return !s.tipGoal.link.empty() || s.startBox.first >= 0 || s.goalBox.first >= 0;
}

/// The benchmark scenes. Numbers here describe the scene files (walls,
/// rooms, link tips); see the comments at the top of each file.
inline std::vector<SceneDef> benchScenes() {
  const double halfPi = M_PI / 2;
  std::vector<SceneDef> v;
  // Pointers into v stay valid: each is used before the next add().
  auto add = [&](const char* name, const char* robot, const char* file, const char* description, double budget,
                 bool quick) {
    SceneDef s;
    s.name = name, s.robot = robot, s.sceneFile = file, s.description = description;
    s.budget = budget, s.quick = quick;
    v.push_back(std::move(s));
    return &v.back();
  };
  add("planar_2r_open", "planar_2r", "planar_2r_open.yaml", "2R arm, two obstacles, connected", 0.5, false);
  {
    SceneDef* s = add("planar_2r_narrow", "planar_2r", "planar_2r_narrow.yaml",
                       "2R arm, arc wall with a slot; half the goals put link2 through the slot", 0.5, false);
    s->tipGoal = {"link2", Eigen::Vector3d(0.44, 0, 0.15), 0.90, 60 * M_PI / 180};
  }
  {
    SceneDef* s = add("planar_2r_infeasible", "planar_2r", "planar_2r_infeasible.yaml",
                       "2R arm, posts at +-90 deg split joint1 into three components", 0.5, true);
    s->splits = {{0, {-halfPi, halfPi}, 0.1}};
  }
  add("slider_polygons", "planar_slider", "../polygons.yaml",
      "translating triangle among five boxes, connected (the thesis' figure 5.1 setting)", 0.5, true);
  add("planar_3r_open", "planar_3r", "planar_3r_open.yaml", "3R arm, three obstacles, connected", 0.5, false);
  {
    SceneDef* s = add("planar_3r_narrow", "planar_3r", "planar_3r_narrow.yaml",
                       "3R arm, arc wall with a slot; half the goals put link3 through the slot", 0.5, true);
    s->tipGoal = {"link3", Eigen::Vector3d(0.33, 0, 0.15), 1.12, 50 * M_PI / 180};
  }
  {
    SceneDef* s = add("planar_3r_infeasible", "planar_3r", "planar_3r_infeasible.yaml",
                       "3R arm, posts at +-90 deg split joint1 into three components", 0.5, false);
    s->splits = {{0, {-halfPi, halfPi}, 0.1}};
  }
  {
    SceneDef* s = add("se2_maze", "se2_polygon", "se2_maze.yaml",
                       "SE(2) pentagon, S-shaped corridor; half the goals in the far corridor; a sealed room", 1.0, false);
    s->sealed = {0, {1.3, -1.9}, {1.9, -1.3}};
    s->goalBox = {0, {1.1, -2.0}, {2.0, 2.0}};
  }
  {
    SceneDef* s = add("se2_bugtrap", "se2_polygon", "se2_bugtrap.yaml",
                       "SE(2) pentagon, bug trap; half the starts inside the trap; a sealed room", 1.0, true);
    s->sealed = {0, {-1.9, -1.9}, {-1.3, -1.3}};
    s->startBox = {0, {-0.6, -0.6}, {0.6, 0.6}};
  }
  {
    SceneDef* s = add("puma3_boxes", "puma3", "puma3_boxes.yaml",
                      "Puma (3 DOF) among boxes; a wall splits joint1 at 0, the base column joint2 at -90 deg", 1.0,
                      true);
    // Joint2 at -pi/2 points link2 down into the base column; upright is
    // outside its limits: the two tilt sides are apart, and the wall in the
    // plane y = 0 blocks joint1 near 0 on either side.
    s->splits = {{0, {0.0}, 0.1}, {1, {-halfPi}, 0.1}};
  }
  {
    SceneDef* s = add("ur5_like_boxes", "ur5_like", "ur5_like_boxes.yaml",
                       "6-DOF arm among five boxes, no designed split (all presumed feasible)", 2.0, true);
    s->replayCap = 6;
  }
  {
    SceneDef* s = add("free_box_hole", "free_box", "free_box_hole.yaml",
                       "free-flying box, wall with a hole; half the queries cross it; a sealed cage", 1.5, true);
    s->sealed = {0, {0.7, 0.7, 0.3}, {1.2, 1.2, 0.8}};
    s->startBox = {0, {-1.5, -1.5, 0.0}, {-0.15, 1.5, 1.5}};
    s->goalBox = {0, {0.15, -1.5, 0.0}, {1.5, 1.5, 1.5}};
    s->replayCap = 10;
  }
  return v;
}

} // namespace canny::bench

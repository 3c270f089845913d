// Roadmaps of robot configuration spaces (constraints::Constraints, wedge
// leaves) against a brute-force flood fill of free space on a grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <memory>
#include <random>
#include <cmath>
#include <thread>
#include <stdexcept>
#include <string>
#include <vector>

#include "../constraints/oracle_scene.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/cspace/configuration_space.h"
#include "canny_planner/cspace/group_spec.h"
#include "canny_planner/cspace/robot_model.h"
#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/roadmap/roadmap.h"
#include "canny_planner/roadmap/roadmap_builder.h"
#include "canny_planner/roadmap/stratum_system.h"
#include "canny_planner/roadmap/transformed_set.h"

using namespace canny;

namespace {

std::string configFile(const std::string& rel) { return std::string(CANNY_SOURCE_DIR) + "/config/" + rel; }

std::shared_ptr<const constraints::Constraints> problem(const std::string& robot, const geometry::Scene& scene,
                                                        const constraints::ConstraintsOptions& options = {}) {
  auto model = std::make_shared<const cspace::RobotModel>(
      cspace::RobotModel::fromUrdfFile(configFile("robots/" + robot + ".urdf")));
  auto space = std::make_shared<const cspace::ConfigurationSpace>(
      model, cspace::loadGroupSpecFile(configFile("robots/" + robot + ".yaml")));
  return constraints::Constraints::build(space, scene, options);
}

/// The prism form with exact contacts (vertex on vertex, edge along edge as exact curves).
std::shared_ptr<const constraints::PrismForm> exactPrismForm(const std::shared_ptr<const constraints::Constraints>& c) {
  constraints::PrismFormOptions po;
  po.exactContacts = true;
  return constraints::PrismForm::build(c, nullptr, po);
}

constraints::ConstraintsOptions perturbed(double angle) {
  constraints::ConstraintsOptions o;
  o.perturbation = angle;
  return o;
}

/// Components of the free cells of an N^d grid of cell centres over the joint
/// box (d = 2 or 3), face neighbours joined. The grid is uniform in the
/// coordinates, or with uniformInAngle in the joint angle of tan-half
/// coordinates (2 atan(u)), whose cells near u = 0 are otherwise twice as
/// wide in angle as the u box is wide per cell.
int floodFill(const constraints::Constraints& c, int N, std::vector<int>* labelOut = nullptr,
              bool uniformInAngle = false) {
  const int d = c.dimension();
  const auto& box = c.box();
  long total = 1;
  for (int i = 0; i < d; ++i) total *= N;
  std::vector<char> free(total);
  constraints::EvaluationWorkspace ws;
  std::vector<double> x(d);
  for (long k = 0; k < total; ++k) {
    long r = k;
    for (int i = 0; i < d; ++i) {
      const double t = (r % N + 0.5) / N;
      if (uniformInAngle && c.space().coordinates()[i].kind == cspace::CoordinateKind::TanHalfAngle) {
        const double a = std::atan(box[i].lo()), b = std::atan(box[i].hi());
        x[i] = std::tan(a + t * (b - a));
      } else {
        x[i] = box[i].lo() + t * box[i].width();
      }
      r /= N;
    }
    free[k] = c.isFree(x.data(), ws);
  }
  std::vector<int> label(total, -1);
  int comps = 0;
  std::vector<long> stack;
  for (long s = 0; s < total; ++s) {
    if (!free[s] || label[s] >= 0) continue;
    label[s] = comps;
    stack.push_back(s);
    while (!stack.empty()) {
      long k = stack.back();
      stack.pop_back();
      long stride = 1;
      for (int i = 0; i < d; ++i, stride *= N) {
        long ci = (k / stride) % N;
        for (int dir : {-1, 1}) {
          if (ci + dir < 0 || ci + dir >= N) continue;
          long nb = k + dir * stride;
          if (free[nb] && label[nb] < 0) {
            label[nb] = comps;
            stack.push_back(nb);
          }
        }
      }
    }
    ++comps;
  }
  if (labelOut) *labelOut = label;
  return comps;
}

/// Build options of these tests: one thread (reproducible timing), the given localization depth.
roadmap::BuildOptions oneThread(int localizeDepth) {
  roadmap::BuildOptions opt;
  opt.threads = 1;
  opt.localizeDepth = localizeDepth;
  return opt;
}

Eigen::VectorXd coords(const constraints::Constraints& c, std::vector<double> joints) {
  std::vector<double> u = c.space().toCoordinates(joints);
  return Eigen::Map<Eigen::VectorXd>(u.data(), static_cast<int>(u.size()));
}

// 2R arm, a wall beside the base on +x: link 1 crosses it at joint1 = 0
// whatever joint2 does, and the limits (+-3.0) keep joint1 from going round.
const char* kWallScene = R"(frame: world
objects:
  - id: wall
    type: box
    dimensions: [0.12, 0.14, 0.3]
    position: [0.3, 0, 0.15]
)";

// 2R arm, one pillar in reach of link 2 only: link 2 folds past it.
geometry::Scene pillarScene() { return geometry::loadSceneFile(configFile("scenes/planar_2r_pillar.yaml")); }

/// planar_3r with the given joint limits (an empty string keeps the URDF's
/// +-3 rad) around a post on the x axis at 0.75 m.
std::shared_ptr<const constraints::Constraints> planar3RAroundAPost(const std::vector<std::string>& limits) {
  std::ifstream in(configFile("robots/planar_3r.urdf"));
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string wide = "lower=\"-3.0\" upper=\"3.0\"";
  size_t at = 0;
  for (const std::string& limit : limits) {
    at = urdf.find(wide, at);
    if (at == std::string::npos) throw std::runtime_error("planar_3r.urdf: fewer joints limited to +-3.0 than expected");
    if (!limit.empty()) urdf.replace(at, wide.size(), limit);
    at += limit.empty() ? wide.size() : limit.size();
  }
  auto model = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfString(urdf, configFile("robots")));
  auto space = std::make_shared<const cspace::ConfigurationSpace>(
      model, cspace::loadGroupSpecFile(configFile("robots/planar_3r.yaml")));
  return constraints::Constraints::build(space, geometry::loadSceneString(R"(frame: world
objects:
  - id: post
    type: box
    dimensions: [0.1, 0.1, 0.3]
    position: [0.75, 0.0, 0.15]
)", "."));
}

}  // namespace

// The flood fill alone: the scenes of the roadmap tests below and the
// product's two_rooms scene separate free space as their comments claim.
TEST(CspaceFloodFill, ScenesHaveTheClaimedComponents) {
  EXPECT_EQ(floodFill(*problem("planar_2r", geometry::loadSceneString(kWallScene, ".")), 160), 2);
  EXPECT_EQ(floodFill(*problem("planar_2r", pillarScene()), 160), 1);
  // two_rooms: joint1 = 0 is blocked by east_wall whatever joints 2 and 3 do
  // (link 1 alone reaches it) and the limits +-2.8 keep joint1 from going round.
  auto rooms = problem("default_arm", geometry::loadSceneFile(configFile("scenes/two_rooms.yaml")));
  std::vector<int> label;
  EXPECT_GE(floodFill(*rooms, 40, &label), 2);
  constraints::EvaluationWorkspace ws;
  for (double j2 : {-2.0, 0.0, 2.0})
    for (double j3 : {-2.0, 0.0, 2.0}) {
      Eigen::VectorXd x = coords(*rooms, {0.0, j2, j3});
      EXPECT_FALSE(rooms->isFree(x.data(), ws));
    }
  Eigen::VectorXd up = coords(*rooms, {1.5708, 0.0, 0.0}), down = coords(*rooms, {-1.5708, 0.0, 0.0});
  EXPECT_TRUE(rooms->isFree(up.data(), ws));
  EXPECT_TRUE(rooms->isFree(down.data(), ws));
}

// The same scenes through the perturbed wedge form, the route of robots the
// prism form does not cover (spatial arms, non-prism pieces). Disabled: these
// builds do not finish in the test budget yet: most localization boxes hold
// more than 16 co-vanishing near-duplicate primitives (docs/roadmap.md,
// Limits). Run with --gtest_also_run_disabled_tests. The prism-form tests at
// the end of this file build these scenes, certified.
TEST(CspaceRoadmap, DISABLED_Planar2RWallSplitsFreeSpace) {
  auto c = problem("planar_2r", geometry::loadSceneString(kWallScene, "."), perturbed(1e-2));
  ASSERT_EQ(c->dimension(), 2);
  const int grid = floodFill(*c, 160);
  EXPECT_EQ(grid, 2);
  roadmap::BuildOptions opt = oneThread(8);
  auto rm = roadmap::Roadmap::build(c, opt);
  EXPECT_EQ(rm->numComponents(), grid);
  Eigen::VectorXd a = coords(*c, {1.5, 0.3}), b = coords(*c, {-1.5, -0.3});
  roadmap::QueryResult q = rm->query(a, b);
  if (rm->certified()) {
    EXPECT_EQ(q.status, roadmap::QueryStatus::ProvenNoPath) << q.reason;
  } else {
    // An uncertified build never claims that no path exists.
    EXPECT_NE(q.status, roadmap::QueryStatus::ProvenNoPath);
    EXPECT_NE(q.status, roadmap::QueryStatus::PathFound);
  }
  std::string notes;
  for (const auto& n : rm->stats().notes) notes += n + "\n";
  EXPECT_TRUE(rm->certified()) << rm->stats().undecided << " undecided:\n" << notes;
  roadmap::QueryResult same = rm->query(a, coords(*c, {2.5, -1.0}));
  EXPECT_EQ(same.status, roadmap::QueryStatus::PathFound) << same.reason;
}

TEST(CspaceRoadmap, DISABLED_Planar2RPillarOneComponent) {
  auto c = problem("planar_2r", pillarScene(), perturbed(1e-2));
  const int grid = floodFill(*c, 160);
  EXPECT_EQ(grid, 1);
  roadmap::BuildOptions opt = oneThread(8);
  auto rm = roadmap::Roadmap::build(c, opt);
  EXPECT_EQ(rm->numComponents(), grid);
  roadmap::QueryResult q = rm->query(coords(*c, {-0.5, 0.0}), coords(*c, {1.2, 0.0}));
  EXPECT_EQ(q.status, roadmap::QueryStatus::PathFound) << q.reason;
}

// A cancel reaches a robot build that is busy in its event systems: the build
// returns, marked cancelled, instead of running to its end.
class CancelStopsABusyBuild : public ::testing::TestWithParam<int> {};

TEST_P(CancelStopsABusyBuild, OnOneOrTwoThreads) {
  auto c = problem("planar_2r", pillarScene(), perturbed(1e-2));
  std::atomic<bool> stop{false};
  roadmap::BuildOptions opt = oneThread(5);
  opt.threads = GetParam();
  opt.cancel = &stop;
  std::atomic<bool> inEvents{false};
  opt.progress = [&](double, const std::string& stage) {
    if (stage == "events") inEvents = true;
  };
  std::thread canceller([&] {
    while (!inEvents) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    stop = true;
  });
  auto rm = roadmap::Roadmap::build(c, opt);
  canceller.join();
  EXPECT_TRUE(rm->stats().cancelled);
  EXPECT_FALSE(rm->certified());
}

INSTANTIATE_TEST_SUITE_P(Threads, CancelStopsABusyBuild, ::testing::Values(1, 2));

// The roadmap on the exact planar (prism) form of the 2R arm: no
// perturbation, every decision certified, components as the flood fill.
TEST(CspaceRoadmap, PrismFormPillarOneComponentCertified) {
  auto c = problem("planar_2r", pillarScene());
  std::string why;
  auto pf = constraints::PrismForm::build(c, &why);
  ASSERT_TRUE(pf) << why;
  const int grid = floodFill(*c, 160);
  EXPECT_EQ(grid, 1);
  roadmap::BuildOptions opt = oneThread(8);
  auto rm = roadmap::Roadmap::build(pf, opt);
  EXPECT_TRUE(rm->certified()) << (rm->stats().notes.empty() ? "" : rm->stats().notes[0]);
  EXPECT_EQ(rm->numComponents(), grid);
  EXPECT_GT(rm->stats().silhouetteCurves, 4);
  // Every node in S to rounding (boundary nodes have rho = 0).
  for (const auto& n : rm->graph().nodes()) {
    std::vector<double> x(n.x.data(), n.x.data() + n.x.size());
    EXPECT_GE(c->evaluate(x).rho, -1e-9);
  }
  roadmap::QueryResult q = rm->query(coords(*c, {-0.5, 0.0}), coords(*c, {1.2, 0.0}), false);
  EXPECT_EQ(q.status, roadmap::QueryStatus::PathFound) << q.reason;
}

// The wall beside the base splits free space in two (joint1 cannot pass 0):
// the prism-form roadmap finds both components and proves "no path" between
// them; within one side it finds a path.
TEST(CspaceRoadmap, PrismFormWallProvesNoPathBetweenSides) {
  auto c = problem("planar_2r", geometry::loadSceneString(kWallScene, "."));
  auto pf = constraints::PrismForm::build(c);
  ASSERT_TRUE(pf);
  roadmap::BuildOptions opt;
  opt.threads = 1;
  auto rm = roadmap::Roadmap::build(pf, opt);
  EXPECT_TRUE(rm->certified()) << (rm->stats().notes.empty() ? "" : rm->stats().notes[0]);
  EXPECT_EQ(rm->numComponents(), floodFill(*c, 160));
  EXPECT_EQ(rm->numComponents(), 2);
  roadmap::QueryResult across = rm->query(coords(*c, {1.0, 0.0}), coords(*c, {-1.0, 0.0}), false);
  EXPECT_EQ(across.status, roadmap::QueryStatus::ProvenNoPath) << across.reason;
  roadmap::QueryResult within = rm->query(coords(*c, {1.0, 0.0}), coords(*c, {2.5, -2.0}), false);
  EXPECT_EQ(within.status, roadmap::QueryStatus::PathFound) << within.reason;
}

// planar_3r with joint1 within +-0.3 rad (joints 2 and 3 within +-1.5) and a
// post on the x axis at 0.75 m that link 2 meets around joint1 + joint2 = 0:
// two components. Links 2 and 3 meet the post vertex on vertex and edge along
// edge, curves on which four pieces vanish at once; with exact contacts each
// is the stratum of its own pair and the combinations holding a third piece of
// it are no event systems (without, their solver runs subdivided those curves
// to the box budget: the events were not done after 10 minutes).
// Built on one thread, on two and on five (localization, events and slices
// split between them), the roadmap is the same, to the last bit.
TEST(CspaceRoadmap, Planar3RAroundAPostCertifiedWithExactContactsOnOneOrSeveralThreads) {
  auto c = planar3RAroundAPost({"lower=\"-0.3\" upper=\"0.3\"", "lower=\"-1.5\" upper=\"1.5\"", "lower=\"-1.5\" upper=\"1.5\""});
  auto pf = exactPrismForm(c);
  ASSERT_TRUE(pf);
  ASSERT_TRUE(pf->exactContacts());
  roadmap::BuildOptions opt;
  opt.threads = 1;
  auto rm = roadmap::Roadmap::build(pf, opt);
  EXPECT_TRUE(rm->certified()) << rm->stats().firstUndecided();
  EXPECT_EQ(rm->numComponents(), floodFill(*c, 40));
  EXPECT_EQ(rm->numComponents(), 2);
  roadmap::QueryResult across = rm->query(coords(*c, {0.0, 0.8, 0.0}), coords(*c, {0.0, -0.8, 0.0}), false);
  EXPECT_EQ(across.status, roadmap::QueryStatus::ProvenNoPath) << across.reason;
  roadmap::QueryResult within = rm->query(coords(*c, {0.0, 0.8, 0.0}), coords(*c, {0.2, 1.2, -0.5}), false);
  EXPECT_EQ(within.status, roadmap::QueryStatus::PathFound) << within.reason;
  // Two threads, as on this machine, and five (more workers than some stages
  // have tasks; the localization's parts get a share of the memory budget).
  for (int threads : {2, 5}) {
    SCOPED_TRACE(threads);
    opt.threads = threads;
    auto two = roadmap::Roadmap::build(pf, opt);
    EXPECT_EQ(two->graph().serialize(), rm->graph().serialize());
    EXPECT_EQ(two->stats().strata, rm->stats().strata);
    EXPECT_EQ(two->stats().boundaryBoxes, rm->stats().boundaryBoxes);
    EXPECT_EQ(two->stats().freeBoxes, rm->stats().freeBoxes);
    EXPECT_EQ(two->stats().blockedBoxes, rm->stats().blockedBoxes);
    EXPECT_EQ(two->stats().criticalPoints, rm->stats().criticalPoints);
    EXPECT_EQ(two->stats().notes, rm->stats().notes);
    EXPECT_EQ(two->stats().undecided, rm->stats().undecided);
    EXPECT_EQ(two->stats().silhouetteCurves, rm->stats().silhouetteCurves);
    EXPECT_EQ(two->stats().slices, rm->stats().slices);
    EXPECT_EQ(two->stats().flatSystems, rm->stats().flatSystems);
    EXPECT_EQ(two->certified(), rm->certified());
    // A query builds its two slices in parallel; the path is the same.
    roadmap::QueryResult again = two->query(coords(*c, {0.0, 0.8, 0.0}), coords(*c, {0.2, 1.2, -0.5}), false);
    EXPECT_EQ(again.status, within.status);
    ASSERT_EQ(again.path.size(), within.path.size());
    for (size_t k = 0; k < again.path.size(); ++k) EXPECT_EQ(again.path[k], within.path[k]);
  }
  EXPECT_GT(rm->stats().strata, 1);  // more than one stratum for the threads to share
}

// planar_3r with joint1 over its full +-3 rad (built in the quarter-angle
// chart) and joints 2 and 3 within +-0.6 rad, around a post that link 2
// cannot pass: certified, with the flood fill's two components, through the
// chart (paths and queries in the problem's coordinates).
TEST(CspaceRoadmap, Planar3RWideFirstJointCertifiedThroughTheQuarterAngleChart) {
  auto c = planar3RAroundAPost({"", "lower=\"-0.6\" upper=\"0.6\"", "lower=\"-0.6\" upper=\"0.6\""});
  auto pf = exactPrismForm(c);
  ASSERT_TRUE(pf);
  roadmap::BuildOptions opt;
  opt.threads = 1;
  opt.quarterAngle = {true, false, false};
  auto rm = roadmap::Roadmap::build(pf, opt);
  EXPECT_TRUE(rm->certified()) << rm->stats().firstUndecided();
  // Link 2 cannot pass the post: its tip is always farther from the base
  // than the post, joint 2 always nearer, so the post stays on one side of
  // it. The blocked band is about 0.23 rad wide in joint1; a grid uniform in
  // u = tan(theta1/2) (28 units wide) has cells 0.28 rad wide near
  // theta1 = 0 even at N = 200 and leaks through it (1 component), so the
  // grid is uniform in angle (0.05 rad).
  EXPECT_EQ(rm->numComponents(), floodFill(*c, 120, nullptr, true));
  EXPECT_EQ(rm->numComponents(), 2);
  // Nodes come back in the problem's coordinates, inside its box (to rounding).
  for (const auto& n : rm->graph().nodes())
    for (int i = 0; i < 3; ++i)
      ASSERT_LE(std::fabs(n.x[i] - c->box()[i].mid()), 0.5 * c->box()[i].width() * (1 + 1e-9)) << i;
  roadmap::QueryResult across = rm->query(coords(*c, {1.0, 0.0, 0.0}), coords(*c, {-1.0, 0.0, 0.0}), false);
  EXPECT_EQ(across.status, roadmap::QueryStatus::ProvenNoPath) << across.reason;
  roadmap::QueryResult within = rm->query(coords(*c, {1.0, 0.0, 0.0}), coords(*c, {2.5, 0.3, -0.3}), false);
  ASSERT_EQ(within.status, roadmap::QueryStatus::PathFound) << within.reason;
  EXPECT_NEAR((within.path.front() - coords(*c, {1.0, 0.0, 0.0})).norm(), 0.0, 1e-12);
  EXPECT_NEAR((within.path.back() - coords(*c, {2.5, 0.3, -0.3})).norm(), 0.0, 1e-12);
}

// The bench scene with three components (two posts cut joint1 at +-90 deg).
// Some of its curve pieces between two events are a single chord along a
// curve that runs nearly parallel to the slices: the point that classifies
// such a piece is found across the chord. Held at fixed x1 it slid along the
// curve, away from the chord, and the pieces were dropped as undecided (the
// build was not certified).
TEST(CspaceRoadmap, PrismFormThreeComponentsCertifiedAcrossNearlyVerticalChords) {
  auto c = problem("planar_2r", geometry::loadSceneFile(configFile("scenes/bench/planar_2r_infeasible.yaml")));
  auto pf = constraints::PrismForm::build(c);
  ASSERT_TRUE(pf);
  roadmap::BuildOptions opt;
  opt.threads = 1;
  auto rm = roadmap::Roadmap::build(pf, opt);
  EXPECT_TRUE(rm->certified()) << rm->stats().firstUndecided();
  EXPECT_EQ(rm->stats().undecided, 0);
  EXPECT_EQ(rm->numComponents(), floodFill(*c, 160));
  EXPECT_EQ(rm->numComponents(), 3);
  roadmap::QueryResult across = rm->query(coords(*c, {0.0, 0.0}), coords(*c, {2.5, 0.0}), false);
  EXPECT_EQ(across.status, roadmap::QueryStatus::ProvenNoPath) << across.reason;
}

namespace {
// planar_3r (limits +-3 rad) and a rotated block.
std::shared_ptr<const constraints::Constraints> planar3RBesideARotatedBlock() {
  return problem("planar_3r", geometry::loadSceneString(R"(frame: world
objects:
  - id: block
    type: box
    dimensions: [0.14, 0.14, 0.3]
    position: [0.95, 0.4, 0.15]
    orientation: [0, 0, 0.2474040, 0.9689124]
)", "."));
}
// The same in the prism form with exact contacts.
std::shared_ptr<const constraints::PrismForm> planar3RAndARotatedBlock() {
  return exactPrismForm(planar3RBesideARotatedBlock());
}
}  // namespace

// planar_3r over its full joint ranges (+-3 rad, all three joints in the
// quarter-angle chart, as the planner builds them) beside a rotated block:
// certified, with the flood fill's single component (uniform in angle at 60
// cells per axis; 90 and 120 find the same). Decided only since slices sit
// in the middle of their gaps, crossings converge at the noise floor, and
// contact curves decide their pieces (docs/roadmap.md, "Wide joint ranges").
// Two threads, as the node builds; several minutes.
TEST(CspaceRoadmap, Planar3RFullRangesNearABlockCertifiedWithTheFloodFillsComponent) {
  auto c = planar3RBesideARotatedBlock();
  auto pf = exactPrismForm(c);
  ASSERT_TRUE(pf);
  roadmap::BuildOptions opt;
  opt.threads = 2;
  opt.quarterAngle = {true, true, true};  // what the planner's roadmapBuildOptions gives these ranges
  auto rm = roadmap::Roadmap::build(pf, opt);
  EXPECT_TRUE(rm->certified()) << rm->stats().firstUndecided();
  EXPECT_EQ(rm->stats().undecided, 0);
  const int flood = floodFill(*c, 60, nullptr, true);
  EXPECT_EQ(flood, 1);
  EXPECT_EQ(rm->numComponents(), flood);
  // From folded one way to folded the other, past the block: a path in the
  // problem's coordinates between the two (its pieces along silhouette curves
  // lie on the boundary of S, so they are not checked here; the planner
  // certifies the trajectory it returns).
  const Eigen::VectorXd from = coords(*c, {-2.5, 2.0, -2.0}), to = coords(*c, {2.5, -2.0, 2.0});
  roadmap::QueryResult q = rm->query(from, to, false);
  ASSERT_EQ(q.status, roadmap::QueryStatus::PathFound) << q.reason;
  EXPECT_NEAR((q.path.front() - from).norm(), 0.0, 1e-12);
  EXPECT_NEAR((q.path.back() - to).norm(), 0.0, 1e-12);
  std::printf("planar_3r +-3 rad near a block: %.0f s, %zu nodes, %zu edges, %d slices\n", rm->buildSeconds(),
              rm->graph().nodes().size(), rm->graph().edges().size(), rm->stats().slices);
}

// A trace that starts at a critical point of pi1 on a curve (its tangent has
// x1 part zero up to rounding) may see the x1 part change sign in its first
// step; that is the start event, not a second critical point. One slice of the
// default arm among six_obstacles.yaml (x1 = -0.43546 in the build's rotated,
// charted coordinates) has such a start on the curve of link3's vertex on a
// face of wall_southwest: before, a spurious "fold" node at the critical
// point and an undecided piece between the two left the slice uncertified.
TEST(CspaceRoadmap, ATraceFromACriticalPointIsNoSecondCriticalPoint) {
  auto c = problem("default_arm", geometry::loadSceneFile(configFile("scenes/six_obstacles.yaml")));
  auto pf = exactPrismForm(c);
  ASSERT_TRUE(pf);
  roadmap::BuildOptions opt;
  opt.threads = 1;
  opt.quarterAngle = {true, true, true};  // what the planner's roadmapBuildOptions gives these ranges
  auto rm = roadmap::Roadmap::restore(pf, opt, roadmap::RoadmapGraph(), roadmap::BuildStats(), 0.0);
  const std::shared_ptr<const constraints::MinMaxSet> rotated(rm, &rm->rotatedSet());
  const roadmap::LevelResult slice =
      roadmap::buildLevel(std::make_shared<roadmap::SliceSet>(rotated, -0.435457631676474), {}, opt, 1);
  EXPECT_EQ(slice.stats.undecided, 0) << slice.stats.firstUndecided();
  int critical = 0;
  for (const auto& n : slice.graph.nodes()) {
    EXPECT_NE(n.label.rfind("fold:", 0), 0u) << n.label << " at " << n.x.transpose();
    critical += n.label.rfind("critical:", 0) == 0;
  }
  EXPECT_GT(critical, 10);
}

// The quarter-angle chart over a real C-space: planar_3r (limits +-3 rad)
// and a rotated box, exact contacts. Values are the base set's at the
// chart's image, derivatives agree with central differences, and every
// enclosure over rotated boxes (the roadmap's mapped boxes, the centred forms
// carried through the chart) holds the sampled values, gradients, Hessians
// and third derivatives along a coordinate of every piece.
TEST(QuarterAngleSet, ComposesTheBaseSetAndEnclosesOverRotatedBoxes) {
  auto pf = planar3RAndARotatedBlock();
  ASSERT_TRUE(pf);
  const int n = pf->dimension();
  auto q = std::make_shared<roadmap::QuarterAngleSet>(pf, std::vector<bool>(n, true));
  for (int i = 0; i < n; ++i) {
    EXPECT_TRUE(q->chart().value(q->box()[i]).contains(pf->box()[i])) << i;
    EXPECT_GT(q->box()[i].lo(), -0.94);
    EXPECT_LT(q->box()[i].hi(), 0.94);  // tan(3/4) = 0.9316
  }
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> U(0, 1);
  auto inBox = [&](const std::vector<algebra::Interval>& box) {
    Eigen::VectorXd x(n);
    for (int i = 0; i < n; ++i) x[i] = box[i].lo() + U(rng) * box[i].width();
    return x;
  };
  // Points: values, gradients, Hessians and third derivatives along a
  // direction against the base and differences.
  const double h = 1e-6;
  ASSERT_TRUE(q->providesThirdBounds());
  for (int it = 0; it < 100; ++it) {
    const Eigen::VectorXd v = inBox(q->box());
    const Eigen::VectorXd u = q->toBase(v);
    EXPECT_NEAR((q->fromBase(u) - v).norm(), 0.0, 1e-14);
    const int g = it % pf->numGroups();
    const int p = it % pf->numPieces(g);
    EXPECT_EQ(q->pieceValue(g, p, v.data()), pf->pieceValue(g, p, u.data()));
    std::vector<double> grad(n), hess(n * n), gp(n), gm(n);
    q->pieceGradient(g, p, v.data(), grad.data());
    q->pieceHessian(g, p, v.data(), hess.data());
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd a = v, b = v;
      a[i] += h;
      b[i] -= h;
      const double diff = (q->pieceValue(g, p, a.data()) - q->pieceValue(g, p, b.data())) / (2 * h);
      EXPECT_NEAR(grad[i], diff, 1e-6 * (1 + std::fabs(diff))) << "gradient " << i;
      q->pieceGradient(g, p, a.data(), gp.data());
      q->pieceGradient(g, p, b.data(), gm.data());
      for (int j = 0; j < n; ++j) {
        const double hd = (gp[j] - gm[j]) / (2 * h);
        EXPECT_NEAR(hess[j * n + i], hd, 1e-5 * (1 + std::fabs(hd))) << "Hessian " << i << "," << j;
      }
    }
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) d[i] = U(rng) - 0.5;
    std::vector<double> third(n), hp(n * n), hm(n * n);
    ASSERT_TRUE(q->pieceThird(g, p, v.data(), d.data(), third.data()));
    const double h3 = 1e-5;
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd a = v, b = v;
      a[i] += h3;
      b[i] -= h3;
      q->pieceHessian(g, p, a.data(), hp.data());
      q->pieceHessian(g, p, b.data(), hm.data());
      double diff = 0.0;
      for (int r = 0; r < n; ++r)
        for (int s = 0; s < n; ++s) diff += (hp[r * n + s] - hm[r * n + s]) / (2 * h3) * d[r] * d[s];
      EXPECT_NEAR(third[i], diff, 1e-4 * (1 + std::fabs(diff))) << "third " << i;
    }
  }
  // Rotated boxes: every enclosure of the rotated quarter-angle set holds
  // the samples.
  roadmap::RotatedSet rs(q, roadmap::genericRotation(n, 5));
  int checked = 0;
  for (int it = 0; it < 40; ++it) {
    const Eigen::VectorXd centre = rs.fromBase(inBox(q->box()));
    std::vector<algebra::Interval> Y(n);
    for (int i = 0; i < n; ++i) {
      const double r = 0.002 + 0.02 * U(rng);  // |v| stays below 0.97
      Y[i] = algebra::Interval(centre[i] - r, centre[i] + r);
    }
    for (int g = 0; g < pf->numGroups(); ++g) {
      for (int p = 0; p < pf->numPieces(g); ++p) {
        const algebra::Interval B = rs.pieceBound(g, p, Y.data());
        std::vector<algebra::Interval> G(n), H(n * n), T(n), D(n);
        rs.pieceGradientBound(g, p, Y.data(), G.data());
        rs.pieceHessianBound(g, p, Y.data(), H.data());
        const int j = (g + p) % n;  // the second derivative along a coordinate, as in a fold system
        for (int i = 0; i < n; ++i) D[i] = algebra::Interval(i == j ? 1.0 : 0.0);
        ASSERT_TRUE(rs.pieceThirdBound(g, p, Y.data(), D.data(), T.data()));
        for (int s = 0; s < 4; ++s) {
          const Eigen::VectorXd y = inBox(Y);
          const double val = rs.pieceValue(g, p, y.data());
          ASSERT_TRUE(B.contains(val)) << g << " " << p << ": " << val << " not in [" << B.lo() << ", " << B.hi() << "]";
          std::vector<double> grad(n), hess(n * n);
          rs.pieceGradient(g, p, y.data(), grad.data());
          rs.pieceHessian(g, p, y.data(), hess.data());
          for (int i = 0; i < n; ++i) ASSERT_TRUE(G[i].contains(grad[i])) << g << " " << p << " gradient " << i;
          for (int i = 0; i < n * n; ++i) ASSERT_TRUE(H[i].contains(hess[i])) << g << " " << p << " Hessian " << i;
          std::vector<double> e(n, 0.0), third(n);
          e[j] = 1.0;
          ASSERT_TRUE(rs.pieceThird(g, p, y.data(), e.data(), third.data()));
          for (int i = 0; i < n; ++i) ASSERT_TRUE(T[i].contains(third[i])) << g << " " << p << " third " << i;
          if (s == 0) {  // the rotated point form against differences of the rotated Hessians
            const double h3 = 1e-5;
            std::vector<double> hp(n * n), hm(n * n);
            for (int i = 0; i < n; ++i) {
              Eigen::VectorXd a = y, b = y;
              a[i] += h3;
              b[i] -= h3;
              rs.pieceHessian(g, p, a.data(), hp.data());
              rs.pieceHessian(g, p, b.data(), hm.data());
              const double diff = (hp[j * n + j] - hm[j * n + j]) / (2 * h3);
              EXPECT_NEAR(third[i], diff, 1e-4 * (1 + std::fabs(diff))) << g << " " << p << " third " << i;
            }
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

// Pieces of a pair that a joint moves together (link1 against link3 under
// joint1, link1 against the block under joints 2 and 3) are constant along
// that coordinate; through the chart and the generic rotation the direction
// given is the normal (Q e_i) x (Q e_j). Values stay put along it, and every
// gradient (of the piece and of its derivative in x3) is orthogonal to it.
TEST(FlatPieces, ConstantAlongTheirDirectionThroughTheChartAndTheRotation) {
  auto pf = planar3RAndARotatedBlock();
  ASSERT_TRUE(pf);
  const int n = 3;
  auto q = std::make_shared<roadmap::QuarterAngleSet>(pf, std::vector<bool>(n, true));
  roadmap::RotatedSet rs(q, roadmap::genericRotation(n, 1));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  int flatPieces = 0;
  for (int g = 0; g < pf->numGroups(); ++g)
    for (int p = 0; p < pf->numPieces(g); ++p) {
      std::vector<algebra::Interval> D(n);
      if (!rs.pieceFlatDirection(g, p, D.data())) continue;
      ++flatPieces;
      EXPECT_TRUE(roadmap::flatAcrossSlices(rs, {g, p}));
      Eigen::Vector3d d(D[0].mid(), D[1].mid(), D[2].mid());
      for (int i = 0; i < n; ++i) EXPECT_LT(D[i].width(), 1e-14);
      d.normalize();
      for (int it = 0; it < 10; ++it) {
        Eigen::Vector3d y;
        for (int i = 0; i < n; ++i) y[i] = rs.box()[i].lo() + (0.1 + 0.8 * U(rng)) * rs.box()[i].width();
        const Eigen::Vector3d z = y + 0.05 * (U(rng) - 0.5) * d;
        EXPECT_NEAR(rs.pieceValue(g, p, y.data()), rs.pieceValue(g, p, z.data()), 1e-12) << rs.pieceName(g, p);
        std::vector<double> grad(n), hess(n * n);
        rs.pieceGradient(g, p, y.data(), grad.data());
        rs.pieceHessian(g, p, y.data(), hess.data());
        const Eigen::Vector3d gv(grad[0], grad[1], grad[2]), h3(hess[6], hess[7], hess[8]);
        EXPECT_NEAR(gv.dot(d), 0.0, 1e-12 * (1 + gv.norm()));
        EXPECT_NEAR(h3.dot(d), 0.0, 1e-12 * (1 + h3.norm()));
      }
    }
  EXPECT_GT(flatPieces, 50);
}

// The chart's continuation past its knot is C^2 and its enclosures hold
// point values on intervals within, across and beyond the knot (and past the
// pole |v| = 1 of the formula).
TEST(QuarterChart, ContinuesPastTheKnotAndEncloses) {
  const roadmap::QuarterChart c(0.9);
  const double k = c.knot(), e = 1e-9;
  EXPECT_NEAR(c.value(k + e), c.value(k - e), 1e-5);
  EXPECT_NEAR(c.slope(k + e), c.slope(k - e), 1e-4);
  EXPECT_NEAR(c.curvature(k + e), c.curvature(k - e), 1e-3);
  EXPECT_NEAR(c.value(-k - e), -c.value(k + e), 1e-12);
  for (double t : {-0.8, -0.2, 0.0, 0.3, 0.85}) EXPECT_NEAR(roadmap::QuarterChart::inverse(c.value(t)), t, 1e-14);
  EXPECT_NEAR(c.value(std::tan(0.6)), std::tan(1.2), 1e-12);  // v = tan(theta/4) -> u = tan(theta/2)
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.6, 1.6), W(0, 0.4), S(0, 1);
  for (int it = 0; it < 2000; ++it) {
    const double lo = U(rng), hi = lo + W(rng);
    const algebra::Interval V(lo, hi), val = c.value(V), sl = c.slope(V), cu = c.curvature(V), th = c.third(V);
    for (int s = 0; s < 5; ++s) {
      const double v = lo + S(rng) * (hi - lo);
      ASSERT_TRUE(val.contains(c.value(v))) << v;
      ASSERT_TRUE(sl.contains(c.slope(v))) << v;
      ASSERT_TRUE(cu.contains(c.curvature(v))) << v;
      ASSERT_TRUE(th.contains(c.third(v))) << v;
      // The derivatives are those of the values (central differences).
      const double h = 1e-6;
      EXPECT_NEAR(c.slope(v), (c.value(v + h) - c.value(v - h)) / (2 * h), 1e-5 * (1 + c.slope(v)));
      EXPECT_NEAR(c.curvature(v), (c.slope(v + h) - c.slope(v - h)) / (2 * h), 1e-4 * (1 + std::fabs(c.curvature(v))));
      if (std::fabs(std::fabs(v) - k) > 2 * h) {  // the third derivative jumps to 0 at the knot
        EXPECT_NEAR(c.third(v), (c.curvature(v + h) - c.curvature(v - h)) / (2 * h), 1e-3 * (1 + c.third(v)));
      }
    }
  }
}

// On a contact curve (exact contacts) all four pieces of the curve vanish, so
// a leaf whose only candidates are among them is 0 there, whatever rounding
// gives its enclosure at a point that Newton's method left 1e-14 off the
// curve. A point put on a curve's own pair is decided by that rule, neither
// refuted by a leaf of the curve's other pieces enclosed just above 0 nor
// left undecided where only those leaves bound (a right-angled link corner
// on a hexagon's 120 degree corner, where neither side of the link
// separates the two). A point on a mixed pair (two curves) counts only the
// pieces both curves hold; it must be refuted where a group is clearly
// negative. Oracle: the leaves' values in floating point, where they are far
// from 0. Without the rule, points on edge-along-edge curves of link 1 and
// link 3 are refuted (mutation checked).
TEST(StratumMembership, DecidedOnContactCurvesThroughTheirOtherPieces) {
  auto pf = exactPrismForm(problem("planar_3r", geometry::loadSceneString(R"(frame: world
objects:
  - id: post
    type: cylinder
    dimensions: [0.3, 0.12]
    facets: 6
    position: [0.8, 0.3, 0.15]
)", ".")));
  ASSERT_TRUE(pf);
  ASSERT_TRUE(pf->exactContacts());
  const int n = pf->dimension();
  std::mt19937 rng(11);
  std::vector<constraints::MinMaxSet::ContactCurve> curves;
  auto groupValue = [&](int g, const std::vector<double>& x) {
    double v = -1e300;
    for (int j = 0; j < pf->numLeaves(g); ++j) v = std::max(v, pf->value(g, j, x.data()));
    return v;
  };
  int proven = 0, refuted = 0, otherPieces = 0;
  for (int g = 0; g < pf->numGroups(); ++g)
    for (int p = 0; p < pf->numPieces(g); ++p)
      for (int q = p + 1; q < pf->numPieces(g); ++q) {
        // Own pairs (one curve) and mixed pairs (two: only what both curves
        // hold vanishes at a common zero of the pair).
        if (!pf->contactCurves(g, p, q, curves)) continue;
        for (int trial = 0; trial < 80; ++trial) {
          std::vector<double> x(n);
          for (int i = 0; i < n; ++i)
            x[i] = std::uniform_real_distribution<double>(pf->box()[i].lo(), pf->box()[i].hi())(rng);
          if (!fixtures::newtonOntoPieces(*pf, g, p, q, x)) continue;
          // Expected: refuted where some group is clearly negative, proven where
          // this pair touches (its value 0 to rounding) and the others are clear.
          bool otherNegative = false, othersClear = true;
          for (int h = 0; h < pf->numGroups(); ++h) {
            if (h == g) continue;
            const double v = groupValue(h, x);
            otherNegative = otherNegative || v < -1e-9;
            othersClear = othersClear && std::fabs(v) > 1e-9;
          }
          const double own = groupValue(g, x);
          std::vector<algebra::Interval> X(n);
          for (int i = 0; i < n; ++i) X[i] = algebra::Interval(x[i]);
          const roadmap::Certainty c = roadmap::stratumMembership(*pf, {{g, p}, {g, q}}, X.data());
          if (otherNegative || own < -1e-9) {
            EXPECT_EQ(c, roadmap::Certainty::Refuted) << pf->pieceName(g, p) << " | " << pf->pieceName(g, q);
            ++refuted;
          } else if (othersClear && std::fabs(own) < 1e-12) {
            // On a mixed pair the point's own curve is not known, and a leaf of
            // its other pieces may keep the sign of the 1e-14 by which Newton's
            // point misses the curve: only own pairs must be proven there.
            if (curves.size() != 1) continue;
            EXPECT_EQ(c, roadmap::Certainty::Proven) << pf->pieceName(g, p) << " | " << pf->pieceName(g, q);
            ++proven;
            // A leaf at 0 that is only the curve's other pieces: its sign
            // comes from the curve, not from rounding (which may put it
            // either side of 0 at a point Newton's method left 1e-14 off).
            bool others = false;
            std::vector<int> cand;
            for (int j = 0; j < pf->numLeaves(g); ++j) {
              if (std::fabs(pf->value(g, j, x.data())) > 1e-9) continue;
              pf->candidatePieces(g, j, X.data(), cand);
              bool none = !cand.empty();
              for (int r : cand) none = none && r != p && r != q;
              others = others || none;
            }
            if (others) ++otherPieces;
          }
        }
      }
  EXPECT_GT(proven, 20);
  EXPECT_GT(refuted, 20);
  EXPECT_GE(otherPieces, 10);
  std::printf("points on contact curves: %d proven (%d with a leaf at 0 that is the curve's other pieces), %d refuted\n",
              proven, otherPieces, refuted);
}

// A vertex where a third piece meets a contact curve (of a link's vertex on
// the post's vertex, or an edge along an edge): every piece of the
// curve vanishes there, so the edge of each of them with the third piece runs
// through the event, and the event must be on each of those curves. Missing
// one, a trace along that edge passed the event by, and its piece was judged
// at a point beyond it (the default arm among two walls: a stratum's first
// slice cut off from the rest of its component).
TEST(EventSystems, AVertexOnAContactCurveIsOnTheEdgesOfAllItsPieces) {
  auto c = planar3RAroundAPost({"lower=\"-0.3\" upper=\"0.3\"", "lower=\"-1.5\" upper=\"1.5\"", "lower=\"-1.5\" upper=\"1.5\""});
  auto pf = exactPrismForm(c);
  ASSERT_TRUE(pf);
  ASSERT_TRUE(pf->exactContacts());
  roadmap::AtomEvaluator ev(*pf);
  const int n = pf->dimension();
  std::mt19937 rng(5);
  std::vector<constraints::MinMaxSet::ContactCurve> curves;
  int vertices = 0, extra = 0, ownPairs = 0, systems = 0, sameGroup = 0;
  for (int g = 0; g < pf->numGroups(); ++g)
    for (int p = 0; p < pf->numPieces(g); ++p)
      for (int q = p + 1; q < pf->numPieces(g); ++q) {
        if (!pf->contactCurves(g, p, q, curves) || !roadmap::ownPair(curves, p, q) || curves[0].pieces.size() < 3)
          continue;
        const std::vector<int> pieces = curves[0].pieces;
        ++ownPairs;
        // Points of the curve; the pieces of other groups small at one are
        // solved with the pair near it.
        for (int trial = 0; trial < 40 && vertices < 30; ++trial) {
          std::vector<double> x(n);
          for (int i = 0; i < n; ++i)
            x[i] = std::uniform_real_distribution<double>(pf->box()[i].lo(), pf->box()[i].hi())(rng);
          if (!fixtures::newtonOntoPieces(*pf, g, p, q, x)) continue;
          bool inBox = true;
          for (int i = 0; i < n; ++i) inBox = inBox && pf->box()[i].contains(x[i]);
          if (!inBox) continue;
          for (int h = 0; h < pf->numGroups(); ++h)
            for (int t = 0; t < pf->numPieces(h); ++t) {
              if (std::fabs(pf->pieceValue(h, t, x.data())) > 0.01) continue;
              // A piece of the curve itself meets it nowhere in particular.
              if (h == g && std::find(pieces.begin(), pieces.end(), t) != pieces.end()) continue;
              ++systems;
              sameGroup += h == g;
              std::vector<roadmap::LeafId> combo{{g, p}, {g, q}, {h, t}};
              std::sort(combo.begin(), combo.end());
              const auto specs = roadmap::eventSystems(3, {combo}, pf.get());
              ASSERT_EQ(specs.size(), 1u);
              ASSERT_EQ(specs[0].kind, roadmap::EventKind::Vertex);
              auto through = [&](const roadmap::LeafId& a, const roadmap::LeafId& b) {
                std::vector<roadmap::LeafId> e{a, b};
                std::sort(e.begin(), e.end());
                for (const auto& k : specs[0].curves)
                  if (k.kind == roadmap::CurveKind::Edge3D && k.leaves == e) return true;
                return false;
              };
              // Every piece of the curve makes an edge with the third one, but a
              // piece of the same group whose zeros with it are contact curves
              // of their own (no edge; only the pair's own three are kept).
              for (int r : pieces) {
                std::vector<constraints::MinMaxSet::ContactCurve> own;
                const bool ownCurves = h == g && r != p && r != q && pf->contactCurves(g, t, r, own);
                EXPECT_EQ(through({h, t}, {g, r}), !ownCurves) << pf->pieceName(g, r) << " with " << pf->pieceName(h, t);
              }
              std::vector<algebra::Interval> near(n);
              for (int i = 0; i < n; ++i) near[i] = algebra::intersect(pf->box()[i], algebra::Interval(x[i] - 0.05, x[i] + 0.05));
              for (const auto& root : roadmap::solveSquareSystem(ev.system(specs[0].atoms), near).roots) {
                ++vertices;
                extra += static_cast<int>(specs[0].curves.size()) - 3;
                // Each curve named runs through the root: its pieces vanish there.
                for (const auto& k : specs[0].curves)
                  for (const auto& l : k.leaves) EXPECT_LT(std::fabs(pf->pieceValue(l.group, l.leaf, root.x.data())), 1e-9);
              }
            }
        }
      }
  EXPECT_GT(vertices, 5);
  EXPECT_GT(extra, 5);
  EXPECT_GT(sameGroup, 5);
  std::printf("contact curves %d, systems %d (%d with a third piece of the same group), vertices on them %d, "
              "edges through those beyond the three of the pieces' pairs %d\n",
              ownPairs, systems, sameGroup, vertices, extra);
}

// The event solver's exclusion of sub-boxes with the scope of the box they lie
// in (the leaves that may be maximal there, and their candidate pieces over
// it) never excludes a box that holds a point of the stratum: at points where
// a piece vanishes on the boundary of S (proven by stratumMembership), every
// box around the point inside a larger box W is kept, with the scope of W as
// without it. Boxes of W off the stratum are still excluded.
TEST(StratumScope, ScopedExclusionKeepsEveryPointOfTheStratum) {
  auto c = planar3RAroundAPost({"lower=\"-0.3\" upper=\"0.3\"", "lower=\"-1.5\" upper=\"1.5\"", "lower=\"-1.5\" upper=\"1.5\""});
  auto pf = exactPrismForm(c);
  ASSERT_TRUE(pf);
  const int n = pf->dimension();
  std::mt19937 rng(11);
  auto around = [&](const std::vector<double>& x, double r) {
    std::vector<algebra::Interval> b(n);
    for (int i = 0; i < n; ++i) b[i] = algebra::intersect(pf->box()[i], algebra::Interval(x[i] - r, x[i] + r));
    return b;
  };
  int onStratum = 0, excluded = 0, excludedWithout = 0;
  std::vector<double> grad(n);
  for (int trial = 0; trial < 30000 && onStratum < 60; ++trial) {
    const int g = std::uniform_int_distribution<int>(0, pf->numGroups() - 1)(rng);
    const int p = std::uniform_int_distribution<int>(0, pf->numPieces(g) - 1)(rng);
    std::vector<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = std::uniform_real_distribution<double>(pf->box()[i].lo(), pf->box()[i].hi())(rng);
    for (int it = 0; it < 30; ++it) {  // Newton onto the piece's zero set
      const double f = pf->pieceValue(g, p, x.data());
      pf->pieceGradient(g, p, x.data(), grad.data());
      double gg = 0;
      for (double v : grad) gg += v * v;
      if (!(gg > 0) || !std::isfinite(f)) break;
      for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i] - f * grad[i] / gg, pf->box()[i].lo(), pf->box()[i].hi());
    }
    if (!(std::fabs(pf->pieceValue(g, p, x.data())) <= 1e-12)) continue;
    const std::vector<roadmap::LeafId> zero{{g, p}};
    if (roadmap::stratumMembership(*pf, zero, around(x, 1e-12).data()) != roadmap::Certainty::Proven) continue;
    ++onStratum;
    const auto W = around(x, 0.2);
    const roadmap::StratumScope scope = roadmap::stratumScope(*pf, zero, W.data());
    for (double r : {0.1, 0.02, 1e-4}) {
      const auto X = around(x, r);
      EXPECT_TRUE(roadmap::mayHoldStratum(*pf, zero, X.data(), &scope)) << pf->pieceName(g, p) << " r " << r;
      EXPECT_TRUE(roadmap::mayHoldStratum(*pf, zero, X.data()));
      const auto off = around({x[0] + 0.15, x[1] - 0.1, x[2] + 0.12}, r * 0.5);  // inside W
      if (std::any_of(off.begin(), off.end(), [](const algebra::Interval& b) { return b.isEmpty(); })) continue;
      excluded += !roadmap::mayHoldStratum(*pf, zero, off.data(), &scope);
      excludedWithout += !roadmap::mayHoldStratum(*pf, zero, off.data());
    }
  }
  EXPECT_GE(onStratum, 60);
  EXPECT_GT(excluded, 0);
  std::printf("points on the stratum %d; boxes off it excluded with the scope %d, without %d\n", onStratum, excluded,
              excludedWithout);
}

// In a two-dimensional set a mixed pair (a side of one polygon with a vertex
// of the other, and the other way round) vanishes together at the points of
// its two contact curves (points here: a vertex on a vertex and an edge along
// an edge). Its vertex systems are those curves' own pairs, and their roots
// are the pair's own roots: every root of either system is a common zero of
// the pair, and every root of the pair's system is a root of one of them.
TEST(EventSystems, AMixedPairInThePlaneIsSolvedAsItsCurvesOwnPairs) {
  auto pf = exactPrismForm(problem("planar_2r", pillarScene()));
  ASSERT_TRUE(pf);
  ASSERT_TRUE(pf->exactContacts());
  roadmap::AtomEvaluator ev(*pf);
  std::vector<constraints::MinMaxSet::ContactCurve> curves;
  int mixed = 0, roots = 0;
  for (int g = 0; g < pf->numGroups(); ++g)
    for (int p = 0; p < pf->numPieces(g); ++p)
      for (int q = p + 1; q < pf->numPieces(g); ++q) {
        if (!pf->contactCurves(g, p, q, curves) || curves.size() != 2) continue;
        ++mixed;
        const std::vector<roadmap::LeafId> pair{{g, p}, {g, q}};
        const auto specs = roadmap::eventSystems(2, {pair}, pf.get());
        ASSERT_EQ(specs.size(), 2u);
        std::vector<Eigen::VectorXd> own;
        for (size_t k = 0; k < 2; ++k) {
          EXPECT_EQ(specs[k].kind, roadmap::EventKind::Vertex);
          EXPECT_EQ(specs[k].leaves, pair);
          EXPECT_EQ(std::minmax(specs[k].atoms[0].a.leaf, specs[k].atoms[1].a.leaf), std::minmax(curves[k].p, curves[k].q));
          for (const auto& r : roadmap::solveSquareSystem(ev.system(specs[k].atoms), pf->box()).roots) {
            EXPECT_LT(std::fabs(pf->pieceValue(g, p, r.x.data())), 1e-12);
            EXPECT_LT(std::fabs(pf->pieceValue(g, q, r.x.data())), 1e-12);
            own.push_back(r.x);
          }
        }
        const roadmap::KrawczykResult direct = roadmap::solveSquareSystem(
            ev.system({roadmap::Atom{roadmap::Atom::Value, pair[0], {}, 0}, roadmap::Atom{roadmap::Atom::Value, pair[1], {}, 0}}),
            pf->box());
        for (const auto& r : direct.roots) {
          ++roots;
          bool found = false;
          for (const auto& o : own) found = found || (o - r.x).norm() < 1e-9;
          EXPECT_TRUE(found) << pf->pieceName(g, p) << " | " << pf->pieceName(g, q);
        }
      }
  EXPECT_GT(mixed, 10);
  EXPECT_GT(roots, 5);
  std::printf("mixed pairs %d, their roots %d\n", mixed, roots);
}

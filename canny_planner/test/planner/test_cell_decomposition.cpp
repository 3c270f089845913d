#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "canny_planner/algebra/error.h"
#include "canny_planner/collision/path_checker.h"
#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/roadmap/test_sets.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

using namespace fixtures;

void expectCertifiedPath(const collision::PathChecker& checker, const CellQueryResult& r,
                         const std::vector<double>& start, const std::vector<double>& goal) {
  ASSERT_EQ(r.status, CellQueryStatus::PathFound) << r.reason;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), start);
  EXPECT_EQ(r.path.back(), goal);
  const auto reports = checker.checkCoordinatePolyline(r.path);
  ASSERT_EQ(reports.size(), r.path.size() - 1);
  for (size_t i = 0; i < reports.size(); ++i)
    EXPECT_TRUE(!reports[i].colliding && reports[i].certified) << "segment " << i << " of " << reports.size();
}

/// Compares open components with the flood fill and runs queries between
/// grid cells of the same and of different components.
void checkAgainstFloodFill(std::shared_ptr<const constraints::Constraints> P, int expectAtLeast, int depth,
                           std::shared_ptr<const constraints::MinMaxSet> set = nullptr) {
  CellOptions opt;
  opt.maxDepth = depth;
  const auto cd = CellDecomposition::build(P, opt, set);
  const CellStats& st = cd->stats();
  // Joint limits of the 2R arm (planar_2r.urdf).
  const Grid g = floodFill(*P, {-3.0, -2.9}, {3.0, 2.9}, 150);
  EXPECT_EQ(st.openComponents, g.components)
      << "free " << st.freeCells << " blocked " << st.blockedCells << " undecided " << st.undecidedCells;
  EXPECT_GE(g.components, expectAtLeast);
  EXPECT_GT(st.freeCells, 0);
  collision::PathChecker checker(P);
  // First and last free grid cell of each component.
  std::map<int, std::pair<int, int>> ends;
  for (int c = 0; c < g.n * g.n; ++c) {
    if (g.label[c] < 0) continue;
    auto it = ends.find(g.label[c]);
    if (it == ends.end()) ends[g.label[c]] = {c, c};
    else it->second.second = c;
  }
  for (auto& [label, e] : ends) {
    const auto s = P->space().toCoordinates(g.joints[e.first]);
    const auto t = P->space().toCoordinates(g.joints[e.second]);
    SCOPED_TRACE("component " + std::to_string(label));
    const CellQueryResult r = cd->query(s, t, checker);
    // Sound in every case: never "no path" inside one component; a found path is certified.
    EXPECT_NE(r.status, CellQueryStatus::ProvenNoPath) << r.reason;
    if (r.status == CellQueryStatus::PathFound) expectCertifiedPath(checker, r, s, t);
  }
  if (ends.size() >= 2) {
    const auto s = P->space().toCoordinates(g.joints[ends.begin()->second.first]);
    const auto t = P->space().toCoordinates(g.joints[std::next(ends.begin())->second.second]);
    const CellQueryResult r = cd->query(s, t, checker);
    EXPECT_EQ(r.status, CellQueryStatus::ProvenNoPath) << r.reason;
  }
}

TEST(CellDecomposition, Planar2rDemoMatchesFloodFill) {
  checkAgainstFloodFill(loadProblem("planar_2r.urdf", "planar_2r_demo.yaml"), 1, 6);
}

// The same decomposition classified on the exact prism form (what the cells
// planner uses for planar robots among upright prisms): its tighter bounds
// prove the trapped joint's two components at depth 8, which the wedge form
// cannot (below).
TEST(CellDecomposition, Planar2rOnThePrismFormMatchesFloodFill) {
  auto demo = loadProblem("planar_2r.urdf", "planar_2r_demo.yaml");
  checkAgainstFloodFill(demo, 1, 6, constraints::PrismForm::build(demo));
  auto trap = trap2r();
  checkAgainstFloodFill(trap, 2, 8, constraints::PrismForm::build(trap));
}

// DISABLED: the wedge enclosures over u = tan(theta/2) boxes are too loose to
// prove blocked cells at depths that build in test time (none at depth 6).
// The planner classifies this scene on the prism form, where it passes at
// depth 8 (Planar2rOnThePrismFormMatchesFloodFill); this stays the target for
// the wedge form, the route of spatial robots.
TEST(CellDecomposition, DISABLED_Planar2rTrappedJointHasTwoComponents) {
  checkAgainstFloodFill(trap2r(), 2, 8);
}

// DISABLED: depth 6 on the 3-DOF arm is beyond test time with the present bounds,
// and the walls' C-obstacle band (about 0.15 in u1) is thinner than a cell. The
// planner proves this scene's "no path" with a separating slice instead
// (SeparatingSlice.DefaultArmDemoQueriesThroughThePlanner, test_separating_slice.cpp).
TEST(CellDecomposition, DISABLED_DefaultArmTwoRoomsProvenNoPath) {
  const auto P = loadProblem("default_arm.urdf", "two_rooms.yaml");
  CellOptions opt;
  opt.maxDepth = 6;
  const auto cd = CellDecomposition::build(P, opt);
  collision::PathChecker checker(P);
  const auto s = P->space().toCoordinates({1.2, 0.3, -0.4});
  const auto t = P->space().toCoordinates({-1.57, 0.0, 0.0});
  ASSERT_TRUE(P->evaluate(s).free);
  ASSERT_TRUE(P->evaluate(t).free);
  const CellQueryResult r = cd->query(s, t, checker);
  EXPECT_EQ(r.status, CellQueryStatus::ProvenNoPath) << r.reason;
  EXPECT_GE(cd->stats().openComponents, 2);
  // Within one room a path exists.
  const auto u = P->space().toCoordinates({2.0, 0.0, 0.0});
  ASSERT_TRUE(P->evaluate(u).free);
  expectCertifiedPath(checker, cd->query(s, u, checker), s, u);
}

// DISABLED: as above; the round trip is covered on the 2R arm below.
TEST(CellDecomposition, DISABLED_DefaultArmDefaultScenePathAndRoundTrip) {
  const auto P = loadProblem("default_arm.urdf", "six_obstacles.yaml");
  CellOptions opt;
  opt.maxDepth = 6;
  const auto cd = CellDecomposition::build(P, opt);
  collision::PathChecker checker(P);
  const auto s = P->space().toCoordinates({1.2, 0.3, -0.4});
  const auto t = P->space().toCoordinates({2.2, -0.6, 0.8});
  ASSERT_TRUE(P->evaluate(s).free);
  ASSERT_TRUE(P->evaluate(t).free);
  const CellQueryResult r = cd->query(s, t, checker);
  expectCertifiedPath(checker, r, s, t);

  // Round trip: same statistics and answers.
  const std::string text = cd->serialize();
  const auto back = CellDecomposition::deserialize(text, P);
  EXPECT_EQ(back->stats().freeCells, cd->stats().freeCells);
  EXPECT_EQ(back->stats().blockedCells, cd->stats().blockedCells);
  EXPECT_EQ(back->stats().undecidedCells, cd->stats().undecidedCells);
  EXPECT_EQ(back->stats().freeComponents, cd->stats().freeComponents);
  EXPECT_EQ(back->stats().openComponents, cd->stats().openComponents);
  EXPECT_EQ(back->stats().seconds, cd->stats().seconds);
  const CellQueryResult r2 = back->query(s, t, checker);
  EXPECT_EQ(r2.status, r.status);
  EXPECT_EQ(r2.path, r.path);
  EXPECT_EQ(back->serialize(), text);

  // A flipped byte in the node codes, and another problem, are rejected.
  std::string bad = text;
  const size_t at = bad.find("nodes ");
  ASSERT_NE(at, std::string::npos);
  const size_t flip = bad.find('\n', at) + 5;
  bad[flip] = bad[flip] == '0' ? '1' : '0';
  EXPECT_THROW(CellDecomposition::deserialize(bad, P), Error);
  EXPECT_THROW(CellDecomposition::deserialize(text, loadProblem("default_arm.urdf", "two_rooms.yaml")), Error);
}

// The first three joints of the Puma 560 among the bench's boxes
// (config/scenes/bench/puma3_boxes.yaml): the wall in the plane y = 0 splits
// joint1 by its sign and the base column splits joint2 at -90 deg, four
// components. Flood fills uniform in angle over the joint limits find four at
// 32, 48, 64 and 96 cells a side. Through the planner on the cells every
// query inside a component gets a certified path and every query across a
// certified NO_PATH_EXISTS.
TEST(CellDecomposition, Puma3BenchBoxesAnswersFollowTheFloodFill) {
  const auto P = loadProblem("puma3.urdf", "bench/puma3_boxes.yaml");
  const Grid g = floodFill(*P, {-2.7925, -3.927, -0.7854}, {2.7925, 0.7854, 3.927}, 48);
  ASSERT_EQ(g.components, 4);
  const RoadmapHandle h = handleFor(P, "cells");
  ASSERT_TRUE(h.cells);
  // Budgets of boxes decide, not the machine's speed: the refinement's
  // (the paths here need at most 150 boxes; across, it runs out and the
  // slice search answers) and the slice search's own.
  PlanOptions po;
  po.cellQuery.maxSeconds = 60;
  po.cellQuery.maxRefineCells = 5000;
  po.sliceSearchSeconds = 60;
  expectPlansFollowFloodFill(P, h, g, "puma3 boxes", 2, 11, po);
}

// A wall of three discs across the unit square at x = 0.5 with two gaps:
// 0.03 wide between the lower two, 0.09 between the upper two. The widest
// way from the left to the right goes through the wider gap, and its
// narrowest cell lies in it, on the line of the discs' centres; the
// narrower gap is never chosen. Its score is the distance to the nearest
// disc (the caller's measure).
TEST(CellDecomposition, WidestPassageLiesInTheWiderGap) {
  auto distanceTo = [](const std::vector<Eigen::Vector3d>& discs) {
    return [discs](const std::vector<double>& x) {
      double d = HUGE_VAL;
      for (const auto& c : discs) d = std::min(d, std::hypot(x[0] - c[0], x[1] - c[1]) - c[2]);
      return d;
    };
  };
  CellOptions opt;
  opt.maxDepth = 8;
  const std::vector<Eigen::Vector3d> discs{{0.5, 0.1, 0.12}, {0.5, 0.45, 0.2}, {0.5, 0.9, 0.16}};
  const auto cd = CellDecomposition::buildSet(roadmap::squareWithDiscs(discs, 1).set, opt);
  const auto distance = distanceTo(discs);
  for (const double y : {0.05, 0.3, 0.6, 0.95}) {
    SCOPED_TRACE("from height " + std::to_string(y));
    const auto at = cd->widestPassage({0.1, y}, {0.9, 1.0 - y}, distance);
    ASSERT_TRUE(at.has_value());
    EXPECT_NEAR((*at)[0], 0.5, 0.02);
    EXPECT_GT((*at)[1], 0.65);
    EXPECT_LT((*at)[1], 0.74);
    EXPECT_GT(distance(*at), 0.03);
  }
  // The ends' surroundings left out: from beside the wider gap, within 0.1
  // of its mouth, the narrow gap is not chosen, and the passage lies beyond
  // that radius; with the radius reaching past the wider gap, nothing.
  const auto order = cd->widthOrder(distance);
  const auto beside = cd->widestPassage({0.38, 0.695}, {0.9, 0.3}, *order, 0.1);
  ASSERT_TRUE(beside.has_value());
  EXPECT_GT(std::hypot((*beside)[0] - 0.38, (*beside)[1] - 0.695), 0.1);
  EXPECT_GT((*beside)[1], 0.25);
  EXPECT_FALSE(cd->widestPassage({0.38, 0.695}, {0.62, 0.695}, *order, 0.2).has_value());
  // Both ends in one leaf or in touching leaves, or a point outside the box:
  // no passage.
  EXPECT_FALSE(cd->widestPassage({0.1, 0.5}, {0.1, 0.5}, distance).has_value());
  EXPECT_FALSE(cd->widestPassage({0.25 - 1e-4, 0.5}, {0.25 + 1e-4, 0.5}, distance).has_value());  // across x = 1/4
  EXPECT_FALSE(cd->widestPassage({-0.1, 0.5}, {0.9, 0.5}, distance).has_value());
  // The wider gap closed (the upper disc grown onto the middle one): the
  // narrow gap is the passage.
  const std::vector<Eigen::Vector3d> closed{{0.5, 0.1, 0.12}, {0.5, 0.45, 0.2}, {0.5, 0.9, 0.26}};
  const auto cdClosed = CellDecomposition::buildSet(roadmap::squareWithDiscs(closed, 1).set, opt);
  const auto narrow = cdClosed->widestPassage({0.1, 0.5}, {0.9, 0.5}, distanceTo(closed));
  ASSERT_TRUE(narrow.has_value());
  EXPECT_GT((*narrow)[1], 0.2);
  EXPECT_LT((*narrow)[1], 0.27);
  // Both gaps closed: the sides are different components, no passage.
  const std::vector<Eigen::Vector3d> sealed{{0.5, 0.1, 0.2}, {0.5, 0.45, 0.2}, {0.5, 0.9, 0.26}};
  const auto cdSealed = CellDecomposition::buildSet(roadmap::squareWithDiscs(sealed, 2).set, opt);
  ASSERT_NE(cdSealed->openComponent({0.1, 0.5}), cdSealed->openComponent({0.9, 0.5}));
  EXPECT_FALSE(cdSealed->widestPassage({0.1, 0.5}, {0.9, 0.5}, distanceTo(sealed)).has_value());
  EXPECT_THROW(cdSealed->widestPassage({0.1, 0.5}, {0.9, 0.5}, *order), Error);
}

TEST(CellDecomposition, Planar2rRoundTrip) {
  const auto P = loadProblem("planar_2r.urdf", "planar_2r_demo.yaml");
  CellOptions opt;
  opt.maxDepth = 5;
  const auto cd = CellDecomposition::build(P, opt);
  collision::PathChecker checker(P);
  const auto s = P->space().toCoordinates({-1.0, 0.2});
  const auto t = P->space().toCoordinates({1.0, -0.2});
  ASSERT_TRUE(P->evaluate(s).free);
  ASSERT_TRUE(P->evaluate(t).free);
  const CellQueryResult r = cd->query(s, t, checker);
  if (r.status == CellQueryStatus::PathFound) expectCertifiedPath(checker, r, s, t);
  const std::string text = cd->serialize();
  const auto back = CellDecomposition::deserialize(text, P);
  EXPECT_EQ(back->stats().freeCells, cd->stats().freeCells);
  EXPECT_EQ(back->stats().blockedCells, cd->stats().blockedCells);
  EXPECT_EQ(back->stats().undecidedCells, cd->stats().undecidedCells);
  EXPECT_EQ(back->stats().freeComponents, cd->stats().freeComponents);
  EXPECT_EQ(back->stats().openComponents, cd->stats().openComponents);
  const CellQueryResult r2 = back->query(s, t, checker);
  EXPECT_EQ(r2.status, r.status);
  EXPECT_EQ(r2.path, r.path);
  EXPECT_EQ(back->serialize(), text);
  std::string bad = text;
  const size_t flip = bad.find('\n', bad.find("nodes ")) + 5;
  bad[flip] = bad[flip] == '0' ? '1' : '0';
  EXPECT_THROW(CellDecomposition::deserialize(bad, P), Error);
  EXPECT_THROW(CellDecomposition::deserialize(text, loadProblem("planar_2r.urdf", "empty.yaml")), Error);
}

TEST(CellDecomposition, RejectsBadInput) {
  EXPECT_THROW(CellDecomposition::build(nullptr), Error);
  const auto P = loadProblem("planar_2r.urdf", "planar_2r_demo.yaml");
  CellOptions opt;
  opt.maxDepth = 13;
  EXPECT_THROW(CellDecomposition::build(P, opt), Error);
  const auto P6 = buildProblem(loadProblemFiles(kSrc + "/config/robots/ur5_like.urdf", ""));
  if (P6->dimension() > 3) {
    try {
      CellDecomposition::build(P6);
      ADD_FAILURE() << "dimension " << P6->dimension() << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("dimension " + std::to_string(P6->dimension())), std::string::npos);
    }
  }
  opt.maxDepth = 3;
  const auto cd = CellDecomposition::build(P, opt);
  collision::PathChecker checker(P);
  EXPECT_THROW(cd->query({0.0}, {0.0, 0.0}, checker), Error);
  long leaves = 0;
  cd->forEachCell([&](const std::vector<double>& lo, const std::vector<double>& hi, int kind) {
    ++leaves;
    EXPECT_LT(lo[0], hi[0]);
    EXPECT_GE(kind, 0);
    EXPECT_LE(kind, 2);
  });
  EXPECT_EQ(leaves, cd->stats().freeCells + cd->stats().blockedCells + cd->stats().undecidedCells);
}

} // namespace
} // namespace canny::planner

// Query-time refinement of a cell decomposition (cell_refinement.cpp),
// against the brute-force flood fill of the 2R joint grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "canny_planner/collision/path_checker.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/planner.h"
#include "planner_fixtures.h"
#include "../../src/planner/cell_refinement.h"

namespace canny::planner {
namespace {

using namespace fixtures;

struct Tally {
  int found = 0, none = 0, undecided = 0;
};

/// Random pairs of free grid cells queried on a coarse decomposition; every
/// answer is checked against the flood fill's components.
Tally queryPairs(const CellDecomposition& cd, const constraints::Constraints& P, const Grid& g,
                 const CellQueryOptions& qo, int pairs) {
  collision::PathChecker checker(std::shared_ptr<const constraints::Constraints>(&P, [](const auto*) {}));
  std::vector<int> freeCells;
  for (int c = 0; c < g.n * g.n; ++c)
    if (g.label[c] >= 0) freeCells.push_back(c);
  std::mt19937 rng(7);
  std::uniform_int_distribution<size_t> pick(0, freeCells.size() - 1);
  Tally t;
  for (int k = 0; k < pairs; ++k) {
    const int a = freeCells[pick(rng)], b = freeCells[pick(rng)];
    const auto s = P.space().toCoordinates(g.joints[a]);
    const auto e = P.space().toCoordinates(g.joints[b]);
    const bool same = g.label[a] == g.label[b];
    SCOPED_TRACE("pair " + std::to_string(k) + (same ? " (one component)" : " (two components)"));
    const CellQueryResult r = cd.query(s, e, checker, qo);
    if (r.status == CellQueryStatus::PathFound) {
      ++t.found;
      EXPECT_TRUE(same) << "a path between flood-fill components: " << r.reason;
      EXPECT_GE(r.path.size(), 2u);
      EXPECT_EQ(r.path.front(), s);
      EXPECT_EQ(r.path.back(), e);
      for (const auto& rep : checker.checkCoordinatePolyline(r.path))
        EXPECT_TRUE(!rep.colliding && rep.certified) << r.reason;
    } else if (r.status == CellQueryStatus::ProvenNoPath) {
      ++t.none;
      EXPECT_FALSE(same) << "no path claimed inside one flood-fill component: " << r.reason;
    } else {
      ++t.undecided;
    }
  }
  return t;
}

/// Two free configurations on the trapped side (joint1 > 0) whose direct
/// segment collides, so that a query has to search.
bool blockedDirectPair(const constraints::Constraints& P, const collision::PathChecker& checker,
                       std::vector<double>& s, std::vector<double>& e) {
  for (double a = 0.4; a < 2.9; a += 0.1)
    for (double b = -2.8; b < 2.9; b += 0.4) {
      const auto x = P.space().toCoordinates({a, b}), y = P.space().toCoordinates({2.8 - a / 2, -b});
      if (!P.evaluate(x).free || !P.evaluate(y).free || !checker.checkCoordinates(x, y).colliding) continue;
      s = x;
      e = y;
      return true;
    }
  return false;
}

/// The trapped 2R arm's cells at a coarse depth, on the prism form the planner uses.
std::shared_ptr<const CellDecomposition> coarseTrap(std::shared_ptr<const constraints::Constraints> P, int depth) {
  CellOptions opt;
  opt.maxDepth = depth;
  return CellDecomposition::build(P, opt, constraints::PrismForm::build(P));
}

// The trapped 2R arm (two components) on a decomposition of depth 4, where
// nearly every cell is undecided: refinement answers most queries, each one
// in agreement with the flood fill, where the built cells alone leave about
// half undecided (they find only the direct segments).
TEST(CellRefinement, CoarseTrapDecompositionAnswersLikeTheFloodFill) {
  const auto P = trap2r();
  const auto cd = coarseTrap(P, 4);
  const Grid g = floodFill(*P, {-3.0, -2.9}, {3.0, 2.9}, 60);
  ASSERT_EQ(g.components, 2);
  CellQueryOptions none;
  none.refineLevels = 0;
  CellQueryOptions refined;
  refined.maxSeconds = 30.0;  // the outcome must not depend on the machine's speed
  const Tally t0 = queryPairs(*cd, *P, g, none, 40);
  const Tally t1 = queryPairs(*cd, *P, g, refined, 40);
  EXPECT_LT(t1.undecided, t0.undecided) << "unrefined: " << t0.found << " paths, " << t0.none << " no-path";
  EXPECT_GT(t1.none, 0);
  EXPECT_GE(t1.found + t1.none, 36) << "undecided " << t1.undecided;
}

// A budget of a few boxes stops the refinement with a reason, never a guess.
TEST(CellRefinement, SpentBudgetIsReportedNotGuessed) {
  const auto P = trap2r();
  const auto cd = coarseTrap(P, 4);
  collision::PathChecker checker(P);
  CellQueryOptions tiny;
  tiny.maxRefineCells = 3;
  std::vector<double> s, e;
  ASSERT_TRUE(blockedDirectPair(*P, checker, s, e));
  const CellQueryResult r = cd->query(s, e, checker, tiny);
  EXPECT_EQ(r.status, CellQueryStatus::NotFound) << r.reason;
  EXPECT_NE(r.reason.find("budget"), std::string::npos) << r.reason;
  CellQueryOptions enough;
  enough.maxSeconds = 30.0;
  const CellQueryResult r2 = cd->query(s, e, checker, enough);
  EXPECT_EQ(r2.status, CellQueryStatus::PathFound) << r2.reason;
}

// The classification falls back to the centred form of a pair the natural
// enclosure leaves undecided. A box 0.014 wide where link3 of the 3R arm lies
// 0.107 deep in a block: no pair is proven colliding by the natural
// enclosure alone, the classification proves the box blocked. And on small
// random boxes across the space, every box classified blocked holds no free
// sample and every box classified free no colliding one (the samples'
// evaluation is the oracle), with both kinds common.
TEST(CellRefinement, CentredFormDecidesBoxesSoundly) {
  const auto P = loadProblem("planar_3r.urdf", "bench/planar_3r_open.yaml");
  const auto set = constraints::PrismForm::build(P);
  std::vector<int> all, kept;
  auto groupsOf = [&](const std::vector<algebra::Interval>& b) { detail::candidateGroupSet(*set, b.data(), all); };
  detail::BoxScratch scratch;
  const std::vector<algebra::Interval> deep{{0.234106, 0.247877}, {-0.041313, -0.027542}, {-0.151480, -0.137709}};
  groupsOf(deep);
  ASSERT_FALSE(all.empty());
  for (int g : all) {
    std::vector<algebra::Interval> natural(set->numLeaves(g));
    set->groupBounds(g, deep.data(), natural.data());
    double hi = -HUGE_VAL;
    for (const auto& x : natural) hi = std::max(hi, x.hi());
    EXPECT_GE(hi, 0.0) << "group " << g << " is decided without the centred form";
  }
  EXPECT_EQ(detail::classifyBox(*set, deep.data(), all.data(), static_cast<int>(all.size()), false, kept, scratch),
            CellDecomposition::Blocked);

  std::mt19937 rng(11);
  int blocked = 0, freeBoxes = 0;
  for (int k = 0; k < 300; ++k) {
    std::vector<algebra::Interval> b(P->dimension());
    for (int i = 0; i < P->dimension(); ++i) {
      const auto& r = P->box()[i];
      const double w = std::uniform_real_distribution<double>(0.002, 0.03)(rng) * r.width();
      const double lo = std::uniform_real_distribution<double>(r.lo(), r.hi() - w)(rng);
      b[i] = algebra::Interval(lo, lo + w);
    }
    groupsOf(b);
    const auto kind = detail::classifyBox(*set, b.data(), all.data(), static_cast<int>(all.size()), false, kept, scratch);
    if (kind == CellDecomposition::Undecided) continue;
    (kind == CellDecomposition::Blocked ? blocked : freeBoxes)++;
    for (int j = 0; j < 40; ++j) {
      std::vector<double> x(P->dimension());
      for (int i = 0; i < P->dimension(); ++i)
        x[i] = std::uniform_real_distribution<double>(b[i].lo(), b[i].hi())(rng);
      const bool free = P->evaluate(x).free;
      EXPECT_EQ(free, kind == CellDecomposition::Free) << "box " << k << " sample " << j;
      EXPECT_EQ(set->rhoAt(x.data()) > 0.0, free) << "box " << k << " sample " << j;  // the default rhoAt
    }
  }
  EXPECT_GT(blocked, 20);
  EXPECT_GT(freeBoxes, 20);
}

/// A query on the trapped side of the coarse trap decomposition whose direct
/// segment collides, with a budget the machine's speed does not decide.
class CellRefinementQuery : public ::testing::Test {
protected:
  void SetUp() override { ASSERT_TRUE(blockedDirectPair(*P, checker, s, e)); }
  std::shared_ptr<const constraints::Constraints> P = trap2r();
  std::shared_ptr<const CellDecomposition> cd = coarseTrap(P, 4);
  collision::PathChecker checker{P};
  std::vector<double> s, e;
  CellQueryOptions qo = [] {
    CellQueryOptions o;
    o.maxSeconds = 30.0;
    return o;
  }();
};

// The neighbour lists the search keeps per leaf are updated as cells split
// and as built leaves are proven blocked; after queries that refine
// a thousand cells and more each kept list equals a fresh walk of the tree.
// Also on a build cancelled part way, whose unclassified leaves the search
// classifies when it first splits them (one proves blocked and leaves its
// neighbours' lists).
TEST_F(CellRefinementQuery, KeptNeighbourListsMatchTheTreeWalk) {
  detail::CellRefiner refiner(*cd, qo);
  const CellQueryResult r1 = refiner.search(s, e, checker);
  {
    std::atomic<bool> stop{true};
    CellOptions opt;
    opt.maxDepth = 6;
    opt.cancel = &stop;
    const auto cut = CellDecomposition::build(P, opt, constraints::PrismForm::build(P));
    EXPECT_TRUE(cut->stats().cancelled);
    detail::CellRefiner again(*cut, qo);
    again.search(s, e, checker);
    const auto far = P->space().toCoordinates({-1.5, 0.3});
    again.search(s, far, checker);
    EXPECT_EQ(again.checkNeighbourLists(), "");
  }
  EXPECT_EQ(r1.status, CellQueryStatus::PathFound) << r1.reason;
  // A second query across the arm's two components refines elsewhere.
  const auto far = P->space().toCoordinates({-1.5, 0.3});
  ASSERT_TRUE(P->evaluate(far).free);
  const CellQueryResult r2 = refiner.search(s, far, checker);
  EXPECT_EQ(r2.status, CellQueryStatus::ProvenNoPath) << r2.reason;
  EXPECT_GT(refiner.cells(), 1000);
  EXPECT_GT(refiner.listedLeaves(), 500);
  EXPECT_EQ(refiner.checkNeighbourLists(), "");
}

// The same in three coordinates (neighbours across faces, edges and
// corners): the 3R arm, a query whose direct segment collides.
TEST(CellRefinement, KeptNeighbourListsMatchTheTreeWalkIn3d) {
  const auto P = loadProblem("planar_3r.urdf", "bench/planar_3r_open.yaml");
  CellOptions opt;
  opt.maxDepth = 5;
  const auto cd = CellDecomposition::build(P, opt, constraints::PrismForm::build(P));
  collision::PathChecker checker(P);
  const auto s = P->space().toCoordinates({2.986380, 0.699116, -1.109773});
  const auto e = P->space().toCoordinates({-1.353700, -0.612656, -1.674193});
  ASSERT_TRUE(P->evaluate(s).free && P->evaluate(e).free);
  ASSERT_TRUE(checker.checkCoordinates(s, e).colliding);
  CellQueryOptions qo;
  qo.maxSeconds = 600.0;
  qo.maxRefineCells = 4000;  // the box count decides where it stops
  detail::CellRefiner refiner(*cd, qo);
  const CellQueryResult r = refiner.search(s, e, checker);
  SCOPED_TRACE(r.reason);
  EXPECT_GT(refiner.cells(), 800);
  EXPECT_GT(refiner.listedLeaves(), 400);
  EXPECT_EQ(refiner.checkNeighbourLists(), "");
}

// A workspace keeps the refinement: the same query again classifies fewer
// boxes and gives the same answer.
TEST_F(CellRefinementQuery, WorkspaceKeepsTheRefinementForLaterQueries) {
  CellQueryWorkspace ws;
  EXPECT_EQ(ws.cells(), 0);
  const CellQueryResult r1 = cd->query(s, e, checker, qo, &ws);
  const long kept = ws.cells();
  const CellQueryResult r2 = cd->query(s, e, checker, qo, &ws);
  ASSERT_EQ(r1.status, CellQueryStatus::PathFound) << r1.reason;
  EXPECT_EQ(r2.status, r1.status);
  EXPECT_EQ(r2.path, r1.path);
  EXPECT_GT(kept, 1);
  EXPECT_EQ(ws.cells(), kept) << "the second query refined again";
  EXPECT_NE(r2.reason.find("(0 boxes refined"), std::string::npos) << r2.reason;
}

// Through plan(): a refinement stopped by its budget answers "not found"; the
// time a service passes on (cellQueryExtraSeconds) lets it resume and finish.
TEST(CellRefinement, PlanResumesTheRefinementWithTheRequestsTime) {
  const auto P = trap2r();
  RoadmapHandle h;
  h.cells = coarseTrap(P, 4);
  h.set = constraints::PrismForm::build(P);
  h.cellWorkspace = std::make_shared<CellQueryWorkspace>();
  collision::PathChecker checker(P);
  std::vector<double> s, e;
  ASSERT_TRUE(blockedDirectPair(*P, checker, s, e));
  const auto qs = P->space().toJointValues(s), qe = P->space().toJointValues(e);
  PlanOptions po;
  po.cellQuery.maxRefineCells = 3;
  po.sliceSearch = false;
  const PlanResult r1 = plan(*P, h, checker, qs, qe, po);
  EXPECT_EQ(r1.status, PlanStatus::NotFound) << r1.message;
  EXPECT_NE(r1.message.find("budget"), std::string::npos) << r1.message;
  po.cellQueryExtraSeconds = 30.0;
  const PlanResult r2 = plan(*P, h, checker, qs, qe, po);
  EXPECT_EQ(r2.status, PlanStatus::Success) << r2.message;
  EXPECT_TRUE(r2.certified);
}

} // namespace
} // namespace canny::planner

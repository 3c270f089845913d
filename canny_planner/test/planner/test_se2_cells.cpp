// The SE(2) robot on the certified cell decomposition: the angle chart
// (roadmap::AngleChartSet: (x, y, c, s) -> (x, y, v), v = tan(theta/4)), its
// seam v = +-1 identified in the cells, and paths wound across theta = +-pi.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <random>
#include <string>
#include <vector>

#include "canny_planner/algebra/error.h"
#include "canny_planner/collision/path_checker.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/planner/separating_slice.h"
#include "canny_planner/roadmap/angle_chart_set.h"
#include "planner_fixtures.h"

namespace canny::planner {
namespace {

using algebra::Interval;
using namespace fixtures;
using roadmap::AngleChartSet;
using roadmap::CircleChart;

// A closed room (interior [-0.4, 0.4]^2, walls 0.1 thick) in the middle of
// the workspace ([-2, 2]^2): the pentagon (radius 0.25) turns freely inside,
// so free space has two components, both resolved by a 0.1 m grid.
const char* kRoomScene = R"(
frame: world
objects:
  - {id: room_s, type: box, dimensions: [1.0, 0.1, 0.3], position: [0.0, -0.45, 0.15]}
  - {id: room_n, type: box, dimensions: [1.0, 0.1, 0.3], position: [0.0, 0.45, 0.15]}
  - {id: room_w, type: box, dimensions: [0.1, 0.8, 0.3], position: [-0.45, 0.0, 0.15]}
  - {id: room_e, type: box, dimensions: [0.1, 0.8, 0.3], position: [0.45, 0.0, 0.15]}
)";

// A wall across the middle, x = 0, y in [-1, 1]: the straight motion between
// its two sides collides, a path goes round one of its ends.
const char* kWallScene = R"(
frame: world
objects:
  - {id: wall, type: box, dimensions: [0.1, 2.0, 0.3], position: [0.0, 0.0, 0.15]}
)";

// The wall, and a pocket open to the west around (1, 0): the pentagon fits
// in it only near theta = pi (its far corner pointing west, along the
// pocket), so no turn by a whole turn happens inside.
const char* kWallPostScene = R"(
frame: world
objects:
  - {id: wall, type: box, dimensions: [0.1, 2.0, 0.3], position: [0.0, 0.0, 0.15]}
  - {id: pocket_n, type: box, dimensions: [0.75, 0.1, 0.3], position: [0.975, 0.245, 0.15]}
  - {id: pocket_s, type: box, dimensions: [0.75, 0.1, 0.3], position: [0.975, -0.265, 0.15]}
  - {id: pocket_e, type: box, dimensions: [0.1, 0.4, 0.3], position: [1.27, -0.01, 0.15]}
)";

// A wall through the whole workspace (y beyond +-2): x = 0 cuts it in two.
const char* kCutScene = R"(
frame: world
objects:
  - {id: cut, type: box, dimensions: [0.1, 5.0, 0.3], position: [0.0, 0.0, 0.15]}
)";

std::shared_ptr<const constraints::Constraints> se2(const char* yaml, const char* name) {
  return problemWithScene("se2_polygon.urdf", yaml, kSrc + "/config/scenes", name);
}

double angleOf(const std::vector<double>& q) { return q.at(2); }

TEST(CircleChart, ValuesDerivativesAndRangesAreThoseOfTheQuarterAngle) {
  for (double v = -1.0; v <= 1.0; v += 1.0 / 64) {
    const double th = 4 * std::atan(v);
    EXPECT_NEAR(CircleChart::c(v), std::cos(th), 1e-14);
    EXPECT_NEAR(CircleChart::s(v), std::sin(th), 1e-14);
    EXPECT_NEAR(CircleChart::fromCircle(std::cos(th), std::sin(th)), v, 1e-12) << v;
    double dc, ds, ddc, dds;
    CircleChart::derivatives(v, dc, ds, ddc, dds);
    const double h = 1e-6;
    EXPECT_NEAR(dc, (CircleChart::c(v + h) - CircleChart::c(v - h)) / (2 * h), 1e-7);
    EXPECT_NEAR(ds, (CircleChart::s(v + h) - CircleChart::s(v - h)) / (2 * h), 1e-7);
    double dc1, ds1, u1, u2, dc0, ds0;
    CircleChart::derivatives(v + h, dc1, ds1, u1, u2);
    CircleChart::derivatives(v - h, dc0, ds0, u1, u2);
    EXPECT_NEAR(ddc, (dc1 - dc0) / (2 * h), 1e-6);
    EXPECT_NEAR(dds, (ds1 - ds0) / (2 * h), 1e-6);
  }
  // The seam: both ends are theta = pi.
  EXPECT_EQ(CircleChart::c(1.0), -1.0);
  EXPECT_EQ(CircleChart::c(-1.0), -1.0);
  EXPECT_EQ(CircleChart::s(1.0), 0.0);
  EXPECT_EQ(CircleChart::s(-1.0), 0.0);
  // Ranges over intervals hold every sampled value, across the extrema too
  // (0, +-tan(pi/8), +-1), and the derivative enclosures hold the derivatives.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.2, 1.2), W(0.0, 0.8);
  for (int k = 0; k < 400; ++k) {
    const double a = U(rng), b = a + W(rng) * (k % 3 == 0 ? 0.01 : 1.0);
    const Interval V(a, b);
    const Interval C = CircleChart::c(V), S = CircleChart::s(V), dC = CircleChart::dc(V), dS = CircleChart::ds(V);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int j = 0; j <= 200; ++j) {
      const double v = std::min(b, a + (b - a) * j / 200);
      ASSERT_TRUE(C.contains(CircleChart::c(v))) << v << " in [" << a << ", " << b << "]";
      ASSERT_TRUE(S.contains(CircleChart::s(v))) << std::setprecision(17) << v << " in [" << a << ", " << b << "]";
      double dc, ds, ddc, dds;
      CircleChart::derivatives(v, dc, ds, ddc, dds);
      ASSERT_TRUE(dC.contains(dc)) << v;
      ASSERT_TRUE(dS.contains(ds)) << v;
      lo = std::min(lo, CircleChart::c(v));
      hi = std::max(hi, CircleChart::c(v));
    }
    // Tight within |v| <= 1.5: the range of c is the sampled one up to the sampling step.
    if (b > 1.5) continue;
    EXPECT_LT(C.hi() - hi, 0.05);
    EXPECT_LT(lo - C.lo(), 0.05);
  }
}

TEST(AngleChartSet, IsTheProblemComposedWithTheChart) {
  const auto P = se2(kWallScene, "wall");
  const auto set = cellSet(P);
  const auto* chart = dynamic_cast<const AngleChartSet*>(set.get());
  ASSERT_NE(chart, nullptr);
  const auto& base = chart->base();
  ASSERT_EQ(set->dimension(), 3);
  EXPECT_EQ(set->numEqualities(), 0);
  EXPECT_EQ(chart->baseDimension(), 4);
  EXPECT_FALSE(set->periodic(0));
  EXPECT_FALSE(set->periodic(1));
  EXPECT_TRUE(set->periodic(2));
  EXPECT_EQ(chart->baseAxis(0), 0);
  EXPECT_EQ(chart->baseAxis(1), 1);
  EXPECT_EQ(chart->baseAxis(2), -1);
  EXPECT_EQ(set->box()[2], Interval(-1.0, 1.0));
  EXPECT_EQ(chart->toBase({0.3, -0.2, 1.0}), chart->toBase({0.3, -0.2, -1.0}));  // the seam
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> X(-1.9, 1.9), V(-1.0, 1.0), H(0.001, 0.1);
  int groupsChecked = 0, derivativesChecked = 0;
  for (int k = 0; k < 200; ++k) {
    const std::vector<double> x{X(rng), X(rng), V(rng)};
    const std::vector<double> b = chart->toBase(x);
    EXPECT_NEAR(b[2] * b[2] + b[3] * b[3], 1.0, 1e-14);
    const std::vector<double> back = chart->fromBase(b);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], x[i], 1e-12);
    // The joint values through the chart and through the problem agree.
    const auto q = P->space().toJointValues(b);
    EXPECT_NEAR(q[2], 4 * std::atan(x[2]), 1e-12);
    EXPECT_EQ(set->rhoAt(x.data()), base.rhoAt(b.data()));
    // Leaf values are the base's; the pieces (smooth) have the chain rule's
    // gradients (central differences) and Hessians (differences of gradients).
    for (int g = 0; g < set->numGroups(); ++g) {
      for (int l = 0; l < set->numLeaves(g); ++l) EXPECT_EQ(set->value(g, l, x.data()), base.value(g, l, b.data()));
      for (int p = 0; p < set->numPieces(g); ++p) {
        ASSERT_EQ(set->pieceValue(g, p, x.data()), base.pieceValue(g, p, b.data()));
        double grad[3], hess[9];
        set->pieceGradient(g, p, x.data(), grad);
        set->pieceHessian(g, p, x.data(), hess);
        const double h = 1e-6;
        for (int i = 0; i < 3; ++i) {
          std::vector<double> xp = x, xm = x;
          xp[i] += h;
          xm[i] -= h;
          const double fd = (set->pieceValue(g, p, xp.data()) - set->pieceValue(g, p, xm.data())) / (2 * h);
          EXPECT_NEAR(grad[i], fd, 1e-6 * (1 + std::fabs(fd))) << "group " << g << " piece " << p << " axis " << i;
          double gp[3], gm[3];
          set->pieceGradient(g, p, xp.data(), gp);
          set->pieceGradient(g, p, xm.data(), gm);
          for (int j = 0; j < 3; ++j) {
            const double fd2 = (gp[j] - gm[j]) / (2 * h);
            EXPECT_NEAR(hess[j * 3 + i], fd2, 1e-4 * (1 + std::fabs(fd2)));
          }
          ++derivativesChecked;
        }
      }
    }
    // Enclosures over boxes around x hold the values at sampled points of the box.
    const double w = H(rng);
    const std::vector<Interval> box{Interval(x[0] - w, x[0] + w), Interval(x[1] - w, x[1] + w),
                                    Interval(std::max(-1.0, x[2] - w), std::min(1.0, x[2] + w))};
    const constraints::OwnMappedBox own(box.data(), 3);
    std::vector<int> cand;
    set->candidateGroups(box.data(), cand);
    for (int g = 0; g < set->numGroups(); ++g) {
      const int n = set->numLeaves(g);
      std::vector<Interval> natural(n), centred(n);
      set->groupBounds(g, box.data(), natural.data());
      set->groupBoundsMapped(g, own.box, centred.data());
      const bool candidate = std::find(cand.begin(), cand.end(), g) != cand.end();
      for (int j = 0; j < 20; ++j) {
        std::vector<double> y(3);
        for (int i = 0; i < 3; ++i) y[i] = box[i].lo() + (box[i].hi() - box[i].lo()) * ((j * (i + 3)) % 21) / 20.0;
        double groupMax = -HUGE_VAL;
        for (int l = 0; l < n; ++l) {
          const double v = set->value(g, l, y.data());
          groupMax = std::max(groupMax, v);
          ASSERT_TRUE(natural[l].contains(v)) << "group " << g << " leaf " << l;
          ASSERT_TRUE(centred[l].contains(v)) << "group " << g << " leaf " << l;
          ASSERT_TRUE(set->bound(g, l, box.data()).contains(v));
        }
        // The broad phase keeps every group whose maximum is <= 0 somewhere.
        if (groupMax <= 0.0) {
          EXPECT_TRUE(candidate) << "group " << g;
          ++groupsChecked;
        }
      }
    }
  }
  EXPECT_GT(groupsChecked, 0);
  EXPECT_GT(derivativesChecked, 1000);
}

// The mapped box passed on to a base with a centred form of its own: a
// smooth function of (x, c, s) on the circle c^2 + s^2 = 1, bounded by the
// mean-value form over mapped boxes. Through the chart (x, v) its enclosures
// hold every sampled value, and on small boxes they are tighter than the
// natural enclosure over the lifted box.
class CircleField final : public constraints::MinMaxSet {
public:
  int dimension() const override { return 3; }
  const std::vector<Interval>& box() const override { return box_; }
  int numEqualities() const override { return 1; }
  int numGroups() const override { return 1; }
  int numLeaves(int) const override { return 1; }
  // f = x c + 0.5 s - 0.2 x^2 s
  double value(int, int, const double* y) const override {
    return y[0] * y[1] + 0.5 * y[2] - 0.2 * y[0] * y[0] * y[2];
  }
  void gradient(int, int, const double* y, double* g) const override {
    g[0] = y[1] - 0.4 * y[0] * y[2];
    g[1] = y[0];
    g[2] = 0.5 - 0.2 * y[0] * y[0];
  }
  void hessian(int, int, const double* y, double* h) const override {
    const double H[9] = {-0.4 * y[2], 1.0, -0.4 * y[0], 1.0, 0.0, 0.0, -0.4 * y[0], 0.0, 0.0};
    std::copy(H, H + 9, h);
  }
  Interval bound(int, int, const Interval* y) const override {
    return y[0] * y[1] + 0.5 * y[2] - 0.2 * algebra::sqr(y[0]) * y[2];
  }
  void gradientBound(int, int, const Interval* y, Interval* g) const override {
    g[0] = y[1] - 0.4 * y[0] * y[2];
    g[1] = y[0];
    g[2] = 0.5 - 0.2 * algebra::sqr(y[0]);
  }
  void groupBoundsMapped(int group, const constraints::MappedBox& b, Interval* out) const override {
    Interval g[3];
    gradientBound(group, 0, b.hull, g);
    Interval v = bound(group, 0, b.centre);
    for (int k = 0; k < b.k; ++k) {
      Interval slope(0.0);
      for (int i = 0; i < 3; ++i) slope = slope + g[i] * b.map[i * b.k + k];
      v = v + slope * Interval(-b.radius[k], b.radius[k]);
    }
    out[0] = algebra::intersect(v, bound(group, 0, b.hull));
  }

private:
  std::vector<Interval> box_{Interval(-2.0, 2.0), Interval(-1.0, 1.0), Interval(-1.0, 1.0)};
};

TEST(AngleChartSet, PassesMappedBoxesOnInTheMeanValueForm) {
  const AngleChartSet set(std::make_shared<CircleField>(), {{1, 2}});
  ASSERT_EQ(set.dimension(), 2);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> X(-1.8, 1.8), V(-1.0, 1.0), W(0.001, 0.2);
  double widthMapped = 0.0, widthNatural = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double x = X(rng), v = V(rng), w = W(rng);
    const std::vector<Interval> box{Interval(x - w, x + w), Interval(std::max(-1.0, v - w), std::min(1.0, v + w))};
    const constraints::OwnMappedBox own(box.data(), 2);
    Interval mapped, natural;
    set.groupBoundsMapped(0, own.box, &mapped);
    set.groupBounds(0, box.data(), &natural);
    for (int j = 0; j <= 10; ++j)
      for (int i = 0; i <= 10; ++i) {
        const double y[2] = {box[0].lo() + box[0].width() * i / 10, box[1].lo() + box[1].width() * j / 10};
        const double f = set.value(0, 0, y);
        ASSERT_TRUE(mapped.contains(f)) << "box " << k;
        ASSERT_TRUE(natural.contains(f)) << "box " << k;
      }
    if (w < 0.02) {
      widthMapped += mapped.width();
      widthNatural += natural.width();
    }
  }
  EXPECT_LT(widthMapped, 0.8 * widthNatural);
}

TEST(AngleChartSet, RejectsWhatItCannotChart) {
  const auto P = se2(kWallScene, "wall");
  EXPECT_THROW(AngleChartSet(nullptr, {{2, 3}}), Error);
  EXPECT_THROW(AngleChartSet(P, {{2, 4}}), Error);          // out of range
  EXPECT_THROW(AngleChartSet(P, {{2, 3}, {3, 1}}), Error);  // a coordinate twice
  EXPECT_THROW(AngleChartSet(P, {}), Error);                // an equality left
  // A free body's quaternion is no circle: not charted, and it is no cell problem.
  const auto box = loadProblem("free_box.urdf", "empty.yaml");
  EXPECT_TRUE(circlePairs(*box).empty());
  EXPECT_EQ(cellSet(box)->dimension(), box->dimension());
  EXPECT_EQ(effectivePlanner(*box, "cells"), "freeways");
  EXPECT_EQ(effectivePlanner(*P, "cells"), "cells");
  EXPECT_EQ(effectivePlanner(*P, "roadmap"), "cells");
}

// Components against a flood fill of an (x, y, theta) grid, theta periodic:
// the grid's component count, then for every pair of its components (a
// component with itself included) queries between random cells of them: a
// certified path inside one (certified again as executed, wound across the
// seam by the planner), "no path" across.
void expectComponentsOfFloodFill(const std::shared_ptr<const constraints::Constraints>& P, const std::string& what,
                                 int n, int components, int queriesPerPair, unsigned seed) {
  const Grid g = floodFill(*P, {-2.0, -2.0, -M_PI}, {2.0, 2.0, M_PI}, n, {false, false, true});
  ASSERT_EQ(g.components, components);
  const RoadmapHandle h = handleFor(P, "cells");
  ASSERT_TRUE(h.cells);
  EXPECT_EQ(h.cells->box().size(), 3u);
  collision::PathChecker checker(P);
  CellQueryOptions qo;
  qo.maxSeconds = 60;
  qo.maxRefineCells = 2000000;
  // The cells' own answer first, then the planner's.
  expectPlansFollowFloodFill(P, h, g, what, queriesPerPair, seed, PlanOptions{},
                             [&](const std::vector<double>& s, const std::vector<double>& t, bool same) {
                               const CellQueryResult r = h.cells->query(s, t, checker, qo, h.cellWorkspace.get());
                               if (!same) {
                                 EXPECT_EQ(r.status, CellQueryStatus::ProvenNoPath) << r.reason;
                                 return;
                               }
                               ASSERT_EQ(r.status, CellQueryStatus::PathFound) << r.reason;
                               EXPECT_EQ(r.path.front(), s);
                               EXPECT_EQ(r.path.back(), t);
                             });
}

// The closed room: the room and the outside, resolved by a 0.1 m grid.
TEST(Se2Cells, ClosedRoomMatchesFloodFill) {
  expectComponentsOfFloodFill(se2(kRoomScene, "room"), "room", 40, 2, 2, 3);
}

// The bench's maze and bug trap (config/scenes/bench): the corridors or the
// trap with the world round them, and the sealed room. Their gaps are either
// closed or wider than the pentagon, so grids from 40 to 240 cells a side
// all find these two components.
TEST(Se2Cells, BenchMazeMatchesFloodFill) {
  expectComponentsOfFloodFill(loadProblem("se2_polygon.urdf", "bench/se2_maze.yaml"), "maze", 64, 2, 3, 5);
}

TEST(Se2Cells, BenchBugTrapMatchesFloodFill) {
  expectComponentsOfFloodFill(loadProblem("se2_polygon.urdf", "bench/se2_bugtrap.yaml"), "bug trap", 64, 2, 3, 7);
}

// theta from 3.0 to -3.0 round the wall's end: the short way turns through
// pi (0.28 rad), the joint values run on past pi, and the trajectory ends at
// the goal's pose, -3.0 + 2 pi (turning on to -3.0 itself would hit the post).
TEST(Se2Cells, PathsTurnTheShortWayAcrossTheSeam) {
  const auto P = se2(kWallPostScene, "wall_post");
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  opt.planner = "roadmap";  // resolves to the cells of the chart
  const RoadmapHandle h = obtainRoadmap(P, opt);
  ASSERT_TRUE(h.cells);
  collision::PathChecker checker(P);
  const std::vector<double> start{-1.0, 0.0, 3.0}, goal{1.0, 0.0, -3.0};
  EXPECT_TRUE(checker.checkJointValues(start, goal, collision::Interpolation::JointLinear).colliding);
  const std::vector<double> wound{goal[0], goal[1], goal[2] + 2 * M_PI};
  EXPECT_TRUE(checker.checkJointValues(wound, goal, collision::Interpolation::JointLinear).colliding)
      << "the full turn at the goal must hit the post";
  PlanOptions po;
  po.cellQuery.maxSeconds = 10;
  po.cellQuery.maxRefineCells = 400000;
  const PlanResult r = plan(*P, h, checker, start, goal, po);
  ASSERT_EQ(r.status, PlanStatus::Success) << r.message;
  EXPECT_TRUE(r.certified);
  ASSERT_GE(r.waypoints.size(), 3u);
  expectExecutedSegmentsFree(checker, r.waypoints, "wall");
  EXPECT_EQ(r.waypoints.front(), start);
  EXPECT_NEAR(angleOf(r.waypoints.back()), -3.0 + 2 * M_PI, 1e-12);
  EXPECT_EQ(r.waypoints.back()[0], goal[0]);
  EXPECT_EQ(r.waypoints.back()[1], goal[1]);
  double turned = 0.0;
  for (size_t i = 0; i + 1 < r.waypoints.size(); ++i)
    turned += std::fabs(angleOf(r.waypoints[i + 1]) - angleOf(r.waypoints[i]));
  EXPECT_LT(turned, 2.0) << "the long way round is 6 rad";
  // The same configuration: the goal's pose.
  const auto a = P->space().toCoordinates(r.waypoints.back()), b = P->space().toCoordinates(goal);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12);
}

TEST(Se2Cells, WallThroughTheWorkspaceIsProvenToSeparate) {
  const auto P = se2(kCutScene, "cut");
  const auto set = cellSet(P);
  const auto* chart = dynamic_cast<const constraints::ChartedSet*>(set.get());
  ASSERT_NE(chart, nullptr);
  const std::vector<double> start{-1.0, 0.5, 3.0}, goal{1.0, -0.5, -3.0};
  // The separating slice in the chart's coordinates: x = c, never the angle.
  const auto cut = findSeparatingSlice(*set, chart->fromBase(P->space().toCoordinates(start)),
                                       chart->fromBase(P->space().toCoordinates(goal)));
  ASSERT_TRUE(cut.has_value());
  EXPECT_EQ(cut->axis, 0);
  RoadmapServiceOptions opt;
  opt.cacheDir.clear();
  opt.planner = "cells";
  const RoadmapHandle h = obtainRoadmap(P, opt);
  collision::PathChecker checker(P);
  const PlanResult r = plan(*P, h, checker, start, goal, PlanOptions{});
  EXPECT_EQ(r.status, PlanStatus::NoPathExists) << r.message;
  EXPECT_TRUE(r.certified);
}

// A periodic axis is never cut: going round through the seam passes any slice.
class PeriodicBand final : public constraints::MinMaxSet {
public:
  explicit PeriodicBand(bool periodic) : periodic_(periodic) {}
  int dimension() const override { return 2; }
  const std::vector<Interval>& box() const override { return box_; }
  int numGroups() const override { return 1; }
  int numLeaves(int) const override { return 1; }
  // Blocked where |x0 - 0.5| < 0.1, whatever x1.
  double value(int, int, const double* x) const override { return std::fabs(x[0] - 0.5) - 0.1; }
  void gradient(int, int, const double* x, double* g) const override {
    g[0] = x[0] >= 0.5 ? 1.0 : -1.0;
    g[1] = 0.0;
  }
  void hessian(int, int, const double*, double* h) const override { std::fill(h, h + 4, 0.0); }
  Interval bound(int, int, const Interval* b) const override { return algebra::abs(b[0] - 0.5) - 0.1; }
  void gradientBound(int, int, const Interval*, Interval* g) const override {
    g[0] = Interval(-1.0, 1.0);
    g[1] = Interval(0.0);
  }
  bool periodic(int axis) const override { return periodic_ && axis == 0; }

private:
  bool periodic_;
  std::vector<Interval> box_{Interval(0.0, 1.0), Interval(0.0, 1.0)};
};

TEST(SeparatingSlice, NeverCutsAPeriodicAxis) {
  const std::vector<double> a{0.2, 0.5}, b{0.8, 0.5};
  EXPECT_TRUE(findSeparatingSlice(PeriodicBand(false), a, b).has_value());
  EXPECT_FALSE(findSeparatingSlice(PeriodicBand(true), a, b).has_value());
}

} // namespace
} // namespace canny::planner

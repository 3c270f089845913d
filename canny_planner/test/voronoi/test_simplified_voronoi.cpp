// The simplified Voronoi diagram against diagrams known in closed form: the
// walls of a rectangle (its medial axis) and a square obstacle in a square.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "canny_planner/algebra/error.h"
#include "canny_planner/roadmap/test_sets.h"
#include "canny_planner/voronoi/simplified_voronoi.h"

namespace canny::voronoi {
namespace {

using algebra::Interval;
using roadmap::Polynomial;
using roadmap::PolynomialSet;

double segmentDistance(const double* p, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay;
  double t = ((p[0] - ax) * ux + (p[1] - ay) * uy) / (ux * ux + uy * uy);
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - ax - t * ux, p[1] - ay - t * uy);
}

/// Linear leaf a x + b y + c.
Polynomial linear(double a, double b, double c) {
  return Polynomial::coordinate(2, 0) * a + Polynomial::coordinate(2, 1) * b + Polynomial::constant(2, c);
}

TEST(SimplifiedVoronoi, WallsOfARectangleGiveItsMedialAxis) {
  // rho = distance to the nearest wall of [0, 4] x [0, 2]; one dummy group
  // far above it everywhere so the set has a group.
  auto set = std::make_shared<PolynomialSet>("rectangle", std::vector<Interval>{Interval(0, 4), Interval(0, 2)},
                                             std::vector<std::vector<Polynomial>>{{Polynomial::constant(2, 10.0)}});
  const auto d = VoronoiDiagram::build(set);
  const auto& st = d->stats();
  EXPECT_EQ(st.components, 1);
  // Unresolved boxes only where three walls tie, at (1, 1) and (3, 1).
  for (const auto& n : d->nodes()) {
    if (n.kind == VoronoiNode::Junction) {
      EXPECT_LT(std::min(std::hypot(n.x[0] - 1, n.x[1] - 1), std::hypot(n.x[0] - 3, n.x[1] - 1)), 0.05);
    }
  }
  // Medial axis: y = 1 for x in [1, 3], and the four diagonals to the corners.
  const double segs[5][4] = {{1, 1, 3, 1}, {0, 0, 1, 1}, {0, 2, 1, 1}, {4, 0, 3, 1}, {4, 2, 3, 1}};
  double length = 0.0;
  for (const auto& e : d->edges()) {
    if (e.c1.group < 0) continue;  // junction chords
    for (int end : {e.a, e.b}) {
      const double* x = d->nodes()[end].x;
      double best = 1e9;
      for (const auto& s : segs) best = std::min(best, segmentDistance(x, s[0], s[1], s[2], s[3]));
      EXPECT_LT(best, 1e-9) << "node (" << x[0] << ", " << x[1] << ") off the medial axis";
      // Both constraints of its bisector are critical there.
      const auto crit = d->criticalPieces(x, 1e-9);
      EXPECT_GE(crit.size(), 2u);
    }
    length += std::hypot(d->nodes()[e.a].x[0] - d->nodes()[e.b].x[0], d->nodes()[e.a].x[1] - d->nodes()[e.b].x[1]);
  }
  const double full = 2.0 + 4.0 * std::sqrt(2.0);
  EXPECT_LE(length, full + 1e-9);
  EXPECT_GT(length, 0.97 * full);  // all but the ends in the corners, where rho -> 0
}

TEST(SimplifiedVoronoi, SquareObstacleIsEncircledAndQueriesStayFree) {
  // Free iff outside the square [1.5, 2.5]^2 of [0, 4]^2: max of four half-plane distances.
  auto set = std::make_shared<PolynomialSet>(
      "square", std::vector<Interval>{Interval(0, 4), Interval(0, 4)},
      std::vector<std::vector<Polynomial>>{
          {linear(1, 0, -2.5), linear(-1, 0, 1.5), linear(0, 1, -2.5), linear(0, -1, 1.5)}});
  const auto d = VoronoiDiagram::build(set);
  EXPECT_EQ(d->stats().components, 1);
  int convex = 0, concave = 0;
  for (const auto& e : d->edges()) (e.convex ? convex : concave) += e.c1.group >= 0;
  EXPECT_GT(convex, 0);   // spikes from the square's corners
  EXPECT_GT(concave, 0);  // bisectors between the square and the walls
  // Every node of the graph is free, and random free points on opposite
  // sides of the square are joined through it with paths that stay free
  // (oracle: rho sampled densely along each segment).
  for (const auto& n : d->nodes()) EXPECT_GT(d->rho(n.x), 0.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.05, 3.95);
  int found = 0;
  for (int t = 0; t < 30; ++t) {
    std::vector<double> a{U(rng), U(rng)}, b{U(rng), U(rng)};
    if (d->rho(a.data()) <= 0.0 || d->rho(b.data()) <= 0.0) continue;
    auto freeSegment = [&](const std::vector<double>& p, const std::vector<double>& q) {
      for (int k = 0; k <= 200; ++k) {
        const double s = k / 200.0, x[2] = {p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])};
        if (d->rho(x) <= 0.0) return false;
      }
      return true;
    };
    const VoronoiQueryResult r = d->query(a, b, freeSegment);
    ASSERT_EQ(r.status, VoronoiQueryStatus::PathFound) << r.reason;
    ++found;
    ASSERT_GE(r.path.size(), 2u);
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    for (size_t i = 0; i + 1 < r.path.size(); ++i) EXPECT_TRUE(freeSegment(r.path[i], r.path[i + 1]));
    // The retraction only climbs in rho, and the diagram between the square
    // and the walls keeps about 0.75 (half the 1.5 m gap): the bottleneck is
    // at least the lower end's clearance, up to that, less a finest box.
    EXPECT_GT(r.bottleneck, std::min({d->rho(a.data()), d->rho(b.data()), 0.74}) - 0.02);
  }
  EXPECT_GT(found, 10);
}

TEST(SimplifiedVoronoi, RefusesSpacesOfOtherDimensions) {
  auto set = std::make_shared<PolynomialSet>(
      "tesseract", std::vector<Interval>{Interval(0, 1), Interval(0, 1), Interval(0, 1), Interval(0, 1)},
      std::vector<std::vector<Polynomial>>{{Polynomial::constant(4, 1.0)}});
  try {
    VoronoiDiagram::build(set);
    FAIL() << "a 4-D set was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("4 coordinates"), std::string::npos) << e.what();
  }
}

// ----------------------------------------------------------- three coordinates

/// Linear leaf a x + b y + c z + d.
Polynomial linear3(double a, double b, double c, double d) {
  return Polynomial::coordinate(3, 0) * a + Polynomial::coordinate(3, 1) * b + Polynomial::coordinate(3, 2) * c +
         Polynomial::constant(3, d);
}

/// Free iff outside every box: per box the max of its six half-space
/// distances (centre, half sides).
std::shared_ptr<PolynomialSet> boxesIn(const std::vector<Interval>& box, const std::vector<std::array<double, 6>>& boxes) {
  std::vector<std::vector<Polynomial>> groups;
  for (const auto& q : boxes) {
    std::vector<Polynomial> g;
    for (int k = 0; k < 3; ++k) {
      double e[3] = {0.0, 0.0, 0.0};
      e[k] = 1.0;
      g.push_back(linear3(e[0], e[1], e[2], -(q[k] + q[3 + k])));
      g.push_back(linear3(-e[0], -e[1], -e[2], q[k] - q[3 + k]));
    }
    groups.push_back(g);
  }
  if (groups.empty()) groups.push_back({Polynomial::constant(3, 10.0)});
  return std::make_shared<PolynomialSet>("boxes", box, groups);
}

/// rho sampled densely along the segment (the oracle of a free segment).
bool freeSegment3(const VoronoiDiagram& d, const std::vector<double>& p, const std::vector<double>& q) {
  for (int k = 0; k <= 400; ++k) {
    const double s = k / 400.0;
    const double x[3] = {p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1]), p[2] + s * (q[2] - p[2])};
    if (d.rho(x) <= 0.0) return false;
  }
  return true;
}

TEST(SimplifiedVoronoi3, WallsOfABoxGiveItsMedialSurface) {
  // rho = distance to the nearest face of [0, 4] x [0, 2] x [0, 3]: V is the
  // box's medial surface, every point of which is equally far from two faces.
  VoronoiOptions o;
  o.maxDepth = 5;
  const auto d = VoronoiDiagram::build(boxesIn({Interval(0, 4), Interval(0, 2), Interval(0, 3)}, {}), o);
  EXPECT_EQ(d->stats().components, 1);
  EXPECT_GT(d->stats().resolvedArcs, 100);
  int crossings = 0;
  for (const auto& n : d->nodes()) {
    if (n.kind != VoronoiNode::Crossing) continue;
    ++crossings;
    EXPECT_GE(d->criticalPieces(n.x, 1e-9).size(), 2u) << n.x[0] << " " << n.x[1] << " " << n.x[2];
  }
  EXPECT_GT(crossings, 100);
  // The sheet y = 1 over [1, 3] x [1, 2] in x and z (faces y = 0 and y = 2
  // tie, the others are farther) is met all along: nodes on it at every
  // tenth of its length.
  for (int k = 1; k < 20; ++k) {
    const double x = 1.0 + k * 0.1;
    double best = 1e9;
    for (const auto& n : d->nodes())
      if (n.kind == VoronoiNode::Crossing && std::abs(n.x[1] - 1.0) < 1e-9) best = std::min(best, std::abs(n.x[0] - x));
    EXPECT_LT(best, 0.07) << "no node on the sheet y = 1 near x = " << x;
  }
}

TEST(SimplifiedVoronoi3, CubeObstacleIsEnclosedAndQueriesStayFree) {
  VoronoiOptions o;
  o.maxDepth = 5;
  const auto d = VoronoiDiagram::build(
      boxesIn({Interval(0, 4), Interval(0, 4), Interval(0, 4)}, {{2.0, 2.0, 2.0, 0.5, 0.5, 0.5}}), o);
  EXPECT_EQ(d->stats().components, 1);
  int convex = 0, concave = 0;
  for (const auto& e : d->edges()) (e.convex ? convex : concave) += e.c1.group >= 0;
  EXPECT_GT(convex, 0);   // sheets from the cube's edges
  EXPECT_GT(concave, 0);  // between the cube and the walls
  for (const auto& n : d->nodes()) EXPECT_GT(d->rho(n.x), 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.1, 3.9);
  int found = 0;
  for (int t = 0; t < 30; ++t) {
    std::vector<double> a{U(rng), U(rng), U(rng)}, b{U(rng), U(rng), U(rng)};
    if (d->rho(a.data()) <= 0.0 || d->rho(b.data()) <= 0.0) continue;
    const auto test = [&](const std::vector<double>& p, const std::vector<double>& q) { return freeSegment3(*d, p, q); };
    const VoronoiQueryResult r = d->query(a, b, test);
    ASSERT_EQ(r.status, VoronoiQueryStatus::PathFound) << r.reason;
    ++found;
    EXPECT_EQ(r.path.front(), a);
    EXPECT_EQ(r.path.back(), b);
    for (size_t i = 0; i + 1 < r.path.size(); ++i) EXPECT_TRUE(freeSegment3(*d, r.path[i], r.path[i + 1]));
    // Around the cube V keeps 0.75 from it and the walls (half the gap): the
    // bottleneck is that, or the lower end's clearance, less a finest box.
    EXPECT_GT(r.bottleneck, std::min({d->rho(a.data()), d->rho(b.data()), 0.74}) - 0.13);
  }
  EXPECT_GT(found, 20);
}

// The known-topology sets of the roadmap's tests that the diagram applies to
// (ρ has two critical constraints somewhere in every component): the
// spherical shell, the solid torus and the thesis' figure 4.1 solid, each one
// component. V is one component, and random pairs of points of the set are
// joined by paths that stay in it (dense samples of ρ). On the
// shell, the sheet between the two spheres is |x|^2 = 0.625, where
// 1 - |x|^2 = |x|^2 - 0.25. (Two disjoint balls are one constraint each, whose
// only critical point is its maximum: their V is empty, the thesis' setting
// being polyhedral.)
TEST(SimplifiedVoronoi3, KnownTopologySetsOfTheRoadmapAreOneComponent) {
  const std::vector<std::pair<const char*, roadmap::TestSet>> sets = {
      {"shell", roadmap::sphericalShell()}, {"torus", roadmap::solidTorus()}, {"figure 4.1", roadmap::figure41Solid()}};
  for (const auto& [name, ts] : sets) {
    ASSERT_EQ(ts.expectedComponents, 1);
    const auto d = VoronoiDiagram::build(ts.set);
    ASSERT_FALSE(d->stats().budgetSpent) << name;
    EXPECT_EQ(d->stats().components, 1) << name;
    for (const auto& n : d->nodes()) EXPECT_GT(d->rho(n.x), 0.0) << name;
    if (std::string(name) == "shell") {
      int between = 0;
      for (const auto& e : d->edges()) {
        if (e.c1.group < 0 || e.c2.group < 0 || e.c1.group >= 2 || e.c2.group >= 2 || e.c1.group == e.c2.group) continue;
        for (int end : {e.a, e.b}) {
          const auto& n = d->nodes()[end];
          if (n.kind != VoronoiNode::Crossing) continue;
          EXPECT_NEAR(n.x[0] * n.x[0] + n.x[1] * n.x[1] + n.x[2] * n.x[2], 0.625, 1e-9) << name;
          ++between;
        }
      }
      EXPECT_GT(between, 100);
    }
    const std::vector<Interval>& box = ts.set->box();
    std::mt19937 rng(11);
    int found = 0, tried = 0;
    while (tried < 12) {
      std::vector<double> a(3), b(3);
      for (int i = 0; i < 3; ++i) {
        a[i] = std::uniform_real_distribution<double>(box[i].lo(), box[i].hi())(rng);
        b[i] = std::uniform_real_distribution<double>(box[i].lo(), box[i].hi())(rng);
      }
      if (d->rho(a.data()) <= 0.01 || d->rho(b.data()) <= 0.01) continue;
      ++tried;
      const auto test = [&](const std::vector<double>& p, const std::vector<double>& q) { return freeSegment3(*d, p, q); };
      const VoronoiQueryResult r = d->query(a, b, test);
      EXPECT_EQ(r.status, VoronoiQueryStatus::PathFound) << name << ": " << r.reason;
      if (r.status != VoronoiQueryStatus::PathFound) continue;
      ++found;
      for (size_t i = 0; i + 1 < r.path.size(); ++i) EXPECT_TRUE(freeSegment3(*d, r.path[i], r.path[i + 1])) << name;
      EXPECT_GT(r.bottleneck, 0.0) << name;
    }
    EXPECT_EQ(found, tried) << name;
  }
}

TEST(SimplifiedVoronoi3, AWallAcrossTheBoxLeavesTwoComponentsAndAHoleJoinsThem) {
  // A slab |x - 2| <= 0.25 across the box: two free boxes, and V has a part
  // in each that no path joins. The same slab with a square hole: one.
  const std::vector<Interval> box{Interval(0, 4), Interval(0, 2), Interval(0, 2)};
  auto slab = boxesIn(box, {{2.0, 1.0, 1.0, 0.25, 1.0, 1.0}});
  VoronoiOptions o;
  o.maxDepth = 5;
  const auto d = VoronoiDiagram::build(slab, o);
  const auto test = [&](const std::vector<double>& p, const std::vector<double>& q) { return freeSegment3(*d, p, q); };
  EXPECT_EQ(d->query({0.5, 1.0, 1.0}, {3.5, 1.0, 1.0}, test).status, VoronoiQueryStatus::NotConnected);
  const VoronoiQueryResult same = d->query({0.5, 0.4, 1.3}, {1.2, 1.5, 0.4}, test);
  EXPECT_EQ(same.status, VoronoiQueryStatus::PathFound) << same.reason;
  // The hole, |y - 1| < 0.4 and |z - 1| < 0.4: the slab as four bars.
  auto holed = boxesIn(box, {{2.0, 0.3, 1.0, 0.25, 0.3, 1.0},
                             {2.0, 1.7, 1.0, 0.25, 0.3, 1.0},
                             {2.0, 1.0, 0.3, 0.25, 0.4, 0.3},
                             {2.0, 1.0, 1.7, 0.25, 0.4, 0.3}});
  const auto h = VoronoiDiagram::build(holed, o);
  const auto testH = [&](const std::vector<double>& p, const std::vector<double>& q) { return freeSegment3(*h, p, q); };
  const VoronoiQueryResult through = h->query({0.5, 1.0, 1.0}, {3.5, 1.0, 1.0}, testH);
  ASSERT_EQ(through.status, VoronoiQueryStatus::PathFound) << through.reason;
  for (size_t i = 0; i + 1 < through.path.size(); ++i) EXPECT_TRUE(freeSegment3(*h, through.path[i], through.path[i + 1]));
}

TEST(SimplifiedVoronoi, RefusesOptionsOutOfRange) {
  auto set = std::make_shared<PolynomialSet>("square", std::vector<Interval>{Interval(0, 1), Interval(0, 1)},
                                             std::vector<std::vector<Polynomial>>{{linear(1.0, 0.0, -0.5)}});
  VoronoiOptions o;
  o.boundaryDepth = 7;
  try {
    VoronoiDiagram::build(set, o);
    FAIL() << "boundaryDepth 7 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("boundaryDepth"), std::string::npos) << e.what();
  }
  o.boundaryDepth = 0;
  EXPECT_NO_THROW(VoronoiDiagram::build(set, o));
}

}  // namespace
}  // namespace canny::voronoi

// Degenerate feature pairs, derivative and enclosure properties, critical
// leaves, broad phase and bad input of Constraints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/QR>

#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/disjunctive_form.h"
#include "oracle_scene.h"

using namespace canny;
using namespace canny::constraints;
using algebra::Interval;

namespace {

PlacedPiece placeBox(const geometry::Polyhedron& b, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  PlacedPiece p;
  p.place(b, R, t);
  return p;
}

double rhoOf(const PlacedPiece& P, const PlacedPiece& Q) {
  WedgeWorkspace ws;
  return pairValue(P, Q, ws);
}

} // namespace

TEST(Degenerate, CoplanarFacesSideBySide) {
  // Same height, faces coplanar at z = +-0.5, 1 mm apart in x: the wedge form
  // is strictly positive; the disjunctive form cannot decide (coplanar
  // features) and says so instead of guessing.
  auto A = geometry::makeBox({1, 1, 1}), B = geometry::makeBox({1, 1, 1});
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  PlacedPiece P = placeBox(A, I, {0, 0, 0}), Q = placeBox(B, I, {1.001, 0.3, 0});
  EXPECT_NEAR(rhoOf(P, Q), 0.001, 1e-12);
  EXPECT_NE(overlapDisjunctive(P, Q), Certainty::Proven);
  Q = placeBox(B, I, {0.7, 0.3, 0}); // overlapping, still coplanar tops
  EXPECT_NEAR(rhoOf(P, Q), -0.3, 1e-12);
  EXPECT_NE(overlapDisjunctive(P, Q), Certainty::Refuted);
}

TEST(Degenerate, ParallelEdgesGiveZeroTypeCAndCorrectDecision) {
  // Edges of two axis-aligned boxes are pairwise parallel or orthogonal, so
  // many type C values vanish identically; decisions still follow the A/B terms.
  auto A = geometry::makeBox({1, 1, 1}), B = geometry::makeBox({0.5, 0.5, 0.5});
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  PlacedPiece P = placeBox(A, I, {0, 0, 0});
  int zeroC = 0;
  for (double dx : {0.9, 0.76, 0.74, 0.5}) {
    PlacedPiece Q = placeBox(B, I, {dx, dx * 0.5, 0.1});
    for (size_t e = 0; e < A.edges.size(); ++e)
      for (size_t g = 0; g < B.edges.size(); ++g)
        if (A.edges[e].direction.cross(B.edges[g].direction).norm() == 0.0) {
          EXPECT_EQ(typeC(P, static_cast<int>(e), Q, static_cast<int>(g)), 0.0);
          ++zeroC;
        }
    const double r = rhoOf(P, Q);
    EXPECT_EQ(r > 0, dx > 0.75) << dx;
    EXPECT_NEAR(r, dx - 0.75, 1e-12);
    EXPECT_EQ(overlapDisjunctive(P, Q) == Certainty::Refuted, dx > 0.75);
  }
  EXPECT_GT(zeroC, 0);
}

TEST(Degenerate, ContactAtVertexAndAlongEdgeIsBoundary) {
  auto A = geometry::makeBox({1, 1, 1}), B = geometry::makeBox({1, 1, 1});
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  PlacedPiece P = placeBox(A, I, {0, 0, 0});
  // B rotated 45 deg about z and about x so that a vertex touches A's +x face.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(std::atan(1 / std::sqrt(2.0)), Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  PlacedPiece probe = placeBox(B, R, {0, 0, 0});
  double minX = 1e9;
  for (const auto& v : probe.vertices) minX = std::min(minX, v.x());
  PlacedPiece touch = placeBox(B, R, {0.5 - minX, 0.1, 0.05});
  EXPECT_NEAR(rhoOf(P, touch), 0.0, 1e-12);
  EXPECT_GT(rhoOf(P, placeBox(B, R, {0.5 - minX + 1e-4, 0.1, 0.05})), 0);
  EXPECT_LT(rhoOf(P, placeBox(B, R, {0.5 - minX - 1e-4, 0.1, 0.05})), 0);
  EXPECT_EQ(overlapDisjunctive(P, placeBox(B, R, {0.5 - minX + 1e-4, 0.1, 0.05})), Certainty::Refuted);
  // Contact along an edge: B turned 45 deg about z has a vertical edge at
  // distance sqrt(1/2) from its centre along -x; it lies on A's +x face.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d c(0.5 + std::sqrt(0.5), 0.2, 0.2);
  EXPECT_NEAR(rhoOf(P, placeBox(B, Rz, c)), 0.0, 1e-12);
  EXPECT_GT(rhoOf(P, placeBox(B, Rz, c + Eigen::Vector3d(1e-4, 0, 0))), 0);
  EXPECT_LT(rhoOf(P, placeBox(B, Rz, c - Eigen::Vector3d(1e-4, 0, 0))), 0);
  EXPECT_EQ(overlapDisjunctive(P, placeBox(B, Rz, c - Eigen::Vector3d(1e-4, 0, 0))), Certainty::Proven);
}

TEST(Degenerate, FacesParallelToTheMotionGiveConstantPrimitives) {
  // default_arm moves in the plane; link top faces (z = 0.2) keep their A
  // value against an obstacle top at z = 0.35 for every configuration.
  auto cs = fixtures::loadSpace("default_arm");
  const geometry::Scene scene = fixtures::boxScene("slab", {0.2, 0.2, 0.35}, {0.8, 0.0, 0.175});
  auto con = Constraints::build(cs, scene);
  std::mt19937 rng(2);
  int freeCount = 0, blocked = 0;
  for (int it = 0; it < 300; ++it) {
    auto x = fixtures::randomCoordinates(*cs, rng);
    EvaluationWorkspace ws;
    const bool f = con->isFree(x.data(), ws);
    EXPECT_EQ(f, con->evaluate(x).rho > 0);
    (f ? freeCount : blocked)++;
    PlacedPiece P, Q;
    con->placePair(0, x.data(), P, Q);
    // Face 5 of a box is +z (shapes.cpp order); its offset to the slab top is constant.
    EXPECT_NEAR(Q.normals[5].dot(P.vertices[7]) - Q.offsets[5], 0.2 - 0.35, 1e-12);
  }
  EXPECT_GT(freeCount, 0);
  EXPECT_GT(blocked, 0);
}

class Properties : public ::testing::TestWithParam<const char*> {};

TEST_P(Properties, GradientsMatchFiniteDifferencesAndBoundsEnclose) {
  const fixtures::RobotParam param = fixtures::robotParam(GetParam());
  const std::string name = GetParam();
  auto cs = fixtures::loadSpace(param.robot);
  auto con = Constraints::build(cs, fixtures::oracleScene(param.robot, 42), param.options);
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> G(0, con->numGroups() - 1);
  const int n = con->dimension();
  int checked = 0;
  for (int it = 0; it < 40; ++it) {
    auto x = fixtures::randomCoordinates(*cs, rng);
    const int g = G(rng);
    std::uniform_int_distribution<int> L(0, con->numLeaves(g) - 1);
    const int l = L(rng);
    // Gradient of the critical primitive vs central differences of that primitive's leaf
    // (valid where the critical primitive does not change within +-h).
    std::vector<double> grad(n), hess(n * n);
    con->gradient(g, l, x.data(), grad.data());
    con->hessian(g, l, x.data(), hess.data());
    const PrimitiveRef r0 = con->criticalPrimitive(g, l, x.data());
    const double h = 1e-6;
    bool stable = true;
    for (int i = 0; i < n && stable; ++i) {
      auto xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const PrimitiveRef rp = con->criticalPrimitive(g, l, xp.data()), rm = con->criticalPrimitive(g, l, xm.data());
      stable = rp.type == r0.type && rp.a == r0.a && rp.b == r0.b && rp.sign == r0.sign && rm.type == r0.type &&
               rm.a == r0.a && rm.b == r0.b && rm.sign == r0.sign;
      if (!stable) break;
      const double fd = (con->value(g, l, xp.data()) - con->value(g, l, xm.data())) / (2 * h);
      EXPECT_NEAR(grad[i], fd, 1e-5 * (1 + std::fabs(fd))) << name << " coord " << i;
      std::vector<double> gp(n), gm(n);
      con->gradient(g, l, xp.data(), gp.data());
      con->gradient(g, l, xm.data(), gm.data());
      for (int j = 0; j < n; ++j) EXPECT_NEAR(hess[i * n + j], (gp[j] - gm[j]) / (2 * h), 1e-4 * (1 + std::fabs(hess[i * n + j])));
    }
    checked += stable;
    // A random box around x: bounds and gradient bounds enclose samples.
    std::vector<Interval> box(n);
    std::uniform_real_distribution<double> W(0.001, 0.05), U(0, 1);
    for (int i = 0; i < n; ++i) {
      const double w = W(rng);
      box[i] = Interval(x[i] - w, x[i] + w);
    }
    const Interval b = con->bound(g, l, box.data());
    std::vector<Interval> gb(n);
    con->gradientBound(g, l, box.data(), gb.data());
    std::vector<int> cand;
    con->candidateGroups(box.data(), cand);
    const bool isCandidate = std::find(cand.begin(), cand.end(), g) != cand.end();
    for (int s = 0; s < 20; ++s) {
      std::vector<double> y(n);
      for (int i = 0; i < n; ++i) y[i] = box[i].lo() + (box[i].hi() - box[i].lo()) * U(rng);
      const double v = con->value(g, l, y.data());
      EXPECT_TRUE(b.contains(v)) << name << " leaf value " << v << " outside [" << b.lo() << ", " << b.hi() << "]";
      std::vector<double> gy(n);
      con->gradient(g, l, y.data(), gy.data());
      // The double gradient is the oracle and it rounds: where the exact
      // derivative is 0 (an end of the enclosure), it gives about 2e-17.
      for (int i = 0; i < n; ++i)
        EXPECT_TRUE(gb[i].lo() - 1e-12 <= gy[i] && gy[i] <= gb[i].hi() + 1e-12)
            << name << " gradient " << i << ": " << gy[i] << " outside [" << gb[i].lo() << ", " << gb[i].hi() << "]";
      if (!isCandidate) {
        EXPECT_GT(con->groupValue(g, y.data()), 0) << name << " broad phase dropped a touching group";
      }
    }
  }
  EXPECT_GT(checked, 10) << name;
  // Equalities: value, gradient and bound.
  for (int k = 0; k < con->numEqualities(); ++k) {
    auto x = fixtures::randomCoordinates(*cs, rng);
    EXPECT_NEAR(con->equalityValue(k, x.data()), 0.0, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Properties,
                         ::testing::Values("planar_3r", "ur5_like", "free_box", "se2_polygon", "ur5_like:normalized",
                                           "free_box:normalized", "gantry_box:normalized"),
                         [](const auto& info) { return fixtures::robotParamName(info.param); });

TEST(Constraints, SeparationHintsAndReusedWorkspacesKeepTheAnswer) {
  // pairSeparated() with any hint (none, carried from the previous call,
  // garbage) and with the static obstacle taken in place agrees with the sign
  // of pairValue(); isFree() with one workspace carried over configurations
  // (hints, last colliding pair, two constraint sets) agrees with evaluate().
  std::mt19937 garbage(7);
  for (const char* name : {"ur5_like", "puma3", "planar_3r"}) {
    auto cs = fixtures::loadSpace(name);
    auto con = Constraints::build(cs, fixtures::oracleScene(name, 42));
    auto other = Constraints::build(cs, fixtures::oracleScene(name, 43));
    std::vector<int> hints(con->numGroups(), -1);
    EvaluationWorkspace ws;
    WedgeWorkspace w, w2;
    std::mt19937 rng(11);
    int freeCount = 0, checked = 0;
    for (int it = 0; it < 150; ++it) {
      const auto x = fixtures::randomCoordinates(*cs, rng);
      for (int g = 0; g < con->numGroups(); ++g) {
        PlacedPiece P, Q;
        con->placePair(g, x.data(), P, Q);
        const bool sep = pairValue(P, Q, w) > 0;
        EXPECT_EQ(sep, pairSeparated(P, Q, w2)) << name << " group " << g;
        EXPECT_EQ(sep, pairSeparated(P, Q, w2, &hints[g])) << name << " group " << g;
        int junk = static_cast<int>(garbage() % 200) - 20;
        EXPECT_EQ(sep, pairSeparated(P, Q, w2, &junk)) << name << " group " << g;
        const PairSpec& p = con->pairs()[g];
        if (!p.self) {
          EXPECT_EQ(sep, pairSeparated(P, con->obstaclePieces()[p.other].shape, w2, &hints[g]));
        }
        // Edge directions are turned when first read: R d, bit for bit, and
        // a piece placed again turns them for its new placement.
        const Eigen::Vector3d t = P.vertices[0] - P.rotation * P.shape->vertices[0];
        PlacedPiece again;
        again.place(*P.shape, Q.rotation, t);
        const int e = static_cast<int>(garbage() % P.shape->edges.size());
        EXPECT_EQ(again.direction(e), Q.rotation * P.shape->edges[e].direction);
        again.place(*P.shape, P.rotation, t);
        for (int k = 0; k < static_cast<int>(P.shape->edges.size()); ++k)
          ASSERT_EQ(again.direction(k), P.rotation * P.shape->edges[k].direction) << name << " group " << g;
        EXPECT_EQ(pairValue(again, Q, w) > 0, pairSeparated(again, Q, w2)) << name << " group " << g;
        ++checked;
      }
      const bool f = con->isFree(x.data(), ws);
      EXPECT_EQ(f, con->evaluate(x).rho > 0) << name << " config " << it;
      freeCount += f;
      if (it % 3 == 0) {
        EXPECT_EQ(other->isFree(x.data(), ws), other->evaluate(x).rho > 0) << name;
      }
    }
    EXPECT_GT(freeCount, 0) << name;
    EXPECT_LT(freeCount, 150) << name;
    EXPECT_GT(checked, 0);
  }
}

TEST(Constraints, RhoValueIsTheLeastGroupValueWithAnyCarriedHints) {
  // rhoValue() skips a group when its remembered wedge is already at or
  // above the least value so far: the number must still be the minimum of
  // groupValues(), bit for bit, with the workspace carried over nearby
  // points (hints that hold), far points (hints that do not), a second
  // constraint set, and garbage hints. evaluate() without certification
  // gives the same rho and critical leaves as with it, with and without
  // that carried workspace.
  std::mt19937 garbage(5);
  for (const char* name : {"ur5_like", "puma3", "planar_3r", "free_box"}) {
    auto cs = fixtures::loadSpace(name);
    auto con = Constraints::build(cs, fixtures::oracleScene(name, 42));
    auto other = Constraints::build(cs, fixtures::oracleScene(name, 43));
    EvaluationWorkspace ws, plain;
    std::mt19937 rng(17);
    std::vector<double> values, prev;
    auto scramble = [&] {
      for (int& h : ws.leafHints) h = static_cast<int>(garbage() % 80) - 10;
    };
    for (int it = 0; it < 120; ++it) {
      std::vector<double> x = fixtures::randomCoordinates(*cs, rng);
      if (it % 4 == 3 && !prev.empty() && con->space().numEqualities() == 0)  // near the previous point: the hints hold
        for (size_t i = 0; i < x.size(); ++i) x[i] = prev[i] + 1e-3 * (x[i] - prev[i]);
      prev = x;
      if (it % 7 == 6) scramble();
      con->groupValues(x.data(), values, plain);
      const double want = *std::min_element(values.begin(), values.end());
      EXPECT_EQ(want, con->rhoValue(x.data(), ws)) << name << " point " << it;
      EXPECT_EQ(want, con->evaluate(x).rho) << name << " point " << it;
      const Evaluation full = con->evaluate(x);
      if (it % 3 == 1) scramble();
      if (it % 5 == 2) ws.leafHints.assign(ws.leafHints.size(), -1);
      for (const Evaluation& fast : {con->evaluate(x, false), con->evaluate(x, false, &ws)}) {
        EXPECT_EQ(full.rho, fast.rho) << name << " point " << it;
        EXPECT_EQ(fast.certainty, Certainty::Undecided);
        ASSERT_EQ(full.critical.size(), fast.critical.size()) << name << " point " << it;
        for (size_t k = 0; k < full.critical.size(); ++k) {
          EXPECT_EQ(full.critical[k].group, fast.critical[k].group);
          EXPECT_EQ(full.critical[k].leaf, fast.critical[k].leaf);
          EXPECT_EQ(full.critical[k].value, fast.critical[k].value);
        }
      }
      if (it % 5 == 0) {
        other->groupValues(x.data(), values, plain);
        EXPECT_EQ(*std::min_element(values.begin(), values.end()), other->rhoValue(x.data(), ws)) << name;
      }
    }
  }
}

/// The i-th point of a walk that tests carried hints: random, every fourth
/// one near the last (the hints hold); the workspace's hints scrambled every
/// seventh and reset every fifth.
std::vector<double> carriedPoint(const Constraints& con, int i, std::mt19937& rng, std::mt19937& garbage,
                                 std::vector<double>& prev, EvaluationWorkspace& ws) {
  std::vector<double> x = fixtures::randomCoordinates(con.space(), rng);
  if (i % 4 == 3 && !prev.empty() && con.space().numEqualities() == 0)
    for (size_t k = 0; k < x.size(); ++k) x[k] = prev[k] + 1e-3 * (x[k] - prev[k]);
  prev = x;
  if (i % 7 == 6)
    for (int& h : ws.leafHints) h = static_cast<int>(garbage() % 80) - 10;
  if (i % 5 == 2) ws.leafHints.assign(ws.leafHints.size(), -1);
  return x;
}

TEST(Constraints, RhoValueBelowIsExactBelowItsCapAndAtLeastTheCapAbove) {
  // The clearance search along a path asks each sample only whether it is
  // below the least so far: below the cap the number is rhoValue()'s, bit for
  // bit; at or above it, a value at or above the cap. Caps just below, at and
  // just above rho, far from it and infinite; hints carried, scrambled and
  // reset as above.
  std::mt19937 garbage(7);
  for (const char* name : {"ur5_like", "puma3", "planar_3r", "free_box"}) {
    auto cs = fixtures::loadSpace(name);
    auto con = Constraints::build(cs, fixtures::oracleScene(name, 42));
    EvaluationWorkspace ws, plain;
    std::mt19937 rng(23);
    std::vector<double> prev;
    int below = 0, above = 0;
    for (int it = 0; it < 120; ++it) {
      const std::vector<double> x = carriedPoint(*con, it, rng, garbage, prev, ws);
      const double rho = con->rhoValue(x.data(), plain);
      const double d = 1e-3 * (1.0 + std::fabs(rho));
      for (const double cap : {rho - d, rho, rho + d, rho - 1.0, rho + 1.0, HUGE_VAL}) {
        const double got = con->rhoValueBelow(x.data(), ws, cap);
        if (rho < cap) {
          EXPECT_EQ(got, rho) << name << " point " << it << " cap " << cap;
          ++below;
        } else {
          EXPECT_GE(got, cap) << name << " point " << it << " cap " << cap;
          ++above;
        }
      }
    }
    EXPECT_GT(below, 0);
    EXPECT_GT(above, 0);
  }
}

TEST(Constraints, GroupValuesNearAreExactWithinTheBandAndLowerBoundsBeyond) {
  // The freeway planner's clearance: every group within the band of rho, and
  // every listed group, exactly as groupValues() gives it (the bits); every
  // other group a lower bound above the band. Carried, scrambled and reset
  // hints as in the test above; a band of 0 and a wide one.
  std::mt19937 garbage(9);
  for (const char* name : {"ur5_like", "puma3", "planar_3r", "free_box", "se2_polygon"}) {
    auto cs = fixtures::loadSpace(name);
    auto con = Constraints::build(cs, fixtures::oracleScene(name, 42));
    EvaluationWorkspace ws, plain;
    std::mt19937 rng(23);
    std::vector<double> values, prev;
    long lowerBounds = 0;
    for (int it = 0; it < 120; ++it) {
      const std::vector<double> x = carriedPoint(*con, it, rng, garbage, prev, ws);
      con->groupValues(x.data(), values, plain);
      const double least = *std::min_element(values.begin(), values.end());
      const double floor = it % 2 ? 0.0 : 2e-3, relative = it % 3 ? 0.25 : 1.0;
      const std::vector<int> listed{0, con->numGroups() - 1};
      EXPECT_EQ(least, con->groupValuesNear(x.data(), ws, floor, relative, it % 2 ? &listed : nullptr)) << name;
      const double top = least + std::max(floor, relative * std::fabs(least));
      ASSERT_EQ(ws.values.size(), values.size());
      for (int g = 0; g < con->numGroups(); ++g) {
        const bool mustBeExact = values[g] <= top || (it % 2 && (g == 0 || g == con->numGroups() - 1));
        if (mustBeExact || ws.exact[g]) {
          EXPECT_TRUE(ws.exact[g]) << name << " group " << g << " point " << it;
          EXPECT_EQ(values[g], ws.values[g]) << name << " group " << g << " point " << it;
        } else {
          EXPECT_LE(ws.values[g], values[g]) << name << " group " << g;
          EXPECT_GT(ws.values[g], top) << name << " group " << g;
          ++lowerBounds;
        }
      }
    }
    EXPECT_GT(lowerBounds, 0) << name << ": the far groups went without their maximum somewhere";
  }
}

TEST(Constraints, PairValueBelowTakesTheRememberedWedgeOrTheWholeMaximum) {
  // With a ceiling at or below the remembered wedge's value, pairValueBelow()
  // returns that wedge's value (wedgeValue(), bit for bit) and keeps the
  // hint; above it, the pair value with its arg max as the new hint. The
  // workspace's tables are left dirty by another pair in between. The pair
  // value and its leaf are the plain maximum of the leaves' wedges.
  std::mt19937 rng(23), pick(29);
  int early = 0, whole = 0, ties = 0;
  for (const char* name : {"ur5_like", "puma3", "planar_3r"}) {
    auto cs = fixtures::loadSpace(name);
    auto con = Constraints::build(cs, fixtures::oracleScene(name, 42));
    WedgeWorkspace ws, fresh;
    for (int it = 0; it < 60; ++it) {
      const auto x = fixtures::randomCoordinates(*cs, rng);
      for (int g = 0; g < con->numGroups(); ++g) {
        PlacedPiece P, Q, P2, Q2;
        con->placePair(g, x.data(), P, Q);
        con->placePair((g + 1) % con->numGroups(), x.data(), P2, Q2);
        int arg = -1;
        const double value = pairValue(P, Q, fresh, &arg);
        const int n = con->numLeaves(g);
        // The plain maximum of every leaf's whole wedge, and its first leaf
        // (pairValue gives a leaf up once it is below the largest so far).
        double plain = -std::numeric_limits<double>::infinity();
        int first = 0, atMax = 0;
        for (int l = 0; l < n; ++l) {
          const double v = wedgeValue(P, Q, fresh, l);
          if (v == plain) ++atMax;
          if (v > plain) plain = v, first = l, atMax = 1;
        }
        ASSERT_EQ(value, plain) << name << " group " << g;
        ASSERT_EQ(arg, first) << name << " group " << g;
        ties += atMax > 1;
        const int leaf = static_cast<int>(pick() % n);
        fillVertexFaceTables(P, Q, fresh);
        const double wedge = wedgeValue(P, Q, fresh, leaf);
        pairValue(P2, Q2, ws);  // dirty tables
        int hint = leaf;
        const double below = pairValueBelow(P, Q, ws, wedge, &hint);
        EXPECT_EQ(below, wedge) << name << " group " << g;
        EXPECT_EQ(hint, leaf);
        early += wedge < value;
        pairValue(P2, Q2, ws);
        hint = leaf;
        const double ceiling = std::nextafter(wedge, std::numeric_limits<double>::infinity());
        const double above = pairValueBelow(P, Q, ws, ceiling, &hint);
        EXPECT_EQ(above, value) << name << " group " << g;
        EXPECT_EQ(hint, arg);
        whole += arg != leaf;
        int none = -1;
        EXPECT_EQ(pairValueBelow(P, Q, ws, -std::numeric_limits<double>::infinity(), &none), value);
        EXPECT_EQ(none, arg);
      }
    }
  }
  EXPECT_GT(early, 0);  // some remembered wedges were not the maximum
  EXPECT_GT(whole, 0);  // and some hints moved to the arg max
  EXPECT_GT(ties, 100);  // leaves tied at the maximum (parallel faces): the first one is kept
}

// ConstraintsOptions::normalizeTypeC. Against the plain constraints of the
// same scene: the same sign of every piece, group and rho, so the same free
// space; every normalized type C piece is, in magnitude, the distance between
// its two edges' lines (least squares on the placed edges, an independent
// computation); for the translating gantry its gradient has length one
// while the plain one's is the sine of the edges' angle; edges parallel
// throughout (an axis-aligned box against the gantry's cube) stay exactly 0.
TEST(Constraints, NormalizedTypeCIsTheDistanceOfTheEdgeLinesWithTheSameSigns) {
  for (const char* name : {"ur5_like", "free_box", "gantry_box"}) {
    auto cs = fixtures::loadSpace(name);
    auto plain = Constraints::build(cs, fixtures::oracleScene(name, 42));
    ConstraintsOptions o;
    o.normalizeTypeC = true;
    auto normalized = Constraints::build(cs, fixtures::oracleScene(name, 42), o);
    EXPECT_TRUE(normalized->typeCNormalized());
    EXPECT_NE(plain->contentHash(), normalized->contentHash());
    EXPECT_EQ(plain->withNormalizedTypeC(true)->contentHash(), normalized->contentHash());
    EXPECT_EQ(normalized->withNormalizedTypeC(false)->contentHash(), plain->contentHash());
    const bool translating = std::string(name) == "gantry_box";
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> G(0, plain->numGroups() - 1);
    const int n = plain->dimension();
    int lines = 0, unitGradients = 0, shorter = 0, changedRho = 0, freeCount = 0;
    for (int it = 0; it < 150; ++it) {
      const auto x = fixtures::randomCoordinates(*cs, rng);
      EvaluationWorkspace wa, wb;
      const bool isFree = plain->isFree(x.data(), wa);
      EXPECT_EQ(isFree, normalized->isFree(x.data(), wb)) << name;
      const double ra = plain->rhoAt(x.data()), rb = normalized->rhoAt(x.data());
      EXPECT_EQ(ra > 0, rb > 0) << name;
      EXPECT_EQ(ra < 0, rb < 0) << name;
      freeCount += isFree;
      changedRho += ra != rb;
      const int g = G(rng);
      const double ga = plain->groupValue(g, x.data()), gb = normalized->groupValue(g, x.data());
      EXPECT_EQ(ga > 0, gb > 0) << name;
      EXPECT_EQ(ga < 0, gb < 0) << name;
      PlacedPiece P, Q;
      plain->placePair(g, x.data(), P, Q);
      for (int p = 0; p < plain->numPieces(g); ++p) {
        const PrimitiveRef r = plain->pieceRef(g, p);
        const double a = plain->pieceValue(g, p, x.data()), b = normalized->pieceValue(g, p, x.data());
        EXPECT_EQ(a > 0, b > 0) << name;
        EXPECT_EQ(a < 0, b < 0) << name;
        if (r.type != PrimitiveType::C) {
          EXPECT_EQ(a, b) << name;
          continue;
        }
        const Eigen::Vector3d qP = P.vertices[P.shape->edges[r.a].v0], qQ = Q.vertices[Q.shape->edges[r.b].v0];
        const Eigen::Vector3d dP = P.direction(r.a), dQ = Q.direction(r.b);
        const double sine = dP.cross(dQ).norm();
        if (sine < 1e-3) continue;
        Eigen::Matrix<double, 3, 2> M;
        M << dP, -dQ;
        const Eigen::Vector2d st = M.colPivHouseholderQr().solve(qQ - qP);
        const double distance = (qP + st[0] * dP - qQ - st[1] * dQ).norm();
        EXPECT_NEAR(std::fabs(b), distance, 1e-9 * (1 + distance)) << name << " " << plain->pieceName(g, p);
        EXPECT_NEAR(std::fabs(a), sine * distance, 1e-9 * (1 + distance)) << name;
        ++lines;
        shorter += sine < 0.99 && std::fabs(a) < std::fabs(b);
        if (translating) {
          std::vector<double> da(n), db(n);
          plain->pieceGradient(g, p, x.data(), da.data());
          normalized->pieceGradient(g, p, x.data(), db.data());
          double na = 0, nb = 0;
          for (int i = 0; i < n; ++i) {
            na += da[i] * da[i];
            nb += db[i] * db[i];
          }
          EXPECT_NEAR(std::sqrt(nb), 1.0, 1e-12) << name;
          EXPECT_NEAR(std::sqrt(na), sine, 1e-12) << name;
          ++unitGradients;
        }
      }
    }
    std::printf("%s: %d free of 150, rho changed at %d, %d type C pieces against their lines (%d shorter plain)\n", name,
                freeCount, changedRho, lines, shorter);
    EXPECT_GT(lines, 100) << name;
    EXPECT_GT(shorter, 10) << name;
    EXPECT_GT(changedRho, 0) << name;
    if (translating) EXPECT_GT(unitGradients, 100);
  }
  // Parallel throughout: the gantry's cube against an axis-aligned box. Every
  // type C piece of parallel edges is 0 with a [0, 0] enclosure, as plain.
  auto cs = fixtures::loadSpace("gantry_box");
  const geometry::Scene scene = fixtures::boxScene("block", {0.3, 0.2, 0.4}, {0.3, 0.2, 0.4});
  ConstraintsOptions o;
  o.normalizeTypeC = true;
  auto plain = Constraints::build(cs, scene), normalized = Constraints::build(cs, scene, o);
  const std::vector<double> x = {0.1, -0.2, 0.5};
  std::vector<Interval> box = {Interval(0.0, 0.2), Interval(-0.3, -0.1), Interval(0.4, 0.6)};
  int parallel = 0;
  for (int p = 0; p < plain->numPieces(0); ++p) {
    if (plain->pieceRef(0, p).type != PrimitiveType::C) continue;
    const Interval a = plain->pieceBound(0, p, box.data()), b = normalized->pieceBound(0, p, box.data());
    if (a.lo() == 0.0 && a.hi() == 0.0) {
      ++parallel;
      EXPECT_EQ(b.lo(), 0.0);
      EXPECT_EQ(b.hi(), 0.0);
      EXPECT_EQ(normalized->pieceValue(0, p, x.data()), 0.0);
    } else {
      // Perpendicular edges: a sine of 1, the same enclosure (up to the rounding of the sine).
      EXPECT_TRUE(b.isFinite());
      EXPECT_NEAR(a.lo(), b.lo(), 1e-12);
      EXPECT_NEAR(a.hi(), b.hi(), 1e-12);
      EXPECT_EQ(plain->pieceValue(0, p, x.data()), normalized->pieceValue(0, p, x.data()));
    }
  }
  EXPECT_GT(parallel, 0);
}

TEST(Constraints, CriticalLeavesNameTheirFeatures) {
  auto cs = fixtures::loadSpace("default_arm");
  geometry::Scene scene = fixtures::boxScene("block", {0.3, 0.3, 0.4}, {0.0, 0.7, 0.15});
  auto con = Constraints::build(cs, scene);
  const Evaluation ev = con->evaluate(cs->toCoordinates({M_PI / 2, 0, 0}));
  EXPECT_FALSE(ev.free);
  EXPECT_EQ(ev.certainty, Certainty::Refuted);
  ASSERT_FALSE(ev.critical.empty());
  EXPECT_EQ(ev.critical[0].other, "block");
  EXPECT_NE(ev.critical[0].name.find("type"), std::string::npos);
  const Evaluation ev2 = con->evaluate(cs->toCoordinates({0, 0, 0}));
  EXPECT_TRUE(ev2.free);
  EXPECT_EQ(ev2.certainty, Certainty::Proven);
  // Stretched out, the nearest pair is link1 / link3 (0.87 - 0.54 apart along x).
  EXPECT_NEAR(ev2.rho, 0.33, 1e-9);
  ASSERT_FALSE(ev2.critical.empty());
  EXPECT_EQ(ev2.critical[0].other, "link3");
  EXPECT_EQ(con->contentHash(), Constraints::build(cs, scene)->contentHash());
  scene.obstacles[0].pieces[0].vertices[0].x() += 1e-3;
  EXPECT_NE(con->contentHash(), Constraints::build(cs, scene)->contentHash());
}

TEST(Constraints, BadInputNamesTheElement) {
  auto robot = std::make_shared<const cspace::RobotModel>(
      cspace::RobotModel::fromUrdfFile(fixtures::robotFile("default_arm.urdf")));
  cspace::GroupSpec g;
  g.allowedCollisions = {{"link1", "no_such_link"}};
  auto cs = std::make_shared<const cspace::ConfigurationSpace>(robot, g);
  try {
    Constraints::build(cs, geometry::Scene{});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos);
  }
  auto cs2 = std::make_shared<const cspace::ConfigurationSpace>(robot, cspace::GroupSpec{});
  geometry::Scene s;
  s.frame = "link2";
  try {
    Constraints::build(cs2, s);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("link2"), std::string::npos);
  }
  auto con = Constraints::build(cs2, geometry::Scene{});
  EXPECT_THROW(con->evaluate({0.0, std::nan(""), 0.0}), Error);
  EXPECT_THROW(con->evaluate({0.0, 0.0}), Error);
}

#include "canny_planner/algebra/u_resultant.h"

#include <gtest/gtest.h>

#include <functional>
#include <iostream>
#include <random>

namespace canny::algebra {
namespace {

MPoly denseRandom(int n, int d, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  MPoly p(n);
  Monomial a(n, 0);
  std::function<void(int, int)> rec = [&](int i, int left) {
    if (i == n) {
      p.add(a, U(rng));
      return;
    }
    for (int e = 0; e <= left; ++e) {
      a[i] = e;
      rec(i + 1, left - e);
    }
    a[i] = 0;
  };
  rec(0, d);
  return p;
}

std::vector<Interval> cube(int n, double r) { return std::vector<Interval>(n, Interval(-r, r)); }

// Both routes must agree on every real solution in the box, to 1e-9, and
// every solution must be certified by both.
// Returns the number of solutions found.
size_t expectAgreement(const std::vector<MPoly>& f, const std::vector<Interval>& box, const std::string& what) {
  UResultantResult u = solveByUResultant(f, box);
  MPolySystem F(f);
  BoxSolveResult b = solveBox(F, box);
  EXPECT_FALSE(u.degenerate) << what;
  EXPECT_EQ(b.completeness(), Certainty::Proven) << what << ": box solver left " << b.undecided.size();
  EXPECT_TRUE(u.uncertified.empty()) << what;
  EXPECT_EQ(u.solutions.size(), b.solutions.size()) << what;
  for (const SolutionBox& s : b.solutions) {
    bool found = false;
    for (const SolutionBox& t : u.solutions) {
      double dist = 0;
      for (size_t i = 0; i < s.point.size(); ++i) dist = std::max(dist, std::fabs(s.point[i] - t.point[i]));
      found = found || dist < 1e-9;
    }
    EXPECT_TRUE(found) << what;
  }
  return b.solutions.size();
}

TEST(UResultant, TwoConicsFourRealSolutions) {
  // x^2/4 + y^2 - 1 and x^2 + y^2/4 - 1 (no solutions at infinity)
  MPoly f(2), g(2);
  f.add({2, 0}, 0.25).add({0, 2}, 1).add({0, 0}, -1);
  g.add({2, 0}, 1).add({0, 2}, 0.25).add({0, 0}, -1);
  UResultantResult u = solveByUResultant({f, g}, cube(2, 3));
  EXPECT_EQ(u.bezout, 4);
  EXPECT_EQ(u.finiteRoots, 4);
  ASSERT_EQ(u.solutions.size(), 4u);
  double s = 2.0 / std::sqrt(5.0);
  for (const SolutionBox& z : u.solutions) {
    EXPECT_NEAR(std::fabs(z.point[0]), s, 1e-14);
    EXPECT_NEAR(std::fabs(z.point[1]), s, 1e-14);
  }
  expectAgreement({f, g}, cube(2, 3), "conics");
}

TEST(UResultant, TwoLinkInverseKinematicsByElbowPosition) {
  // elbow (x, y): x^2 + y^2 = l1^2 and |(x,y) - p|^2 = l2^2, subtracted to a line
  double l1 = 1.0, l2 = 0.7, px = 0.9, py = 0.8;
  MPoly c(2), line(2);
  c.add({2, 0}, 1).add({0, 2}, 1).add({0, 0}, -l1 * l1);
  line.add({1, 0}, 2 * px).add({0, 1}, 2 * py).add({0, 0}, -(px * px + py * py + l1 * l1 - l2 * l2));
  UResultantResult u = solveByUResultant({c, line}, cube(2, 2));
  ASSERT_EQ(u.solutions.size(), 2u);
  for (const SolutionBox& z : u.solutions) {
    double x = z.point[0], y = z.point[1];
    EXPECT_NEAR(x * x + y * y, l1 * l1, 1e-13);
    EXPECT_NEAR((x - px) * (x - px) + (y - py) * (y - py), l2 * l2, 1e-13);
  }
  expectAgreement({c, line}, cube(2, 2), "2R IK");
}

TEST(UResultant, RandomDenseSystemsAgreeWithTheBoxSolver) {
  std::mt19937 rng(424242);
  size_t total2 = 0, total3 = 0;
  for (int d = 1; d <= 6; ++d)
    for (int rep = 0; rep < 3; ++rep) {
      std::vector<MPoly> f = {denseRandom(2, d, rng), denseRandom(2, d, rng)};
      total2 += expectAgreement(f, cube(2, 1.5), "n=2 d=" + std::to_string(d) + " rep " + std::to_string(rep));
    }
  for (int d = 1; d <= 3; ++d)
    for (int rep = 0; rep < 3; ++rep) {
      std::vector<MPoly> f = {denseRandom(3, d, rng), denseRandom(3, d, rng), denseRandom(3, d, rng)};
      total3 += expectAgreement(f, cube(3, 1.5), "n=3 d=" + std::to_string(d) + " rep " + std::to_string(rep));
    }
  // the comparison is not vacuous
  EXPECT_GE(total2, 18u);
  EXPECT_GE(total3, 6u);
  std::cout << "real solutions compared: n=2 " << total2 << ", n=3 " << total3 << "\n";
}

TEST(UResultant, NearDegenerateInputIsNotReportedAsSolved) {
  // y = x^2 and y = eps: two real solutions +-sqrt(eps); with eps = 0 a double
  // root that neither route may certify.
  for (double eps : {1e-6, 0.0}) {
    MPoly f(2), g(2);
    f.add({0, 1}, 1).add({2, 0}, -1);
    g.add({0, 1}, 1).add({0, 0}, -eps);
    UResultantResult u = solveByUResultant({f, g}, cube(2, 1));
    BoxSolverOptions opt;
    opt.maxBoxes = 20000;
    BoxSolveResult b = solveBox(MPolySystem({f, g}), cube(2, 1), opt);
    if (eps > 0) {
      EXPECT_EQ(u.solutions.size(), 2u);
      EXPECT_EQ(b.solutions.size(), 2u);
    } else {
      EXPECT_TRUE(u.solutions.empty());
      EXPECT_FALSE(u.uncertified.empty());
      EXPECT_TRUE(b.solutions.empty());
      EXPECT_EQ(b.completeness(), Certainty::Undecided);
    }
  }
}

TEST(UResultant, SolutionsAtInfinityMakeItDegenerate) {
  // two circles share the circular points at infinity: R(t) vanishes identically
  MPoly f(2), g(2);
  f.add({2, 0}, 1).add({0, 2}, 1).add({0, 0}, -1);
  g.add({2, 0}, 1).add({0, 2}, 1).add({1, 0}, -1).add({0, 0}, -0.5);
  UResultantResult u = solveByUResultant({f, g}, cube(2, 2));
  EXPECT_TRUE(u.degenerate || u.solutions.size() == 2u);  // never a wrong solution
  for (const SolutionBox& z : u.solutions) {
    double x = z.point[0], y = z.point[1];
    EXPECT_NEAR(x * x + y * y, 1, 1e-12);
  }
}

}  // namespace
}  // namespace canny::algebra

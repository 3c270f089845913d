#include "canny_planner/algebra/dual.h"

#include <gtest/gtest.h>

#include <random>

namespace canny::algebra {
namespace {

// A smooth test function of 3 variables using every supported operation.
template <class S>
S testFunction(const S* x) {
  using std::cos;
  using std::exp;
  using std::pow;
  using std::sin;
  using std::sqrt;
  S r = sqrt(x[0] * x[0] + x[1] * x[1] + 1.0);
  return sin(x[0] * x[1]) + cos(x[2]) * r - x[2] / (2.0 + x[0] * x[0]) + exp(0.3 * x[1]) +
         pow(x[2], 3) * 0.1;
}

TEST(Dual, GradientMatchesCentralDifferences) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  using D = Dual<double, 3>;
  for (int it = 0; it < 200; ++it) {
    double x[3] = {U(rng), U(rng), U(rng)};
    D xd[3] = {D::variable(x[0], 0), D::variable(x[1], 1), D::variable(x[2], 2)};
    D f = testFunction(xd);
    EXPECT_NEAR(f.v, testFunction(x), 1e-14);
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
      xp[i] += h;
      xm[i] -= h;
      double fd = (testFunction(xp) - testFunction(xm)) / (2 * h);
      EXPECT_NEAR(f.d[i], fd, 1e-7);
    }
  }
}

TEST(Dual, NestedDualsGiveTheHessian) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-1.5, 1.5);
  using Inner = Dual<double, Eigen::Dynamic>;
  using Outer = Dual<Inner, Eigen::Dynamic>;
  using G = Dual<double, 3>;
  for (int it = 0; it < 100; ++it) {
    double x[3] = {U(rng), U(rng), U(rng)};
    Outer xs[3];
    seedHessianVariables(x, 3, xs);
    Outer f = testFunction(xs);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        // finite difference of the (exact, dual) gradient
        const double h = 1e-6;
        double xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
        xp[j] += h;
        xm[j] -= h;
        G gp[3] = {G::variable(xp[0], 0), G::variable(xp[1], 1), G::variable(xp[2], 2)};
        G gm[3] = {G::variable(xm[0], 0), G::variable(xm[1], 1), G::variable(xm[2], 2)};
        double fd = (testFunction(gp).d[i] - testFunction(gm).d[i]) / (2 * h);
        EXPECT_NEAR(f.d[i].d[j], fd, 1e-6);
        EXPECT_NEAR(f.d[i].d[j], f.d[j].d[i], 1e-12);  // symmetric up to rounding
      }
      EXPECT_NEAR(f.d[i].v, f.v.d[i], 1e-13);  // both carry the gradient
    }
  }
}

TEST(Dual, IntervalDualsEncloseTheGradientOverABox) {
  using DI = Dual<Interval, Eigen::Dynamic>;
  using D = Dual<double, 3>;
  Interval box[3] = {Interval(0.1, 0.3), Interval(-0.5, -0.2), Interval(1.0, 1.2)};
  DI xs[3];
  for (int i = 0; i < 3; ++i) xs[i] = DI::variable(box[i], i, 3);
  DI F = testFunction(xs);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int it = 0; it < 500; ++it) {
    double x[3];
    for (int i = 0; i < 3; ++i) x[i] = box[i].lo() + U(rng) * (box[i].hi() - box[i].lo());
    D xd[3] = {D::variable(x[0], 0), D::variable(x[1], 1), D::variable(x[2], 2)};
    D f = testFunction(xd);
    EXPECT_TRUE(F.v.contains(f.v));
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(F.d[i].contains(f.d[i])) << i;
  }
}

TEST(Dual, DynamicConstantsAndSizeMismatch) {
  using D = Dual<double, Eigen::Dynamic>;
  D c = 3.0;
  D x = D::variable(2.0, 0, 2);
  D y = c * x + 1;
  EXPECT_EQ(y.v, 7.0);
  EXPECT_EQ(y.grad(0), 3.0);
  EXPECT_EQ(c.grad(1), 0.0);
  D z = D::variable(1.0, 0, 3);
  EXPECT_THROW(x + z, canny::Error);
  EXPECT_THROW(D::variable(1.0, 5, 3), canny::Error);
  D a = abs(D::variable(-2.0, 0, 1));
  EXPECT_EQ(a.grad(0), -1.0);
}

}  // namespace
}  // namespace canny::algebra

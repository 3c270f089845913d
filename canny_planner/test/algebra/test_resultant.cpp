#include "canny_planner/algebra/resultant.h"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

namespace canny::algebra {
namespace {

MPoly poly(int n, const std::vector<std::pair<Monomial, double>>& terms) {
  MPoly p(n);
  for (const auto& [a, c] : terms) p.add(a, c);
  return p;
}

const ResultantMethod kMethods[] = {ResultantMethod::DeterminantRatio,
                                    ResultantMethod::CharacteristicPolynomial};

TEST(Resultant, LinearSystemsGiveTheDeterminant) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> U(-9, 9);
  for (int n = 1; n <= 4; ++n) {
    for (int rep = 0; rep < 5; ++rep) {
      Eigen::MatrixXd A(n, n);
      std::vector<MPoly> f;
      for (int i = 0; i < n; ++i) {
        MPoly p(n);
        for (int j = 0; j < n; ++j) {
          A(i, j) = U(rng) * 0.5;
          Monomial a(n, 0);
          a[j] = 1;
          p.add(a, A(i, j));
        }
        if (p.isZero()) {  // keep every form nonzero
          Monomial a(n, 0);
          a[0] = 1;
          p.add(a, 1.0);
          A(i, 0) = 1.0;
        }
        f.push_back(p);
      }
      double det = A.determinant();
      for (ResultantMethod m : kMethods) {
        ResultantValue r = macaulayResultant(f, m);
        EXPECT_NEAR(std::fabs(r.value.value), std::fabs(det), 1e-9 * (1 + std::fabs(det))) << "n=" << n;
      }
    }
  }
}

TEST(Resultant, SylvesterMatchesTheProductFormula) {
  std::vector<double> r = {1.0, 3.0}, s = {-1.0, 0.5, 2.0};
  double a = 2.0, b = 3.0;
  UPoly<double> f(a), g(b);
  for (double x : r) f = f * UPoly<double>({-x, 1.0});
  for (double x : s) g = g * UPoly<double>({-x, 1.0});
  double prod = std::pow(a, 3) * std::pow(b, 2);
  for (double x : r)
    for (double y : s) prod *= (x - y);
  ExactValue R = sylvesterResultant(f, g);
  EXPECT_DOUBLE_EQ(R.value, prod);
  // common root -> exactly zero
  UPoly<double> h = f * UPoly<double>({-0.25, 1.0});
  UPoly<double> k = g * UPoly<double>({-0.25, 1.0});
  EXPECT_TRUE(sylvesterResultant(h, k).isZero);
}

TEST(Resultant, ClassicalValues) {
  // R(x^2, y^2, z^2) = 1 and R(a x^2, b y^2, c z) = a^2 b^2 c^4.
  std::vector<MPoly> pure = {poly(3, {{{2, 0, 0}, 1}}), poly(3, {{{0, 2, 0}, 1}}),
                             poly(3, {{{0, 0, 2}, 1}})};
  std::vector<MPoly> diag = {poly(3, {{{2, 0, 0}, 2}}), poly(3, {{{0, 2, 0}, 3}}),
                             poly(3, {{{0, 0, 1}, 5}})};
  for (ResultantMethod m : kMethods) {
    EXPECT_EQ(macaulayResultant(pure, m).value.rational, "1");
    EXPECT_EQ(macaulayResultant(diag, m).value.rational, "22500");
  }
}

TEST(Resultant, ThesisExampleTwoQuadricsAndALine) {
  // (3.14) with numbers; eliminating z by the line z = -(cx x + cy y) gives
  // two binary quadrics whose Sylvester resultant equals R up to sign.
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> U(-6, 6);
  for (int rep = 0; rep < 5; ++rep) {
    double a[6], b[6];
    for (double& v : a) v = U(rng);
    for (double& v : b) v = U(rng);
    a[0] = 2, b[3] = -3;  // nonzero a_xx, b_yy
    double cx = U(rng), cy = U(rng);
    // monomial order: xx xy xz yy yz zz
    const Monomial mons[6] = {{2, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 2, 0}, {0, 1, 1}, {0, 0, 2}};
    MPoly f1(3), f2(3), f3(3);
    for (int i = 0; i < 6; ++i) f1.add(mons[i], a[i]), f2.add(mons[i], b[i]);
    f3.add({1, 0, 0}, cx).add({0, 1, 0}, cy).add({0, 0, 1}, 1.0);
    std::vector<MPoly> f = {f1, f2, f3};
    // the binary forms must keep degree 2 in x (Sylvester uses actual degrees)
    if (a[0] - a[2] * cx + a[5] * cx * cx == 0 || b[0] - b[2] * cx + b[5] * cx * cx == 0) continue;
    // substitute z = -(cx x + cy y), dehomogenize y = 1: quadratic in x
    auto binary = [&](const double* c) {
      // c_xx x^2 + c_xy x + c_xz x z + c_yy + c_yz z + c_zz z^2, z = -(cx x + cy)
      UPoly<double> x = UPoly<double>::identity();
      UPoly<double> z = (x * cx + cy) * -1.0;
      return x * x * c[0] + x * c[1] + x * z * c[2] + UPoly<double>(c[3]) + z * c[4] + z * z * c[5];
    };
    ExactValue S = sylvesterResultant(binary(a), binary(b));
    for (ResultantMethod m : kMethods) {
      ResultantValue R = macaulayResultant(f, m);
      EXPECT_DOUBLE_EQ(std::fabs(R.value.value), std::fabs(S.value)) << "rep " << rep;
    }
  }
}

TEST(Resultant, HomogeneousSystemsWithAndWithoutCommonZeros) {
  // x^2 - yz, y^2 - xz, x + y - 2z: common zero (1:1:1)
  MPoly f1 = poly(3, {{{2, 0, 0}, 1}, {{0, 1, 1}, -1}});
  MPoly f2 = poly(3, {{{0, 2, 0}, 1}, {{1, 0, 1}, -1}});
  MPoly g = poly(3, {{{1, 0, 0}, 1}, {{0, 1, 0}, 1}, {{0, 0, 1}, -2}});
  MPoly h = poly(3, {{{1, 0, 0}, 1}, {{0, 1, 0}, 1}, {{0, 0, 1}, -2.5}});
  for (ResultantMethod m : kMethods) {
    EXPECT_TRUE(macaulayResultant({f1, f2, g}, m).value.isZero);
    EXPECT_FALSE(macaulayResultant({f1, f2, h}, m).value.isZero);
  }
  EXPECT_TRUE(hasCommonProjectiveZero({f1, f2, g}));
  EXPECT_FALSE(hasCommonProjectiveZero({f1, f2, h}));
  // Algorithm 3.1 on affine input (3 lines in the plane): concurrent lines
  // and parallel lines (common point at infinity) are solvable, a generic
  // triple is not.
  MPoly l1 = poly(2, {{{1, 0}, 1}, {{0, 1}, 1}, {{0, 0}, -1}});
  MPoly l2 = poly(2, {{{1, 0}, 1}, {{0, 1}, 1}, {{0, 0}, -2}});
  MPoly l3 = poly(2, {{{1, 0}, 1}, {{0, 1}, -1}, {{0, 0}, -2}});
  MPoly l5 = poly(2, {{{1, 0}, 1}, {{0, 1}, 3}});
  MPoly l6 = poly(2, {{{1, 0}, 1}, {{0, 1}, 1}, {{0, 0}, -5}});
  EXPECT_TRUE(hasCommonProjectiveZero({l1, l3, l5}));
  EXPECT_TRUE(hasCommonProjectiveZero({l1, l2, l6}));
  EXPECT_FALSE(hasCommonProjectiveZero({l1, l2, l3}));
}

TEST(Resultant, MethodOneFallsBackWhenADenominatorVanishes) {
  // a_xx = 0 makes a^2_{1,0} = a_xx^3 vanish: §3.1.1 specialization needed.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> U(-5, 5);
  for (int rep = 0; rep < 5; ++rep) {
    MPoly f1 = poly(3, {{{1, 1, 0}, double(U(rng) | 1)}, {{0, 2, 0}, double(U(rng))}, {{0, 0, 2}, 1.0},
                        {{1, 0, 1}, double(U(rng))}});
    MPoly f2 = poly(3, {{{2, 0, 0}, double(U(rng))}, {{0, 2, 0}, 1.0}, {{0, 1, 1}, double(U(rng))},
                        {{0, 0, 2}, double(U(rng))}});
    MPoly f3 = poly(3, {{{1, 0, 0}, double(U(rng))}, {{0, 1, 0}, double(U(rng))}, {{0, 0, 1}, 1.0}});
    ResultantValue r1 = macaulayResultant({f1, f2, f3}, ResultantMethod::DeterminantRatio);
    ResultantValue r2 = macaulayResultant({f1, f2, f3}, ResultantMethod::CharacteristicPolynomial);
    EXPECT_TRUE(r1.usedSpecialization);
    EXPECT_EQ(r1.value.rational, r2.value.rational) << "rep " << rep;
  }
}

TEST(Resultant, BadInputThrows) {
  MPoly f = poly(2, {{{1, 0}, 1}, {{0, 0}, 1}});  // not homogeneous
  MPoly g = poly(2, {{{0, 1}, 1}});
  EXPECT_THROW(macaulayResultant({f, g}), canny::Error);
  EXPECT_THROW(macaulayResultant({g}), canny::Error);
  EXPECT_THROW(sylvesterResultant(UPoly<double>(), UPoly<double>({1.0, 1.0})), canny::Error);
  EXPECT_GT(gapTheoremBits(2, 3, 10.0), 0.0);
}

}  // namespace
}  // namespace canny::algebra

#include "canny_planner/algebra/polynomial.h"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

namespace canny::algebra {
namespace {

template <class T>
class UPolyTyped : public ::testing::Test {};
using Scalars = ::testing::Types<double, Interval>;
TYPED_TEST_SUITE(UPolyTyped, Scalars);

TYPED_TEST(UPolyTyped, ArithmeticDegreeDerivative) {
  using P = UPoly<TypeParam>;
  P p({TypeParam(1.0), TypeParam(-3.0), TypeParam(2.0)});  // 2s^2 - 3s + 1
  P q = p * p - 2.0 * p + 1.0;                              // (p - 1)^2
  EXPECT_EQ(q.degree(), 4);
  P d = p.derivative();
  EXPECT_EQ(d.degree(), 1);
  EXPECT_TRUE(detail::toInterval(d(TypeParam(2.0))).contains(5.0));
  EXPECT_TRUE(detail::toInterval(q(TypeParam(0.5))).contains(1.0));
  P z = p - p;
  EXPECT_EQ(z.trim().degree(), -1);
  P line = P::line(TypeParam(1.0), TypeParam(3.0));
  EXPECT_TRUE(detail::toInterval(line(TypeParam(0.5))).contains(2.0));
  P comp = p.compose(line);  // p(1 + 2s)
  EXPECT_TRUE(detail::toInterval(comp(TypeParam(0.5))).contains(3.0));
  EXPECT_THROW(P::monomial(TypeParam(1.0), -1), canny::Error);
}

TYPED_TEST(UPolyTyped, EnclosureContainsSamples) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int it = 0; it < 100; ++it) {
    std::vector<TypeParam> c;
    std::vector<double> cd;
    for (int k = 0; k <= 8; ++k) cd.push_back(U(rng)), c.push_back(TypeParam(cd.back()));
    UPoly<TypeParam> p(c);
    double a = U(rng), b = a + 0.5 * (1 + U(rng));
    Interval E = p.enclose(Interval(a, b));
    for (int s = 0; s <= 50; ++s) {
      long double x = a + (b - a) * s / 50.0L, v = 0;
      for (int k = 8; k >= 0; --k) v = v * x + cd[k];
      EXPECT_LE((long double)E.lo(), v);
      EXPECT_GE((long double)E.hi(), v);
    }
  }
}

TEST(UPoly, EigenMatricesOfPolynomials) {
  // rotation by the half-angle path u(s) = s: R = [[1-u^2, -2u],[2u, 1-u^2]] (times 1/(1+u^2))
  using P = UPoly<double>;
  P u = P::identity();
  Eigen::Matrix<P, 2, 2> R;
  R << 1.0 - u * u, -2.0 * u, 2.0 * u, 1.0 - u * u;
  Eigen::Matrix<P, 2, 2> RtR = R.transpose() * R;
  P expected = (1.0 + u * u) * (1.0 + u * u);
  EXPECT_EQ(RtR(0, 0), expected);
  EXPECT_EQ(RtR(0, 1).trim().degree(), -1);
  Eigen::Matrix<UPoly<Interval>, 2, 1> v;
  v << UPoly<Interval>(Interval(1.0, 1.1)), UPoly<Interval>::identity();
  Eigen::Matrix<UPoly<Interval>, 2, 2> Ri = R.unaryExpr([](const P& e) { return e.castTo<Interval>(); });
  Eigen::Matrix<UPoly<Interval>, 2, 1> w = Ri * v;
  EXPECT_TRUE(w[0](Interval(0.0)).contains(1.05));
}

}  // namespace
}  // namespace canny::algebra

#include "canny_planner/algebra/root_isolation.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "canny_planner/algebra/sturm.h"

namespace canny::algebra {
namespace {

// Number of random polynomials in the oracle test (about 2 s per 2,000 in
// Release); CANNY_FULL=1 runs 100,000
// (command: CANNY_FULL=1 test_canny_algebra --gtest_filter='RootIsolation.*').
int oracleCount() {
  const char* full = std::getenv("CANNY_FULL");
  return (full && std::string(full) == "1") ? 100000 : 10000;
}

UPoly<double> fromRoots(const std::vector<double>& roots, double lead = 1.0) {
  UPoly<double> p(lead);
  for (double r : roots) p = p * UPoly<double>({-r, 1.0});
  return p;
}

TEST(RootIsolation, SimpleRootsAreIsolatedAndContainTheRoots) {
  UPoly<double> p = fromRoots({0.25, 0.5, 0.75});
  RootIsolationResult r = isolateRoots(p, 0.0, 1.0);
  ASSERT_EQ(r.completeness(), Certainty::Proven);
  ASSERT_EQ(r.count(), 3);
  double expected[] = {0.25, 0.5, 0.75};
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(r.roots[i].where.contains(expected[i])) << r.roots[i].where;
    EXPECT_EQ(r.roots[i].multiplicity, 1);
    EXPECT_EQ(sturmCount(p, r.roots[i].where.lo(), r.roots[i].where.hi()), 1);
  }
}

TEST(RootIsolation, MultipleRootsGetTheirMultiplicity) {
  UPoly<double> p = fromRoots({0.5, 0.5, 0.5, 0.25, -3.0});
  RootIsolationResult r = isolateRoots(p, 0.0, 1.0);
  ASSERT_EQ(r.completeness(), Certainty::Proven);
  ASSERT_EQ(r.count(), 2);
  EXPECT_TRUE(r.roots[0].where.contains(0.25));
  EXPECT_EQ(r.roots[0].multiplicity, 1);
  EXPECT_TRUE(r.roots[1].where.contains(0.5));
  EXPECT_EQ(r.roots[1].multiplicity, 3);
}

TEST(RootIsolation, RootsExactlyAtTheEnds) {
  UPoly<double> p = fromRoots({0.0, 1.0, 1.0, 0.375});
  RootIsolationResult r = isolateRoots(p, 0.0, 1.0);
  ASSERT_EQ(r.completeness(), Certainty::Proven);
  ASSERT_EQ(r.count(), 3);
  EXPECT_EQ(r.roots[0].where, Interval(0.0));
  EXPECT_EQ(r.roots[0].proof, RootProof::ExactEndpoint);
  EXPECT_TRUE(r.roots[1].where.contains(0.375));
  EXPECT_EQ(r.roots[2].where, Interval(1.0));
  EXPECT_EQ(r.roots[2].multiplicity, 2);
}

TEST(RootIsolation, ZeroPolynomialAndBadInput) {
  RootIsolationResult r = isolateRoots(UPoly<double>(), 0.0, 1.0);
  EXPECT_TRUE(r.identicallyZero);
  EXPECT_EQ(r.completeness(), Certainty::Undecided);
  EXPECT_THROW(isolateRoots(UPoly<double>({1.0, 2.0}), 1.0, 0.0), canny::Error);
  EXPECT_THROW(isolateRoots(UPoly<double>({1.0, std::nan("")}), 0.0, 1.0), canny::Error);
  EXPECT_EQ(isolateRoots(UPoly<double>(3.0), 0.0, 1.0).count(), 0);
}

TEST(RootIsolation, RefinementKeepsTheRoot) {
  UPoly<double> p({-2.0, 0.0, 1.0});  // sqrt(2)
  RootIsolationResult r = isolateRoots(p, 0.0, 4.0);
  ASSERT_EQ(r.count(), 1);
  IsolatedRoot fine = refineRoot(r, 0, 1e-14);
  EXPECT_LE(fine.where.width(), 1e-14);
  EXPECT_TRUE(fine.where.contains(std::sqrt(2.0)));
  EXPECT_EQ(sturmCount(p, fine.where.lo(), fine.where.hi()), 1);
}

// Random polynomials with exact double coefficients: dense ones, and products
// with dyadic (multiple) roots and the interval ends placed on roots.
struct RandomCase {
  UPoly<double> p;
  double a, b;
};

RandomCase makeCase(std::mt19937_64& rng, int index) {
  std::uniform_int_distribution<int> deg(1, 32);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  RandomCase c;
  int kind = index % 3;
  if (kind == 0) {  // dense
    int n = deg(rng);
    std::vector<double> co(n + 1);
    for (double& x : co) x = U(rng);
    c.p = UPoly<double>(co);
    c.a = -1.5 + 0.5 * U(rng);
    c.b = 1.5 + 0.5 * U(rng);
    return c;
  }
  // (x - k/8)^m factors times a small-integer polynomial; all exact in doubles
  std::uniform_int_distribution<int> K(-8, 8), M(1, 3), coef(-9, 9);
  std::vector<double> roots;
  int nf = 1 + index % 4;
  for (int f = 0; f < nf; ++f) {
    double r = K(rng) / 8.0;
    int m = M(rng);
    for (int j = 0; j < m; ++j) roots.push_back(r);
  }
  int rest = std::uniform_int_distribution<int>(0, 6)(rng);
  std::vector<double> q(rest + 1);
  for (double& x : q) x = coef(rng);
  if (q.back() == 0) q.back() = 1;
  // scale roots to integers: prod (8x - k)
  UPoly<double> p(q);
  for (double r : roots) p = p * UPoly<double>({-8.0 * r, 8.0});
  c.p = p;
  if (kind == 1) {  // ends on roots
    c.a = roots.front();
    c.b = roots.back();
    if (c.a > c.b) std::swap(c.a, c.b);
    if (c.a == c.b) c.b = c.a + 0.5;
  } else {
    c.a = -1.0;
    c.b = 1.0;
  }
  return c;
}

bool exactlyRepresentable(const UPoly<double>& p) {
  for (double c : p.coeffs())
    if (std::fabs(c) >= 9007199254740992.0) return false;  // products of integers stay exact below 2^53
  return true;
}

TEST(RootIsolation, AgreesWithExactSturmCountOnRandomPolynomials) {
  std::mt19937_64 rng(20240611);
  const int count = oracleCount();
  int undecidedCases = 0, checked = 0;
  for (int i = 0; i < count; ++i) {
    RandomCase c = makeCase(rng, i);
    if (!exactlyRepresentable(c.p) || c.p.degree() > 32) {
      --i;  // draw again (same seed sequence, deterministic)
      continue;
    }
    ++checked;
    RootIsolationResult r = isolateRoots(c.p, c.a, c.b);
    int exact = sturmCount(c.p, c.a, c.b);
    if (r.completeness() != Certainty::Proven) {
      ++undecidedCases;
      int bound = 0;
      for (const UndecidedRoots& u : r.undecided) bound += u.maxRoots;
      EXPECT_LE(r.count(), exact);
      EXPECT_GE(r.count() + bound, exact);
      continue;
    }
    ASSERT_EQ(r.count(), exact) << "case " << i << " " << c.p << " on [" << c.a << ", " << c.b << "]";
    for (size_t k = 0; k + 1 < r.roots.size(); ++k)
      EXPECT_LE(r.roots[k].where.hi(), r.roots[k + 1].where.lo());
    if (i < 300) {  // every isolating interval holds exactly one distinct root
      for (const IsolatedRoot& z : r.roots) {
        EXPECT_EQ(sturmCount(c.p, z.where.lo(), z.where.hi()), 1) << "case " << i;
        if (z.where.isPoint()) {
          EXPECT_EQ(exactMultiplicity(c.p, z.where.lo()), z.multiplicity);
        }
      }
    }
  }
  EXPECT_EQ(checked, count);
  EXPECT_EQ(undecidedCases, 0);
}

TEST(RootIsolation, IntervalCoefficientsCoverEveryMemberOfTheFamily) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int it = 0; it < 200; ++it) {
    int n = 1 + it % 12;
    std::vector<double> mid(n + 1);
    for (double& x : mid) x = U(rng);
    std::vector<Interval> co;
    double rel = 1e-9;
    for (double x : mid) co.push_back(Interval(x - rel * std::fabs(x), x + rel * std::fabs(x)));
    UPoly<Interval> P(co);
    RootIsolationResult r = isolateRoots(P, -1.0, 1.0);
    // sample members: midpoint and random corners
    for (int s = 0; s < 4; ++s) {
      std::vector<double> m(n + 1);
      for (int k = 0; k <= n; ++k)
        m[k] = s == 0 ? mid[k] : (U(rng) > 0 ? co[k].hi() : co[k].lo());
      UPoly<double> q(m);
      int covered = 0;
      for (const IsolatedRoot& z : r.roots) {
        int cnt = sturmCount(q, z.where.lo(), z.where.hi());
        EXPECT_EQ(cnt, 1) << "member root count in an isolating interval";
        covered += cnt;
      }
      for (const UndecidedRoots& u : r.undecided) covered += sturmCount(q, u.where.lo(), u.where.hi());
      EXPECT_EQ(covered, sturmCount(q, -1.0, 1.0)) << "a member root escaped";
    }
  }
}

TEST(RootIsolation, IntervalCoefficientsNearADoubleRootAreUndecided) {
  // (x - 1/2)^2 + [-1e-12, 1e-12]: zero, one double or two roots; cannot be decided.
  UPoly<Interval> P({Interval(0.25 - 1e-12, 0.25 + 1e-12), Interval(-1.0), Interval(1.0)});
  RootIsolationResult r = isolateRoots(P, 0.0, 1.0);
  EXPECT_EQ(r.count(), 0);
  ASSERT_EQ(r.undecided.size(), 1u);
  EXPECT_TRUE(r.undecided[0].where.contains(0.5));
  EXPECT_GE(r.undecided[0].maxRoots, 2);
  EXPECT_EQ(r.completeness(), Certainty::Undecided);
}

TEST(RootIsolation, IntervalCoefficientsWithExactZeroAtStart) {
  // c0 = [0,0]: s = 0 is certainly a root; the rest has a root near 0.5
  UPoly<Interval> P({Interval(0.0), Interval(-0.5, -0.4999), Interval(1.0)});
  RootIsolationResult r = isolateRoots(P, 0.0, 1.0);
  ASSERT_EQ(r.completeness(), Certainty::Proven);
  ASSERT_EQ(r.count(), 2);
  EXPECT_EQ(r.roots[0].proof, RootProof::ExactEndpoint);
  EXPECT_TRUE(r.roots[1].where.contains(0.5));
}

}  // namespace
}  // namespace canny::algebra

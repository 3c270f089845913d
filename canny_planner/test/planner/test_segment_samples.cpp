// Clearance samples along a segment (segment_samples.h): the least sampled
// value and where it is, with and without a stop, against a brute-force scan
// of the same samples.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "../../src/planner/segment_samples.h"

using namespace canny::planner::detail;

namespace {

/// A generalized distance on the line through the segment, exact below the
/// cap and a value above it elsewhere (the contract of the planner's probes),
/// counting its evaluations. Values are quantized so that equal least values
/// at several samples occur.
struct Probe {
  std::vector<double> c;  // f(x) = round(4 (sum_k c_k sin(k x) + c_0)) / 4
  int calls = 0;
  double f(double x) const {
    double v = c[0];
    for (size_t k = 1; k < c.size(); ++k) v += c[k] * std::sin(static_cast<double>(k) * x);
    return std::round(4.0 * v) / 4.0;
  }
  double operator()(const Joints& q, double cap) {
    ++calls;
    const double v = f(q[0]);
    return v < cap ? v : cap + 0.75;
  }
};

} // namespace

TEST(SegmentSamples, TheLeastSampleAndItsFirstPlaceWithOrWithoutAStop) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1), L(0.0, 3.0);
  std::uniform_int_distribution<int> S(2, 40);
  int stopped = 0, kept = 0, ties = 0;
  for (int it = 0; it < 3000; ++it) {
    Probe p;
    p.c = {U(rng), U(rng), U(rng), 0.5 * U(rng)};
    const Joints a{U(rng) * 3, U(rng)}, b{a[0] + L(rng) * (U(rng) < 0 ? -1 : 1), U(rng)};
    const int samples = S(rng);
    const bool withEnd = it % 2 == 0;
    // Brute force: every sample, the first of the least.
    const int n = std::max(samples, static_cast<int>(std::ceil(distance(a, b) / kClearanceStep)));
    double least = std::numeric_limits<double>::infinity(), at = 0.0;
    int atLeast = 0;
    for (int k = 0; k <= (withEnd ? n : n - 1); ++k) {
      const double t = static_cast<double>(k) / n, v = p.f(lerp(a, b, t)[0]);
      if (v == least) ++atLeast;
      if (v < least) least = v, at = t, atLeast = 1;
    }
    ties += atLeast > 1;
    const LowPoint plain = lowestRho(p, a, b, samples, withEnd);
    ASSERT_EQ(plain.rho, least);
    ASSERT_EQ(plain.t, at);
    const double stop = least + 0.3 * U(rng);
    const LowPoint s = lowestRho(p, a, b, samples, withEnd, stop);
    ASSERT_EQ(s.rho < stop, least < stop) << it;
    if (least < stop) {
      ++stopped;
      continue;
    }
    ++kept;
    ASSERT_EQ(s.rho, least) << it;
    ASSERT_EQ(s.t, at) << it;
  }
  EXPECT_GT(stopped, 500);
  EXPECT_GT(kept, 500);
  EXPECT_GT(ties, 300);  // equal least values at several samples were met
}

// A dip in the middle of a long segment is found after a few samples when a
// stop is given, not after half of them.
TEST(SegmentSamples, AStopFindsADipInTheMiddleCoarseFirst) {
  Probe p;
  p.c = {1.0};
  struct Dip {
    Probe& p;
    double operator()(const Joints& q, double cap) {
      ++p.calls;
      const double v = std::fabs(q[0] - 1.0) < 0.05 ? -1.0 : 1.0;
      return v < cap ? v : cap + 0.75;
    }
  } dip{p};
  const Joints a{0.0}, b{2.0};  // about 100 samples 0.02 apart
  const int n = static_cast<int>(std::ceil(distance(a, b) / kClearanceStep));
  ASSERT_GE(n, 100);
  const LowPoint s = lowestRho(dip, a, b, 2, true, 0.0);
  EXPECT_LT(s.rho, 0.0);
  // t = 0, then steps of 64, 32 and 16 samples: the sixth sample is at 0.96.
  EXPECT_LE(p.calls, 8);
  p.calls = 0;
  const LowPoint full = lowestRho(dip, a, b, 2, true);
  EXPECT_EQ(full.rho, -1.0);
  EXPECT_EQ(p.calls, n + 1);
}

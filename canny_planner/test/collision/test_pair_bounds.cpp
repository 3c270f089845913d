// The interval wedge predicate at point poses must agree with the constraints
// layer's double-precision wedge test wherever the latter is not borderline.

#include <gtest/gtest.h>

#include <random>

#include "../../src/collision/pair_bounds.h"
#include "canny_planner/geometry/shapes.h"

namespace canny::collision {
namespace {

TEST(PairBounds, WedgeOverlapMatchesConstraintsLayer) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), sz(0.1, 0.6);
  int agree = 0, overlaps = 0;
  for (int k = 0; k < 3000; ++k) {
    const geometry::Polyhedron A = geometry::makeBox({sz(rng), sz(rng), sz(rng)});
    const geometry::Polyhedron B = k % 2 ? geometry::makeBox({sz(rng), sz(rng), sz(rng)}) : geometry::makeCylinder(0.2, 0.3, 8);
    const Eigen::Matrix3d R = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Vector3d t(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    constraints::PlacedPiece P, Q;
    P.place(A, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
    Q.place(B, R, t);
    constraints::WedgeWorkspace ws;
    const double v = constraints::pairValue(P, Q, ws);
    detail::HTI X = detail::HTI::identity();
    for (int i = 0; i < 9; ++i) X.m[i] = R(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) X.t[i] = t[i];
    detail::IntervalPiece IP, IQ;
    IP.place(A, detail::HTI::identity());
    IQ.place(B, X);
    const detail::Truth o = detail::wedgeOverlap(IP, IQ);
    if (std::abs(v) < 1e-9) continue;
    ASSERT_NE(o, v > 0 ? detail::kTrue : detail::kFalse) << "case " << k << " pair value " << v;
    agree += (o == (v > 0 ? detail::kFalse : detail::kTrue));
    overlaps += v < 0;
  }
  EXPECT_GT(overlaps, 100);
  EXPECT_GT(agree, 2500);
}

} // namespace
} // namespace canny::collision

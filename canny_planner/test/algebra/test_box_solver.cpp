#include "canny_planner/algebra/box_solver.h"

#include <gtest/gtest.h>

#include <cmath>

namespace canny::algebra {
namespace {

// Two ellipses crossing in 4 points: x^2/4 + y^2 = 1 and x^2 + y^2/4 = 1,
// zeros (+-s, +-s) with s = 2/sqrt(5).
struct TwoEllipses {
  int dim() const { return 2; }
  template <class S>
  void operator()(const S* x, S* f) const {
    f[0] = x[0] * x[0] * 0.25 + x[1] * x[1] - 1.0;
    f[1] = x[0] * x[0] + x[1] * x[1] * 0.25 - 1.0;
  }
};

// Planar 2R arm, link lengths l1, l2, reaching (px, py): joint angles directly
// (sin/cos through the interval type).
struct TwoLinkIK {
  double l1 = 1.0, l2 = 0.7, px = 0.9, py = 0.8;
  int dim() const { return 2; }
  template <class S>
  void operator()(const S* q, S* f) const {
    using std::cos;
    using std::sin;
    f[0] = l1 * cos(q[0]) + l2 * cos(q[0] + q[1]) - px;
    f[1] = l1 * sin(q[0]) + l2 * sin(q[0] + q[1]) - py;
  }
};

// x^2 = 0, y = 0: a double zero, cannot be certified.
struct DoubleZero {
  int dim() const { return 2; }
  template <class S>
  void operator()(const S* x, S* f) const {
    f[0] = x[0] * x[0];
    f[1] = x[1] - 0.25;
  }
};

TEST(BoxSolver, TwoEllipsesFourCertifiedZeros) {
  auto F = makeAutoDiffSystem(TwoEllipses{});
  BoxSolveResult r = solveBox(F, {Interval(-3, 3), Interval(-3, 3)});
  ASSERT_EQ(r.completeness(), Certainty::Proven);
  ASSERT_EQ(r.solutions.size(), 4u);
  double s = 2.0 / std::sqrt(5.0);
  for (const SolutionBox& z : r.solutions) {
    EXPECT_NEAR(std::fabs(z.point[0]), s, 1e-14);
    EXPECT_NEAR(std::fabs(z.point[1]), s, 1e-14);
    EXPECT_TRUE(z.enclosure[0].contains(z.point[0]));
    EXPECT_LT(z.enclosure[0].width(), 1e-12);
  }
}

TEST(BoxSolver, ExclusionPredicateDiscardsBoxes) {
  auto F = makeAutoDiffSystem(TwoEllipses{});
  // keep only x > 0
  BoxExclusion positiveX = [](const Interval* b) { return b[0].certainlyNegative(); };
  BoxSolveResult r = solveBox(F, {Interval(-3, 3), Interval(-3, 3)}, {}, positiveX);
  ASSERT_EQ(r.completeness(), Certainty::Proven);
  ASSERT_EQ(r.solutions.size(), 2u);
  for (const SolutionBox& z : r.solutions) EXPECT_GT(z.point[0], 0);
}

TEST(BoxSolver, TwoLinkInverseKinematics) {
  TwoLinkIK ik;
  auto F = makeAutoDiffSystem(ik);
  BoxSolveResult r = solveBox(F, {Interval(-3.1, 3.1), Interval(-3.1, 3.1)});
  ASSERT_EQ(r.completeness(), Certainty::Proven);
  ASSERT_EQ(r.solutions.size(), 2u);  // elbow up / elbow down
  double d2 = ik.px * ik.px + ik.py * ik.py;
  double c2 = (d2 - ik.l1 * ik.l1 - ik.l2 * ik.l2) / (2 * ik.l1 * ik.l2);
  for (const SolutionBox& z : r.solutions) {
    EXPECT_NEAR(std::cos(z.point[1]), c2, 1e-12);
    double f[2];
    F.eval(z.point.data(), f, nullptr);
    EXPECT_NEAR(f[0], 0, 1e-14);
    EXPECT_NEAR(f[1], 0, 1e-14);
  }
}

struct Lines {
  int dim() const { return 2; }
  template <class S>
  void operator()(const S* x, S* f) const {
    f[0] = x[0] * 3.0 + x[1] - 1.0;
    f[1] = x[0] - x[1] * 2.0 + 2.0;
  }
};

TEST(BoxSolver, ZeroOnInputBoundaryAndOnRoundCoordinates) {
  // zeros at (0, 0.5) region: x = 0 exactly is the centre of the box and a
  // likely split face; y = 1 is on the input boundary.
  auto F = makeAutoDiffSystem(Lines{});
  BoxSolveResult r = solveBox(F, {Interval(-1, 1), Interval(-1, 1)});
  ASSERT_EQ(r.solutions.size() + r.undecided.size(), 1u);
  ASSERT_EQ(r.solutions.size(), 1u);  // zero (0, 1): on the boundary, certified inside
  EXPECT_NEAR(r.solutions[0].point[0], 0, 1e-15);
  EXPECT_NEAR(r.solutions[0].point[1], 1, 1e-15);
}

TEST(BoxSolver, SingularZeroComesBackUndecided) {
  auto F = makeAutoDiffSystem(DoubleZero{});
  BoxSolverOptions opt;
  opt.maxBoxes = 20000;
  BoxSolveResult r = solveBox(F, {Interval(-1, 1), Interval(-1, 1)}, opt);
  EXPECT_TRUE(r.solutions.empty());
  ASSERT_FALSE(r.undecided.empty());
  EXPECT_EQ(r.completeness(), Certainty::Undecided);
  for (const UndecidedBox& u : r.undecided) {
    EXPECT_TRUE(u.box[0].contains(0.0) || u.box[0].mag() < 1e-3);
  }
}

TEST(BoxSolver, BadInputThrows) {
  auto F = makeAutoDiffSystem(TwoEllipses{});
  EXPECT_THROW(solveBox(F, {Interval(0, 1)}), canny::Error);
  EXPECT_THROW(solveBox(F, {Interval(0, 1), Interval::entire()}), canny::Error);
}

}  // namespace
}  // namespace canny::algebra

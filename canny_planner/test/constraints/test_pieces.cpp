// Smooth pieces of the wedge leaves (MinMaxSet piece interface) and the
// general-position perturbation of ConstraintsOptions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Dense>

#include "canny_planner/constraints/constraints.h"
#include "canny_planner/cspace/configuration_space.h"
#include "canny_planner/cspace/group_spec.h"
#include "canny_planner/cspace/robot_model.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/geometry/shapes.h"
#include "oracle_scene.h"

using namespace canny;
using namespace canny::constraints;
using algebra::Interval;

class Pieces : public ::testing::TestWithParam<const char*> {};

// At every sampled point of a random box the leaf's value is the value of one
// of its candidate pieces over that box; piece bounds and gradient bounds
// enclose the samples; piece gradients, Hessians and third derivatives along
// a direction match central differences; the piece numbering round-trips
// through pieceRef / pieceIndex.
TEST_P(Pieces, LeafEqualsACandidatePieceAndBoundsEnclose) {
  const fixtures::RobotParam param = fixtures::robotParam(GetParam());
  const std::string name = GetParam();
  auto cs = fixtures::loadSpace(param.robot);
  auto con = Constraints::build(cs, fixtures::oracleScene(param.robot, 7), param.options);
  auto plain = con->withNormalizedTypeC(false);
  int bounded = 0, unbounded = 0;  // normalized type C candidates with and without a finite Hessian bound
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> G(0, con->numGroups() - 1);
  std::uniform_real_distribution<double> W(0.001, 0.03), U(0, 1);
  const int n = con->dimension();
  for (int it = 0; it < 30; ++it) {
    const int g = G(rng);
    for (int p = 0; p < con->numPieces(g); p += 7) EXPECT_EQ(con->pieceIndex(g, con->pieceRef(g, p)), p);
    std::uniform_int_distribution<int> L(0, con->numLeaves(g) - 1);
    const int l = L(rng);
    auto x = fixtures::randomCoordinates(*cs, rng);
    std::vector<Interval> box(n);
    for (int i = 0; i < n; ++i) {
      const double w = W(rng);
      box[i] = Interval(x[i] - w, x[i] + w);
    }
    std::vector<int> cand;
    bool degenerate = false;
    con->candidatePieces(g, l, box.data(), cand, &degenerate);
    ASSERT_TRUE(std::is_sorted(cand.begin(), cand.end()));
    for (int s = 0; s < 10; ++s) {
      std::vector<double> y(n);
      for (int i = 0; i < n; ++i) y[i] = box[i].lo() + box[i].width() * U(rng);
      const double v = con->value(g, l, y.data());
      bool matched = false;
      // A type C piece is the +C form; a leaf may take -C (the same function up to sign).
      for (int p : cand) {
        const double pv = con->pieceValue(g, p, y.data());
        const bool typeC = con->pieceRef(g, p).type == PrimitiveType::C;
        matched = matched || std::fabs(pv - v) <= 1e-9 * (1 + std::fabs(v)) ||
                  (typeC && std::fabs(pv + v) <= 1e-9 * (1 + std::fabs(v)));
      }
      // The critical primitive of the leaf is one of the candidates (or an exactly-zero piece left out).
      const int crit = con->pieceIndex(g, con->criticalPrimitive(g, l, y.data()));
      EXPECT_TRUE(matched || (degenerate && v == 0.0)) << name << " leaf value " << v << " is no candidate's";
      EXPECT_TRUE(std::binary_search(cand.begin(), cand.end(), crit) || (degenerate && v == 0.0)) << name;
    }
    for (int p : cand) {
      const Interval b = con->pieceBound(g, p, box.data());
      std::vector<Interval> gb(n), hb(n * n);
      con->pieceGradientBound(g, p, box.data(), gb.data());
      con->pieceHessianBound(g, p, box.data(), hb.data());
      // A normalized type C piece is divided by the sine of its edges' angle:
      // where that may vanish over the box its enclosures are only signed
      // (the function has no bounded derivatives there). The sine is the
      // ratio of the plain piece to the normalized one.
      const bool divided = param.options.normalizeTypeC && con->pieceRef(g, p).type == PrimitiveType::C;
      bool finite = true;
      for (const auto& h : hb) finite = finite && h.isFinite();
      if (divided && !finite) {
        double leastSine = 1.0;
        for (int s = 0; s < 200; ++s) {
          std::vector<double> y(n);
          for (int i = 0; i < n; ++i) y[i] = box[i].lo() + box[i].width() * U(rng);
          const double normalized = con->pieceValue(g, p, y.data());
          if (normalized != 0.0) leastSine = std::min(leastSine, std::fabs(plain->pieceValue(g, p, y.data()) / normalized));
        }
        EXPECT_LT(leastSine, 0.1) << name << " " << con->pieceName(g, p) << ": no finite Hessian bound";
        ++unbounded;
      } else {
        EXPECT_TRUE(finite) << name << " piece Hessian bound not finite";
        if (divided) ++bounded;
      }
      std::vector<double> y(n), gy(n), hy(n * n);
      for (int i = 0; i < n; ++i) y[i] = box[i].lo() + box[i].width() * U(rng);
      EXPECT_TRUE(b.contains(con->pieceValue(g, p, y.data()))) << name;
      con->pieceGradient(g, p, y.data(), gy.data());
      con->pieceHessian(g, p, y.data(), hy.data());
      for (int i = 0; i < n; ++i) {
        // The double gradient is the oracle and it rounds: where the exact
        // derivative is 0 (an end of the enclosure), it gives about 2e-17.
        EXPECT_TRUE(gb[i].lo() - 1e-12 <= gy[i] && gy[i] <= gb[i].hi() + 1e-12)
            << name << " gradient " << i << ": " << gy[i] << " outside [" << gb[i].lo() << ", " << gb[i].hi() << "]";
        auto yp = y, ym = y;
        const double h = 1e-6;
        yp[i] += h;
        ym[i] -= h;
        const double fd = (con->pieceValue(g, p, yp.data()) - con->pieceValue(g, p, ym.data())) / (2 * h);
        EXPECT_NEAR(gy[i], fd, 1e-5 * (1 + std::fabs(fd))) << name << " coord " << i;
        for (int j = 0; j < n; ++j) EXPECT_TRUE(hb[i * n + j].contains(hy[i * n + j])) << name << " Hessian";
        // Hessian row i against central differences of the gradient.
        std::vector<double> gp(n), gm(n);
        const double hh = 1e-5;
        yp = y;
        ym = y;
        yp[i] += hh;
        ym[i] -= hh;
        con->pieceGradient(g, p, yp.data(), gp.data());
        con->pieceGradient(g, p, ym.data(), gm.data());
        for (int j = 0; j < n; ++j) {
          const double fd2 = (gp[j] - gm[j]) / (2 * hh);
          EXPECT_NEAR(hy[i * n + j], fd2, 1e-4 * (1 + std::fabs(fd2))) << name << " Hessian " << i << "," << j;
        }
      }
      // Third derivatives along a random direction: the enclosure holds the
      // point value, which matches central differences of the Hessian.
      std::vector<double> d(n), ty(n), hp(n * n), hm(n * n);
      std::vector<Interval> di(n), tb(n);
      for (int i = 0; i < n; ++i) {
        d[i] = 2 * U(rng) - 1;
        di[i] = Interval(d[i]);
      }
      ASSERT_TRUE(con->providesThirdBounds());
      ASSERT_TRUE(con->pieceThirdBound(g, p, box.data(), di.data(), tb.data()));
      ASSERT_TRUE(con->pieceThird(g, p, y.data(), d.data(), ty.data()));
      for (int k = 0; k < n; ++k) {
        EXPECT_TRUE(tb[k].lo() - 1e-12 <= ty[k] && ty[k] <= tb[k].hi() + 1e-12)
            << name << " third " << k << ": " << ty[k] << " outside [" << tb[k].lo() << ", " << tb[k].hi() << "]";
        auto yp = y, ym = y;
        const double h3 = 1e-5;
        yp[k] += h3;
        ym[k] -= h3;
        con->pieceHessian(g, p, yp.data(), hp.data());
        con->pieceHessian(g, p, ym.data(), hm.data());
        double fd3 = 0.0;
        for (int a = 0; a < n; ++a)
          for (int b2 = 0; b2 < n; ++b2) fd3 += (hp[a * n + b2] - hm[a * n + b2]) / (2 * h3) * d[a] * d[b2];
        EXPECT_NEAR(ty[k], fd3, 1e-4 * (1 + std::fabs(fd3))) << name << " third " << k;
      }
    }
  }
  if (param.options.normalizeTypeC) {
    std::printf("%s: normalized type C candidates with a finite Hessian bound %d, without %d\n", name.c_str(), bounded,
                unbounded);
    EXPECT_GT(bounded, 10 * unbounded) << name;
  }
}

// Over a rotated box (x = c + M y, M orthogonal, |y_k| <= r_k, as the
// roadmap's generic rotation maps its boxes) the wedge form's bounds of every
// piece and leaf enclose sampled values; each sampled leaf value is the value
// of one of the leaf's candidates; pieces said not to vanish together keep
// the sign of their difference; a piece bounded alone encloses its samples;
// and groupBounds over a plain box equals the leaves bounded one by one.
TEST_P(Pieces, MappedBoundsEncloseAndKeepTheCandidates) {
  const fixtures::RobotParam param = fixtures::robotParam(GetParam());
  const std::string name = GetParam();
  auto cs = fixtures::loadSpace(param.robot);
  auto con = Constraints::build(cs, fixtures::oracleScene(param.robot, 7), param.options);
  const int n = con->dimension();
  std::mt19937 rng(23);
  std::normal_distribution<double> Gauss(0, 1);
  std::uniform_real_distribution<double> W(0.002, 0.03), U(-1, 1);
  std::uniform_int_distribution<int> G(0, con->numGroups() - 1);
  double widthMapped = 0, widthHull = 0;
  int apart = 0;
  for (int it = 0; it < 40; ++it) {
    Eigen::MatrixXd A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = Gauss(rng);
    const Eigen::MatrixXd M = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
    std::vector<Interval> map(n * n), hull(n), centre(n);
    std::vector<double> radius(n);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k) map[i * n + k] = Interval(M(i, k));
    for (int k = 0; k < n; ++k) radius[k] = W(rng);
    const auto c = fixtures::randomCoordinates(*cs, rng);
    for (int i = 0; i < n; ++i) {
      centre[i] = hull[i] = Interval(c[i]);
      for (int k = 0; k < n; ++k) hull[i] = hull[i] + map[i * n + k] * Interval(-radius[k], radius[k]);
    }
    MappedBox b;
    b.hull = hull.data(), b.centre = centre.data(), b.map = map.data(), b.radius = radius.data(), b.k = n;
    std::vector<std::vector<double>> samples;
    for (int s = 0; s < 8; ++s) {
      Eigen::VectorXd y(n);
      for (int k = 0; k < n; ++k) y[k] = U(rng) * radius[k];
      const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(c.data(), n) + M * y;
      samples.emplace_back(x.data(), x.data() + n);
    }
    const int g = G(rng);
    // Pieces and leaves alone (nothing kept for this group and box yet).
    std::vector<std::pair<int, Interval>> alone, aloneLeaves;
    for (int p = it % 5; p < con->numPieces(g); p += 9) {
      alone.push_back({p, con->pieceBoundMapped(g, p, b)});
      for (const auto& x : samples) {
        const double v = con->pieceValue(g, p, x.data());
        ASSERT_TRUE(v >= alone.back().second.lo() - 1e-12 && v <= alone.back().second.hi() + 1e-12)
            << name << " " << con->pieceName(g, p);
      }
    }
    for (int l = it % 3; l < con->numLeaves(g); l += 4) aloneLeaves.push_back({l, con->boundMapped(g, l, b)});
    std::vector<Interval> leaves(con->numLeaves(g)), plain(con->numLeaves(g));
    con->groupBoundsMapped(g, b, leaves.data());
    con->groupBounds(g, hull.data(), plain.data());
    // Alone or from the group's table: the same bits.
    for (const auto& [p, v] : alone) {
      EXPECT_EQ(con->pieceBoundMapped(g, p, b).lo(), v.lo()) << name << " " << con->pieceName(g, p);
      EXPECT_EQ(con->pieceBoundMapped(g, p, b).hi(), v.hi()) << name << " " << con->pieceName(g, p);
    }
    for (const auto& [l, v] : aloneLeaves) {
      EXPECT_EQ(leaves[l].lo(), v.lo()) << name << " " << con->leafName(g, l);
      EXPECT_EQ(leaves[l].hi(), v.hi()) << name << " " << con->leafName(g, l);
    }
    for (int l = 0; l < con->numLeaves(g); ++l) {
      // The plain group bounds are the leaves' own, to the bit.
      const Interval one = con->bound(g, l, hull.data());
      EXPECT_EQ(plain[l].lo(), one.lo());
      EXPECT_EQ(plain[l].hi(), one.hi());
      EXPECT_EQ(con->boundMapped(g, l, b).lo(), leaves[l].lo());
      EXPECT_EQ(con->boundMapped(g, l, b).hi(), leaves[l].hi());
      std::vector<int> cand;
      con->candidatePiecesMapped(g, l, b, cand);
      for (const auto& x : samples) {
        const double v = con->value(g, l, x.data());
        ASSERT_TRUE(v >= leaves[l].lo() - 1e-12 && v <= leaves[l].hi() + 1e-12) << name << " " << con->leafName(g, l);
        // The leaf takes +C or -C of a type C piece.
        const bool matched = std::any_of(cand.begin(), cand.end(), [&](int p) {
          const double pv = con->pieceValue(g, p, x.data());
          const bool typeC = con->pieceRef(g, p).type == PrimitiveType::C;
          return std::fabs(pv - v) <= 1e-12 * (1 + std::fabs(v)) || (typeC && std::fabs(pv + v) <= 1e-12 * (1 + std::fabs(v)));
        });
        EXPECT_TRUE(matched) << name << " " << con->leafName(g, l);
      }
    }
    for (int p = 0; p < con->numPieces(g); ++p) {
      const Interval mapped = con->pieceBoundMapped(g, p, b);
      widthMapped += std::min(mapped.width(), 1e3);
      widthHull += std::min(con->pieceBound(g, p, hull.data()).width(), 1e3);
      for (const auto& x : samples) {
        const double v = con->pieceValue(g, p, x.data());
        ASSERT_TRUE(v >= mapped.lo() - 1e-12 && v <= mapped.hi() + 1e-12) << name << " " << con->pieceName(g, p);
      }
    }
    for (int p = 0; p < con->numPieces(g); p += 3)
      for (int q = p + 1; q < con->numPieces(g); q += 7) {
        if (con->canVanishTogetherMapped(g, p, q, b)) continue;
        ++apart;
        const double d0 = con->pieceValue(g, p, samples[0].data()) - con->pieceValue(g, q, samples[0].data());
        for (const auto& x : samples) {
          const double d = con->pieceValue(g, p, x.data()) - con->pieceValue(g, q, x.data());
          ASSERT_GT(d * d0, 0.0) << name << " " << con->pieceName(g, p) << " / " << con->pieceName(g, q);
        }
      }
  }
  EXPECT_LE(widthMapped, widthHull * (1 + 1e-12)) << name;
  if (con->hasCentredForms()) {
    EXPECT_GT(apart, 0) << name;
  }
  std::printf("%s: mapped / hull width %.3f, pairs apart %d\n", name.c_str(), widthMapped / widthHull, apart);
}

INSTANTIATE_TEST_SUITE_P(Robots, Pieces,
                         ::testing::Values("planar_2r", "planar_3r", "puma3", "default_arm", "planar_slider",
                                           "puma3:normalized", "gantry_box:normalized", "free_box:normalized"),
                         [](const auto& info) { return fixtures::robotParamName(info.param); });

// Piece evaluations reuse the body transforms of the last point or box per
// thread. Calls alternating between two configuration spaces of the same
// dimension (different kinematics) at the same point and box must each see
// their own transforms: the critical piece of every leaf equals the leaf's
// value (computed without the reuse), and piece bounds enclose it.
TEST(Pieces, InterleavedSpacesKeepTheirOwnTransforms) {
  auto a = Constraints::build(fixtures::loadSpace("planar_3r"), fixtures::oracleScene("planar_3r", 7));
  auto b = Constraints::build(fixtures::loadSpace("puma3"), fixtures::oracleScene("puma3", 7));
  ASSERT_EQ(a->dimension(), b->dimension());
  const int n = a->dimension();
  std::mt19937 rng(11);
  int checked = 0;
  for (int it = 0; it < 5; ++it) {
    auto xs = fixtures::randomCoordinates(a->space(), rng);
    std::vector<Interval> box(n);
    for (int i = 0; i < n; ++i) box[i] = Interval(xs[i] - 0.01, xs[i] + 0.01);
    for (int g = 0; g < std::min(a->numGroups(), b->numGroups()); g += 3)
      for (int l = 0; l < std::min(a->numLeaves(g), b->numLeaves(g)); l += 4)
        for (const Constraints* c : {a.get(), b.get()}) {
          const PrimitiveRef r = c->criticalPrimitive(g, l, xs.data());
          const int crit = c->pieceIndex(g, r);
          const double v = r.sign * c->value(g, l, xs.data());  // pieces carry +C for -C primitives
          EXPECT_NEAR(c->pieceValue(g, crit, xs.data()), v, 1e-12 * (1 + std::fabs(v)))
              << c->space().robot().name() << " group " << g << " leaf " << l;
          EXPECT_TRUE(c->pieceBound(g, crit, box.data()).contains(v)) << c->space().robot().name();
          ++checked;
        }
  }
  EXPECT_GT(checked, 50);
}

// A planar arm among upright boxes: vertical edges give identically-zero type C
// pieces (reported degenerate); the perturbation removes them.
TEST(Pieces, PerturbationRemovesIdenticallyZeroPieces) {
  auto cs = fixtures::loadSpace("planar_2r");
  geometry::Scene scene;
  scene.frame = "world";
  geometry::Obstacle ob;
  ob.id = "pillar";
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.75, 0.3, 0.15);
  ob.pieces.push_back(geometry::transformed(geometry::makeBox(Eigen::Vector3d(0.15, 0.15, 0.3)), X));
  scene.obstacles.push_back(ob);
  auto countDegenerate = [&](const Constraints& c) {
    int deg = 0;
    std::vector<Interval> box = c.box();
    std::vector<int> cand;
    for (int g = 0; g < c.numGroups(); ++g)
      for (int l = 0; l < c.numLeaves(g); ++l) {
        bool d = false;
        c.candidatePieces(g, l, box.data(), cand, &d);
        deg += d;
      }
    return deg;
  };
  auto plain = Constraints::build(cs, scene);
  ConstraintsOptions o;
  o.perturbation = 1e-2;
  auto turned = Constraints::build(cs, scene, o);
  EXPECT_GT(countDegenerate(*plain), 0);
  EXPECT_EQ(countDegenerate(*turned), 0);
  EXPECT_NE(plain->contentHash(), turned->contentHash());
}

// The perturbed pieces lie inside the originals, so the perturbed free space
// contains the true one: free stays free at random configurations, and the
// perturbation only frees configurations within a small distance of contact.
TEST(Pieces, PerturbedFreeSpaceContainsTheTrueOne) {
  for (const char* name : {"planar_3r", "puma3", "ur5_like"}) {
    auto cs = fixtures::loadSpace(name);
    const geometry::Scene scene = fixtures::oracleScene(name, 11);
    ConstraintsOptions o;
    o.perturbation = 1e-2;
    auto plain = Constraints::build(cs, scene), turned = Constraints::build(cs, scene, o);
    std::mt19937 rng(3);
    EvaluationWorkspace ws;
    int free = 0, blocked = 0, freed = 0;
    for (int it = 0; it < 3000; ++it) {
      auto x = fixtures::randomCoordinates(*cs, rng);
      const bool f0 = plain->isFree(x.data(), ws), f1 = turned->isFree(x.data(), ws);
      if (f0) {
        EXPECT_TRUE(f1) << name << ": a free configuration collides after the perturbation";
      }
      free += f0;
      blocked += !f0;
      freed += !f0 && f1;
    }
    EXPECT_GT(free, 0) << name;
    EXPECT_GT(blocked, 0) << name;
    EXPECT_LT(freed, blocked / 10 + 1) << name;
  }
}

// Type C normalized on a turning link: link1 of the 2R arm against a block
// turned 0.3 rad about z, over boxes of joint1 around 0.3 rad, where the
// horizontal edges of the two become parallel. The normalized pieces' bounds
// stay finite there (held to the distance of the edges' first vertices),
// enclose every sampled value, and each value is at most that distance; away
// from parallel (joint1 around 1.1 rad) the bounds are those of the quotient.
TEST(Pieces, NormalizedTypeCBoundedWhereEdgesTurnParallel) {
  auto cs = fixtures::loadSpace("planar_2r");
  const geometry::Scene scene = fixtures::boxScene("block", {0.3, 0.2, 0.33}, {0.2, 0.7, 0.15}, 0.3);
  ConstraintsOptions o;
  o.normalizeTypeC = true;
  auto con = Constraints::build(cs, scene, o);
  auto plain = con->withNormalizedTypeC(false);
  int g = -1;
  for (int k = 0; k < con->numGroups(); ++k)
    if (!con->pairs()[k].self && con->robotPieces()[con->pairs()[k].robotPiece].link == "link1") g = k;
  ASSERT_GE(g, 0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  int nearParallel = 0, checked = 0;
  for (double centre : {0.3, 1.1}) {
    const std::vector<Interval> box = {Interval(std::tan((centre - 0.01) / 2), std::tan((centre + 0.01) / 2)),
                                       Interval(-0.2, 0.2)};
    for (int p = 0; p < con->numPieces(g); ++p) {
      if (con->pieceRef(g, p).type != PrimitiveType::C) continue;
      const Interval b = con->pieceBound(g, p, box.data());
      const Interval a = plain->pieceBound(g, p, box.data());
      if (a.lo() == 0.0 && a.hi() == 0.0) continue;  // vertical edges: parallel throughout
      EXPECT_TRUE(b.isFinite()) << con->pieceName(g, p) << " at " << centre;
      double leastSine = 1.0;
      for (int sIdx = 0; sIdx < 100; ++sIdx) {
        const std::vector<double> y = {box[0].lo() + box[0].width() * U(rng), box[1].lo() + box[1].width() * U(rng)};
        const double v = con->pieceValue(g, p, y.data()), w = plain->pieceValue(g, p, y.data());
        EXPECT_TRUE(b.contains(v)) << con->pieceName(g, p) << ": " << v << " outside [" << b.lo() << ", " << b.hi() << "]";
        EXPECT_EQ(v > 0, w > 0);
        EXPECT_EQ(v < 0, w < 0);
        if (v != 0.0) leastSine = std::min(leastSine, std::fabs(w / v));
        PlacedPiece P, Q;
        con->placePair(g, y.data(), P, Q);
        const PrimitiveRef r = con->pieceRef(g, p);
        const double reach = (Q.vertices[Q.shape->edges[r.b].v0] - P.vertices[P.shape->edges[r.a].v0]).norm();
        EXPECT_LE(std::fabs(v), reach * (1 + 1e-12) + 1e-15);
        ++checked;
      }
      nearParallel += centre == 0.3 && leastSine < 0.01;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(nearParallel, 0);  // the boxes around 0.3 rad do hold nearly parallel edges
}

TEST(InsetTurned, StaysInsideTheOriginalAndKeepsTopology) {
  std::mt19937 rng(1);
  std::normal_distribution<double> N(0, 1);
  const geometry::Polyhedron box = geometry::makeBox(Eigen::Vector3d(0.4, 0.1, 0.25));
  for (double angle : {1e-4, 1e-2, 0.2}) {
    const Eigen::Vector3d axis(N(rng), N(rng), N(rng));
    const geometry::Polyhedron t = geometry::insetTurned(box, angle, axis);
    ASSERT_EQ(t.vertices.size(), box.vertices.size());
    ASSERT_EQ(t.faces.size(), box.faces.size());
    EXPECT_TRUE(geometry::isConvex(t));
    for (const auto& v : t.vertices)
      for (const auto& f : box.faces) EXPECT_LE(geometry::faceDistance(f, v), 0.0) << angle;
    EXPECT_LT(geometry::volume(t), geometry::volume(box));
    EXPECT_GT(geometry::volume(t), geometry::volume(box) * (1 - 30 * angle));
    // The faces turned by at most the angle, and some face by at least half of it.
    double most = 0.0;
    for (size_t f = 0; f < box.faces.size(); ++f) {
      const double a = std::acos(std::min(1.0, t.faces[f].normal.dot(box.faces[f].normal)));
      EXPECT_LE(a, angle * (1 + 1e-6) + 1e-7);
      most = std::max(most, a);
    }
    EXPECT_GE(most, 0.5 * angle);
  }
}

namespace {
// Two fingers on a base, each turned by its own joint, or the second
// mimicking the first; a block beside them.
std::shared_ptr<const Constraints> fingers(bool mimic) {
  auto finger = [mimic](const std::string& name, double y) {
    return "<link name=\"" + name + "\"><collision><origin xyz=\"0.3 0 0\"/><geometry><box size=\"0.6 0.1 0.1\"/>"
           "</geometry></collision></link>"
           "<joint name=\"j_" + name + "\" type=\"revolute\"><parent link=\"base\"/><child link=\"" + name +
           "\"/><origin xyz=\"0 " + std::to_string(y) + " 0\"/><axis xyz=\"0 0 1\"/>"
           "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>" +
           (mimic && name == "f2" ? "<mimic joint=\"j_f1\" multiplier=\"-1\"/>" : "") + "</joint>";
  };
  const std::string xml = "<robot name=\"fingers\"><link name=\"base\"/>" + finger("f1", 0.3) + finger("f2", -0.3) +
                          "</robot>";
  auto model = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfString(xml));
  auto space = std::make_shared<const cspace::ConfigurationSpace>(model, cspace::GroupSpec{});
  return Constraints::build(space, geometry::loadSceneString(R"(frame: world
objects:
  - id: block
    type: box
    dimensions: [0.2, 0.2, 0.2]
    position: [0.8, -0.6, 0]
)", "."));
}
}  // namespace

// A pair whose bodies a coordinate moves both or neither is flat along it:
// the second finger against the block does not depend on the first finger's
// joint. When the second finger mimics the first, the first joint's
// coordinate turns it too, and no flat direction is claimed.
TEST(Pieces, FlatDirectionOnlyWhereNoCoordinateMovesOneBodyOfThePair) {
  for (bool mimic : {false, true}) {
    auto con = fingers(mimic);
    int checked = 0, movedByFirst = 0;
    for (int g = 0; g < con->numGroups(); ++g) {
      const std::string name = con->pieceName(g, 0);
      if (name.find("f2") == std::string::npos || name.find("block") == std::string::npos) continue;
      for (int p = 0; p < con->numPieces(g); ++p) {
        std::vector<Interval> d(con->dimension());
        const bool flat = con->pieceFlatDirection(g, p, d.data());
        // Turning the first finger's coordinate (the only one, with the mimic)
        // leaves the pair's pieces unchanged exactly when they are flat along it.
        std::vector<double> x(con->dimension(), 0.1), y = x;
        y[0] += 0.3;
        const bool moved = std::fabs(con->pieceValue(g, p, x.data()) - con->pieceValue(g, p, y.data())) > 1e-12;
        if (mimic) {
          EXPECT_FALSE(flat) << name;
        } else {
          ASSERT_TRUE(flat) << name;
          for (int i = 0; i < con->dimension(); ++i) EXPECT_TRUE(d[i] == Interval(0.0) || d[i] == Interval(1.0));
          if (d[0] == Interval(1.0)) {
            EXPECT_FALSE(moved) << name;
          }
        }
        movedByFirst += moved;
        ++checked;
      }
    }
    EXPECT_GT(checked, 0) << mimic;
    if (mimic) {
      EXPECT_GT(movedByFirst, 0);  // the mimic turns the second finger with the first coordinate
    }
  }
}

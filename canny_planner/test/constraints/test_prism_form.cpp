// The planar (prism) form of Constraints: same free set as the wedge form,
// pieces that enclose the leaves, refusal where the reduction does not hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/QR>

#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/cspace/group_spec.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/shapes.h"
#include "oracle_scene.h"

using namespace canny;
using namespace canny::constraints;
using algebra::Interval;

namespace {

/// Upright boxes and a post at random yaw through the arm's layer, one box
/// above it (its pairs are always free), none coplanar with a link face.
geometry::Scene uprightScene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  geometry::Scene scene;
  auto add = [&](const std::string& id, geometry::Polyhedron p, double z) {
    const double r = 0.3 + 0.8 * U(rng), a = 2 * M_PI * U(rng);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(2 * M_PI * U(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
    geometry::Obstacle ob;
    ob.id = id;
    ob.pieces.push_back(geometry::transformed(p, X));
    scene.obstacles.push_back(ob);
  };
  for (int i = 0; i < 6; ++i)
    add("box" + std::to_string(i),
        geometry::makeBox(Eigen::Vector3d(0.05 + 0.2 * U(rng), 0.05 + 0.2 * U(rng), 0.33), "box" + std::to_string(i)),
        0.165);
  add("post", geometry::makeCylinder(0.06, 0.33, 12, "post"), 0.165);
  add("shelf", geometry::makeBox(Eigen::Vector3d(0.3, 0.3, 0.05), "shelf"), 0.6);
  return scene;
}

double rhoOf(const MinMaxSet& s, const double* x) {
  double rho = std::numeric_limits<double>::infinity();
  for (int g = 0; g < s.numGroups(); ++g) {
    double mx = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < s.numLeaves(g); ++l) mx = std::max(mx, s.value(g, l, x));
    rho = std::min(rho, mx);
  }
  return rho;
}

/// Over random boxes, every group's leaves bounded at once (groupBounds) and
/// each leaf alone (bound) are, to the bit, the min of the source pieces'
/// own enclosures (Constraints::pieceBound of each piece's representative,
/// lifted), as the prism form's pieces stand for them.
void expectGroupBoundsAreTheirPieces(const PrismForm& pf, const Constraints& con, const cspace::ConfigurationSpace& cs,
                                     unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> W(0.001, 0.1);
  const int n = pf.dimension();
  int compared = 0;
  for (int it = 0; it < 40; ++it) {
    auto x = fixtures::randomCoordinates(cs, rng);
    std::vector<Interval> box(n);
    for (int i = 0; i < n; ++i) box[i] = Interval(x[i] - W(rng), x[i] + W(rng));
    for (int g = 0; g < pf.numGroups(); ++g) {
      std::vector<Interval> leaves(pf.numLeaves(g));
      pf.groupBounds(g, box.data(), leaves.data());
      std::vector<Interval> pieces(pf.numPieces(g));
      for (int p = 0; p < pf.numPieces(g); ++p) {
        const int rep = pf.representative(g, p);
        const Interval v = con.pieceBound(pf.sourceGroup(g), con.pieceIndex(pf.sourceGroup(g), pf.pieceRef(g, rep)),
                                          box.data());
        pieces[p] = pf.lift() > 0.0 ? v + Interval(pf.lift()) : v;
      }
      for (int l = 0; l < pf.numLeaves(g); ++l) {
        Interval m;
        for (int k = 0; k < pf.leafSize(g, l); ++k) {
          const Interval& v = pieces[pf.pieceOffset(g, l) + k];
          m = k == 0 ? v : algebra::min(m, v);
        }
        const Interval alone = pf.bound(g, l, box.data());
        ASSERT_EQ(leaves[l].lo(), m.lo()) << pf.leafName(g, l);
        ASSERT_EQ(leaves[l].hi(), m.hi()) << pf.leafName(g, l);
        ASSERT_EQ(alone.lo(), m.lo()) << pf.leafName(g, l);
        ASSERT_EQ(alone.hi(), m.hi()) << pf.leafName(g, l);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100);
}

} // namespace

class PrismFormRobots : public ::testing::TestWithParam<const char*> {};

// At random configurations the prism form and the wedge form agree on the
// sign of rho (away from the boundary, where rounding may differ).
TEST_P(PrismFormRobots, SameFreeSetAsTheWedgeForm) {
  const std::string name = GetParam();
  auto cs = fixtures::loadSpace(name);
  auto con = Constraints::build(cs, uprightScene(3));
  std::string why;
  auto pf = PrismForm::build(con, &why);
  ASSERT_TRUE(pf) << why;
  EXPECT_GE(pf->numDroppedPairs(), 1);  // the shelf above the arm
  EXPECT_LT(pf->numGroups(), con->numGroups());
  std::mt19937 rng(11);
  int free = 0, blocked = 0;
  for (int it = 0; it < 3000; ++it) {
    auto x = fixtures::randomCoordinates(*cs, rng);
    const double a = rhoOf(*con, x.data()), b = rhoOf(*pf, x.data());
    if (std::fabs(a) < 1e-9) continue;
    ASSERT_EQ(a > 0, b > 0) << name << " wedge rho " << a << " prism rho " << b;
    (a > 0 ? free : blocked)++;
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(blocked, 100);
}

// Leaf values are values of candidate pieces; piece bounds enclose samples;
// every piece is a type A or B primitive (no type C).
TEST_P(PrismFormRobots, PiecesEncloseTheLeaves) {
  const std::string name = GetParam();
  auto cs = fixtures::loadSpace(name);
  auto pf = PrismForm::build(Constraints::build(cs, uprightScene(4)));
  ASSERT_TRUE(pf);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> W(0.001, 0.05), U(0, 1);
  const int n = pf->dimension();
  for (int it = 0; it < 200; ++it) {
    const int g = std::uniform_int_distribution<int>(0, pf->numGroups() - 1)(rng);
    const int l = std::uniform_int_distribution<int>(0, pf->numLeaves(g) - 1)(rng);
    auto x = fixtures::randomCoordinates(*cs, rng);
    std::vector<Interval> box(n);
    for (int i = 0; i < n; ++i) {
      const double w = W(rng);
      box[i] = Interval(x[i] - w, x[i] + w);
    }
    std::vector<int> cand;
    pf->candidatePieces(g, l, box.data(), cand);
    ASSERT_FALSE(cand.empty());
    const Interval lb = pf->bound(g, l, box.data());
    for (int s = 0; s < 5; ++s) {
      std::vector<double> y(n);
      for (int i = 0; i < n; ++i) y[i] = box[i].lo() + box[i].width() * U(rng);
      const double v = pf->value(g, l, y.data());
      EXPECT_TRUE(lb.contains(v));
      bool matched = false;
      for (int p : cand) {
        const double pv = pf->pieceValue(g, p, y.data());
        EXPECT_TRUE(pf->pieceBound(g, p, box.data()).contains(pv));
        matched = matched || std::fabs(pv - v) <= 1e-12 * (1 + std::fabs(v));
      }
      EXPECT_TRUE(matched) << name << " leaf " << pf->leafName(g, l);
    }
    for (int p = 0; p < pf->numPieces(g); ++p) EXPECT_NE(pf->pieceRef(g, p).type, PrimitiveType::C);
  }
}

// The leaves of a pair at once (each face and cap vertex placed once) are the
// leaves the pieces give one by one, to the bit.
TEST_P(PrismFormRobots, GroupBoundsAreTheirPiecesAtOnce) {
  auto cs = fixtures::loadSpace(GetParam());
  auto con = Constraints::build(cs, uprightScene(6));
  auto pf = PrismForm::build(con);
  ASSERT_TRUE(pf);
  expectGroupBoundsAreTheirPieces(*pf, *con, *cs, 17);
  // A group or leaf out of range is an error that names it.
  std::vector<Interval> box(pf->dimension(), Interval(0.0)), out(64);
  EXPECT_THROW(pf->groupBounds(pf->numGroups(), box.data(), out.data()), Error);
  EXPECT_THROW(pf->bound(0, pf->numLeaves(0), box.data()), Error);
  EXPECT_THROW(pf->bound(-1, 0, box.data()), Error);
}

INSTANTIATE_TEST_SUITE_P(Planar, PrismFormRobots, ::testing::Values("planar_2r", "planar_3r", "default_arm"));

// A translating robot with an edge parallel to an obstacle's: pieces that
// are the same affine function are merged, and every piece value is at least
// the exact primitive it stands for (so the set contains the exact one) and
// within lift() of it. The post is turned by 1e-13 rad, so the merged pieces
// differ by a few 1e-14 m: without the lift the representative would lie
// below some of the pieces it stands for.
TEST(PrismForm, MergedDuplicatesLiftTheSetOverTheExactOne) {
  auto cs = fixtures::loadSpace("planar_slider");
  geometry::Scene scene;
  geometry::Obstacle ob;
  ob.id = "post";
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(1e-13, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, 0.0, 0.15);
  ob.pieces.push_back(geometry::transformed(geometry::makeBox(Eigen::Vector3d(0.3, 0.3, 0.3), "post"), X));
  scene.obstacles.push_back(ob);
  auto con = Constraints::build(cs, scene);
  auto pf = PrismForm::build(con);
  ASSERT_TRUE(pf);
  // The triangle's edge at x = -0.1 against the post's faces of normal +-x:
  // two box vertices against the triangle's face, two triangle vertices
  // against the box's face, one function.
  EXPECT_GE(pf->numMergedPieces(), 3);
  EXPECT_GT(pf->lift(), 1e-15);
  EXPECT_LE(pf->lift(), 1e-12);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> W(0.001, 0.2);
  double below = 0.0;  // how far a representative alone falls below a piece it stands for
  for (int it = 0; it < 500; ++it) {
    auto x = fixtures::randomCoordinates(*cs, rng);
    std::vector<Interval> box(x.size());
    for (size_t i = 0; i < x.size(); ++i) box[i] = Interval(x[i] - W(rng), x[i] + W(rng));
    for (int g = 0; g < pf->numGroups(); ++g) {
      for (int p = 0; p < pf->numPieces(g); ++p) {
        const int src = con->pieceIndex(pf->sourceGroup(g), pf->pieceRef(g, p));
        const double exact = con->pieceValue(pf->sourceGroup(g), src, x.data());
        const double here = pf->pieceValue(g, p, x.data());
        ASSERT_GE(here, exact - 4e-16) << pf->pieceName(g, p);
        ASSERT_LE(here - exact, 2 * pf->lift() + 4e-16) << pf->pieceName(g, p);
        EXPECT_GE(pf->pieceBound(g, p, box.data()).hi(), exact) << pf->pieceName(g, p);
        below = std::max(below, exact - (here - pf->lift()));
      }
      for (int l = 0; l < pf->numLeaves(g); ++l) {
        std::vector<int> cand;
        pf->candidatePieces(g, l, box.data(), cand);
        for (int p : cand) EXPECT_EQ(pf->representative(g, p), p);  // merged pieces are named by their representative
      }
    }
  }
  EXPECT_GT(below, 1e-15);  // the lift is needed
  expectGroupBoundsAreTheirPieces(*pf, *con, *cs, 19);  // merged pieces take their representative's bounds
  // The same robot among boxes at generic yaw has no duplicates.
  auto generic = PrismForm::build(Constraints::build(cs, uprightScene(3)));
  ASSERT_TRUE(generic);
  EXPECT_EQ(generic->numMergedPieces(), 0);
  EXPECT_EQ(generic->lift(), 0.0);
}

// Over a rotated box (a box of y mapped by x = c + M (y - mid), M orthogonal,
// as the roadmap's generic rotation does) the centred forms enclose every
// sampled piece and leaf value, keep the candidate piece of every sampled
// leaf value, and are tighter than the enclosures over the box's hull.
TEST(PrismForm, CentredFormsOverRotatedBoxesEncloseAndTighten) {
  for (const char* name : {"planar_2r", "planar_3r", "default_arm", "planar_slider"}) {
    auto cs = fixtures::loadSpace(name);
    auto con = Constraints::build(cs, uprightScene(6));
    ASSERT_TRUE(con->hasCentredForms()) << name;
    auto pf = PrismForm::build(con);
    ASSERT_TRUE(pf) << name;
    const int n = pf->dimension();
    std::mt19937 rng(17);
    std::normal_distribution<double> G(0, 1);
    std::uniform_real_distribution<double> W(0.002, 0.03), U(-1, 1);
    double widthMapped = 0, widthHull = 0;
    int removedLeaves = 0, apartPairs = 0;
    for (int it = 0; it < 60; ++it) {
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) = G(rng);
      const Eigen::MatrixXd M = Eigen::HouseholderQR<Eigen::MatrixXd>(A).householderQ();
      std::vector<Interval> map(n * n);
      std::vector<double> radius(n);
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) map[i * n + k] = Interval(M(i, k));
      for (int k = 0; k < n; ++k) radius[k] = W(rng);
      const auto c = fixtures::randomCoordinates(*cs, rng);
      std::vector<Interval> hull(n), centre(n);
      for (int i = 0; i < n; ++i) {
        centre[i] = Interval(c[i]);
        hull[i] = centre[i];
        for (int k = 0; k < n; ++k) hull[i] = hull[i] + map[i * n + k] * Interval(-radius[k], radius[k]);
      }
      MappedBox b;
      b.hull = hull.data();
      b.centre = centre.data();
      b.map = map.data();
      b.radius = radius.data();
      b.k = n;
      std::vector<std::vector<double>> samples;
      for (int s = 0; s < 6; ++s) {
        Eigen::VectorXd y(n);
        for (int k = 0; k < n; ++k) y[k] = U(rng) * radius[k];
        const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(c.data(), n) + M * y;
        samples.emplace_back(x.data(), x.data() + n);
      }
      for (int g = 0; g < pf->numGroups(); ++g) {
        std::vector<Interval> leaves(pf->numLeaves(g));
        pf->groupBoundsMapped(g, b, leaves.data());
        for (int p = 0; p < pf->numPieces(g); ++p) {
          const Interval mapped = pf->pieceBoundMapped(g, p, b), plain = pf->pieceBound(g, p, hull.data());
          widthMapped += mapped.width();
          widthHull += plain.width();
          for (const auto& x : samples) {
            const double v = pf->pieceValue(g, p, x.data());
            ASSERT_GE(v, mapped.lo() - 1e-12) << name << " " << pf->pieceName(g, p);
            ASSERT_LE(v, mapped.hi() + 1e-12) << name << " " << pf->pieceName(g, p);
          }
        }
        // The leaves kept as possible maxima carry the group's value.
        std::vector<int> maximal(pf->numLeaves(g));
        for (int l = 0; l < pf->numLeaves(g); ++l) maximal[l] = l;
        pf->maximalLeavesMapped(g, b, maximal);
        for (const auto& x : samples) {
          double all = -1e300, kept = -1e300;
          for (int l = 0; l < pf->numLeaves(g); ++l) all = std::max(all, pf->value(g, l, x.data()));
          for (int l : maximal) kept = std::max(kept, pf->value(g, l, x.data()));
          ASSERT_EQ(all, kept) << name << " group " << g;
        }
        removedLeaves += pf->numLeaves(g) - static_cast<int>(maximal.size());
        // Pieces that cannot vanish together keep the sign of their difference.
        for (int p = 0; p < pf->numPieces(g); p += 3)
          for (int q = p + 1; q < pf->numPieces(g); q += 5) {
            if (pf->canVanishTogetherMapped(g, p, q, b)) continue;
            ++apartPairs;
            const double d0 = pf->pieceValue(g, p, samples[0].data()) - pf->pieceValue(g, q, samples[0].data());
            for (const auto& x : samples) {
              const double d = pf->pieceValue(g, p, x.data()) - pf->pieceValue(g, q, x.data());
              ASSERT_GT(d * d0, 0.0) << name << " " << pf->pieceName(g, p) << " / " << pf->pieceName(g, q);
            }
          }
        for (int l = 0; l < pf->numLeaves(g); ++l) {
          EXPECT_EQ(pf->boundMapped(g, l, b).lo(), leaves[l].lo());
          std::vector<int> cand;
          pf->candidatePiecesMapped(g, l, b, cand);
          for (const auto& x : samples) {
            const double v = pf->value(g, l, x.data());
            EXPECT_GE(v, leaves[l].lo() - 1e-12);
            EXPECT_LE(v, leaves[l].hi() + 1e-12);
            const bool matched = std::any_of(cand.begin(), cand.end(), [&](int p) {
              return std::fabs(pf->pieceValue(g, p, x.data()) - v) <= 1e-12 * (1 + std::fabs(v));
            });
            EXPECT_TRUE(matched) << name << " " << pf->leafName(g, l);
          }
        }
      }
    }
    // Measured: 0.35-0.45 of the hull's widths for the arms, 0.81 for the
    // translating robot (affine pieces: only the wrapping is saved).
    EXPECT_LT(widthMapped, (std::string(name) == "planar_slider" ? 0.9 : 0.6) * widthHull) << name;
    RecordProperty(std::string("mapped_over_hull_") + name, std::to_string(widthMapped / widthHull));
    EXPECT_GT(apartPairs, 0) << name;
    std::printf("%s: centred / hull width %.3f, leaves removed %d, pieces apart %d\n", name, widthMapped / widthHull,
                removedLeaves, apartPairs);
  }
}

// Where the reduction does not hold the form is refused, naming the reason.
// With exact contacts (the roadmap's option) every prism lies a few um inside
// the given one on a grid, each side plane passes exactly through its two
// bottom vertices, and on every contact curve all its pieces vanish: a point
// that Newton's method puts on a curve's own pair zeroes the other two pieces
// too, and a point on a mixed pair lies on one of its two curves.
TEST(PrismForm, ExactContactsPutSidesThroughTheirVerticesAndFourPiecesOnEachCurve) {
  auto cs = fixtures::loadSpace("planar_3r");
  auto con = Constraints::build(cs, uprightScene(5));
  PrismFormOptions po;
  po.exactContacts = true;
  auto pf = PrismForm::build(con, nullptr, po);
  ASSERT_TRUE(pf);
  ASSERT_TRUE(pf->exactContacts());
  auto plain = PrismForm::build(con);
  ASSERT_TRUE(plain);
  EXPECT_FALSE(plain->exactContacts());
  std::vector<MinMaxSet::ContactCurve> curves;
  for (int p = 1; p < plain->numPieces(0); ++p) EXPECT_FALSE(plain->contactCurves(0, 0, p, curves));

  auto checkShape = [](const geometry::Polyhedron& S, const geometry::Polyhedron& old) {
    double zlo = S.vertices[0].z();
    for (const auto& v : S.vertices) zlo = std::min(zlo, v.z());
    for (const auto& f : S.faces) {
      if (f.normal.z() != 0.0) continue;
      int bottom = 0;
      for (int v : f.vertices) {
        const Eigen::Vector3d& p = S.vertices[v];
        if (p.z() != zlo) continue;
        ++bottom;
        EXPECT_EQ(f.normal.x() * p.x() + f.normal.y() * p.y(), f.offset) << S.name;  // exactly on its side
      }
      EXPECT_EQ(bottom, 2) << S.name;
    }
    for (size_t v = 0; v < S.vertices.size(); ++v) {
      for (const auto& f : old.faces) EXPECT_LT(f.normal.dot(S.vertices[v]) - f.offset, 0.0) << S.name;  // inside
      const double moved = (S.vertices[v] - old.vertices[v]).norm();
      EXPECT_GT(moved, 1e-6) << S.name;  // a few um
      EXPECT_LT(moved, 1e-5) << S.name;
    }
  };
  for (size_t i = 0; i < con->robotPieces().size(); ++i)
    checkShape(pf->constraints().robotPieces()[i].shape, con->robotPieces()[i].shape);
  for (size_t j = 0; j < con->obstaclePieces().size(); ++j)
    checkShape(pf->constraints().obstaclePieces()[j].shape, con->obstaclePieces()[j].shape);

  // Newton's method (minimum-norm steps) on pieces p and q from random starts.
  std::mt19937 rng(4);
  auto vanish = [&](int g, const MinMaxSet::ContactCurve& k, const std::vector<double>& x) {
    for (int r : k.pieces)
      if (std::abs(pf->pieceValue(g, r, x.data())) > 1e-11) return false;
    return true;
  };
  int own = 0, mixed = 0;
  for (int g = 0; g < pf->numGroups(); ++g)
    for (int p = 0; p < pf->numPieces(g); ++p)
      for (int q = p + 1; q < pf->numPieces(g); ++q) {
        if (!pf->contactCurves(g, p, q, curves)) continue;
        for (const auto& k : curves) {
          EXPECT_EQ(k.pieces.size(), 4u);
          EXPECT_NE(std::find(k.pieces.begin(), k.pieces.end(), k.p), k.pieces.end());
          EXPECT_NE(std::find(k.pieces.begin(), k.pieces.end(), k.q), k.pieces.end());
        }
        for (int trial = 0; trial < 3; ++trial) {
          std::vector<double> x = fixtures::randomCoordinates(*cs, rng);
          if (!fixtures::newtonOntoPieces(*pf, g, p, q, x)) continue;
          if (curves.size() == 1) {
            ++own;
            EXPECT_TRUE(vanish(g, curves[0], x)) << pf->pieceName(g, p) << " | " << pf->pieceName(g, q);
          } else {
            ++mixed;
            EXPECT_TRUE(vanish(g, curves[0], x) || vanish(g, curves[1], x))
                << pf->pieceName(g, p) << " | " << pf->pieceName(g, q);
          }
        }
      }
  EXPECT_GT(own, 50);
  EXPECT_GT(mixed, 50);

  // A translating robot keeps its relative orientations: the merge of
  // parallel-edge pieces applies there instead.
  auto slider = PrismForm::build(Constraints::build(fixtures::loadSpace("planar_slider"), uprightScene(5)), nullptr, po);
  ASSERT_TRUE(slider);
  EXPECT_FALSE(slider->exactContacts());

  // Refused where a rotation would not be exact or two links keep their
  // relative orientation: a joint outside the group held at its lower limit
  // (0.5 rad: cos and sin rounded), and links 1 and 3 of an arm whose joints 2
  // and 3 are prismatic.
  auto arm = [](const char* j2, const char* j3, const char* j4) {
    auto link = [](const std::string& name, double length) {
      return "<link name=\"" + name + "\"><collision><origin xyz=\"" + std::to_string(length / 2) +
             " 0 0.15\"/><geometry><box size=\"" + std::to_string(length) + " 0.06 0.1\"/></geometry></collision></link>";
    };
    auto joint = [](const std::string& name, const std::string& parent, const std::string& child, double x,
                    const std::string& spec) {
      return "<joint name=\"" + name + "\" " + spec.substr(0, spec.find('|')) + "><parent link=\"" + parent +
             "\"/><child link=\"" + child + "\"/><origin xyz=\"" + std::to_string(x) + " 0 0\"/>" +
             spec.substr(spec.find('|') + 1) + "</joint>";
    };
    const std::string revolute = "type=\"revolute\"|<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
    std::string urdf = "<robot name=\"arm\"><link name=\"base\"/>" + link("l1", 0.5) + link("l2", 0.4) + link("l3", 0.3) +
                       link("l4", 0.2) + joint("joint1", "base", "l1", 0.0, revolute) + joint("joint2", "l1", "l2", 0.5, j2) +
                       joint("joint3", "l2", "l3", 0.4, j3) + joint("joint4", "l3", "l4", 0.3, j4) + "</robot>";
    auto model = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfString(urdf));
    return std::make_shared<const cspace::ConfigurationSpace>(model,
                                                              cspace::parseGroupSpec("group: [joint1, joint2, joint3]"));
  };
  const std::string revolute = "type=\"revolute\"|<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
  const std::string held = "type=\"revolute\"|<axis xyz=\"0 0 1\"/><limit lower=\"0.5\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
  const std::string slide = "type=\"prismatic\"|<axis xyz=\"1 0 0\"/><limit lower=\"0\" upper=\"0.2\" effort=\"1\" velocity=\"1\"/>";
  auto exactFor = [&](const std::shared_ptr<const cspace::ConfigurationSpace>& space) {
    auto f = PrismForm::build(Constraints::build(space, uprightScene(5)), nullptr, po);
    return f && f->exactContacts();
  };
  EXPECT_TRUE(exactFor(arm(revolute.c_str(), revolute.c_str(), revolute.c_str())));  // joint4 held at 0
  EXPECT_FALSE(exactFor(arm(revolute.c_str(), revolute.c_str(), held.c_str())));
  EXPECT_FALSE(exactFor(arm(slide.c_str(), slide.c_str(), revolute.c_str())));
}

TEST(PrismForm, RefusedForSpatialArmsAndNonPrismPieces) {
  std::string why;
  EXPECT_FALSE(PrismForm::build(Constraints::build(fixtures::loadSpace("puma3"), uprightScene(1)), &why));
  EXPECT_NE(why.find("joint"), std::string::npos) << why;
  geometry::Scene tilted = uprightScene(1);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.6, 0.2, 0.15);
  geometry::Obstacle ob;
  ob.id = "leaning";
  ob.pieces.push_back(geometry::transformed(geometry::makeBox(Eigen::Vector3d(0.1, 0.1, 0.3), "leaning/box"), X));
  tilted.obstacles.push_back(ob);
  why.clear();
  EXPECT_FALSE(PrismForm::build(Constraints::build(fixtures::loadSpace("planar_2r"), tilted), &why));
  EXPECT_NE(why.find("leaning/box"), std::string::npos) << why;
}

#pragma once
// Test and benchmark fixtures: robots from config/robots with a seeded scene
// of eleven obstacles (boxes, a prism, a triangle mesh and an octree), and
// FCL convex copies of our polyhedra for the oracle.

#include <memory>
#include <random>
#include <string>

#include <Eigen/QR>
#include <fcl/fcl.h>
#include <octomap/OcTree.h>

#include "canny_planner/constraints/constraints.h"
#include "canny_planner/geometry/mesh_loader.h"
#include "canny_planner/geometry/octomap_boxes.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/shapes.h"

namespace canny::fixtures {

inline std::string robotFile(const std::string& name) {
  return std::string(CANNY_SOURCE_DIR) + "/config/robots/" + name;
}

inline std::shared_ptr<const cspace::ConfigurationSpace> loadSpace(const std::string& name) {
  auto robot = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfFile(robotFile(name + ".urdf")));
  return std::make_shared<const cspace::ConfigurationSpace>(robot,
                                                            cspace::loadGroupSpecFile(robotFile(name + ".yaml")));
}

/// A test parameter naming a robot of config/robots, optionally with
/// ":normalized" for its constraints with type C normalized
/// (ConstraintsOptions::normalizeTypeC).
struct RobotParam {
  std::string robot;
  constraints::ConstraintsOptions options;
};

inline RobotParam robotParam(const std::string& param) {
  RobotParam r;
  const auto colon = param.find(':');
  r.robot = param.substr(0, colon);
  r.options.normalizeTypeC = colon != std::string::npos && param.substr(colon + 1) == "normalized";
  return r;
}

/// The gtest name of such a parameter.
inline std::string robotParamName(const std::string& param) {
  std::string s = param;
  for (char& c : s)
    if (c == ':') c = '_';
  return s;
}

/// A scene of one box obstacle `id` (its piece "<id>/box") of the given size,
/// centred at `centre` and turned by `turn` radians about z.
inline geometry::Scene boxScene(const std::string& id, const Eigen::Vector3d& size, const Eigen::Vector3d& centre,
                                double turn = 0.0) {
  geometry::Scene scene;
  geometry::Obstacle ob;
  ob.id = id;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = centre;
  ob.pieces.push_back(geometry::transformed(geometry::makeBox(size, id + "/box"), X));
  scene.obstacles.push_back(ob);
  return scene;
}

/// Where obstacles go: an annulus [rMin, rMax] around `center` in xy, heights in [zMin, zMax].
struct SceneRegion {
  double rMin, rMax, zMin, zMax;
  bool tilt; ///< random 3-D orientation (else about z only)
};

/// Uniform random unit quaternion from three uniforms (Shoemake's method).
inline Eigen::Quaterniond randomQuaternion(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  const double u1 = U(rng), u2 = U(rng), u3 = U(rng);
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(b * std::cos(2 * M_PI * u3), a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2),
                            b * std::sin(2 * M_PI * u3));
}

inline SceneRegion regionFor(const std::string& robot) {
  if (robot == "ur5_like") return {0.3, 0.8, -0.2, 0.8, true};
  if (robot == "puma3") return {0.35, 0.9, 0.2, 1.2, true};
  if (robot == "free_box") return {0.0, 1.4, 0.1, 1.4, true};
  if (robot == "se2_polygon") return {0.3, 1.8, 0.0, 0.0, false};
  return {0.45, 1.1, 0.0, 0.0, false}; // planar arms and default_arm
}

/// Eleven obstacles; planar robots get obstacles spanning z in [0, 0.33] so
/// that no face is coplanar with a link face (link faces lie at 0.05 .. 0.25).
inline geometry::Scene oracleScene(const std::string& robot, unsigned seed) {
  const SceneRegion reg = regionFor(robot);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  auto pose = [&]() {
    const double r = reg.rMin + (reg.rMax - reg.rMin) * U(rng), a = 2 * M_PI * U(rng);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const bool planar = reg.zMax == reg.zMin;
    X.translation() = Eigen::Vector3d(r * std::cos(a), r * std::sin(a),
                                      planar ? 0.165 : reg.zMin + (reg.zMax - reg.zMin) * U(rng));
    if (reg.tilt)
      X.linear() = randomQuaternion(rng).toRotationMatrix();
    else
      X.linear() = Eigen::AngleAxisd(2 * M_PI * U(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return X;
  };
  geometry::Scene scene;
  for (int i = 0; i < 8; ++i) {
    const bool planar = reg.zMax == reg.zMin;
    Eigen::Vector3d size(0.05 + 0.2 * U(rng), 0.05 + 0.2 * U(rng), planar ? 0.33 : 0.05 + 0.2 * U(rng));
    geometry::Obstacle ob;
    ob.id = "box" + std::to_string(i);
    ob.pieces.push_back(geometry::transformed(geometry::makeBox(size, ob.id + "/box"), pose()));
    scene.obstacles.push_back(ob);
  }
  {
    geometry::Obstacle ob;
    ob.id = "post";
    ob.pieces.push_back(geometry::transformed(geometry::makeCylinder(0.06, 0.33, 12, "post/cylinder"), pose()));
    scene.obstacles.push_back(ob);
  }
  {
    // An irregular octahedron as a triangle mesh.
    std::vector<Eigen::Vector3d> v = {{0.12, 0, 0}, {-0.09, 0, 0}, {0, 0.1, 0}, {0, -0.07, 0}, {0.01, 0.02, 0.165}, {-0.02, 0.01, -0.165}};
    std::vector<std::array<int, 3>> t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    geometry::Obstacle ob;
    ob.id = "mesh";
    const Eigen::Isometry3d X = pose();
    for (auto& p : geometry::polyhedraFromTriangles(v, t, "mesh")) ob.pieces.push_back(geometry::transformed(p, X));
    scene.obstacles.push_back(ob);
  }
  {
    octomap::OcTree tree(0.05);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 6; ++k)
          if ((i + j + k) % 4 != 3) tree.updateNode(octomap::point3d(0.025 + 0.05 * i, 0.025 + 0.05 * j, 0.025 + 0.05 * k), true);
    Eigen::Isometry3d X = pose();
    // Cells span z in [-0.013, 0.287]: no cell face is coplanar with a link face.
    if (reg.zMax == reg.zMin) X.translation().z() = -0.013;
    geometry::Obstacle ob;
    ob.id = "octomap";
    ob.pieces = geometry::octreeBoxes(tree, X, "octomap");
    scene.obstacles.push_back(ob);
  }
  return scene;
}

inline std::shared_ptr<fcl::Convex<double>> toFcl(const geometry::Polyhedron& p) {
  auto verts = std::make_shared<std::vector<fcl::Vector3d>>(p.vertices.begin(), p.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& f : p.faces) {
    faces->push_back(static_cast<int>(f.vertices.size()));
    for (int v : f.vertices) faces->push_back(v);
  }
  return std::make_shared<fcl::Convex<double>>(verts, static_cast<int>(p.faces.size()), faces);
}

inline fcl::Transform3d toFclPose(const cspace::HTransform<double>& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T.linear()(i, j) = X.m[3 * i + j];
  T.translation() = fcl::Vector3d(X.t.x, X.t.y, X.t.z);
  return T;
}

/// Minimum-norm Newton steps from x onto the common zero set of pieces p and
/// q of a group: true when both vanish to 1e-14 within 40 steps, every step
/// staying inside the set's box.
inline bool newtonOntoPieces(const constraints::MinMaxSet& set, int g, int p, int q, std::vector<double>& x) {
  const int n = set.dimension();
  for (int it = 0; it < 40; ++it) {
    Eigen::Vector2d F(set.pieceValue(g, p, x.data()), set.pieceValue(g, q, x.data()));
    if (F.norm() < 1e-14) return true;
    Eigen::MatrixXd J(2, n);
    std::vector<double> grad(n);
    set.pieceGradient(g, p, x.data(), grad.data());
    for (int i = 0; i < n; ++i) J(0, i) = grad[i];
    set.pieceGradient(g, q, x.data(), grad.data());
    for (int i = 0; i < n; ++i) J(1, i) = grad[i];
    const Eigen::VectorXd dx = J.completeOrthogonalDecomposition().solve(F);
    for (int i = 0; i < n; ++i) {
      x[i] -= dx[i];
      if (!set.box()[i].contains(x[i])) return false;
    }
  }
  return false;
}

/// Uniform random coordinates of a group (quaternions uniform on S^3).
inline std::vector<double> randomCoordinates(const cspace::ConfigurationSpace& cs, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<double> v;
  for (const auto& gj : cs.groupJoints()) {
    const auto& jm = cs.robot().joints()[gj.joint];
    switch (gj.chart) {
      case cspace::Chart::TanHalf:
      case cspace::Chart::Linear: v.push_back(jm.lower + (jm.upper - jm.lower) * U(rng)); break;
      case cspace::Chart::Circle: v.push_back(-M_PI + 2 * M_PI * U(rng)); break;
      case cspace::Chart::Planar: {
        const auto& c = cs.coordinates()[gj.firstCoordinate];
        const auto& d = cs.coordinates()[gj.firstCoordinate + 1];
        v.push_back(c.lo + (c.hi - c.lo) * U(rng));
        v.push_back(d.lo + (d.hi - d.lo) * U(rng));
        v.push_back(-M_PI + 2 * M_PI * U(rng));
        break;
      }
      case cspace::Chart::Floating: {
        for (int i = 0; i < 3; ++i) {
          const auto& c = cs.coordinates()[gj.firstCoordinate + i];
          v.push_back(c.lo + (c.hi - c.lo) * U(rng));
        }
        const Eigen::Quaterniond q = randomQuaternion(rng);
        v.insert(v.end(), {q.x(), q.y(), q.z(), q.w()});
        break;
      }
    }
  }
  return cs.toCoordinates(v);
}

} // namespace canny::fixtures

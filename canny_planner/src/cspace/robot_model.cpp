#include "canny_planner/cspace/robot_model.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/cspace/content_hash.h"
#include "canny_planner/geometry/mesh_loader.h"
#include "canny_planner/geometry/polyhedron_ops.h"
#include "canny_planner/geometry/shapes.h"

namespace canny::cspace {
namespace {

namespace fs = std::filesystem;

/// Collects urdfdom's console messages so that errors can name the element.
class CaptureHandler : public console_bridge::OutputHandler {
public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  std::string text_;
};

Eigen::Isometry3d toIsometry(const urdf::Pose& p, const std::string& what) {
  const double v[7] = {p.position.x, p.position.y, p.position.z, p.rotation.x,
                       p.rotation.y, p.rotation.z, p.rotation.w};
  for (double x : v)
    if (!std::isfinite(x)) throw canny::Error("URDF: non-finite origin in " + what);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (q.norm() < 1e-12) throw canny::Error("URDF: zero rotation in " + what);
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

std::string resolveMesh(const std::string& uri, const std::string& baseDir, const std::string& link) {
  std::string path = uri;
  if (path.rfind("file://", 0) == 0) return path.substr(7);
  if (path.rfind("package://", 0) == 0) {
    std::string rest = path.substr(10);
    auto slash = rest.find('/');
    std::string pkg = rest.substr(0, slash);
    std::string sub = slash == std::string::npos ? "" : rest.substr(slash + 1);
    for (fs::path dir = fs::absolute(baseDir); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == pkg) return (dir / sub).string();
      if (fs::exists(dir / pkg)) return (dir / pkg / sub).string();
      if (dir == dir.root_path()) break;
    }
    throw canny::Error("URDF link '" + link + "': cannot resolve mesh '" + uri +
                       "' (package '" + pkg + "' not found above " + baseDir + ")");
  }
  fs::path p(path);
  if (p.is_relative()) p = fs::path(baseDir) / p;
  return p.string();
}

std::vector<geometry::Polyhedron> collisionPieces(const urdf::Link& link, const std::string& baseDir,
                                                  const RobotModelOptions& opt) {
  std::vector<geometry::Polyhedron> out;
  int k = 0;
  for (const auto& col : link.collision_array) {
    const std::string what = "link '" + link.name + "' collision " + std::to_string(k);
    const std::string pname = link.name + "/collision" + std::to_string(k);
    ++k;
    if (!col || !col->geometry) continue;
    const Eigen::Isometry3d X = toIsometry(col->origin, what);
    std::vector<geometry::Polyhedron> local;
    try {
      switch (col->geometry->type) {
        case urdf::Geometry::BOX: {
          auto* b = static_cast<const urdf::Box*>(col->geometry.get());
          local.push_back(geometry::makeBox(Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z), pname));
          break;
        }
        case urdf::Geometry::CYLINDER: {
          auto* c = static_cast<const urdf::Cylinder*>(col->geometry.get());
          local.push_back(geometry::makeCylinder(c->radius, c->length, opt.cylinderFacets, pname));
          break;
        }
        case urdf::Geometry::SPHERE: {
          auto* s = static_cast<const urdf::Sphere*>(col->geometry.get());
          local.push_back(
              geometry::makeSphere(s->radius, opt.sphereSegments, opt.sphereRings, pname));
          break;
        }
        case urdf::Geometry::MESH: {
          auto* m = static_cast<const urdf::Mesh*>(col->geometry.get());
          const std::string file = resolveMesh(m->filename, baseDir, link.name);
          if (!fs::exists(file))
            throw canny::Error("mesh file '" + m->filename + "' not found (resolved to " + file + ")");
          geometry::MeshOptions mo;
          mo.scale = Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z);
          local = geometry::loadMeshFile(file, mo);
          for (auto& p : local) p.name = pname + "/" + p.name;
          break;
        }
        default:
          throw canny::Error("unknown geometry type");
      }
    } catch (const canny::Error& e) {
      throw canny::Error("URDF " + what + ": " + e.what());
    }
    for (auto& p : local) out.push_back(geometry::transformed(p, X));
  }
  return out;
}

} // namespace

const char* jointKindName(JointKind k) {
  switch (k) {
    case JointKind::Revolute: return "revolute";
    case JointKind::Continuous: return "continuous";
    case JointKind::Prismatic: return "prismatic";
    case JointKind::Planar: return "planar";
    case JointKind::Floating: return "floating";
  }
  return "?";
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const RobotModelOptions& options) {
  std::ifstream in(path);
  if (!in) throw canny::Error("URDF file '" + path + "' cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string dir = fs::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  return fromUrdfString(ss.str(), dir, options);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const std::string& baseDir,
                                      const RobotModelOptions& options) {
  CaptureHandler capture;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    capture.text_ += e.what();
  }
  console_bridge::useOutputHandler(previous);
  if (!urdf)
    throw canny::Error("URDF: cannot parse robot description: " +
                       (capture.text_.empty() ? std::string("malformed XML") : capture.text_));
  if (!urdf->getRoot()) throw canny::Error("URDF: robot has no root link");

  RobotModel model;
  model.name_ = urdf->getName();
  ContentHash hash;
  hash.add(xml);
  hash.add(static_cast<long long>(options.cylinderFacets));
  hash.add(static_cast<long long>(options.sphereSegments * 1000 + options.sphereRings));

  // Depth-first over links; a fixed joint keeps the child in the parent's body.
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&)> visit =
      [&](const urdf::Link& link, int body, const Eigen::Isometry3d& X_BL) {
        model.linkNames_.push_back(link.name);
        model.linkBody_[link.name] = {body, X_BL};
        Body& b = model.bodies_[body];
        b.links.push_back(link.name);
        for (auto& p : collisionPieces(link, baseDir, options)) {
          b.pieces.push_back(geometry::transformed(p, X_BL));
          b.pieceLinks.push_back(link.name);
        }
        for (const auto& child : link.child_links) {
          const urdf::Joint& j = *child->parent_joint;
          const Eigen::Isometry3d X_LJ =
              toIsometry(j.parent_to_joint_origin_transform, "joint '" + j.name + "' origin");
          if (j.type == urdf::Joint::FIXED) {
            visit(*child, body, X_BL * X_LJ);
            continue;
          }
          JointModel jm;
          jm.name = j.name;
          switch (j.type) {
            case urdf::Joint::REVOLUTE: jm.kind = JointKind::Revolute; break;
            case urdf::Joint::CONTINUOUS: jm.kind = JointKind::Continuous; break;
            case urdf::Joint::PRISMATIC: jm.kind = JointKind::Prismatic; break;
            case urdf::Joint::PLANAR: jm.kind = JointKind::Planar; break;
            case urdf::Joint::FLOATING: jm.kind = JointKind::Floating; break;
            default:
              throw canny::Error("URDF joint '" + j.name + "': unsupported joint type");
          }
          Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
          if (jm.kind != JointKind::Floating) {
            if (!axis.allFinite() || axis.norm() < 1e-12)
              throw canny::Error("URDF joint '" + j.name + "': invalid axis");
            jm.axis = axis.normalized();
          }
          if (j.limits) jm.velocity = j.limits->velocity;
          if (jm.kind == JointKind::Revolute || jm.kind == JointKind::Prismatic) {
            if (!j.limits || !std::isfinite(j.limits->lower) || !std::isfinite(j.limits->upper) ||
                !(j.limits->lower < j.limits->upper))
              throw canny::Error("URDF joint '" + j.name +
                                 "': needs <limit> with finite lower < upper");
            jm.lower = j.limits->lower;
            jm.upper = j.limits->upper;
            jm.hasLimits = true;
          }
          if (j.mimic) {
            if (std::fabs(std::fabs(j.mimic->multiplier) - 1.0) > 1e-12)
              throw canny::Error("URDF joint '" + j.name + "': mimic multiplier " +
                                 std::to_string(j.mimic->multiplier) +
                                 " is not supported (only +1 and -1 keep the constraints algebraic)");
            jm.mimicOf = j.mimic->joint_name;
            jm.mimicMultiplier = j.mimic->multiplier > 0 ? 1.0 : -1.0;
            jm.mimicOffset = j.mimic->offset;
          }
          Body nb;
          nb.name = child->name;
          nb.parent = body;
          nb.joint = static_cast<int>(model.joints_.size());
          nb.X_PJ = X_BL * X_LJ;
          jm.body = static_cast<int>(model.bodies_.size());
          model.joints_.push_back(jm);
          model.bodies_.push_back(nb);
          visit(*child, jm.body, Eigen::Isometry3d::Identity());
        }
      };
  Body root;
  root.name = urdf->getRoot()->name;
  model.bodies_.push_back(root);
  visit(*urdf->getRoot(), 0, Eigen::Isometry3d::Identity());

  for (const auto& j : model.joints_) {
    if (j.mimicOf.empty()) continue;
    int k = model.jointIndex(j.mimicOf);
    if (k < 0)
      throw canny::Error("URDF joint '" + j.name + "': mimics unknown joint '" + j.mimicOf + "'");
    const JointKind a = j.kind, b = model.joints_[k].kind;
    const bool rotA = a == JointKind::Revolute || a == JointKind::Continuous;
    const bool rotB = b == JointKind::Revolute || b == JointKind::Continuous;
    if (!((rotA && rotB) || (a == JointKind::Prismatic && b == JointKind::Prismatic)))
      throw canny::Error("URDF joint '" + j.name + "': mimics '" + j.mimicOf +
                         "' of an incompatible type");
    if (!model.joints_[k].mimicOf.empty())
      throw canny::Error("URDF joint '" + j.name + "': mimics '" + j.mimicOf +
                         "', itself a mimic joint");
  }
  for (const auto& b : model.bodies_)
    for (const auto& p : b.pieces)
      for (const auto& v : p.vertices) hash.add(v);
  model.hash_ = hash.hex();
  return model;
}

int RobotModel::jointIndex(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return -1;
}

int RobotModel::bodyOfLink(const std::string& link) const {
  auto it = linkBody_.find(link);
  return it == linkBody_.end() ? -1 : it->second.first;
}

const Eigen::Isometry3d& RobotModel::linkInBody(const std::string& link) const {
  auto it = linkBody_.find(link);
  if (it == linkBody_.end()) throw canny::Error("unknown link '" + link + "'");
  return it->second.second;
}

std::vector<std::string> RobotModel::defaultGroup() const {
  std::vector<std::string> g;
  for (const auto& j : joints_)
    if (j.mimicOf.empty()) g.push_back(j.name);
  return g;
}

int RobotModel::numPieces() const {
  int n = 0;
  for (const auto& b : bodies_) n += static_cast<int>(b.pieces.size());
  return n;
}

} // namespace canny::cspace

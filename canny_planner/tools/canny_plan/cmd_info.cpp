// canny_plan info: the configuration space of a robot group (JSON).
// The group and workspace bounds come from the YAML beside the URDF
// (config/robots/<name>.yaml) when it exists, else --group FILE; --joints
// overrides the joint list and --bounds xmin,ymin,zmin,xmax,ymax,zmax the
// workspace of planar/floating joints.
#include <filesystem>
#include <memory>
#include <sstream>

#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/constraints.h"
#include "canny_planner/geometry/scene_loader.h"
#include "cli.h"

namespace canny::cli {

/// Robot, group and (optional) scene from the common flags; used by info and check.
std::shared_ptr<const constraints::Constraints> loadRobotAndScene(const Args& args, bool needScene) {
  const std::string urdf = args.required("urdf");
  auto robot = std::make_shared<const cspace::RobotModel>(cspace::RobotModel::fromUrdfFile(urdf));
  cspace::GroupSpec spec;
  if (auto g = args.optional("group")) {
    spec = cspace::loadGroupSpecFile(*g);
  } else if (std::filesystem::exists(cspace::groupSpecPathFor(urdf))) {
    spec = cspace::loadGroupSpecFile(cspace::groupSpecPathFor(urdf));
  }
  if (auto j = args.optional("joints")) {
    spec.joints.clear();
    std::stringstream ss(*j);
    std::string item;
    while (std::getline(ss, item, ','))
      if (!item.empty()) spec.joints.push_back(item);
  }
  if (auto b = args.optionalDoubles("bounds")) {
    if (b->size() != 6) throw UsageError("--bounds takes xmin,ymin,zmin,xmax,ymax,zmax");
    spec.workspace.lo = Eigen::Vector3d((*b)[0], (*b)[1], (*b)[2]);
    spec.workspace.hi = Eigen::Vector3d((*b)[3], (*b)[4], (*b)[5]);
    spec.hasWorkspace = true;
  }
  auto cs = std::make_shared<const cspace::ConfigurationSpace>(robot, spec);
  geometry::Scene scene;
  if (auto s = args.optional("scene")) {
    scene = geometry::loadSceneFile(*s);
  } else if (needScene) {
    args.required("scene");
  }
  return constraints::Constraints::build(cs, scene);
}

namespace {

int runInfo(const Args& args, std::ostream& out) {
  args.allowOnly({"urdf", "scene", "joints", "group", "bounds"});
  auto con = loadRobotAndScene(args, false);
  const cspace::ConfigurationSpace& cs = con->space();
  std::ostringstream o;
  o << "{\"robot\": " << jsonString(cs.robot().name()) << ", \"dimension\": " << cs.dimension()
    << ", \"joint_values\": " << cs.numJointValues() << ", \"joints\": [";
  for (size_t i = 0; i < cs.groupJoints().size(); ++i) {
    const auto& gj = cs.groupJoints()[i];
    const auto& jm = cs.robot().joints()[gj.joint];
    o << (i ? ", " : "") << "{\"name\": " << jsonString(jm.name) << ", \"type\": " << jsonString(cspace::jointKindName(jm.kind))
      << ", \"parametrization\": " << jsonString(cspace::chartName(gj.chart));
    if (jm.hasLimits) o << ", \"limits\": " << jsonArray({jm.lower, jm.upper});
    o << ", \"velocity\": " << jsonNumber(jm.velocity) << "}";
  }
  o << "], \"coordinates\": [";
  for (int i = 0; i < cs.dimension(); ++i) {
    const auto& c = cs.coordinates()[i];
    o << (i ? ", " : "") << "{\"name\": " << jsonString(c.name) << ", \"kind\": " << jsonString(cspace::coordinateKindName(c.kind))
      << ", \"bounds\": " << jsonArray({c.lo, c.hi}) << "}";
  }
  o << "], \"equalities\": " << cs.numEqualities() << ", \"links\": [";
  for (size_t i = 0; i < cs.robot().linkNames().size(); ++i) o << (i ? ", " : "") << jsonString(cs.robot().linkNames()[i]);
  int conservative = 0;
  for (const auto& p : con->robotPieces()) conservative += p.shape.conservative;
  o << "], \"robot_pieces\": " << con->robotPieces().size() << ", \"obstacle_pieces\": " << con->obstaclePieces().size()
    << ", \"convex_pieces\": " << con->robotPieces().size() + con->obstaclePieces().size()
    << ", \"conservative_robot_pieces\": " << conservative << ", \"pairs\": " << con->numGroups()
    << ", \"primitive_predicates\": " << con->numPrimitives() << ", \"static_collisions\": [";
  for (size_t i = 0; i < con->staticCollisions().size(); ++i) o << (i ? ", " : "") << jsonString(con->staticCollisions()[i]);
  o << "], \"hash\": " << jsonString(con->contentHash()) << "}";
  out << o.str() << std::endl;
  return 0;
}

const bool reg = registerCommand(
    "info", {"info --urdf R.urdf [--scene S.yaml] [--joints a,b] [--group G.yaml] [--bounds x0,y0,z0,x1,y1,z1]",
             {},
             runInfo});

} // namespace
} // namespace canny::cli

#include "canny_planner/planner/problem.h"

#include <fstream>
#include <sstream>

#include "canny_planner/algebra/error.h"
#include "canny_planner/cspace/configuration_space.h"
#include "canny_planner/cspace/robot_model.h"
#include "canny_planner/geometry/scene_loader.h"

namespace canny::planner {

namespace {
std::string readFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw Error(what + " file '" + path + "' cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string folderOf(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }
} // namespace

std::vector<std::string> splitNames(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::string t;
    for (char c : item)
      if (!std::isspace(static_cast<unsigned char>(c))) t += c;
    if (!t.empty()) out.push_back(t);
  }
  return out;
}

ProblemSpec loadProblemFiles(const std::string& urdfPath, const std::string& scenePath,
                             const std::vector<std::string>& joints) {
  ProblemSpec spec;
  spec.urdfXml = readFile(urdfPath, "URDF");
  spec.urdfBaseDir = folderOf(urdfPath);
  spec.urdfSource = urdfPath;
  const std::string groupPath = cspace::groupSpecPathFor(urdfPath);
  if (exists(groupPath)) spec.group = cspace::loadGroupSpecFile(groupPath);
  if (!joints.empty()) spec.group.joints = joints;
  if (!scenePath.empty()) {
    spec.scene = geometry::loadSceneFile(scenePath);
  } else {
    spec.scene.frame = "world";
  }
  return spec;
}

std::shared_ptr<const constraints::Constraints> buildProblem(const ProblemSpec& spec) {
  if (spec.urdfXml.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(spec.urdfSource + ": the URDF is empty");
  auto robot = std::make_shared<const cspace::RobotModel>(
      cspace::RobotModel::fromUrdfString(spec.urdfXml, spec.urdfBaseDir));
  auto space = std::make_shared<const cspace::ConfigurationSpace>(robot, spec.group);
  return constraints::Constraints::build(space, spec.scene);
}

} // namespace canny::planner

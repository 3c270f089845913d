#include "canny_planner/cspace/group_spec.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "canny_planner/algebra/error.h"

namespace canny::cspace {
namespace {

Eigen::Vector3d vec3(const YAML::Node& n, const std::string& what) {
  if (!n || !n.IsSequence() || n.size() < 2 || n.size() > 3)
    throw canny::Error(what + ": expected a list of 2 or 3 numbers");
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n.size(); ++i) {
    v[i] = n[i].as<double>();
    if (!std::isfinite(v[i])) throw canny::Error(what + ": non-finite value");
  }
  return v;
}

WorkspaceBounds bounds(const YAML::Node& n, const std::string& what) {
  if (!n.IsMap()) throw canny::Error(what + ": expected {min: [...], max: [...]}");
  WorkspaceBounds b{vec3(n["min"], what + ".min"), vec3(n["max"], what + ".max")};
  for (int i = 0; i < 3; ++i)
    if (b.lo[i] > b.hi[i]) throw canny::Error(what + ": min > max on axis " + std::to_string(i));
  return b;
}

} // namespace

GroupSpec parseGroupSpec(const std::string& text, const std::string& source) {
  GroupSpec g;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw canny::Error(source + ": malformed YAML: " + e.what());
  }
  if (!root || root.IsNull()) return g;
  if (!root.IsMap()) throw canny::Error(source + ": expected a map at the top level");
  try {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      if (key == "name") {
        g.name = v.as<std::string>();
      } else if (key == "group") {
        if (!v.IsSequence()) throw canny::Error(source + ": 'group' must be a list of joint names");
        for (const auto& j : v) g.joints.push_back(j.as<std::string>());
      } else if (key == "workspace") {
        g.workspace = bounds(v, source + ": workspace");
        g.hasWorkspace = true;
      } else if (key == "joint_workspace") {
        for (const auto& j : v)
          g.jointWorkspace[j.first.as<std::string>()] =
              bounds(j.second, source + ": joint_workspace." + j.first.as<std::string>());
      } else if (key == "fixed_joint_values") {
        for (const auto& j : v) g.fixedJointValues[j.first.as<std::string>()] = j.second.as<double>();
      } else if (key == "allowed_collisions") {
        for (const auto& p : v) {
          if (!p.IsSequence() || p.size() != 2)
            throw canny::Error(source + ": allowed_collisions entries are [link_a, link_b]");
          g.allowedCollisions.emplace_back(p[0].as<std::string>(), p[1].as<std::string>());
        }
      } else {
        throw canny::Error(source + ": unknown key '" + key + "'");
      }
    }
  } catch (const YAML::Exception& e) {
    throw canny::Error(source + ": " + e.what());
  }
  return g;
}

GroupSpec loadGroupSpecFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw canny::Error("group file '" + path + "' cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseGroupSpec(ss.str(), path);
}

std::string groupSpecPathFor(const std::string& urdfPath) {
  std::filesystem::path p(urdfPath);
  p.replace_extension(".yaml");
  return p.string();
}

} // namespace canny::cspace

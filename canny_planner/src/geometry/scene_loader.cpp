#include "canny_planner/geometry/scene_loader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/geometry/mesh_loader.h"
#include "canny_planner/geometry/octomap_boxes.h"
#include "canny_planner/geometry/scene_builder.h"

namespace canny::geometry {
namespace {

namespace fs = std::filesystem;

/// Error context: "scene 'f': object 'id' (objects[3])".
class Context {
public:
  Context(std::string source, std::string element)
      : source_(std::move(source)), element_(std::move(element)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw canny::Error(prefix() + ": field '" + field + "': " + what);
  }
  std::string prefix() const { return "scene '" + source_ + "': " + element_; }
  void setElement(std::string e) { element_ = std::move(e); }

private:
  std::string source_;
  std::string element_;
};

double readNumber(const YAML::Node& n, const Context& ctx, const std::string& field) {
  if (!n.IsScalar()) ctx.fail(field, "expected a number");
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    ctx.fail(field, "'" + n.Scalar() + "' is not a number");
  }
  if (!std::isfinite(v)) ctx.fail(field, "value is not finite (" + n.Scalar() + ")");
  return v;
}

std::vector<double> readList(const YAML::Node& n, const Context& ctx, const std::string& field,
                             int expected = -1) {
  if (!n.IsSequence()) ctx.fail(field, "expected a list of numbers");
  if (expected >= 0 && static_cast<int>(n.size()) != expected)
    ctx.fail(field, "expected " + std::to_string(expected) + " values, got " + std::to_string(n.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(readNumber(n[i], ctx, field + "[" + std::to_string(i) + "]"));
  return out;
}

std::string readString(const YAML::Node& n, const Context& ctx, const std::string& field) {
  if (!n.IsScalar() || n.Scalar().empty()) ctx.fail(field, "expected a non-empty string");
  return n.Scalar();
}

void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed, const Context& ctx) {
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      ctx.fail(key, "unknown field (allowed: " + list + ")");
    }
  }
}

Eigen::Isometry3d readPose(const YAML::Node& map, const Context& ctx) {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector4d q(0, 0, 0, 1);
  if (map["position"]) {
    const auto p = readList(map["position"], ctx, "position", 3);
    t = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (map["orientation"]) {
    const auto o = readList(map["orientation"], ctx, "orientation", 4);
    q = Eigen::Vector4d(o[0], o[1], o[2], o[3]);
    if (!(q.norm() > 0.0)) ctx.fail("orientation", "quaternion [x, y, z, w] has zero norm");
  }
  return makePose(t, q, ctx.prefix());
}

std::string resolvePath(const std::string& raw, const std::string& baseDir, const Context& ctx,
                        const std::string& field) {
  std::string p = raw;
  if (p.rfind("file://", 0) == 0) p = p.substr(7);
  if (p.rfind("package://", 0) == 0)
    ctx.fail(field, "'" + raw + "': package:// URLs are not resolved here; use a path relative to the scene file");
  fs::path path(p);
  if (path.is_relative()) path = fs::path(baseDir) / path;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ctx.fail(field, "file '" + path.string() + "' does not exist");
  return path.string();
}

/// Runs f; a canny::Error from below gets the element's context prepended.
template <typename F> auto withContext(const Context& ctx, F&& f) {
  try {
    return f();
  } catch (const canny::Error& e) {
    throw canny::Error(ctx.prefix() + ": " + e.what());
  }
}

Obstacle readObject(const YAML::Node& obj, std::size_t index, const std::string& baseDir,
                    Context ctx) {
  const std::string where = "objects[" + std::to_string(index) + "]";
  ctx.setElement("object " + where);
  if (!obj.IsMap()) ctx.fail("objects", "entry " + std::to_string(index) + " is not a map");
  if (!obj["id"]) ctx.fail("id", "missing");
  const std::string id = readString(obj["id"], ctx, "id");
  ctx.setElement("object '" + id + "' (" + where + ")");
  checkKeys(obj, {"id", "type", "dimensions", "mesh", "scale", "convex_hull", "position",
                  "orientation", "facets"},
            ctx);
  if (!obj["type"]) ctx.fail("type", "missing");
  const std::string type = readString(obj["type"], ctx, "type");
  const Eigen::Isometry3d X_SO = readPose(obj, ctx);

  if (type == "mesh") {
    for (const char* f : {"dimensions", "facets"})
      if (obj[f]) ctx.fail(f, "not used by type mesh");
    if (!obj["mesh"]) ctx.fail("mesh", "missing (type mesh needs a file)");
    const std::string path = resolvePath(readString(obj["mesh"], ctx, "mesh"), baseDir, ctx, "mesh");
    MeshOptions options;
    if (obj["scale"]) {
      const YAML::Node s = obj["scale"];
      if (s.IsScalar()) {
        options.scale.setConstant(readNumber(s, ctx, "scale"));
      } else {
        const auto v = readList(s, ctx, "scale", 3);
        options.scale = Eigen::Vector3d(v[0], v[1], v[2]);
      }
      if ((options.scale.array() <= 0.0).any()) ctx.fail("scale", "must be positive");
    }
    if (obj["convex_hull"]) {
      try {
        options.convexHull = obj["convex_hull"].as<bool>();
      } catch (const YAML::Exception&) {
        ctx.fail("convex_hull", "expected true or false");
      }
    }
    Obstacle o;
    o.id = id;
    const auto pieces = withContext(ctx, [&] { return loadMeshFile(path, options); });
    appendPieces(o, pieces, X_SO);
    for (std::size_t i = 0; i < o.pieces.size(); ++i) o.pieces[i].name = id + "/piece" + std::to_string(i);
    return o;
  }

  const PrimitiveType ptype = withContext(ctx, [&] { return parsePrimitiveType(type, "field 'type'"); });
  for (const char* f : {"mesh", "scale", "convex_hull"})
    if (obj[f]) ctx.fail(f, "only used by type mesh");
  if (!obj["dimensions"]) ctx.fail("dimensions", "missing");
  const int count = ptype == PrimitiveType::Box ? 3 : ptype == PrimitiveType::Cylinder ? 2 : 1;
  const auto dims = readList(obj["dimensions"], ctx, "dimensions", count);
  for (int i = 0; i < count; ++i)
    if (!(dims[i] > 0.0))
      ctx.fail("dimensions", "value " + std::to_string(i) + " must be positive, got " + std::to_string(dims[i]));
  ShapeResolution res;
  if (obj["facets"]) {
    if (ptype == PrimitiveType::Box) ctx.fail("facets", "not used by type box");
    const double f = readNumber(obj["facets"], ctx, "facets");
    if (f != std::floor(f) || f < 3 || f > 1024) ctx.fail("facets", "expected an integer in [3, 1024]");
    res.cylinderFacets = res.sphereSegments = static_cast<int>(f);
    res.sphereRings = std::max(2, static_cast<int>(f) / 2);
  }
  return withContext(ctx, [&] { return makePrimitiveObstacle(id, ptype, dims, X_SO, res); });
}

} // namespace

Scene loadSceneString(const std::string& yamlText, const std::string& baseDir,
                      const std::string& sourceName) {
  Context ctx(sourceName, "top level");
  YAML::Node root;
  try {
    root = YAML::Load(yamlText);
  } catch (const YAML::Exception& e) {
    throw canny::Error("scene '" + sourceName + "': YAML error at line " +
                       std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  Scene scene;
  if (root.IsNull()) return scene;
  if (!root.IsMap()) throw canny::Error("scene '" + sourceName + "': top level is not a map");
  checkKeys(root, {"frame", "objects", "octomap"}, ctx);
  if (root["frame"]) scene.frame = readString(root["frame"], ctx, "frame");
  std::set<std::string> ids;
  if (root["objects"] && !root["objects"].IsNull()) {
    const YAML::Node objects = root["objects"];
    if (!objects.IsSequence()) ctx.fail("objects", "expected a list");
    for (std::size_t i = 0; i < objects.size(); ++i) {
      Obstacle o = readObject(objects[i], i, baseDir, ctx);
      if (!ids.insert(o.id).second) {
        Context dup(sourceName, "object '" + o.id + "' (objects[" + std::to_string(i) + "])");
        dup.fail("id", "duplicate id '" + o.id + "'");
      }
      scene.obstacles.push_back(std::move(o));
    }
  }
  if (root["octomap"]) {
    Context oc(sourceName, "octomap");
    const YAML::Node m = root["octomap"];
    if (!m.IsMap()) oc.fail("octomap", "expected a map with file, position, orientation");
    checkKeys(m, {"id", "file", "position", "orientation"}, oc);
    const std::string id = m["id"] ? readString(m["id"], oc, "id") : "octomap";
    oc.setElement("octomap '" + id + "'");
    if (!m["file"]) oc.fail("file", "missing");
    const std::string path = resolvePath(readString(m["file"], oc, "file"), baseDir, oc, "file");
    if (!ids.insert(id).second) oc.fail("id", "duplicate id '" + id + "'");
    const Eigen::Isometry3d X_SO = readPose(m, oc);
    Obstacle o;
    o.id = id;
    o.pieces = withContext(oc, [&] { return loadOctomapFile(path, X_SO, id); });
    scene.obstacles.push_back(std::move(o));
  }
  return scene;
}

Scene loadSceneFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw canny::Error("scene file '" + path + "' does not exist or cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  const fs::path p(path);
  return loadSceneString(text.str(), p.parent_path().empty() ? "." : p.parent_path().string(), path);
}

} // namespace canny::geometry

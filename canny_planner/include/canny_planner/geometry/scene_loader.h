#pragma once
/// \file
/// \brief Scene files (YAML, DESIGN.md §10, docs/scene_format.md) -> Scene.

#include <string>

#include "canny_planner/geometry/scene.h"

namespace canny::geometry {

/// \brief Loads a scene file. Mesh and octomap paths are relative to the
/// file's folder (absolute paths and `file://` URLs also work).
/// \throws canny::Error naming the file, the object (id, or index when it has
///         no id) and the field for every malformed entry: unknown type or
///         key, wrong dimension count, non-positive or non-finite value,
///         zero quaternion, duplicate id, missing mesh or octomap file.
Scene loadSceneFile(const std::string& path);

/// \brief Parses scene YAML text; relative paths resolve against `baseDir`;
/// `sourceName` names the text in errors.
Scene loadSceneString(const std::string& yamlText, const std::string& baseDir,
                      const std::string& sourceName = "<scene>");

} // namespace canny::geometry

#pragma once
/// \file
/// \brief Shared pieces of the libFuzzer targets: the small robot every
/// target plans for, and "expected" failures (the documented canny::Error and
/// std::invalid_argument answers to bad input) told apart from crashes.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "canny_planner/planner/problem.h"

namespace canny::fuzz {

inline std::string sourceDir() {
  if (const char* d = std::getenv("CANNY_SOURCE_DIR"); d && *d) return d;
  return CANNY_SOURCE_DIR;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "fuzz: cannot read %s\n", path.c_str());
    std::abort();
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// planar_2r (config/robots) with its group file, and `sceneFile` (relative to
/// the repository root; empty = no obstacles).
inline planner::ProblemSpec planar2rSpec(const std::string& sceneFile) {
  const std::string root = sourceDir();
  return planner::loadProblemFiles(root + "/config/robots/planar_2r.urdf",
                                   sceneFile.empty() ? std::string() : root + "/" + sceneFile);
}

/// Fuzzed text must stay small: libFuzzer's -max_len is the first bound, this
/// is the second (inputs from a corpus replay).
inline constexpr size_t kMaxText = 64 * 1024;

/// Aborts (a finding) when `cond` is false: a broken property, not bad input.
#define CANNY_FUZZ_REQUIRE(cond, what)                                                   \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "fuzz property violated: %s (%s:%d)\n", what, __FILE__, __LINE__); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

} // namespace canny::fuzz

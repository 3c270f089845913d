// Roadmap cache files (planner/roadmap_service): what a restarted node reads
// from its cache folder. The first byte picks the form:
//   0: the bytes are the whole file, as found on disk (torn, truncated, edited);
//   1: the bytes follow "canny_cells 1 / key K / canny_cell_decomposition 1 /
//      hash H", and both checksums are made to match (the decoder past them);
//   2: the bytes follow "canny_roadmap 1 / key K", the outer checksum is made
//      to match and the graph section gets its own.
// Every load must either give a structure for this problem or throw
// canny::Error, which the cache turns into a rebuild.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/roadmap/roadmap_graph.h"
#include "fuzz_common.h"

namespace {

struct Fixture {
  std::shared_ptr<const canny::constraints::Constraints> problem;
  std::string path;
};

std::string hex16(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string withChecksum(const std::string& body) {
  std::string b = body;
  if (b.empty() || b.back() != '\n') b += '\n';
  return b + "checksum " + hex16(canny::roadmap::fnv1a(b)) + "\n";
}

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.problem = canny::planner::buildProblem(canny::fuzz::planar2rSpec("test/data/one_box.yaml"));
    x.path = (std::filesystem::temp_directory_path() /
              ("canny_fuzz_cache_" + std::to_string(::getpid()) + ".roadmap")).string();
    return x;
  }();
  return f;
}

canny::planner::RoadmapServiceOptions options(const std::string& plannerName) {
  canny::planner::RoadmapServiceOptions o;
  o.cacheDir.clear();
  o.planner = plannerName;
  return o;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1 || size > canny::fuzz::kMaxText) return 0;
  const Fixture& f = fixture();
  const int form = data[0] % 3;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const auto opt = options(form == 2 ? "roadmap" : "cells");
  const std::string key = canny::planner::roadmapKey(*f.problem, opt);
  std::string file;
  if (form == 0) {
    file = rest;
  } else if (form == 1) {
    const std::string inner =
        withChecksum("canny_cell_decomposition 1\nhash " + f.problem->contentHash() + "\n" + rest);
    file = withChecksum("canny_cells 1\nkey " + key + "\n" + inner);
  } else {
    std::string graph = rest;
    const auto pos = graph.find("graph\n");
    if (pos != std::string::npos) {  // the graph section carries a decimal checksum of its own
      std::string g = graph.substr(pos + 6);
      if (g.empty() || g.back() != '\n') g += '\n';
      graph = graph.substr(0, pos + 6) + g + "checksum " + std::to_string(canny::roadmap::fnv1a(g)) + "\n";
    }
    file = withChecksum("canny_roadmap 1\nkey " + key + "\n" + graph);
  }
  {
    std::ofstream out(f.path, std::ios::binary | std::ios::trunc);
    out << file;
  }
  try {
    const auto h = canny::planner::loadRoadmapFile(f.problem, f.path, opt);
    CANNY_FUZZ_REQUIRE(static_cast<bool>(h), "a load without an error gives a structure");
    CANNY_FUZZ_REQUIRE(h.key == key, "a loaded structure has the problem's key");
    if (h.cells) {
      const std::vector<double> a = {1.2, 0.4}, b = {-1.0, 0.5};
      canny::collision::PathChecker checker(f.problem);
      h.cells->query(a, b, checker);
    }
  } catch (const canny::Error&) {
  }
  return 0;
}

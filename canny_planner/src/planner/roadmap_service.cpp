#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/planner/workspace_separation.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <sstream>
#include <signal.h>
#include <unistd.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/constraints/prism_form.h"
#include "canny_planner/roadmap/angle_chart_set.h"

namespace canny::planner {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "canny_roadmap 1";
constexpr const char* kCellMagic = "canny_cells 1";

namespace magic {
/// Joins every cache key; raise it when the same problem builds a different
/// structure (2: interval chains with cos/sin enclosures of tan-half joints;
/// 3: merged affine duplicate pieces of the planar form; 4: one slice per
/// gap between critical values, contact curves deciding membership; 5: one
/// root enclosure per monotone line piece, the edges through vertices on
/// contact curves, leaves that are zero pieces active at any rounding; 6: no
/// critical values at joins of silhouette curves; 7: joins marked as such, no
/// second critical point at a trace's end event; 8: centred forms of the
/// wedge form's pieces over mapped boxes; 9: cells classified with the
/// centred form where the natural enclosure leaves a pair undecided; 10:
/// cells blocked by chords of the robot across an obstacle).
constexpr int kBuildVersion = 10;
} // namespace magic

std::string hex(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string encode(const roadmap::Roadmap& rm, const std::string& key) {
  const auto& s = rm.stats();
  std::ostringstream o;
  o.precision(17);
  o << kMagic << "\n"
    << "key " << key << "\n"
    << "stats " << s.strata << " " << s.silhouetteCurves << " " << s.criticalPoints << " " << s.joins << " " << s.slices
    << " " << s.undecided << " " << s.freeBoxes << " " << s.blockedBoxes << " " << s.boundaryBoxes << " "
    << (s.cancelled ? 1 : 0) << "\n"
    << "build_s " << rm.buildSeconds() << "\n"
    << "notes " << s.notes.size() << "\n";
  for (const auto& n : s.notes) {
    std::string line = n;
    for (char& c : line)
      if (c == '\n') c = ' ';
    o << line << "\n";
  }
  o << "graph\n" << rm.rotatedGraph().serialize();
  std::string body = o.str();
  if (body.back() != '\n') body += '\n';
  return body + "checksum " + hex(roadmap::fnv1a(body)) + "\n";
}

std::string encodeCells(const CellDecomposition& cells, const std::string& key) {
  std::string body = std::string(kCellMagic) + "\nkey " + key + "\n" + cells.serialize();
  if (body.back() != '\n') body += '\n';
  return body + "checksum " + hex(roadmap::fnv1a(body)) + "\n";
}

/// Checks the outer checksum and returns the body.
std::string verified(const std::string& text, const std::string& source) {
  const auto pos = text.rfind("checksum ");
  if (pos == std::string::npos) throw Error(source + ": no checksum line (truncated file)");
  const std::string body = text.substr(0, pos);
  std::string sum = text.substr(pos + 9);
  while (!sum.empty() && std::isspace(static_cast<unsigned char>(sum.back()))) sum.pop_back();
  if (sum != hex(roadmap::fnv1a(body))) throw Error(source + ": checksum mismatch (corrupted file)");
  return body;
}

void checkKey(std::istream& in, const std::string& expectedKey, const std::string& source) {
  std::string word, key;
  in >> word >> key;
  if (word != "key") throw Error(source + ": missing key line");
  if (key != expectedKey)
    throw Error(source + ": built for another robot/scene/planner (key " + key + ", expected " +
                expectedKey + ")");
  std::string rest;
  std::getline(in, rest);
}

std::shared_ptr<const roadmap::Roadmap> decode(const std::string& text, const std::string& expectedKey,
                                               std::shared_ptr<const constraints::MinMaxSet> set,
                                               const roadmap::BuildOptions& opt, const std::string& source) {
  const std::string body = verified(text, source);
  std::istringstream in(body);
  std::string line, word;
  std::getline(in, line);
  if (line != kMagic) throw Error(source + ": not a roadmap file (first line '" + line + "')");
  checkKey(in, expectedKey, source);
  roadmap::BuildStats st;
  int cancelled = 0;
  in >> word >> st.strata >> st.silhouetteCurves >> st.criticalPoints >> st.joins >> st.slices >> st.undecided >>
      st.freeBoxes >> st.blockedBoxes >> st.boundaryBoxes >> cancelled;
  if (word != "stats" || !in) throw Error(source + ": malformed stats line");
  st.cancelled = cancelled != 0;
  double seconds = 0.0;
  size_t notes = 0;
  in >> word >> seconds;
  if (word != "build_s" || !in) throw Error(source + ": malformed build_s line");
  in >> word >> notes;
  if (word != "notes" || !in) throw Error(source + ": malformed notes line");
  std::getline(in, line);
  for (size_t i = 0; i < notes; ++i) {
    std::getline(in, line);
    st.notes.push_back(line);
  }
  std::getline(in, line);
  if (line != "graph") throw Error(source + ": missing graph section");
  const std::streamoff at = in.tellg();
  if (at < 0) throw Error(source + ": missing graph section");
  roadmap::RoadmapGraph g = roadmap::RoadmapGraph::deserialize(std::string_view(body).substr(static_cast<size_t>(at)));
  return roadmap::Roadmap::restore(std::move(set), opt, std::move(g), st, seconds);
}

/// Cells get the freeway tracer beside them (RoadmapHandle::freeways): a
/// query the first refinement does not answer is traced before the cells go
/// on (plan(), docs/cell_decomposition.md).
void addFreewayFallback(RoadmapHandle& h, const std::shared_ptr<const constraints::Constraints>& problem,
                        const RoadmapServiceOptions& opt) {
  if (h.cells) h.freeways = std::make_shared<const FreewayPlanner>(problem, opt.freeways);
}

RoadmapHandle decodeAny(const std::string& text, const std::string& key,
                        std::shared_ptr<const constraints::Constraints> problem,
                        const RoadmapServiceOptions& opt, const std::string& source) {
  RoadmapHandle h;
  h.key = key;
  h.fromCache = true;
  const bool cells = text.rfind(kCellMagic, 0) == 0;
  h.set = cells ? cellSet(problem) : roadmapSet(problem, "roadmap");
  if (cells) {
    const std::string body = verified(text, source);
    std::istringstream in(body);
    std::string line;
    std::getline(in, line);
    checkKey(in, key, source);
    std::stringstream rest;
    rest << in.rdbuf();
    h.cells = CellDecomposition::deserialize(rest.str(), problem, h.set);
    h.cellWorkspace = std::make_shared<CellQueryWorkspace>();
    addFreewayFallback(h, problem, opt);
  } else {
    h.roadmap = decode(text, key, h.set, roadmapBuildOptions(*problem, opt.build), source);
  }
  h.workspaceSeparator = std::make_shared<const WorkspaceSeparator>(problem);
  return h;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const std::streamoff size = in.tellg();
  if (size < 0) return {};
  std::string text(static_cast<size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(text.data(), size)) return {};
  return text;
}

std::string cachePath(const RoadmapServiceOptions& opt, const std::string& key) {
  return (fs::path(opt.cacheDir) / (key + ".roadmap")).string();
}

} // namespace

std::string RoadmapServiceOptions::defaultCacheDir() {
  if (const char* d = std::getenv("CANNY_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/canny_planner";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/canny_planner";
  return "/tmp/canny_planner_cache";
}

std::string roadmapKey(const constraints::Constraints& problem, const RoadmapServiceOptions& opt) {
  // The planner the name resolves to ("roadmap" for an SE(2) robot is "cells").
  const std::string planner = effectivePlanner(problem, opt.planner);
  std::string k = problem.contentHash() + "-" + planner + "-s" + std::to_string(opt.build.seed);
  // The set a roadmap is built on is part of what it means.
  if (constraints::PrismForm::applies(problem)) k += planner == "roadmap" ? "-prism-exact" : "-prism";
  // And the chart it is built in.
  if (planner == "cells" && !circlePairs(problem).empty()) k += "-angles";
  if (planner == "roadmap") {
    const std::vector<bool> q = roadmapBuildOptions(problem, opt.build).quarterAngle;
    if (std::find(q.begin(), q.end(), true) != q.end()) k += "-quarter";
  }
  // So are the cell budget and the version of the classification: a file from
  // an older build stays sound but may decide far fewer cells, and is rebuilt.
  if (planner == "cells")
    k += "-d" + std::to_string(opt.cells.maxDepth) + "c" + std::to_string(opt.cells.maxCells);
  if (planner == "voronoi" && opt.normalizeTypeC) k += "-normalized_c";
  k += "-v" + std::to_string(magic::kBuildVersion);
  for (char& c : k)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return k;
}

std::shared_ptr<const constraints::MinMaxSet> roadmapSet(std::shared_ptr<const constraints::Constraints> problem,
                                                         const std::string& planner) {
  constraints::PrismFormOptions po;
  po.exactContacts = planner == "roadmap";
  if (auto prism = constraints::PrismForm::build(problem, nullptr, po)) return prism;
  return problem;
}

roadmap::BuildOptions roadmapBuildOptions(const constraints::Constraints& problem, const roadmap::BuildOptions& base) {
  roadmap::BuildOptions o = base;
  const auto& coords = problem.space().coordinates();
  o.quarterAngle.assign(coords.size(), false);
  // Where the joint's range stays within +-pi/2 of the chart's centre (|u| <= 1)
  // the tan-half chart is within a factor 2 of uniform in angle already.
  // Ranges reaching close to +-pi stay in the tan-half chart.
  for (size_t i = 0; i < coords.size(); ++i)
    o.quarterAngle[i] = coords[i].kind == cspace::CoordinateKind::TanHalfAngle &&
                        std::max(std::fabs(coords[i].lo), std::fabs(coords[i].hi)) > 1.0 &&
                        roadmap::QuarterAngleSet::chartable(algebra::Interval(coords[i].lo, coords[i].hi));
  return o;
}

bool knownPlanner(const std::string& name) {
  return name == "roadmap" || name == "cells" || name == "voronoi" || name == "freeways";
}

std::vector<std::pair<int, int>> circlePairs(const constraints::Constraints& problem) {
  std::vector<std::pair<int, int>> out;
  for (const auto& gj : problem.space().groupJoints()) {
    if (gj.chart == cspace::Chart::Floating) return {};  // a quaternion: not charted
    if (gj.chart == cspace::Chart::Circle) out.emplace_back(gj.firstCoordinate, gj.firstCoordinate + 1);
    if (gj.chart == cspace::Chart::Planar) out.emplace_back(gj.firstCoordinate + 2, gj.firstCoordinate + 3);
  }
  return out;
}

std::shared_ptr<const constraints::MinMaxSet> cellSet(std::shared_ptr<const constraints::Constraints> problem) {
  std::shared_ptr<const constraints::MinMaxSet> set = roadmapSet(problem, "cells");
  const std::vector<std::pair<int, int>> circles = circlePairs(*problem);
  if (circles.empty() || static_cast<int>(circles.size()) != problem->numEqualities()) return set;
  return std::make_shared<const roadmap::AngleChartSet>(set, circles);
}

std::string effectivePlanner(const constraints::Constraints& problem, const std::string& name) {
  if (name != "cells" && name != "roadmap") return name;
  if (problem.dimension() <= 3) return name;
  // Circles charted by one angle each: an SE(2) robot has three coordinates.
  const std::vector<std::pair<int, int>> circles = circlePairs(problem);
  const bool charted = !circles.empty() && static_cast<int>(circles.size()) == problem.numEqualities();
  if (charted && problem.dimension() - static_cast<int>(circles.size()) <= 3) return "cells";
  return "freeways";
}

bool RoadmapHandle::certified() const {
  if (roadmap) return roadmap->certified();
  if (cells) return !cells->stats().cancelled;
  if (freeways) return false;
  // Its arcs are certified, but it never certifies "no path" (docs/voronoi.md).
  if (voronoi) return false;
  return cells && !cells->stats().cancelled;
}

bool RoadmapHandle::cancelled() const {
  if (roadmap) return roadmap->stats().cancelled;
  if (voronoi) return voronoi->stats().cancelled;
  return cells && cells->stats().cancelled;
}

namespace {
void checkDiagramSize(const RoadmapHandle& h, size_t n, const char* what) {
  if (h.voronoiChart && n != static_cast<size_t>(h.voronoiChart->dimension()))
    throw Error(std::string("RoadmapHandle::") + what + ": " + std::to_string(n) + " coordinates for a diagram of " +
                std::to_string(h.voronoiChart->dimension()));
}
}  // namespace

std::vector<double> RoadmapHandle::toDiagram(const std::vector<double>& coordinates) const {
  checkDiagramSize(*this, coordinates.size(), "toDiagram");
  if (!voronoiChart) return coordinates;
  const Eigen::VectorXd v =
      voronoiChart->fromBase(Eigen::Map<const Eigen::VectorXd>(coordinates.data(), coordinates.size()));
  return {v.data(), v.data() + v.size()};
}

std::vector<double> RoadmapHandle::fromDiagram(const std::vector<double>& diagram) const {
  checkDiagramSize(*this, diagram.size(), "fromDiagram");
  if (!voronoiChart) return diagram;
  const Eigen::VectorXd u = voronoiChart->toBase(Eigen::Map<const Eigen::VectorXd>(diagram.data(), diagram.size()));
  return {u.data(), u.data() + u.size()};
}

std::vector<std::vector<double>> RoadmapHandle::chordPoints(const voronoi::VoronoiEdge& edge, int pieces) const {
  const double* a = voronoi->nodes().at(edge.a).x;
  const double* b = voronoi->nodes().at(edge.b).x;
  std::vector<std::vector<double>> out;
  for (int k = 0; k <= pieces; ++k) {
    const double t = static_cast<double>(k) / pieces;
    std::vector<double> x(voronoi->dimension());
    for (size_t j = 0; j < x.size(); ++j) x[j] = a[j] + t * (b[j] - a[j]);
    out.push_back(fromDiagram(x));
  }
  return out;
}

double RoadmapHandle::buildSeconds() const {
  if (roadmap) return roadmap->buildSeconds();
  if (voronoi) return voronoi->stats().seconds;
  return cells ? cells->stats().seconds : 0.0;
}

namespace {

// Temporary files "<path>.tmp.<pid>" of writers that were killed before
// their rename: removed when their process no longer exists.
void removeOrphanedTemporaries(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    const long n = std::stol(pid);
    if (n == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(n), 0) != 0 && errno == ESRCH) fs::remove(it->path(), ec);
  }
}

}  // namespace

void saveRoadmapFile(const RoadmapHandle& h, const std::string& path) {
  if (!h) throw Error("saveRoadmapFile: nothing to save");
  if (h.voronoi) throw Error("saveRoadmapFile: Voronoi diagrams are rebuilt, not saved");
  if (h.freeways && !h.cells) throw Error("saveRoadmapFile: freeways are traced per query, there is nothing to save");
  removeOrphanedTemporaries(path);
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write roadmap file '" + tmp + "'");
    out << (h.roadmap ? encode(*h.roadmap, h.key) : encodeCells(*h.cells, h.key));
    out.flush();
    if (!out) throw Error("writing roadmap file '" + tmp + "' failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("cannot move roadmap file into place at '" + path + "'");
  }
}

RoadmapHandle loadRoadmapFile(std::shared_ptr<const constraints::Constraints> problem, const std::string& path,
                              const RoadmapServiceOptions& opt) {
  const std::string text = readAll(path);
  if (text.empty()) throw Error("roadmap file '" + path + "' is missing or empty");
  return decodeAny(text, roadmapKey(*problem, opt), problem, opt, path);
}

RoadmapHandle loadCachedRoadmap(std::shared_ptr<const constraints::Constraints> problem,
                                const RoadmapServiceOptions& opt) {
  RoadmapHandle h;
  h.key = roadmapKey(*problem, opt);
  if (opt.cacheDir.empty() || opt.planner == "voronoi") return h;
  const std::string path = cachePath(opt, h.key);
  const std::string text = readAll(path);
  if (text.empty()) return h;
  try {
    h = decodeAny(text, h.key, problem, opt, path);
  } catch (const Error& e) {
    h.cacheNote = std::string("cached roadmap rejected: ") + e.what();
  }
  return h;
}

namespace {
RoadmapHandle obtainStructure(std::shared_ptr<const constraints::Constraints> problem,
                              const RoadmapServiceOptions& opt) {
  if (!knownPlanner(opt.planner))
    throw Error("unknown planner '" + opt.planner + "' (use 'roadmap', 'cells', 'voronoi' or 'freeways')");
  if (effectivePlanner(*problem, opt.planner) == "freeways") {
    // Nothing to build: each query traces (and is cancelled) on its own.
    RoadmapServiceOptions named = opt;
    named.planner = "freeways";
    RoadmapHandle h;
    h.key = roadmapKey(*problem, named);
    h.set = problem;
    h.freeways = std::make_shared<const FreewayPlanner>(problem, opt.freeways);
    return h;
  }
  if (effectivePlanner(*problem, opt.planner) != opt.planner) {
    RoadmapServiceOptions named = opt;
    named.planner = effectivePlanner(*problem, opt.planner);
    return obtainRoadmap(problem, named);
  }
  if (opt.planner == "voronoi") {
    RoadmapHandle h;
    h.key = roadmapKey(*problem, opt);
    h.set = roadmapSet(opt.normalizeTypeC ? problem->withNormalizedTypeC(true) : problem);
    voronoi::VoronoiOptions vo = opt.voronoi;
    if (!vo.cancel) vo.cancel = opt.build.cancel;
    // Three coordinates: the octree resolves the bisector sheets of linear
    // constraints (prismatic joints); with a revolute joint the sheets curve
    // and nearly every box at an affordable depth stays a junction
    // (measured, docs/voronoi.md), which would be a grid, not the diagram.
    if (h.set->dimension() == 3)
      for (const auto& c : problem->space().coordinates())
        if (c.kind == cspace::CoordinateKind::TanHalfAngle)
          throw Error("the simplified Voronoi diagram of a three-coordinate space is built for prismatic joints; "
                      "coordinate " + c.name + " is of a revolute joint (use the silhouette roadmap, planner "
                      "\"roadmap\")");
    // The roadmap's charts: a tan-half coordinate u = tan(theta/2) of a wide
    // range (|u| up to 14 for +-3 rad) is replaced by v = tan(theta/4).
    const std::vector<bool> quarter = roadmapBuildOptions(*problem, opt.build).quarterAngle;
    std::shared_ptr<const constraints::MinMaxSet> diagramSet = h.set;
    // Only where the diagram can be built: other spaces get its own error.
    const bool buildable = (h.set->dimension() == 2 || h.set->dimension() == 3) && h.set->numEqualities() == 0;
    if (buildable && std::find(quarter.begin(), quarter.end(), true) != quarter.end()) {
      h.voronoiChart = std::make_shared<roadmap::QuarterAngleSet>(h.set, quarter);
      diagramSet = h.voronoiChart;
    }
    if (!vo.measure) {
      // Resolution in joint values: a tan-half coordinate u spans 2 atan(u)
      // radians and a quarter-angle one 4 atan(v), so boxes near the middle of
      // a range are split as finely as those near the joint limits.
      std::vector<double> turns(problem->dimension(), 0.0);
      for (const auto& gj : problem->space().groupJoints())
        if (gj.chart == cspace::Chart::TanHalf)
          turns[gj.firstCoordinate] = h.voronoiChart && quarter[gj.firstCoordinate] ? 4.0 : 2.0;
      vo.measure = [turns](int axis, double lo, double hi) {
        return turns[axis] > 0.0 ? turns[axis] * (std::atan(hi) - std::atan(lo)) : hi - lo;
      };
    }
    h.voronoi = voronoi::VoronoiDiagram::build(diagramSet, vo);
    return h;
  }
  RoadmapHandle h = loadCachedRoadmap(problem, opt);
  if (h) return h;
  h.set = opt.planner == "cells" ? cellSet(problem) : roadmapSet(problem, opt.planner);
  if (opt.planner == "cells") {
    CellOptions co = opt.cells;
    if (!co.progress) co.progress = opt.build.progress;
    if (!co.cancel) co.cancel = opt.build.cancel;
    h.cells = CellDecomposition::build(problem, co, h.set);
    h.cellWorkspace = std::make_shared<CellQueryWorkspace>();
    addFreewayFallback(h, problem, opt);
  } else {
    h.roadmap = roadmap::Roadmap::build(h.set, roadmapBuildOptions(*problem, opt.build));
  }
  h.fromCache = false;
  if (!opt.cacheDir.empty() && !h.cancelled()) {
    std::error_code ec;
    fs::create_directories(opt.cacheDir, ec);
    if (ec) throw Error("cannot create cache folder '" + opt.cacheDir + "': " + ec.message());
    saveRoadmapFile(h, cachePath(opt, h.key));
  }
  return h;
}
} // namespace

RoadmapHandle obtainRoadmap(std::shared_ptr<const constraints::Constraints> problem,
                            const RoadmapServiceOptions& opt) {
  RoadmapHandle h = obtainStructure(problem, opt);
  if (!h.workspaceSeparator) h.workspaceSeparator = std::make_shared<const WorkspaceSeparator>(problem);
  return h;
}

} // namespace canny::planner

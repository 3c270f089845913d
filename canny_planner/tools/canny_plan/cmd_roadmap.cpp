// canny_plan roadmap: build the roadmap (--planner roadmap, the default), the
// certified cell decomposition (--planner cells) or the simplified Voronoi
// diagram (--planner voronoi: two coordinates, or three prismatic joints) of a
// robot among a scene and print its statistics; --out writes it (text,
// checksummed; not the diagram). Spaces of more than three coordinates get
// the freeway planner, traced per query.
#include <fstream>
#include <sstream>

#include "canny_planner/algebra/error.h"
#include "canny_planner/planner/roadmap_service.h"
#include "cli.h"

namespace canny::cli {

std::shared_ptr<const constraints::Constraints> loadRobotAndScene(const Args& args, bool needScene);

/// JSON object of roadmap statistics (shared with `plan`).
std::string roadmapStatsJson(const planner::RoadmapHandle& h) {
  std::ostringstream o;
  if (h.cells) {
    const auto& st = h.cells->stats();
    o << "{\"planner\": \"cells\", \"free_cells\": " << st.freeCells << ", \"blocked_cells\": " << st.blockedCells
      << ", \"undecided_cells\": " << st.undecidedCells << ", \"components\": " << st.openComponents
      << ", \"free_components\": " << st.freeComponents << ", \"build_s\": " << jsonNumber(st.seconds)
      << ", \"certified\": " << (h.certified() ? "true" : "false")
      << ", \"from_cache\": " << (h.fromCache ? "true" : "false") << ", \"key\": " << jsonString(h.key) << "}";
    return o.str();
  }
  if (h.voronoi) {
    const auto& st = h.voronoi->stats();
    o << "{\"planner\": \"voronoi\", \"nodes\": " << st.nodes << ", \"edges\": " << st.edges
      << ", \"components\": " << st.components << ", \"boxes\": " << st.boxes << ", \"arcs\": " << st.resolvedArcs
      << ", \"junctions\": " << st.junctions << ", \"undecided\": " << st.undecided
      << ", \"build_s\": " << jsonNumber(st.seconds) << ", \"certified\": " << (h.certified() ? "true" : "false")
      << ", \"from_cache\": false, \"key\": " << jsonString(h.key) << "}";
    return o.str();
  }
  if (h.freeways) {
    // Nothing is built ahead: freeways are traced per query (plan).
    const auto& fo = h.freeways->options();
    o << "{\"planner\": \"freeways\", \"nodes\": 0, \"edges\": 0, \"components\": null, \"build_s\": 0"
      << ", \"certified\": false, \"traced_per_query\": true, \"step\": " << jsonNumber(fo.step)
      << ", \"sweeps\": " << fo.sweeps << ", \"from_cache\": false, \"key\": " << jsonString(h.key) << "}";
    return o.str();
  }
  const auto& rm = *h.roadmap;
  const auto& st = rm.stats();
  int components = 0;
  rm.graph().componentLabels(&components);
  o << "{\"planner\": \"roadmap\", \"nodes\": " << rm.graph().nodes().size() << ", \"edges\": " << rm.graph().edges().size()
    << ", \"components\": " << components << ", \"critical_points\": " << st.criticalPoints << ", \"joins\": " << st.joins
    << ", \"slices\": " << st.slices << ", \"strata\": " << st.strata
    << ", \"silhouette_curves\": " << st.silhouetteCurves << ", \"undecided\": " << st.undecided
    << ", \"build_s\": " << jsonNumber(rm.buildSeconds()) << ", \"certified\": "
    << (rm.certified() ? "true" : "false") << ", \"from_cache\": " << (h.fromCache ? "true" : "false")
    << ", \"key\": " << jsonString(h.key) << "}";
  return o.str();
}

planner::RoadmapServiceOptions serviceOptionsFromArgs(const Args& args, const std::string& defaultPlanner) {
  planner::RoadmapServiceOptions opt;
  if (auto dir = args.optional("cache-dir")) opt.cacheDir = *dir;
  if (args.has("no-cache")) opt.cacheDir.clear();
  opt.build.seed = static_cast<std::uint64_t>(args.number("seed", 1.0));
  opt.planner = args.optional("planner").value_or(defaultPlanner);
  opt.normalizeTypeC = args.has("normalize-type-c");
  if (opt.normalizeTypeC && opt.planner != "voronoi")
    throw Error("--normalize-type-c applies to the simplified Voronoi diagram (--planner voronoi), not to '" +
                opt.planner + "'");
  return opt;
}

planner::RoadmapHandle roadmapFromArgs(const Args& args,
                                       std::shared_ptr<const constraints::Constraints> con) {
  const planner::RoadmapServiceOptions opt = serviceOptionsFromArgs(args, "roadmap");
  if (auto file = args.optional("roadmap")) return planner::loadRoadmapFile(con, *file, opt);
  return planner::obtainRoadmap(con, opt);
}

namespace {

int runRoadmap(const Args& args, std::ostream& out) {
  args.allowOnly({"urdf", "scene", "joints", "group", "bounds", "out", "cache-dir", "no-cache", "seed",
                  "planner", "normalize-type-c"});
  auto con = loadRobotAndScene(args, false);
  planner::RoadmapHandle h = roadmapFromArgs(args, con);
  if (auto file = args.optional("out")) planner::saveRoadmapFile(h, *file);
  out << roadmapStatsJson(h) << std::endl;
  return 0;
}

const bool reg = registerCommand(
    "roadmap",
    {"roadmap --urdf R.urdf [--scene S.yaml] [--planner roadmap|cells|voronoi|freeways] [--normalize-type-c] [--out FILE] [--cache-dir D | --no-cache] [--seed N]",
     {"no-cache", "normalize-type-c"},
     runRoadmap});

} // namespace
} // namespace canny::cli

// canny_plan plan: plan from start to goal (joint values, group order) on the
// cached roadmap (built and cached when missing, or read from --roadmap).
#include <sstream>

#include "canny_planner/algebra/error.h"
#include "canny_planner/collision/path_checker.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/roadmap_service.h"
#include "cli.h"

namespace canny::cli {

std::shared_ptr<const constraints::Constraints> loadRobotAndScene(const Args& args, bool needScene);
planner::RoadmapHandle roadmapFromArgs(const Args& args, std::shared_ptr<const constraints::Constraints> con);
std::string roadmapStatsJson(const planner::RoadmapHandle& h);

namespace {

const char* cliStatus(planner::PlanStatus s) {
  switch (s) {
    case planner::PlanStatus::Success: return "success";
    case planner::PlanStatus::NoPathExists: return "no_path_exists";
    case planner::PlanStatus::NotFound:
    case planner::PlanStatus::Cancelled: return "not_found";
    default: return "invalid";
  }
}

int runPlan(const Args& args, std::ostream& out) {
  args.allowOnly({"urdf", "scene", "joints", "group", "bounds", "start", "goal", "roadmap", "cache-dir",
                  "no-cache", "seed", "planner", "no-shorten", "query-seconds", "normalize-type-c"});
  const std::vector<double> start = args.doubles("start");
  const std::vector<double> goal = args.doubles("goal");
  auto con = loadRobotAndScene(args, false);
  planner::PlanOptions popt;
  popt.shorten = !args.has("no-shorten");
  if (args.has("query-seconds")) {
    // The cell refinement's time, and its box cap at the default rate.
    const double seconds = args.number("query-seconds", 0.5);
    if (!(seconds > 0.0 && seconds <= 3600.0))
      throw Error("--query-seconds: " + std::to_string(seconds) + " outside (0, 3600]");
    const planner::CellQueryOptions defaults;
    popt.cellQuery.maxSeconds = seconds;
    popt.cellQuery.maxRefineCells = static_cast<long>(defaults.maxRefineCells * seconds / defaults.maxSeconds);
  }
  // Planning needs free-or-not answers only (every returned segment is certified free).
  collision::PathCheckOptions decide;
  decide.stopAtFirstCollision = true;
  collision::PathChecker checker(con, decide);
  // Invalid states are answered before any roadmap is built.
  std::string why;
  planner::PlanResult r;
  planner::PlanStatus s = planner::validateState(*con, start, "start", why);
  if (s == planner::PlanStatus::Success) s = planner::validateState(*con, goal, "goal", why);
  std::string rmJson = "null";
  if (s != planner::PlanStatus::Success) {
    r.status = s;
    r.message = why;
  } else {
    planner::RoadmapHandle h = roadmapFromArgs(args, con);
    rmJson = roadmapStatsJson(h);
    r = planner::plan(*con, h, checker, start, goal, popt);
  }
  std::ostringstream o;
  o << "{\"status\": " << jsonString(cliStatus(r.status)) << ", \"detail\": " << jsonString(planner::toString(r.status))
    << ", \"certified\": " << (r.certified ? "true" : "false") << ", \"message\": " << jsonString(r.message)
    << ", \"path\": [";
  for (size_t i = 0; i < r.waypoints.size(); ++i) o << (i ? ", " : "") << jsonArray(r.waypoints[i]);
  o << "], \"length\": " << jsonNumber(r.length) << ", \"clearance\": "
    << (r.waypoints.empty() ? "null" : jsonNumber(r.clearance)) << ", \"time_s\": " << jsonNumber(r.seconds)
    << ", \"roadmap\": " << rmJson << "}";
  out << o.str() << std::endl;
  return 0;
}

const bool reg = registerCommand(
    "plan",
    {"plan --urdf R.urdf [--scene S.yaml] --start v1,... --goal w1,... [--planner roadmap|cells|voronoi|freeways] [--normalize-type-c] [--roadmap FILE] [--cache-dir D | --no-cache] [--query-seconds T]",
     {"no-cache", "no-shorten", "normalize-type-c"},
     runPlan});

} // namespace
} // namespace canny::cli

// bench_planners: our planners against OMPL 1.5 on the same robots, the same
// convex geometry and the same seeded queries, in one process.
//
// Per scene (bench_scenes.h): queries drawn with a seed (start and goal free
// by our certified evaluation and by FCL), labelled feasible / infeasible by
// the scene's design. Peers: OMPL RRTConnect, PRM, LazyPRMstar, BITstar
// (ompl_peer.h: FCL validity on Constraints' pieces, DiscreteMotionValidator
// at the default resolution, first solution then simplifySolution within the
// per-query budget; PRM-type planners keep their roadmap across queries), and
// on two-dimensional spaces PRM with the maximize-minimum-clearance objective
// (the whole budget per query, not simplified) as the Voronoi planner's peer.
// Ours: planner::plan() on the cell decomposition ("cells"), on the
// silhouette roadmap ("roadmap") and, on two-dimensional spaces, on the
// simplified Voronoi diagram ("voronoi", under the roadmap's build budget),
// each built once (preprocessing, under a build budget) and then queried;
// on spaces of more than three coordinates the freeway planner ("freeways",
// traced per query within the query's budget) instead of cells and roadmap.
// Every returned path is measured the same way: length (joint space),
// clearance (FCL distance to obstacles at samples of the executed motion),
// and a replay of its segments through collision::PathChecker with
// Interpolation::JointLinear (for OMPL: the collisions its discrete checking
// missed).
//
// Usage: bench_planners [--quick] [--seed N] [--queries N] [--scenes a,b,...]
//                       [--planners a,b,...] [--roadmap-build-budget S] [--verbose]
// (--planners: only these rows, by their names such as canny_cells or
// ompl_RRTConnect, for focused runs; the summary then compares what ran.)
// (--roadmap-build-budget: the roadmap and Voronoi builds' budget in seconds,
// for runs of single scenes whose builds take minutes.)
// Prints one JSON object to stdout (progress on stderr).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <csignal>
#include <fstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "bench_scenes.h"
#include "bench_source_dir.h"
#include "bench_util.h"
#include "canny_planner/collision/path_checker.h"
#include "canny_planner/planner/planner.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/planner/roadmap_service.h"
#include "fcl_world.h"
#include "joint_space.h"
#include "ompl_peer.h"
#include <ompl/config.h>

using namespace canny;
using namespace canny::bench;

namespace {

/// Harness parameters (one place; the JSON records them).
struct Settings {
  bool quick = false;
  unsigned long seed = 20261213;
  int queries = 50;                 ///< per scene (full run)
  int quickQueries = 12;            ///< per scene with --quick
  double infeasibleShare = 0.25;    ///< of the queries, where the scene has several regions
  double hardShare = 0.5;           ///< of the feasible queries, where the scene has hard ones
  double quickBudgetScale = 0.5;    ///< per-query budgets under --quick
  double cellsBuildBudget = 30, roadmapBuildBudget = 15;      ///< seconds (full run)
  double quickCellsBuildBudget = 15, quickRoadmapBuildBudget = 6;
  double oursQueryCapFactor = 10;   ///< our queries are cancelled at this many budgets
  double oursRowSeconds = 45, quickOursRowSeconds = 15;  ///< query time per planner and scene, then skip
  double buildGrace = 10;           ///< seconds a cancelled build may take to return before the row is killed
  double omplHardFactor = 2;        ///< an OMPL row is killed after this many budgets per query (+ grace)
  int clearanceSamples = 8;         ///< interior samples per segment for the FCL clearance
  int separatorSamples = 2000;      ///< configurations drawn on each separating band
  long maxDrawTries = 4000000;      ///< rejection sampling per configuration
  double replaySeconds = 120, quickReplaySeconds = 20;  ///< replay time per planner and scene
  int quickReplayCap = 4;
  std::set<std::string> only;       ///< --scenes
  std::set<std::string> planners;   ///< --planners (row names, e.g. canny_cells); empty: all
  bool verbose = false;             ///< --verbose: each of our answers on stderr
};

struct Query {
  JointValues start, goal;
  bool feasible = true;  ///< by the scene's design
  bool hard = false;
};

/// What one planner answered on one query.
struct Answer {
  std::string kind;      ///< path, no_path_exists, not_found, timeout, invalid, error
  double seconds = 0;
  std::vector<JointValues> path;
  double rhoClearance = NAN;  ///< ours: PlanResult::clearance
};

struct Row {
  std::string planner, family, status = "ok", note;
  double preprocessing = 0;
  long peakKb = -1;
  double medianTime = NAN, successRate = NAN, clearanceMedian = NAN;  ///< filled by summarizeRow
  std::vector<Answer> answers;
  Json extra = Json::object();
  std::string detailsText;  ///< extra as text, when the row came from a child process
};

class Drawer {
public:
  Drawer(const SceneDef& s, std::shared_ptr<const constraints::Constraints> con, const Settings& st, unsigned long seed)
      : s_(s), con_(con), world_(con), ranges_(valueRanges(con->space())), rng_(seed), st_(st) {}

  /// A free configuration (certified by us, valid for FCL) in `region`
  /// satisfying `want`.
  JointValues draw(int region, const std::function<bool(const JointValues&)>& want) {
    std::string why;
    for (long t = 0; t < st_.maxDrawTries; ++t) {
      JointValues q = sampleJointValues(ranges_, rng_);
      if (regionOf(s_, q) != region || !want(q)) continue;
      if (planner::validateState(*con_, q, "state", why) != planner::PlanStatus::Success) continue;
      if (world_.valid(q)) return q;
    }
    throw std::runtime_error("scene " + s_.name + ": no free configuration in region " + std::to_string(region) +
                             " after " + std::to_string(st_.maxDrawTries) + " draws");
  }
  /// Configurations on the separating bands drawn free (by us): 0 when the design holds.
  Json separatorCheck(int samples) {
    Json j = Json::object();
    if (s_.splits.empty()) return j.add("kind", s_.sealed.first >= 0 ? "sealed box (closed walls)" : "none");
    long freeCount = 0, total = 0;
    std::uniform_real_distribution<double> U(-1, 1);
    std::string why;
    for (const JointSplit& sp : s_.splits)
      for (double c : sp.cuts)
        for (int i = 0; i < samples; ++i, ++total) {
          JointValues q = sampleJointValues(ranges_, rng_);
          q[sp.value] = c + sp.band * U(rng_);
          freeCount += planner::validateState(*con_, q, "state", why) == planner::PlanStatus::Success;
        }
    return j.add("kind", "joint split").add("splits", static_cast<int>(s_.splits.size())).add("samples", total)
        .add("free_found", freeCount);
  }
  const std::vector<ValueRange>& ranges() const { return ranges_; }

private:
  const SceneDef& s_;
  std::shared_ptr<const constraints::Constraints> con_;
  FclWorld world_;
  std::vector<ValueRange> ranges_;
  std::mt19937_64 rng_;
  const Settings& st_;
};

std::vector<Query> drawQueries(const SceneDef& s, const constraints::Constraints& con, Drawer& d, int n,
                               unsigned long seed, const Settings& st) {
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  const int regions = numRegions(s);
  const int nInf = regions > 1 ? static_cast<int>(std::ceil(n * st.infeasibleShare)) : 0;
  const int nHard = hasHardQueries(s) ? static_cast<int>(std::round((n - nInf) * st.hardShare)) : 0;
  auto any = [](const JointValues&) { return true; };
  std::vector<Query> qs;
  for (int i = 0; i < n; ++i) {
    Query q;
    if (i < nInf) {
      // Across regions: a sealed room is region 1, the outside 0.
      const int a = static_cast<int>(rng() % regions);
      const int b = (a + 1 + static_cast<int>(rng() % (regions - 1))) % regions;
      q.start = d.draw(a, any);
      q.goal = d.draw(b, any);
      q.feasible = false;
    } else {
      const int a = s.sealed.first >= 0 ? 0 : static_cast<int>(rng() % regions);
      q.hard = i < nInf + nHard;
      q.start = d.draw(a, q.hard ? std::function<bool(const JointValues&)>([&](const JointValues& v) {
        return hardStart(s, v); }) : any);
      q.goal = d.draw(a, q.hard ? std::function<bool(const JointValues&)>([&](const JointValues& v) {
        return hardGoal(s, con.space(), v); }) : any);
    }
    qs.push_back(std::move(q));
  }
  std::shuffle(qs.begin(), qs.end(), rng);
  return qs;
}

Row runOmpl(const std::string& name, std::shared_ptr<const constraints::Constraints> con, const std::vector<Query>& qs,
            double budget, const std::function<void()>& built) {
  Row row;
  row.planner = "ompl_" + name;
  row.family = "ompl";
  PeakMemory mem;
  const auto t0 = std::chrono::steady_clock::now();
  OmplPeer peer(con, name);
  row.preprocessing = secondsSince(t0);
  built();
  long checks = 0;
  double maxQuery = 0, maxSimplify = 0;
  for (const Query& q : qs) {
    OmplQuery r = peer.solve(q.start, q.goal, budget);
    maxQuery = std::max(maxQuery, r.seconds);
    maxSimplify = std::max(maxSimplify, r.simplifySeconds);
    Answer a;
    a.seconds = r.seconds;
    a.kind = r.solved ? "path" : "timeout";
    a.path = std::move(r.path);
    checks += r.validityChecks;
    row.answers.push_back(std::move(a));
  }
  row.peakKb = mem.deltaKb();
  row.extra.add("validity_checks", checks).add("motion_resolution", peer.motionResolution())
      .add("multi_query", omplMultiQuery(name)).add("max_query_s", maxQuery).add("max_simplify_s", maxSimplify);
  return row;
}

Row runOurs(const std::string& name, std::shared_ptr<const constraints::Constraints> con,
            const collision::PathChecker& checker, const std::vector<Query>& qs, double buildBudget,
            double queryCap, double rowSeconds, double queryBudget, bool verbose, const std::function<void()>& built) {
  Row row;
  row.planner = "canny_" + name;
  row.family = "ours";
  PeakMemory mem;
  planner::RoadmapServiceOptions opt;
  opt.cacheDir = "";
  opt.planner = name;
  std::atomic<bool> cancel{false};
  opt.build.cancel = &cancel;
  opt.cells.cancel = &cancel;
  planner::RoadmapHandle h;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Watchdog dog(cancel, buildBudget);
    h = planner::obtainRoadmap(con, opt);
  } catch (const std::exception& e) {
    row.status = "not_built";
    row.note = e.what();
  }
  row.preprocessing = secondsSince(t0);
  built();
  row.extra.add("build_budget_s", buildBudget);
  if (h) {
    row.extra.add("build_certified", h.certified()).add("build_cancelled", h.cancelled() || cancel.load());
    if (h.cells) {
      const auto& cs = h.cells->stats();
      row.extra.add("cells_free", cs.freeCells).add("cells_blocked", cs.blockedCells)
          .add("cells_undecided", cs.undecidedCells).add("cell_max_depth", h.cells->maxDepth());
    }
    if (h.roadmap) {
      const auto& rs = h.roadmap->stats();
      row.extra.add("roadmap_nodes", static_cast<long>(h.roadmap->graph().nodes().size()))
          .add("roadmap_undecided", rs.undecided).add("roadmap_components", h.roadmap->numComponents());
    }
  } else if (row.status == "ok") {
    row.status = "not_built";
  }
  // A build stopped at its budget is reported, not queried (its queries
  // would run the unfinished work again).
  if (h && (h.cancelled() || cancel.load())) {
    row.status = "build_incomplete";
    row.note = "build cancelled at its budget of " + Json::number(buildBudget) + " s; not queried";
  }
  int skipped = 0;
  double spent = 0;
  for (const Query& q : qs) {
    Answer a;
    if (row.status != "ok" || spent > rowSeconds) {
      a.kind = "not_found";
      skipped += row.status == "ok";
      row.answers.push_back(a);
      continue;
    }
    std::atomic<bool> stop{false};
    planner::PlanOptions popt;
    popt.cancel = &stop;
    popt.freewaySeconds = queryBudget;  // high-DOF tracing: the query's own budget, as OMPL's
    // The cell refinement as the node runs it: its 0.5 s (0.1 s first, the
    // rest shared by the tracer and the further refinement, plan()), then
    // most of what is left of the query's budget (planner_node.cpp): nothing
    // more for budgets under 0.94 s, 0.05 s on the Puma's 1 s.
    popt.cellQueryExtraSeconds =
        std::max(0.0, 0.8 * queryBudget - popt.cellQuery.maxSeconds - popt.sliceSearchSeconds);
    planner::PlanResult r;
    const auto q0 = std::chrono::steady_clock::now();
    try {
      Watchdog dog(stop, queryCap);
      r = planner::plan(*con, h, checker, q.start, q.goal, popt);
    } catch (const std::exception& e) {
      r.status = planner::PlanStatus::NotFound;
      r.message = e.what();
      a.kind = "error";
    }
    a.seconds = secondsSince(q0);
    spent += a.seconds;
    if (verbose) {
      auto values = [](const std::vector<double>& v) {
        std::string t;
        for (double x : v) t += (t.empty() ? "" : ",") + std::to_string(x);
        return t;
      };
      std::fprintf(stderr, "  %s query %zu (%s -> %s): %.4f s, %d pieces, %d checks, %s: %s\n", row.planner.c_str(),
                   row.answers.size(), values(q.start).c_str(), values(q.goal).c_str(), a.seconds, r.roadmapSegments,
                   r.certifiedChecks, planner::toString(r.status), r.message.c_str());
    }
    if (a.kind.empty()) {
      switch (r.status) {
        case planner::PlanStatus::Success: a.kind = "path"; break;
        case planner::PlanStatus::NoPathExists: a.kind = r.certified ? "no_path_exists" : "not_found"; break;
        case planner::PlanStatus::NotFound: a.kind = "not_found"; break;
        case planner::PlanStatus::Cancelled: a.kind = "timeout"; break;
        default: a.kind = "invalid"; break;
      }
    }
    if (a.kind == "path") a.path = r.waypoints, a.rhoClearance = r.clearance;
    row.answers.push_back(std::move(a));
  }
  row.peakKb = mem.deltaKb();
  row.extra.add("queries_skipped_after_row_time", skipped).add("row_time_cap_s", rowSeconds);
  return row;
}

void writeRow(const Row& r, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return;
  auto line = [](std::string t) {
    for (char& c : t)
      if (c == '\n') c = ' ';
    return t;
  };
  std::fprintf(f, "S %s\nN %s\nP %.17g\nM %ld\nX %s\n", line(r.status).c_str(), line(r.note).c_str(), r.preprocessing,
               r.peakKb, line(r.extra.str()).c_str());
  for (const Answer& a : r.answers) {
    std::fprintf(f, "A %s %.17g %.17g %zu %zu", a.kind.c_str(), a.seconds, a.rhoClearance, a.path.size(),
                 a.path.empty() ? size_t(0) : a.path[0].size());
    for (const auto& w : a.path)
      for (double v : w) std::fprintf(f, " %.17g", v);
    std::fprintf(f, "\n");
  }
  std::fprintf(f, "E end\n");
  std::fclose(f);
}

bool readRow(const std::string& path, Row& r) {
  std::ifstream f(path);
  std::string line;
  bool complete = false;
  while (std::getline(f, line)) {
    if (line.size() < 2) continue;
    const std::string rest = line.substr(2);
    switch (line[0]) {
      case 'S': r.status = rest; break;
      case 'N': r.note = rest; break;
      case 'P': r.preprocessing = std::stod(rest); break;
      case 'M': r.peakKb = std::stol(rest); break;
      case 'X': r.detailsText = rest; break;
      case 'E': complete = true; break;
      case 'A': {
        std::istringstream in(rest);
        Answer a;
        std::string sec, rho;
        size_t n = 0, d = 0;
        in >> a.kind >> sec >> rho >> n >> d;
        a.seconds = std::strtod(sec.c_str(), nullptr);
        a.rhoClearance = std::strtod(rho.c_str(), nullptr);
        a.path.assign(n, JointValues(d));
        for (auto& w : a.path)
          for (double& v : w) in >> v;
        r.answers.push_back(std::move(a));
        break;
      }
      default: break;
    }
  }
  return complete;
}

/// Runs `work` (one planner on one scene) in a child process: a planner
/// that overruns its budget, ignores its cancel flag or crashes costs one
/// row, not the run. The child calls `built` once its preprocessing is done
/// (a line in the result file); the parent kills it when that has not
/// happened after `buildDeadline` seconds, or after `hardLimit` in all.
/// Memory is measured in the child.
Row runIsolated(const std::string& planner, const std::string& family, size_t numQueries, double buildDeadline,
                double hardLimit, const std::function<Row(const std::function<void()>& built)>& work) {
  char tmpl[] = "/tmp/bench_planners_row_XXXXXX";
  const int fd = mkstemp(tmpl);
  if (fd >= 0) close(fd);
  const std::string file = tmpl;
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid == 0) {
    Row r = work([&file] {
      std::FILE* f = std::fopen(file.c_str(), "w");
      if (f) std::fputs("B built\n", f), std::fclose(f);
    });
    writeRow(r, file);
    std::_Exit(0);
  }
  Row row;
  row.planner = planner;
  row.family = family;
  const auto t0 = std::chrono::steady_clock::now();
  int wstatus = 0;
  bool done = pid < 0, built = false;
  std::string why;
  while (!done) {
    done = waitpid(pid, &wstatus, WNOHANG) == pid;
    if (done) break;
    const double t = secondsSince(t0);
    if (!built) {
      std::ifstream f(file);
      std::string line;
      built = std::getline(f, line) && line == "B built";
    }
    if (!built && t > buildDeadline) why = "preprocessing did not finish (or stop at its cancel flag) within " + Json::number(buildDeadline) + " s";
    else if (t > hardLimit) why = "exceeded the hard limit of " + Json::number(hardLimit) + " s for the scene";
    if (!why.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const double elapsed = secondsSince(t0);
  bool ok = false;
  if (pid < 0) {
    row.status = "error";
    row.note = "fork failed";
  } else if (!done) {
    kill(pid, SIGKILL);
    waitpid(pid, &wstatus, 0);
    row.status = "killed";
    row.note = why;
    if (!built) row.preprocessing = elapsed;
  } else if (WIFSIGNALED(wstatus)) {
    row.status = "crashed";
    row.note = std::string("signal ") + std::to_string(WTERMSIG(wstatus));
  } else {
    ok = readRow(file, row);
    if (!ok) row.status = "error", row.note = "no result from the child process";
  }
  std::remove(file.c_str());
  if (!ok) {
    row.answers.assign(numQueries, Answer{"not_found", NAN, {}, NAN});
    row.extra.add("build_deadline_s", buildDeadline).add("hard_limit_s", hardLimit);
  }
  return row;
}

/// Minimum FCL clearance over the executed motion of a path (sampled).
double pathClearance(FclWorld& w, const std::vector<ValueRange>& r, const std::vector<JointValues>& path, int k) {
  double c = w.clearance(path.front());
  for (size_t i = 1; i < path.size(); ++i)
    for (int j = 1; j <= k + 1; ++j) c = std::min(c, w.clearance(interpolate(r, path[i - 1], path[i], double(j) / (k + 1))));
  return c;
}

Json summarizeRow(Row& row, const std::vector<Query>& qs, double budget, FclWorld& world,
                  const std::vector<ValueRange>& ranges, const collision::PathChecker& checker, const Settings& st,
                  int replayCap, double replaySeconds, std::vector<int>& solvedBy) {
  std::vector<double> all, solvedT, lengths, clear, rhoClear;
  int feasible = 0, solved = 0, inBudget = 0;
  std::map<std::string, int> kinds, infeasibleKinds;
  long segs = 0, segsColliding = 0, segsUncertified = 0, pathsColliding = 0, replayed = 0;
  double replayTime = 0;
  bool replayStopped = false;
  for (size_t i = 0; i < qs.size(); ++i) {
    Answer& a = row.answers[i];
    ++kinds[a.kind];
    if (std::isfinite(a.seconds)) all.push_back(a.seconds);
    if (!qs[i].feasible) ++infeasibleKinds[a.kind];
    if (qs[i].feasible) ++feasible;
    if (a.kind != "path" || a.path.size() < 2) continue;
    solvedT.push_back(a.seconds);
    if (qs[i].feasible) {
      ++solved;
      inBudget += a.seconds <= budget;
    }
    lengths.push_back(pathLength(ranges, a.path));
    clear.push_back(pathClearance(world, ranges, a.path, st.clearanceSamples));
    if (std::isfinite(a.rhoClearance)) rhoClear.push_back(a.rhoClearance);
    if ((replayCap > 0 && replayed >= replayCap) || replayTime > replaySeconds) {
      replayStopped = true;
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    bool hit = false, clean = true;
    for (size_t k = 1; k < a.path.size(); ++k) {
      const collision::SegmentReport rep =
          checker.checkJointValues(a.path[k - 1], a.path[k], collision::Interpolation::JointLinear);
      ++segs;
      if (rep.colliding && rep.certified) ++segsColliding, hit = true;
      else if (!rep.certified) ++segsUncertified, clean = false;
    }
    replayTime += secondsSince(t0);
    ++replayed;
    pathsColliding += hit;
    if (!hit && clean) solvedBy[i] += 1;
  }
  Json answers = Json::object(), inf = Json::object();
  for (const auto& [k, n] : kinds) answers.add(k, n);
  for (const auto& [k, n] : infeasibleKinds) inf.add(k, n);
  Json j = Json::object();
  j.add("planner", row.planner).add("family", row.family).add("status", row.status);
  if (!row.note.empty()) j.add("note", row.note);
  j.add("preprocessing_s", row.preprocessing)
      .add("query_s_median", quantile(all, 0.5)).add("query_s_p95", quantile(all, 0.95))
      .add("query_s_median_solved", quantile(solvedT, 0.5))
      .add("feasible_queries", feasible).add("solved", solved).add("solved_within_budget", inBudget)
      .add("success_rate", feasible ? double(inBudget) / feasible : NAN)
      .add("answers", answers).add("infeasible_answers", inf)
      .add("path_length_median", quantile(lengths, 0.5))
      .add("clearance_median", quantile(clear, 0.5)).add("clearance_min", clear.empty() ? NAN : quantile(clear, 0))
      .add("rho_clearance_median", quantile(rhoClear, 0.5))
      .add("replay", Json::object().add("paths", replayed).add("segments", segs)
                         .add("segments_colliding", segsColliding).add("segments_uncertified", segsUncertified)
                         .add("paths_colliding", pathsColliding).add("seconds", replayTime)
                         .add("capped", replayStopped))
      .add("peak_rss_delta_kb", row.peakKb).raw("details", row.detailsText.empty() ? row.extra.str() : row.detailsText);
  row.medianTime = row.status == "ok" ? quantile(all, 0.5) : NAN;
  row.successRate = feasible ? double(inBudget) / feasible : NAN;
  row.clearanceMedian = quantile(clear, 0.5);
  return j;
}

std::string hostName() {
  char host[256] = "unknown";
  gethostname(host, sizeof host);
  return host;
}

} // namespace

int main(int argc, char** argv) {
  Settings st;
  std::string command = "bench_planners";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    command += " " + a;
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
      command += std::string(" ") + argv[i + 1];
      return argv[++i];
    };
    if (a == "--quick") st.quick = true;
    else if (a == "--seed") st.seed = std::stoul(next());
    else if (a == "--queries") st.queries = st.quickQueries = std::stoi(next());
    else if (a == "--verbose") st.verbose = true;
    else if (a == "--scenes") for (auto& n : planner::splitNames(next())) st.only.insert(n);
    else if (a == "--planners") for (auto& n : planner::splitNames(next())) st.planners.insert(n);
    else if (a == "--roadmap-build-budget") st.roadmapBuildBudget = st.quickRoadmapBuildBudget = std::stod(next());
    else {
      std::cerr << "usage: bench_planners [--quick] [--seed N] [--queries N] [--scenes a,b,...] "
                   "[--planners a,b,...] [--roadmap-build-budget S] [--verbose]\n";
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string root = CANNY_SOURCE_DIR;
  const auto tStart = std::chrono::steady_clock::now();
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));

  Json scenes = Json::array(), summary = Json::array();
  int sceneIndex = 0;
  for (const SceneDef& s : benchScenes()) {
    const unsigned long seed = st.seed + 1000 * static_cast<unsigned long>(sceneIndex++);
    if (!st.only.empty() ? !st.only.count(s.name) : (st.quick && !s.quick)) continue;
    const auto tScene = std::chrono::steady_clock::now();
    const int n = st.quick ? st.quickQueries : st.queries;
    const double budget = s.budget * (st.quick ? st.quickBudgetScale : 1.0);
    std::cerr << "[bench_planners] " << s.name << ": " << n << " queries, budget " << budget << " s\n";
    auto spec = planner::loadProblemFiles(root + "/config/robots/" + s.robot + ".urdf",
                                          root + "/config/scenes/bench/" + s.sceneFile);
    auto con = planner::buildProblem(spec);
    Drawer drawer(s, con, st, seed);
    Json sep = drawer.separatorCheck(st.quick ? st.separatorSamples / 4 : st.separatorSamples);
    const std::vector<Query> qs = drawQueries(s, *con, drawer, n, seed, st);
    collision::PathChecker checker(con);
    FclWorld world(con);
    std::vector<Row> rows;
    const bool twoD = con->dimension() == 2 && con->numEqualities() == 0;  // where the Voronoi planner runs
    std::vector<std::string> peers = omplPlannerNames();
    if (twoD) peers.push_back(omplClearancePlannerName());
    auto wanted = [&](const std::string& row) { return st.planners.empty() || st.planners.count(row); };
    for (const std::string& p : peers) {
      if (!wanted("ompl_" + p)) continue;
      std::cerr << "  ompl " << p << "\n";
      rows.push_back(runIsolated("ompl_" + p, "ompl", qs.size(), st.buildGrace, qs.size() * budget * st.omplHardFactor + st.buildGrace,
                                 [&](const std::function<void()>& built) { return runOmpl(p, con, qs, budget, built); }));
    }
    std::vector<std::string> ours{"cells", "roadmap"};
    // Spaces of more than three coordinates: both names mean one planner, the
    // cells of the charted space (an SE(2) robot) or else the freeway planner.
    if (con->dimension() > 3) ours = {planner::effectivePlanner(*con, "cells")};
    if (twoD) ours.push_back("voronoi");  // ch. 5: 2-D spaces
    for (const std::string& p : ours) {
      if (!wanted("canny_" + p)) continue;
      std::cerr << "  ours " << p << "\n";
      const double bb = p == std::string("cells") ? (st.quick ? st.quickCellsBuildBudget : st.cellsBuildBudget)
                                                  : (st.quick ? st.quickRoadmapBuildBudget : st.roadmapBuildBudget);
      const double rowS = st.quick ? st.quickOursRowSeconds : st.oursRowSeconds;
      const double cap = budget * st.oursQueryCapFactor;
      rows.push_back(runIsolated("canny_" + p, "ours", qs.size(), bb + st.buildGrace, bb + st.buildGrace + rowS + cap,
                                 [&](const std::function<void()>& built) {
                                   return runOurs(p, con, checker, qs, bb, cap, rowS, budget, st.verbose, built);
                                 }));
    }
    std::vector<int> verifiedBy(qs.size(), 0);
    Json planners = Json::array();
    std::vector<Json> rowJson;
    const int cap = st.quick ? (s.replayCap ? std::min(s.replayCap, st.quickReplayCap) : st.quickReplayCap * 3) : s.replayCap;
    for (Row& r : rows) {
      std::cerr << "  replay " << r.planner << "\n";
      planners.push(summarizeRow(r, qs, budget, world, drawer.ranges(), checker, st, cap,
                                 st.quick ? st.quickReplaySeconds : st.replaySeconds, verifiedBy));
    }
    // Label checks: a verified path on an "infeasible" query, or a certified
    // "no path" on a "feasible" one, contradicts the design.
    int nInf = 0, conflicts = 0, nHard = 0, noOneSolved = 0;
    for (size_t i = 0; i < qs.size(); ++i) {
      nInf += !qs[i].feasible;
      nHard += qs[i].hard;
      if (!qs[i].feasible && verifiedBy[i] > 0) ++conflicts;
      bool returned = false;
      for (const Row& r : rows) {
        returned = returned || r.answers[i].kind == "path";
        if (qs[i].feasible && r.answers[i].kind == "no_path_exists") ++conflicts;
      }
      if (qs[i].feasible && !returned) ++noOneSolved;
    }
    // Summary: ours (best of our planners) over OMPL's best.
    auto best = [&](const std::string& family, auto metric, bool lower) {
      double b = NAN;
      std::string who;
      for (Row& r : rows) {
        if (r.family != family) continue;
        const double v = metric(r);
        if (!std::isfinite(v)) continue;
        if (!std::isfinite(b) || (lower ? v < b : v > b)) b = v, who = r.planner;
      }
      return std::make_pair(b, who);
    };
    auto medianTime = [](const Row& r) { return r.medianTime; };
    auto success = [](const Row& r) { return r.successRate; };
    auto clearance = [](const Row& r) { return r.clearanceMedian; };
    auto ratio = [&](auto metric, bool lower) {
      const auto o = best("ours", metric, lower), p = best("ompl", metric, lower);
      return Json::object().add("ours", o.first).add("ours_planner", o.second).add("ompl_best", p.first)
          .add("ompl_best_planner", p.second).add("ratio", o.first / p.first);
    };
    // Infeasible queries answered with a certified NO_PATH_EXISTS (OMPL has no such answer).
    auto noPath = [&](const Row& r) {
      if (nInf == 0) return static_cast<double>(NAN);
      int k = 0;
      for (size_t i = 0; i < qs.size(); ++i) k += !qs[i].feasible && r.answers[i].kind == "no_path_exists";
      return static_cast<double>(k) / nInf;
    };
    Json sum = Json::object();
    sum.add("scene", s.name).add("query_time_median", ratio(medianTime, true)).add("success", ratio(success, false))
        .add("clearance_median", ratio(clearance, false)).add("infeasible_certified", ratio(noPath, false));
    summary.push(sum);
    Json sj = Json::object();
    sj.add("scene", s.name).add("robot", s.robot).add("scene_file", "config/scenes/bench/" + s.sceneFile)
        .add("description", s.description).add("coordinates", con->dimension())
        .add("joint_values", con->space().numJointValues()).add("obstacle_pieces", static_cast<long>(con->obstaclePieces().size()))
        .add("seed", seed).add("queries", n).add("infeasible_by_design", nInf).add("hard_queries", nHard)
        .add("feasible_unsolved_by_all", noOneSolved).add("label_conflicts", conflicts)
        .add("budget_s", budget).add("replay_cap_paths", cap).add("separator_check", sep)
        .add("planners", planners).add("seconds", secondsSince(tScene));
    scenes.push(sj);
    std::cerr << "  done in " << secondsSince(tScene) << " s\n";
  }
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  Json out = Json::object();
  out.add("benchmark", "bench_planners").add("command", command).add("date", date).add("host", hostName())
      .add("cpus", static_cast<long>(sysconf(_SC_NPROCESSORS_ONLN))).add("seed", st.seed).add("quick", st.quick)
      .add("ompl_version", std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                               std::to_string(OMPL_PATCH_VERSION))
      .add("method", Json::object()
          .add("ompl", "SimpleSetup; FCL validity on Constraints::robotPieces()/obstaclePieces() (same convex pieces, "
                       "same self pairs); DiscreteMotionValidator at the default resolution; objective path length with "
                       "cost threshold infinity (stop at the first solution); simplifySolution within the rest of the "
                       "budget; PRM and LazyPRMstar keep their roadmap between queries (clearQuery), RRTConnect and "
                       "BITstar clear per query; query time = solve + simplification; on 2-D spaces also "
                       "PRMclearance: PRM with MaximizeMinClearanceObjective (FCL distance as the checker's clearance), "
                       "never satisfied, so it grows its roadmap for the whole budget and returns the graph path of "
                       "largest bottleneck clearance, not simplified")
          .add("isolation", "every planner row (planner x scene) runs in a child process; it is killed when its "
                            "preprocessing takes longer than its build budget + build_grace_s, or in all longer than "
                            "(OMPL) omplHardFactor budgets per query + grace, (ours) build budget + grace + row time + "
                            "one query cap; killed rows keep their row with every answer not_found")
          .add("ours", "planner::obtainRoadmap (no cache) under a build "
                       "budget (cancel flag; a cancelled build is not queried), then planner::plan per query "
                       "(certified as executed, shortcuts on), each cancelled at ours_query_cap_factor budgets, "
                       "queries skipped after ours_row_seconds")
          .add("labels", "feasible/infeasible by scene design (bench_scenes.h); separator_check samples the separating "
                         "band; label_conflicts counts verified paths on infeasible queries and certified no-path "
                         "answers on feasible ones")
          .add("success", "exact path on a feasible query within the per-query budget, over the feasible queries")
          .add("clearance", "FCL distance robot pieces to obstacle pieces, min over waypoints and clearanceSamples "
                            "interior samples per segment of the executed (joint-linear) motion; median over paths")
          .add("replay", "each segment of a returned path through collision::PathChecker::checkJointValues "
                         "(JointLinear); colliding = proven collision; at most replay_cap_paths paths per planner "
                         "and replaySeconds per planner and scene (capped = true when paths were skipped)")
          .add("memory", "peak_rss_delta_kb = VmHWM after the planner's build and queries minus VmRSS before, VmHWM "
                         "reset by writing 5 to /proc/self/clear_refs; allocator caching can hide reuse"))
      .add("settings", Json::object().add("queries", st.quick ? st.quickQueries : st.queries)
          .add("infeasible_share", st.infeasibleShare).add("hard_share", st.hardShare)
          .add("budget_scale", st.quick ? st.quickBudgetScale : 1.0)
          .add("cells_build_budget_s", st.quick ? st.quickCellsBuildBudget : st.cellsBuildBudget)
          .add("roadmap_build_budget_s", st.quick ? st.quickRoadmapBuildBudget : st.roadmapBuildBudget)
          .add("ours_query_cap_factor", st.oursQueryCapFactor)
          .add("ours_row_seconds", st.quick ? st.quickOursRowSeconds : st.oursRowSeconds)
          .add("build_grace_s", st.buildGrace).add("ompl_hard_factor", st.omplHardFactor).add("clearance_samples", st.clearanceSamples)
          .add("replay_seconds", st.quick ? st.quickReplaySeconds : st.replaySeconds))
      .add("scenes", scenes).add("summary", summary)
      .add("total_seconds", secondsSince(tStart)).add("max_rss_kb", static_cast<long>(ru.ru_maxrss));
  std::cout << out.str() << std::endl;
  return 0;
}

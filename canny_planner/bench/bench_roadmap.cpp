// Roadmap build and query on the known-topology sets, and the growth of the
// build time with the obstacle count (the silhouette roadmap on a square with
// k discs, of the 2R arm among k boxes and of a 3R arm among k posts; the cell
// decomposition of the 2R arm among k boxes); prints JSON.
// Usage: bench_roadmap [seed]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>

#include "canny_planner/geometry/scene_loader.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/planner/roadmap_service.h"
#include "canny_planner/roadmap/roadmap.h"
#include "canny_planner/roadmap/test_sets.h"
#include "bench_source_dir.h"

using namespace canny::roadmap;

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Least-squares slope of log(t) over log(k): t ~ k^slope.
double growthExponent(const std::vector<int>& k, const std::vector<double>& t) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(k.size());
  for (size_t i = 0; i < k.size(); ++i) {
    const double x = std::log(static_cast<double>(k[i])), y = std::log(t[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// k discs of radius 0.2 / sqrt(k) on a jittered grid of the unit square (disjoint, off the sides).
TestSet discs(int k, unsigned seed) {
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(k))));
  const double cell = 1.0 / side, r = 0.3 * cell;
  std::vector<Eigen::Vector3d> d;
  unsigned x = seed;
  auto jitter = [&] {
    x = x * 1664525u + 1013904223u;
    return ((x >> 8) / 16777216.0 - 0.5) * 0.2 * cell;
  };
  for (int i = 0; i < k; ++i) d.emplace_back((i % side + 0.5) * cell + jitter(), (i / side + 0.5) * cell + jitter(), r);
  return squareWithDiscs(d, 1);
}

/// The 2R arm among k upright boxes on a ring of radius 0.75 m (link2's reach).
std::string ringScene(int k) {
  std::ostringstream os;
  os << "frame: world\nobjects:\n";
  for (int i = 0; i < k; ++i) {
    const double a = 2 * M_PI * (i + 0.5) / k, c = std::cos(a / 2), s = std::sin(a / 2);
    os << "  - id: b" << i << "\n    type: box\n    dimensions: [0.06, 0.06, 0.4]\n    position: ["
       << 0.75 * std::cos(a) << ", " << 0.75 * std::sin(a) << ", 0.2]\n    orientation: [0, 0, " << s << ", " << c
       << "]\n";
  }
  return os.str();
}

/// k upright posts on a ring of radius 0.75 m, which link 2 of
/// config/robots/planar_3r_elbows.urdf cannot pass: k components.
std::string postRing(int k) {
  std::ostringstream os;
  os << "frame: world\nobjects:\n";
  for (int i = 0; i < k; ++i) {
    const double a = M_PI + 2 * M_PI * i / k, c = std::cos(a / 2), s = std::sin(a / 2);
    os << "  - id: p" << i << "\n    type: box\n    dimensions: [0.1, 0.1, 0.3]\n    position: [" << 0.75 * std::cos(a)
       << ", " << 0.75 * std::sin(a) << ", 0.15]\n    orientation: [0, 0, " << s << ", " << c << "]\n";
  }
  return os.str();
}

/// The silhouette roadmap of a robot among a scene, as the planner obtains it
/// (planner::obtainRoadmap, no cache, two threads): one build, timed.
std::string robotRoadmapRow(const canny::planner::ProblemSpec& spec, double& seconds) {
  canny::planner::RoadmapServiceOptions o;
  o.cacheDir = "";
  o.planner = "roadmap";
  const auto t0 = std::chrono::steady_clock::now();
  const canny::planner::RoadmapHandle h = canny::planner::obtainRoadmap(canny::planner::buildProblem(spec), o);
  seconds = since(t0);
  const auto& rm = h.roadmap;
  std::ostringstream os;
  os << "{\"build_s\": " << seconds << ", \"components\": " << rm->numComponents() << ", \"certified\": "
     << (rm->certified() ? "true" : "false") << ", \"nodes\": " << rm->graph().nodes().size()
     << ", \"slices\": " << rm->stats().slices << "}";
  return os.str();
}

} // namespace

int main(int argc, char** argv) {
  BuildOptions opt;
  if (argc > 1) opt.seed = std::strtoull(argv[1], nullptr, 10);
  struct Item {
    const char* name;
    std::function<TestSet()> make;
  };
  std::vector<Item> items{{"square_disc", [] { return squareWithDiscs({Eigen::Vector3d(0.5, 0.5, 0.2)}, 1); }},
                          {"blocked_square", blockedSquare},
                          {"narrow_passage", [] { return narrowPassage(0.05); }},
                          {"two_balls", twoBalls},
                          {"shell", sphericalShell},
                          {"torus", [] { return solidTorus(); }},
                          {"figure41", figure41Solid}};
  std::cout << "{\"seed\": " << opt.seed << ", \"command\": \"bench_roadmap " << opt.seed << "\", \"sets\": [\n";
  for (size_t i = 0; i < items.size(); ++i) {
    TestSet t = items[i].make();
    auto rm = Roadmap::build(t.set, opt);
    const BuildStats& s = rm->stats();
    Eigen::VectorXd a(t.set->dimension()), b(t.set->dimension());
    for (int k = 0; k < a.size(); ++k) {
      a[k] = t.set->box()[k].lo() + 0.1 * t.set->box()[k].width();
      b[k] = t.set->box()[k].lo() + 0.9 * t.set->box()[k].width();
    }
    auto q0 = std::chrono::steady_clock::now();
    QueryResult q = rm->query(a, b);
    double qt = std::chrono::duration<double>(std::chrono::steady_clock::now() - q0).count();
    std::cout << "  {\"name\": \"" << items[i].name << "\", \"dimension\": " << t.set->dimension()
              << ", \"build_s\": " << rm->buildSeconds() << ", \"strata\": " << s.strata
              << ", \"silhouette_curves\": " << s.silhouetteCurves << ", \"critical_points\": " << s.criticalPoints << ", \"joins\": " << s.joins
              << ", \"slices\": " << s.slices << ", \"nodes\": " << rm->graph().nodes().size()
              << ", \"edges\": " << rm->graph().edges().size() << ", \"components\": " << rm->numComponents()
              << ", \"expected_components\": " << t.expectedComponents << ", \"certified\": "
              << (rm->certified() ? "true" : "false") << ", \"undecided\": " << s.undecided
              << ", \"query_status\": \"" << toString(q.status) << "\", \"query_s\": " << qt << "}"
              << (i + 1 < items.size() ? "," : "") << "\n";
  }
  std::cout << "],\n";
  // Growth with the obstacle count.
  const std::vector<int> counts{1, 2, 4, 8, 16};
  std::vector<double> tRoadmap, tCells;
  std::cout << "\"growth\": {\"obstacles\": [1, 2, 4, 8, 16], \"roadmap_discs\": [";
  for (size_t i = 0; i < counts.size(); ++i) {
    TestSet t = discs(counts[i], static_cast<unsigned>(opt.seed));
    std::shared_ptr<const Roadmap> rm;
    double best = HUGE_VAL;
    for (int rep = 0; rep < 3; ++rep) {  // best of three: the small builds are noisy
      const auto t0 = std::chrono::steady_clock::now();
      rm = Roadmap::build(t.set, opt);
      best = std::min(best, since(t0));
    }
    tRoadmap.push_back(best);
    std::cout << (i ? ", " : "") << "{\"build_s\": " << tRoadmap.back() << ", \"components\": "
              << rm->numComponents() << ", \"certified\": " << (rm->certified() ? "true" : "false") << "}";
  }
  const std::string src = CANNY_SOURCE_DIR;
  std::cout << "], \"cells_planar_2r_ring\": [";
  for (size_t i = 0; i < counts.size(); ++i) {
    canny::planner::ProblemSpec spec = canny::planner::loadProblemFiles(src + "/config/robots/planar_2r.urdf", "");
    spec.scene = canny::geometry::loadSceneString(ringScene(counts[i]), src + "/config/scenes", "ring");
    auto P = canny::planner::buildProblem(spec);
    canny::planner::CellOptions co;
    co.maxDepth = 8;
    const auto set = canny::planner::roadmapSet(P);
    std::shared_ptr<const canny::planner::CellDecomposition> cd;
    double best = HUGE_VAL;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      cd = canny::planner::CellDecomposition::build(P, co, set);
      best = std::min(best, since(t0));
    }
    tCells.push_back(best);
    std::cout << (i ? ", " : "") << "{\"build_s\": " << tCells.back() << ", \"free\": " << cd->stats().freeCells
              << ", \"blocked\": " << cd->stats().blockedCells << "}";
  }
  std::vector<double> tRing, tPosts;
  std::cout << "], \"roadmap_planar_2r_ring\": [";
  for (size_t i = 0; i < counts.size(); ++i) {
    canny::planner::ProblemSpec spec = canny::planner::loadProblemFiles(src + "/config/robots/planar_2r.urdf", "");
    spec.scene = canny::geometry::loadSceneString(ringScene(counts[i]), src + "/config/scenes", "ring");
    tRing.emplace_back();
    std::cout << (i ? ", " : "") << robotRoadmapRow(spec, tRing.back());
  }
  const std::vector<int> posts{1, 2, 4, 8};
  std::cout << "], \"posts\": [1, 2, 4, 8], \"roadmap_planar_3r_posts\": [";
  for (size_t i = 0; i < posts.size(); ++i) {
    canny::planner::ProblemSpec spec = canny::planner::loadProblemFiles(src + "/config/robots/planar_3r_elbows.urdf", "");
    spec.scene = canny::geometry::loadSceneString(postRing(posts[i]), src + "/config/scenes", "posts");
    tPosts.emplace_back();
    std::cout << (i ? ", " : "") << robotRoadmapRow(spec, tPosts.back()) << std::flush;
  }
  std::cout << "], \"exponent_roadmap_discs\": " << growthExponent(counts, tRoadmap)
            << ", \"exponent_cells_planar_2r_ring\": " << growthExponent(counts, tCells)
            << ", \"exponent_roadmap_planar_2r_ring\": " << growthExponent(counts, tRing)
            << ", \"exponent_roadmap_planar_3r_posts\": " << growthExponent(posts, tPosts)
            << ", \"note\": \"build time (best of 3) ~ k^exponent, least squares over log-log; roadmap: silhouette roadmap of the "
               "unit square minus k discs; cells: cell decomposition (depth 8, prism form) of the 2R arm among k "
               "boxes on a ring; roadmap_planar_2r_ring: the silhouette roadmap of that arm and scene (one build, "
               "two threads); roadmap_planar_3r_posts: planar_3r (joint1 +-3 rad, joints 2 and 3 +-0.6 rad) among "
               "k posts on a ring of 0.75 m (k components; one build, two threads); the thesis predicts "
               "O(n^r log n) for r = 2 and 3\"}}\n";
}

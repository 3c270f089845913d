// Roadmap build and query on the known-topology sets; prints JSON.
// Usage: bench_roadmap [seed]
#include <chrono>
#include <cstdlib>
#include <functional>
#include <iostream>

#include "canny_planner/roadmap/roadmap.h"
#include "canny_planner/roadmap/test_sets.h"

using namespace canny::roadmap;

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
              << ", \"silhouette_curves\": " << s.silhouetteCurves << ", \"critical_points\": " << s.criticalPoints
              << ", \"slices\": " << s.slices << ", \"nodes\": " << rm->graph().nodes().size()
              << ", \"edges\": " << rm->graph().edges().size() << ", \"components\": " << rm->numComponents()
              << ", \"expected_components\": " << t.expectedComponents << ", \"certified\": "
              << (rm->certified() ? "true" : "false") << ", \"undecided\": " << s.undecided
              << ", \"query_status\": \"" << toString(q.status) << "\", \"query_s\": " << qt << "}"
              << (i + 1 < items.size() ? "," : "") << "\n";
  }
  std::cout << "]}\n";
}

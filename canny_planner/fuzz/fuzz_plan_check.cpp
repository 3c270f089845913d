// Plan and check requests on planar_2r beside one box (test/data/one_box.yaml),
// with fuzzed joint values: NaN, infinities, huge values, values at and just
// past the limits, wrong counts. What the node's ~check_state, ~check_path and
// ~plan_path run after message conversion. Properties checked on top of
// "no crash": a SUCCESS path replays free and certified through the exact
// checker, never starts or ends in collision, and its times strictly increase.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include "canny_planner/algebra/error.h"
#include "canny_planner/collision/path_checker.h"
#include "canny_planner/planner/cell_decomposition.h"
#include "canny_planner/planner/planner.h"
#include "fuzz_common.h"

namespace {

using canny::planner::PlanStatus;

struct Fixture {
  std::shared_ptr<const canny::constraints::Constraints> problem;
  std::unique_ptr<canny::collision::PathChecker> checker;
  canny::planner::RoadmapHandle cells;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.problem = canny::planner::buildProblem(canny::fuzz::planar2rSpec("test/data/one_box.yaml"));
    x.checker = std::make_unique<canny::collision::PathChecker>(x.problem);
    canny::planner::CellOptions co;
    co.maxDepth = 5;
    co.maxCells = 1500;
    x.cells.cells = canny::planner::CellDecomposition::build(x.problem, co);
    return x;
  }();
  return f;
}

double fuzzValue(FuzzedDataProvider& in) {
  static const double kSpecial[] = {std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::infinity(),
                                    -std::numeric_limits<double>::infinity(),
                                    std::numeric_limits<double>::max(),
                                    std::numeric_limits<double>::denorm_min(),
                                    0.0, -0.0, M_PI, -M_PI, M_PI / 2, 1e-300, 1e300};
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0: return kSpecial[in.ConsumeIntegralInRange<size_t>(0, std::size(kSpecial) - 1)];
    case 1: return in.ConsumeFloatingPoint<double>();
    default: return in.ConsumeFloatingPointInRange<double>(-3.2, 3.2);  // around the limits
  }
}

bool expectedFailure(const std::exception& e) {
  return dynamic_cast<const canny::Error*>(&e) || dynamic_cast<const std::invalid_argument*>(&e);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const Fixture& f = fixture();
  FuzzedDataProvider in(data, size);
  const int dim = f.problem->space().dimension();
  const int points = in.ConsumeIntegralInRange<int>(0, 5);
  std::vector<std::vector<double>> w;
  for (int i = 0; i < points; ++i) {
    // Mostly the right count; sometimes one too few or too many.
    const int n = in.ConsumeIntegralInRange<int>(0, 7) == 0 ? in.ConsumeIntegralInRange<int>(0, 3) : dim;
    std::vector<double> q;
    for (int k = 0; k < n; ++k) q.push_back(fuzzValue(in));
    w.push_back(q);
  }
  const int what = in.ConsumeIntegralInRange<int>(0, 3);
  try {
    if (what == 0 && !w.empty()) {
      // ~check_state: validation, coordinates, evaluation.
      std::string why;
      const PlanStatus s = canny::planner::validateState(*f.problem, w[0], "state", why);
      if (s == PlanStatus::Success) {
        const auto ev = f.problem->evaluate(f.problem->space().toCoordinates(w[0]));
        CANNY_FUZZ_REQUIRE(!std::isnan(ev.rho), "rho is NaN at a valid state");
      }
    } else if (what == 1 && w.size() >= 2) {
      // ~check_path, joint-linear segments.
      const auto reps = f.checker->checkPolyline(w, canny::collision::Interpolation::JointLinear);
      CANNY_FUZZ_REQUIRE(reps.size() == w.size() - 1, "one report per segment");
    } else if (what == 2 && w.size() >= 2) {
      // ~check_path, algebraic segments.
      std::vector<std::vector<double>> coords;
      for (const auto& q : w) coords.push_back(f.problem->space().toCoordinates(q));
      f.checker->checkCoordinatePolyline(coords);
    } else if (w.size() >= 2) {
      // ~plan_path on the cell decomposition.
      std::string why;
      const PlanStatus vs = canny::planner::validateState(*f.problem, w[0], "start", why);
      const PlanStatus vg = canny::planner::validateState(*f.problem, w[1], "goal", why);
      const auto r = canny::planner::plan(*f.problem, f.cells, *f.checker, w[0], w[1]);
      if (r.status == PlanStatus::Success) {
        CANNY_FUZZ_REQUIRE(vs == PlanStatus::Success && vg == PlanStatus::Success,
                           "a path between states that validateState rejects");
        CANNY_FUZZ_REQUIRE(r.waypoints.size() >= 2, "a path has two waypoints or more");
        for (const auto& rep : f.checker->checkPolyline(r.waypoints, canny::collision::Interpolation::JointLinear)) {
          CANNY_FUZZ_REQUIRE(!rep.colliding, "a returned path collides on replay");
          CANNY_FUZZ_REQUIRE(rep.certified, "a returned path does not certify on replay");
        }
        const auto t = canny::planner::timeParametrize(*f.problem, r.waypoints);
        for (size_t i = 1; i < t.size(); ++i) CANNY_FUZZ_REQUIRE(t[i] > t[i - 1], "times strictly increase");
      }
    }
  } catch (const std::exception& e) {
    if (!expectedFailure(e)) throw;
  }
  return 0;
}

// Benchmark of the algebra layer; prints one JSON object.
//   bench_algebra [--quick]
// Speed is stated as a ratio to a peer measured in the same run where one
// exists (Arb's arb_calc_isolate_roots for root isolation); solver times are
// reported as measured (no peer on this machine).

#include <arb_calc.h>
#include <arb_poly.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "canny_planner/algebra/box_solver.h"
#include "canny_planner/algebra/resultant.h"
#include "canny_planner/algebra/root_isolation.h"
#include "canny_planner/algebra/u_resultant.h"

using namespace canny::algebra;

namespace {

constexpr unsigned kSeed = 20240611;

double secondsPerCall(const std::function<void()>& fn, double minSeconds) {
  using clock = std::chrono::steady_clock;
  long reps = 0;
  auto t0 = clock::now();
  double el = 0;
  do {
    fn();
    ++reps;
    el = std::chrono::duration<double>(clock::now() - t0).count();
  } while (el < minSeconds);
  return el / static_cast<double>(reps);
}

// Shifted Chebyshev polynomial T*_n(x) = T_n(2x - 1): n simple roots in (0, 1).
UPoly<double> shiftedChebyshev(int n) {
  UPoly<double> t0(1.0), t1({-1.0, 2.0}), y({-1.0, 2.0});
  for (int k = 1; k < n; ++k) {
    UPoly<double> t2 = 2.0 * y * t1 - t0;
    t0 = t1;
    t1 = t2;
  }
  return t1;
}

struct ArbPolyParam {
  arb_poly_t p;
};

int arbPolyFunc(arb_ptr out, const arb_t x, void* param, slong order, slong prec) {
  auto* P = static_cast<ArbPolyParam*>(param);
  arb_poly_t d;
  arb_poly_init(d);
  arb_poly_set(d, P->p);
  arb_t fact;
  arb_init(fact);
  arb_one(fact);
  for (slong i = 0; i < order; ++i) {
    arb_poly_evaluate(out + i, d, x, prec);
    if (i > 0) {
      arb_mul_ui(fact, fact, static_cast<ulong>(i), prec);
      arb_div(out + i, out + i, fact, prec);
    }
    arb_poly_derivative(d, d, prec);
  }
  arb_clear(fact);
  arb_poly_clear(d);
  return 0;
}

int arbIsolate(const UPoly<double>& p, slong prec) {
  ArbPolyParam param;
  arb_poly_init(param.p);
  arb_poly_fit_length(param.p, p.size());
  for (int k = 0; k < p.size(); ++k) arb_set_d(param.p->coeffs + k, p[k]);
  _arb_poly_set_length(param.p, p.size());
  _arb_poly_normalise(param.p);
  arf_interval_t block;
  arf_interval_init(block);
  arf_set_d(&block->a, 0.0);
  arf_set_d(&block->b, 1.0);
  arf_interval_ptr blocks = nullptr;
  int* flags = nullptr;
  slong n = arb_calc_isolate_roots(&blocks, &flags, arbPolyFunc, &param, block, 60, 100000, 1000, prec);
  int isolated = 0;
  for (slong i = 0; i < n; ++i) isolated += flags[i] == 1;
  _arf_interval_vec_clear(blocks, n);
  flint_free(flags);
  arf_interval_clear(block);
  arb_poly_clear(param.p);
  return isolated;
}

MPoly denseRandom(int n, int d, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  MPoly p(n);
  Monomial a(static_cast<size_t>(n), 0);
  std::function<void(int, int)> rec = [&](int i, int left) {
    if (i == n) {
      p.add(a, U(rng));
      return;
    }
    for (int e = 0; e <= left; ++e) {
      a[static_cast<size_t>(i)] = e;
      rec(i + 1, left - e);
    }
    a[static_cast<size_t>(i)] = 0;
  };
  rec(0, d);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  double minT = quick ? 0.05 : 0.5;
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);

  // 1. root isolation, degree 16 on [0, 1], vs Arb
  UPoly<double> cheb = shiftedChebyshev(16);
  int oursCount = isolateRoots(cheb, 0.0, 1.0).count();
  const slong arbPrec = 128;
  int arbCount = arbIsolate(cheb, arbPrec);
  double tOurs = secondsPerCall([&] { isolateRoots(cheb, 0.0, 1.0); }, minT);
  double tArb = secondsPerCall([&] { arbIsolate(cheb, arbPrec); }, minT);

  // 2. box solver and u-resultant on random dense systems
  struct Case {
    int n, d;
  };
  std::vector<Case> cases = {{2, 6}, {3, 3}, {3, 4}};
  std::string solveJson;
  for (const Case& c : cases) {
    std::mt19937 rng(kSeed + static_cast<unsigned>(10 * c.n + c.d));
    std::vector<MPoly> f;
    for (int i = 0; i < c.n; ++i) f.push_back(denseRandom(c.n, c.d, rng));
    std::vector<Interval> box(static_cast<size_t>(c.n), Interval(-1.5, 1.5));
    MPolySystem F(f);
    UResultantResult u = solveByUResultant(f, box);
    BoxSolveResult b = solveBox(F, box);
    double tU = secondsPerCall([&] { solveByUResultant(f, box); }, minT);
    double tB = secondsPerCall([&] { solveBox(F, box); }, minT);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s{\"n\": %d, \"d\": %d, \"bezout\": %d, \"real_in_box_uresultant\": %zu, "
                  "\"real_in_box_boxsolver\": %zu, \"boxsolver_complete\": %s, "
                  "\"uresultant_s\": %.6g, \"boxsolver_s\": %.6g}",
                  solveJson.empty() ? "" : ", ", c.n, c.d, u.bezout, u.solutions.size(),
                  b.solutions.size(), b.completeness() == canny::Certainty::Proven ? "true" : "false",
                  tU, tB);
    solveJson += buf;
  }

  // 3. exact Macaulay resultant of three random integer quadrics (N = 15)
  std::mt19937 rng(kSeed);
  std::uniform_int_distribution<int> I(-9, 9);
  std::vector<MPoly> q;
  for (int i = 0; i < 3; ++i) {
    MPoly p(3);
    for (int a = 0; a <= 2; ++a)
      for (int b = 0; a + b <= 2; ++b) p.add({a, b, 2 - a - b}, I(rng));
    p.add({i == 0 ? 2 : 0, i == 1 ? 2 : 0, i == 2 ? 2 : 0}, 10);
    q.push_back(p);
  }
  double tM1 = secondsPerCall([&] { macaulayResultant(q, ResultantMethod::DeterminantRatio); }, minT);
  double tM2 = secondsPerCall([&] { macaulayResultant(q, ResultantMethod::CharacteristicPolynomial); }, minT);

  std::printf(
      "{\"benchmark\": \"algebra\", \"host\": \"%s\", \"seed\": %u, \"command\": \"%s%s\",\n"
      " \"root_isolation_deg16\": {\"polynomial\": \"shifted Chebyshev T16(2x-1) on [0,1]\", "
      "\"roots_ours\": %d, \"roots_isolated_by_arb\": %d, \"arb_prec_bits\": %ld, \"arb_maxdepth\": 60, \"arb_maxeval\": 100000, \"ours_s\": %.6g, \"arb_calc_isolate_roots_s\": %.6g, "
      "\"speed_ratio_arb_over_ours\": %.4g},\n"
      " \"solve\": [%s],\n"
      " \"solve_note\": \"the issue cites Singular 4.3.1 at 0.18 s (n=3 d=3) and 7.1 s (n=3 d=4); not run here\",\n"
      " \"macaulay_exact_3_quadrics\": {\"method1_s\": %.6g, \"method2_s\": %.6g}}\n",
      host, kSeed, argv[0], quick ? " --quick" : "", oursCount, arbCount, static_cast<long>(arbPrec), tOurs, tArb, tArb / tOurs,
      solveJson.c_str(), tM1, tM2);
  return 0;
}

#include "canny_planner/algebra/root_isolation.h"

#include <flint/fmpz_poly_factor.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <string>

#include "canny_planner/algebra/bernstein.h"
#include "flint_util.h"

namespace canny::algebra {

namespace {

namespace magic {
// Split fractions tried in order until the value at the split point has a
// certain sign (a root exactly at the split point would stall Descartes).
constexpr double kSplitFractions[] = {0.5, 0.46875, 0.53125, 0.40625, 0.59375};
// Rounds of mutual refinement to separate overlapping isolating intervals
// of different square-free factors.
constexpr int kSeparationRounds = 60;
// A piece whose Bernstein coefficients are at most this many times their
// widths is noise-dominated (see Isolator::process).
constexpr double kNoiseRatio = 4.0;
}  // namespace magic

void checkInput(double a, double b, const char* who) {
  if (!std::isfinite(a) || !std::isfinite(b))
    throw Error(std::string(who) + ": interval bounds must be finite");
  if (a > b) throw Error(std::string(who) + ": a > b");
}

struct Node {
  double lo, hi;
  int depth;
};

// Descartes/Bernstein subdivision of one polynomial (simple roots for exact
// input) on [lo, hi], whose endpoints are not roots.
class Isolator {
public:
  // Bernstein coefficients are computed afresh from the power form on every
  // piece: propagating them by de Casteljau would keep the rounding width of
  // the first conversion, which hides the signs near roots on wide intervals.
  Isolator(const UPoly<Interval>& P, const RootIsolationOptions& opt, int factor, int multiplicity,
           RootIsolationResult& out)
      : P_(P), opt_(opt), factor_(factor), mult_(multiplicity), out_(out) {}

  void run(double lo, double hi) {
    std::vector<Node> stack;
    stack.push_back({lo, hi, 0});
    long nodes = 0;
    while (!stack.empty()) {
      Node nd = std::move(stack.back());
      stack.pop_back();
      if (nodes >= opt_.maxNodes) {
        undecided(nd);
        continue;
      }
      ++nodes;
      process(std::move(nd), stack);
    }
    out_.nodes += nodes;
  }

private:
  void undecided(const Node& nd) { undecided(nd, bernsteinCoefficients(P_, nd.lo, nd.hi)); }
  void undecided(const Node& nd, const std::vector<Interval>& B) {
    int vmin, vmax;
    signVariations(B, vmin, vmax);
    int k0 = 0, k1 = 0;
    while (k0 < static_cast<int>(B.size()) && B[k0].containsZero()) ++k0;
    while (k1 < static_cast<int>(B.size()) && B[B.size() - 1 - k1].containsZero()) ++k1;
    long bound = static_cast<long>(vmax + k0 + k1) * mult_;
    out_.undecided.push_back({Interval(nd.lo, nd.hi), static_cast<int>(std::min<long>(bound, INT_MAX))});
  }

  void isolated(const Node& nd, RootProof proof) {
    out_.roots.push_back({Interval(nd.lo, nd.hi), proof, mult_, factor_});
  }

  void process(Node nd, std::vector<Node>& stack) {
    const std::vector<Interval> B = bernsteinCoefficients(P_, nd.lo, nd.hi);
    const size_t n1 = B.size();
    int s0 = B.front().certainSign(), s1 = B.back().certainSign();
    bool endsCertain = (s0 == 1 || s0 == -1) && (s1 == 1 || s1 == -1);
    int vmin, vmax;
    signVariations(B, vmin, vmax);
    if (vmax == 0 && endsCertain) return;  // no root in [lo, hi]
    if (vmin == 1 && vmax == 1 && endsCertain) {
      isolated(nd, RootProof::Descartes);
      return;
    }
    if (endsCertain && n1 >= 2) {
      bool inc = true, dec = true;
      for (size_t k = 0; k + 1 < n1; ++k) {
        Interval d = B[k + 1] - B[k];
        inc = inc && d.certainlyPositive();
        dec = dec && d.certainlyNegative();
      }
      if (inc || dec) {
        if (s0 != s1) isolated(nd, RootProof::SignChangeMonotonic);
        return;  // monotone: one root on a sign change, none otherwise
      }
    }
    double width = nd.hi - nd.lo;
    // When the coefficients are no larger than a few times their own width,
    // the enclosures are dominated by rounding / coefficient uncertainty and
    // splitting further cannot decide (it would only multiply pieces). On
    // pieces wider than 1 the scaling t -> x amplifies the conversion error,
    // which splitting does reduce, so the test waits for width <= 1.
    double mags = 0, widths = 0;
    for (const Interval& c : B) {
      mags = std::max(mags, std::fabs(c.mid()));
      widths = std::max(widths, c.width());
    }
    bool hopeless = mags <= magic::kNoiseRatio * widths && width <= 1.0;
    if (hopeless || nd.depth >= opt_.maxDepth || width <= opt_.minWidth) {
      undecided(nd, B);
      return;
    }
    // split; prefer a point where p has a certain sign
    double cut = 0;
    bool ok = false;
    for (double f : magic::kSplitFractions) {
      double c = nd.lo + f * width;
      if (!(c > nd.lo && c < nd.hi)) continue;
      cut = c;
      ok = true;
      int sc = P_.enclose(Interval(c)).certainSign();
      if (sc == 1 || sc == -1) break;
    }
    if (!ok) {
      undecided(nd, B);  // no double strictly inside: precision exhausted
      return;
    }
    stack.push_back({cut, nd.hi, nd.depth + 1});
    stack.push_back({nd.lo, cut, nd.depth + 1});
  }

  const UPoly<Interval>& P_;
  const RootIsolationOptions& opt_;
  int factor_;
  int mult_;
  RootIsolationResult& out_;
};

void sortRoots(std::vector<IsolatedRoot>& roots) {
  std::sort(roots.begin(), roots.end(), [](const IsolatedRoot& x, const IsolatedRoot& y) {
    return x.where.lo() < y.where.lo() || (x.where.lo() == y.where.lo() && x.where.hi() < y.where.hi());
  });
}

void finish(RootIsolationResult& r) {
  // Separate overlapping isolating intervals of different factors (each holds
  // one root of its own factor; the roots differ since the factors are coprime).
  for (int round = 0; round < magic::kSeparationRounds; ++round) {
    bool any = false;
    for (size_t i = 0; i < r.roots.size(); ++i) {
      for (size_t j = i + 1; j < r.roots.size(); ++j) {
        IsolatedRoot& x = r.roots[i];
        IsolatedRoot& y = r.roots[j];
        if (x.factor == y.factor || !overlaps(x.where, y.where)) continue;
        if (x.where.isPoint() && y.where.isPoint()) continue;  // distinct exact points cannot overlap
        any = true;
        double w = std::max(x.where.width(), y.where.width()) * 0.25;
        if (x.factor >= 0) x = refineRoot(r.factors[static_cast<size_t>(x.factor)], x, w);
        if (y.factor >= 0) y = refineRoot(r.factors[static_cast<size_t>(y.factor)], y, w);
      }
    }
    if (!any) break;
  }
  // Pairs that precision could not separate are not claimed as isolated.
  std::vector<bool> clash(r.roots.size(), false);
  for (size_t i = 0; i < r.roots.size(); ++i)
    for (size_t j = i + 1; j < r.roots.size(); ++j)
      if (r.roots[i].factor != r.roots[j].factor && overlaps(r.roots[i].where, r.roots[j].where))
        clash[i] = clash[j] = true;
  std::vector<IsolatedRoot> kept;
  for (size_t i = 0; i < r.roots.size(); ++i) {
    if (clash[i]) r.undecided.push_back({r.roots[i].where, r.roots[i].multiplicity});
    else kept.push_back(r.roots[i]);
  }
  r.roots = std::move(kept);
  sortRoots(r.roots);
  std::sort(r.undecided.begin(), r.undecided.end(),
            [](const UndecidedRoots& x, const UndecidedRoots& y) { return x.where.lo() < y.where.lo(); });
  std::vector<UndecidedRoots> merged;
  for (const UndecidedRoots& u : r.undecided) {
    if (!merged.empty() && merged.back().where.hi() >= u.where.lo()) {
      merged.back().where = hull(merged.back().where, u.where);
      long s = static_cast<long>(merged.back().maxRoots) + u.maxRoots;
      merged.back().maxRoots = static_cast<int>(std::min<long>(s, INT_MAX));
    } else {
      merged.push_back(u);
    }
  }
  r.undecided = std::move(merged);
}

// Roots of an exact integer polynomial's factor at a dyadic point; divides
// the linear factor out (exactly) when found.
bool takeRootAt(fmpz_poly_t f, double x) {
  flint::Fmpq X, v;
  flint::setFmpq(X.v, x);
  fmpz_poly_evaluate_fmpq(v.v, f, X.v);
  if (!fmpq_is_zero(v.v)) return false;
  flint::FmpzPoly lin, q;
  fmpz_poly_set_coeff_fmpz(lin.v, 1, fmpq_denref(X.v));
  flint::Fmpz negnum;
  fmpz_neg(negnum.v, fmpq_numref(X.v));
  fmpz_poly_set_coeff_fmpz(lin.v, 0, negnum.v);
  fmpz_poly_div(q.v, f, lin.v);  // exact by Gauss's lemma
  fmpz_poly_swap(f, q.v);
  return true;
}

}  // namespace

const char* toString(RootProof p) {
  switch (p) {
    case RootProof::ExactEndpoint: return "exact-endpoint";
    case RootProof::Descartes: return "descartes";
    case RootProof::SignChangeMonotonic: return "sign-change-monotonic";
    default: return "interval-newton";
  }
}

RootIsolationResult isolateRoots(const UPoly<double>& p, double a, double b,
                                 const RootIsolationOptions& options) {
  checkInput(a, b, "isolateRoots");
  for (int k = 0; k < p.size(); ++k)
    if (!std::isfinite(p[k]))
      throw Error("isolateRoots: coefficient " + std::to_string(k) + " is not finite");
  RootIsolationResult r;
  if (p.degree() < 0) {
    r.identicallyZero = true;
    r.undecided.push_back({Interval(a, b), INT_MAX});
    return r;
  }
  if (p.degree() == 0) return r;
  flint::FmpzPoly P;
  flint::setFmpzPoly(P.v, p);
  fmpz_poly_factor_t fac;
  fmpz_poly_factor_init(fac);
  fmpz_poly_factor_squarefree(fac, P.v);
  for (slong i = 0; i < fac->num; ++i) {
    fmpz_poly_struct* f = fac->p + i;
    int mult = static_cast<int>(fac->exp[i]);
    if (fmpz_poly_degree(f) < 1) continue;
    if (takeRootAt(f, a)) r.roots.push_back({Interval(a), RootProof::ExactEndpoint, mult, -1});
    if (b != a && takeRootAt(f, b)) r.roots.push_back({Interval(b), RootProof::ExactEndpoint, mult, -1});
    if (fmpz_poly_degree(f) < 1 || a == b) continue;
    int index = static_cast<int>(r.factors.size());
    r.factors.push_back(flint::toIntervalPoly(f));
    Isolator iso(r.factors.back(), options, index, mult, r);
    iso.run(a, b);
  }
  fmpz_poly_factor_clear(fac);
  finish(r);
  return r;
}

RootIsolationResult isolateRoots(const UPoly<Interval>& p, double a, double b,
                                 const RootIsolationOptions& options) {
  checkInput(a, b, "isolateRoots");
  bool points = true, allZero = true, allContainZero = true;
  for (int k = 0; k < p.size(); ++k) {
    const Interval& c = p[k];
    if (c.isEmpty() || !c.isFinite())
      throw Error("isolateRoots: coefficient " + std::to_string(k) + " is empty or not finite");
    points = points && c.isPoint();
    allZero = allZero && detail::isExactZero(c);
    allContainZero = allContainZero && c.containsZero();
  }
  if (points) {
    std::vector<double> c;
    for (const Interval& x : p.coeffs()) c.push_back(x.lo());
    return isolateRoots(UPoly<double>(std::move(c)), a, b, options);
  }
  RootIsolationResult r;
  if (allZero || allContainZero) {
    r.identicallyZero = allZero;
    r.undecided.push_back({Interval(a, b), allZero ? INT_MAX : std::max(0, p.size() - 1)});
    return r;
  }
  r.factors.push_back(p);
  if (a == b) {
    Interval v = p.enclose(Interval(a));
    if (v.containsZero()) r.undecided.push_back({Interval(a), std::max(0, p.size() - 1)});
    return r;
  }
  // Exact zeros at the ends (p(a) encloses to [0, 0] for every member):
  // divide by (x - a) resp. (x - b) by synthetic division, which encloses the
  // quotient of every member.
  UPoly<Interval> q = p;
  int ma = 0, mb = 0;
  auto deflate = [&q](double r) {
    const int n = q.size() - 1;
    std::vector<Interval> d(static_cast<size_t>(n));
    Interval acc(0.0);
    for (int k = n; k >= 1; --k) {
      acc = q[k] + Interval(r) * acc;
      d[static_cast<size_t>(k - 1)] = acc;
    }
    q = UPoly<Interval>(std::move(d));
  };
  while (q.size() > 1 && detail::isExactZero(q.enclose(Interval(a)))) {
    deflate(a);
    ++ma;
  }
  while (q.size() > 1 && detail::isExactZero(q.enclose(Interval(b)))) {
    deflate(b);
    ++mb;
  }
  if (ma) r.roots.push_back({Interval(a), RootProof::ExactEndpoint, ma, -1});
  if (mb) r.roots.push_back({Interval(b), RootProof::ExactEndpoint, mb, -1});
  r.factors[0] = q;
  Isolator iso(r.factors[0], options, 0, 1, r);
  iso.run(a, b);
  finish(r);
  return r;
}

IsolatedRoot refineRoot(const UPoly<Interval>& F, const IsolatedRoot& root, double width) {
  IsolatedRoot r = root;
  if (r.where.isPoint() || r.where.width() <= width) return r;
  UPoly<Interval> dF = F.derivative();
  double lo = r.where.lo(), hi = r.where.hi();
  auto signAt = [&F](double x) { return F.enclose(Interval(x)).certainSign(); };
  int sl = signAt(lo), sr = signAt(hi);  // non-roots for isolating intervals
  for (int it = 0; it < 2000 && hi - lo > width; ++it) {
    Interval X(lo, hi);
    Interval d = dF.enclose(X);
    if (!d.containsZero()) {
      double m = X.mid();
      Interval N = Interval(m) - F.enclose(Interval(m)) / d;
      Interval Y = intersect(N, X);
      if (Y.isEmpty()) break;  // impossible while X holds the root
      if (X.interiorContains(N)) r.proof = RootProof::IntervalNewton;
      if (Y.width() < 0.5 * X.width()) {
        if (Y.lo() != lo) sl = signAt(Y.lo());
        if (Y.hi() != hi) sr = signAt(Y.hi());
        lo = Y.lo();
        hi = Y.hi();
        continue;
      }
    }
    // bisection on a certain sign
    bool moved = false;
    for (double f : magic::kSplitFractions) {
      double c = lo + f * (hi - lo);
      if (!(c > lo && c < hi)) continue;
      int sc = signAt(c);
      if (sc == 0) {  // exact root at c
        lo = hi = c;
        moved = true;
        break;
      }
      if (sc != 1 && sc != -1) continue;
      if (sl == 1 || sl == -1) {
        if (sc == sl) lo = c, sl = sc;
        else hi = c, sr = sc;
        moved = true;
        break;
      }
      if (sr == 1 || sr == -1) {
        if (sc == sr) hi = c, sr = sc;
        else lo = c, sl = sc;
        moved = true;
        break;
      }
    }
    if (!moved) break;  // precision limit
  }
  r.where = Interval(lo, hi);
  return r;
}

IsolatedRoot refineRoot(const RootIsolationResult& result, size_t i, double width) {
  if (i >= result.roots.size()) throw Error("refineRoot: root index " + std::to_string(i) + " out of range");
  const IsolatedRoot& r = result.roots[i];
  if (r.factor < 0) return r;
  return refineRoot(result.factors[static_cast<size_t>(r.factor)], r, width);
}

}  // namespace canny::algebra

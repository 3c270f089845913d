#include "canny_planner/algebra/sturm.h"

#include <deque>
#include <vector>

#include "flint_util.h"

namespace canny::algebra {

namespace {

using flint::Fmpq;
using flint::FmpqPoly;
using flint::FmpzPoly;

int signAt(const fmpq_poly_t p, const fmpq_t x) {
  Fmpq v;
  fmpq_poly_evaluate_fmpq(v.v, p, x);
  return fmpq_sgn(v.v);
}

// Removes the factor (x - r) from p while p(r) == 0; returns how often.
int deflate(fmpq_poly_t p, const fmpq_t r) {
  int count = 0;
  FmpqPoly lin, q;
  fmpq_poly_set_coeff_si(lin.v, 1, 1);
  Fmpq negr;
  fmpq_neg(negr.v, r);
  fmpq_poly_set_coeff_fmpq(lin.v, 0, negr.v);
  while (fmpq_poly_degree(p) > 0 && signAt(p, r) == 0) {
    fmpq_poly_div(q.v, p, lin.v);
    fmpq_poly_swap(p, q.v);
    ++count;
  }
  return count;
}

}  // namespace

int exactSign(const UPoly<double>& p, double x) {
  FmpzPoly P;
  flint::setFmpzPoly(P.v, p);
  FmpqPoly Q;
  fmpq_poly_set_fmpz_poly(Q.v, P.v);
  Fmpq X;
  flint::setFmpq(X.v, x);
  return signAt(Q.v, X.v);
}

int exactMultiplicity(const UPoly<double>& p, double x) {
  FmpzPoly P;
  flint::setFmpzPoly(P.v, p);
  if (fmpz_poly_is_zero(P.v)) throw Error("exactMultiplicity: zero polynomial");
  FmpqPoly Q;
  fmpq_poly_set_fmpz_poly(Q.v, P.v);
  Fmpq X;
  flint::setFmpq(X.v, x);
  return deflate(Q.v, X.v);
}

int sturmCount(const UPoly<double>& p, double a, double b) {
  if (!(a <= b)) throw Error("sturmCount: empty interval");
  FmpzPoly P, dP, g, sf;
  flint::setFmpzPoly(P.v, p);
  if (fmpz_poly_is_zero(P.v)) throw Error("sturmCount: zero polynomial");
  if (fmpz_poly_degree(P.v) == 0) return 0;
  fmpz_poly_derivative(dP.v, P.v);
  fmpz_poly_gcd(g.v, P.v, dP.v);
  fmpz_poly_div(sf.v, P.v, g.v);  // square-free part, same distinct roots
  FmpqPoly S;
  fmpq_poly_set_fmpz_poly(S.v, sf.v);
  Fmpq A, B;
  flint::setFmpq(A.v, a);
  flint::setFmpq(B.v, b);
  int endpoints = deflate(S.v, A.v);
  if (b != a) endpoints += deflate(S.v, B.v);
  if (a == b || fmpq_poly_degree(S.v) <= 0) return endpoints;
  // Sturm sequence up to positive factors: primitive pseudo-remainders with
  // the sign of the true remainder restored (lc(B)^d A = Q B + R).
  std::deque<FmpzPoly> seq(2);
  // fmpz_poly_primitive_part would also normalise the sign, which a Sturm
  // sequence must not do: divide by the (positive) content instead.
  auto dropContent = [](fmpz_poly_t f) {
    flint::Fmpz c;
    fmpz_poly_content(c.v, f);
    if (!fmpz_is_zero(c.v) && !fmpz_is_one(c.v)) fmpz_poly_scalar_divexact_fmpz(f, f, c.v);
  };
  fmpq_poly_get_numerator(seq[0].v, S.v);
  dropContent(seq[0].v);
  fmpz_poly_derivative(seq[1].v, seq[0].v);
  dropContent(seq[1].v);
  while (fmpz_poly_degree(seq.back().v) > 0) {
    size_t k = seq.size();
    FmpzPoly R;
    ulong d = 0;
    fmpz_poly_pseudo_rem(R.v, &d, seq[k - 2].v, seq[k - 1].v);
    if (fmpz_poly_is_zero(R.v)) break;
    bool flip = fmpz_sgn(fmpz_poly_lead(seq[k - 1].v)) < 0 && (d % 2 == 1);
    dropContent(R.v);
    if (!flip) fmpz_poly_neg(R.v, R.v);   // next = -rem
    seq.emplace_back();
    fmpz_poly_swap(seq.back().v, R.v);
  }
  auto variationsAt = [&seq](const fmpq_t x) {
    int v = 0, last = 0;
    Fmpq val;
    for (const FmpzPoly& s : seq) {
      fmpz_poly_evaluate_fmpq(val.v, s.v, x);
      int sg = fmpq_sgn(val.v);
      if (sg == 0) continue;
      if (last != 0 && sg != last) ++v;
      last = sg;
    }
    return v;
  };
  return variationsAt(A.v) - variationsAt(B.v) + endpoints;
}

}  // namespace canny::algebra

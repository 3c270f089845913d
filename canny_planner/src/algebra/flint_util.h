#pragma once
// Private helpers around FLINT/Arb for the algebra layer (not installed):
// RAII holders and exact conversions of doubles (which are dyadic rationals).

#include <flint/fmpq.h>
#include <flint/fmpq_poly.h>
#include <flint/fmpz.h>
#include <flint/fmpz_poly.h>

#include <arf.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "canny_planner/algebra/error.h"
#include "canny_planner/algebra/interval.h"
#include "canny_planner/algebra/polynomial.h"

namespace canny::algebra::flint {

struct Fmpz {
  fmpz_t v;
  Fmpz() { fmpz_init(v); }
  ~Fmpz() { fmpz_clear(v); }
  Fmpz(const Fmpz&) = delete;
  Fmpz& operator=(const Fmpz&) = delete;
};

struct Fmpq {
  fmpq_t v;
  Fmpq() { fmpq_init(v); }
  ~Fmpq() { fmpq_clear(v); }
  Fmpq(const Fmpq&) = delete;
  Fmpq& operator=(const Fmpq&) = delete;
};

struct FmpzPoly {
  fmpz_poly_t v;
  FmpzPoly() { fmpz_poly_init(v); }
  ~FmpzPoly() { fmpz_poly_clear(v); }
  FmpzPoly(const FmpzPoly&) = delete;
  FmpzPoly& operator=(const FmpzPoly&) = delete;
};

struct FmpqPoly {
  fmpq_poly_t v;
  FmpqPoly() { fmpq_poly_init(v); }
  ~FmpqPoly() { fmpq_poly_clear(v); }
  FmpqPoly(const FmpqPoly&) = delete;
  FmpqPoly& operator=(const FmpqPoly&) = delete;
};

/// x = m * 2^e exactly with integer m (|m| < 2^53).
inline void splitDouble(double x, std::int64_t& m, long& e) {
  if (!std::isfinite(x)) throw Error("exact conversion: non-finite coefficient");
  if (x == 0.0) {
    m = 0;
    e = 0;
    return;
  }
  int ex;
  double f = std::frexp(x, &ex);  // x = f * 2^ex, 0.5 <= |f| < 1
  m = static_cast<std::int64_t>(std::ldexp(f, 53));
  e = ex - 53;
}

/// Exact rational value of a double.
inline void setFmpq(fmpq_t out, double x) {
  std::int64_t m;
  long e;
  splitDouble(x, m, e);
  Fmpz num, den;
  fmpz_set_si(num.v, m);
  fmpz_one(den.v);
  if (e >= 0) fmpz_mul_2exp(num.v, num.v, static_cast<ulong>(e));
  else fmpz_mul_2exp(den.v, den.v, static_cast<ulong>(-e));
  fmpq_set_fmpz_frac(out, num.v, den.v);
}

/// Integer polynomial with the same roots as p (coefficients scaled by one
/// power of two; exact).
inline void setFmpzPoly(fmpz_poly_t out, const UPoly<double>& p) {
  long emin = 0;
  bool any = false;
  for (double c : p.coeffs()) {
    if (c == 0.0) continue;
    std::int64_t m;
    long e;
    splitDouble(c, m, e);
    emin = any ? std::min(emin, e) : e;
    any = true;
  }
  fmpz_poly_zero(out);
  if (!any) return;
  Fmpz t;
  for (int k = 0; k < p.size(); ++k) {
    double c = p[k];
    if (c == 0.0) continue;
    std::int64_t m;
    long e;
    splitDouble(c, m, e);
    fmpz_set_si(t.v, m);
    fmpz_mul_2exp(t.v, t.v, static_cast<ulong>(e - emin));
    fmpz_poly_set_coeff_fmpz(out, k, t.v);
  }
}

/// Interval coefficients of f * 2^-s, where s keeps magnitudes below 2^900.
inline UPoly<Interval> toIntervalPoly(const fmpz_poly_t f) {
  slong len = fmpz_poly_length(f);
  slong bits = FLINT_ABS(fmpz_poly_max_bits(f));
  ulong shift = bits > 900 ? static_cast<ulong>(bits - 900) : 0;
  std::vector<Interval> c(static_cast<size_t>(len));
  Fmpz q;
  arf_t lo, hi;
  arf_init(lo);
  arf_init(hi);
  for (slong k = 0; k < len; ++k) {
    const fmpz* ck = fmpz_poly_get_coeff_ptr(f, k);
    if (shift == 0) {
      arf_set_fmpz(lo, ck);
      arf_set_fmpz(hi, ck);
    } else {  // ck / 2^shift lies in [floor, floor + 1]
      fmpz_fdiv_q_2exp(q.v, ck, shift);
      arf_set_fmpz(lo, q.v);
      fmpz_add_ui(q.v, q.v, 1);
      arf_set_fmpz(hi, q.v);
      if (fmpz_is_zero(ck)) arf_zero(hi);
    }
    c[static_cast<size_t>(k)] = Interval(arf_get_d(lo, ARF_RND_FLOOR), arf_get_d(hi, ARF_RND_CEIL));
  }
  arf_clear(lo);
  arf_clear(hi);
  return UPoly<Interval>(std::move(c));
}

}  // namespace canny::algebra::flint

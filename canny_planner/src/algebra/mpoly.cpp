#include "canny_planner/algebra/mpoly.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace canny::algebra {

MPoly& MPoly::add(const Monomial& alpha, double c) {
  if (static_cast<int>(alpha.size()) != n_)
    throw Error("MPoly::add: monomial has " + std::to_string(alpha.size()) + " exponents, expected " +
                std::to_string(n_));
  for (int e : alpha)
    if (e < 0) throw Error("MPoly::add: negative exponent");
  if (!std::isfinite(c)) throw Error("MPoly::add: non-finite coefficient");
  if (c == 0.0) return *this;
  double& t = terms_[alpha];
  t += c;
  if (t == 0.0) terms_.erase(alpha);
  return *this;
}

MPoly MPoly::variable(int nvars, int i) {
  if (i < 0 || i >= nvars) throw Error("MPoly::variable: index " + std::to_string(i) + " out of range");
  MPoly p(nvars);
  Monomial a(static_cast<size_t>(nvars), 0);
  a[static_cast<size_t>(i)] = 1;
  return p.add(a, 1.0);
}

MPoly MPoly::constant(int nvars, double c) {
  MPoly p(nvars);
  return p.add(Monomial(static_cast<size_t>(nvars), 0), c);
}

double MPoly::coeff(const Monomial& alpha) const {
  auto it = terms_.find(alpha);
  return it == terms_.end() ? 0.0 : it->second;
}

int MPoly::totalDegree() const {
  int d = -1;
  for (const auto& [a, c] : terms_) d = std::max(d, std::accumulate(a.begin(), a.end(), 0));
  return d;
}

bool MPoly::isHomogeneous() const {
  int d = totalDegree();
  for (const auto& [a, c] : terms_)
    if (std::accumulate(a.begin(), a.end(), 0) != d) return false;
  return true;
}

MPoly MPoly::homogenize() const {
  int d = std::max(0, totalDegree());
  MPoly h(n_ + 1);
  for (const auto& [a, c] : terms_) {
    Monomial b(static_cast<size_t>(n_) + 1);
    b[0] = d - std::accumulate(a.begin(), a.end(), 0);
    std::copy(a.begin(), a.end(), b.begin() + 1);
    h.add(b, c);
  }
  return h;
}

MPoly MPoly::derivative(int i) const {
  MPoly d(n_);
  for (const auto& [a, c] : terms_) {
    if (a[static_cast<size_t>(i)] == 0) continue;
    Monomial b = a;
    --b[static_cast<size_t>(i)];
    d.add(b, c * a[static_cast<size_t>(i)]);
  }
  return d;
}

double MPoly::eval(const double* x) const {
  double s = 0;
  for (const auto& [a, c] : terms_) {
    double t = c;
    for (int i = 0; i < n_; ++i)
      for (int e = 0; e < a[static_cast<size_t>(i)]; ++e) t *= x[i];
    s += t;
  }
  return s;
}

Interval MPoly::eval(const Interval* x) const {
  Interval s(0.0);
  for (const auto& [a, c] : terms_) {
    Interval t(c);
    for (int i = 0; i < n_; ++i)
      if (a[static_cast<size_t>(i)] > 0) t *= pow(x[i], a[static_cast<size_t>(i)]);
    s += t;
  }
  return s;
}

MPoly MPoly::operator+(const MPoly& o) const {
  if (o.n_ != n_) throw Error("MPoly: variable counts differ");
  MPoly r = *this;
  for (const auto& [a, c] : o.terms_) r.add(a, c);
  return r;
}

MPoly MPoly::operator-(const MPoly& o) const { return *this + o * -1.0; }

MPoly MPoly::operator*(const MPoly& o) const {
  if (o.n_ != n_) throw Error("MPoly: variable counts differ");
  MPoly r(n_);
  for (const auto& [a, c] : terms_)
    for (const auto& [b, d] : o.terms_) {
      Monomial e(a.size());
      for (size_t i = 0; i < a.size(); ++i) e[i] = a[i] + b[i];
      r.add(e, c * d);
    }
  return r;
}

MPoly MPoly::operator*(double s) const {
  MPoly r(n_);
  for (const auto& [a, c] : terms_) r.add(a, c * s);
  return r;
}

std::string MPoly::str() const {
  std::ostringstream os;
  os.precision(17);
  bool first = true;
  for (const auto& [a, c] : terms_) {
    os << (first ? "" : " + ") << c;
    for (int i = 0; i < n_; ++i)
      if (a[static_cast<size_t>(i)]) os << "*x" << i << "^" << a[static_cast<size_t>(i)];
    first = false;
  }
  return first ? "0" : os.str();
}

MPolySystem::MPolySystem(std::vector<MPoly> f) : f_(std::move(f)) {
  const int n = dim();
  for (int i = 0; i < n; ++i) {
    if (f_[static_cast<size_t>(i)].nvars() != n)
      throw Error("MPolySystem: polynomial " + std::to_string(i) + " has " +
                  std::to_string(f_[static_cast<size_t>(i)].nvars()) + " variables, expected " +
                  std::to_string(n));
    for (int j = 0; j < n; ++j) df_.push_back(f_[static_cast<size_t>(i)].derivative(j));
  }
}

void MPolySystem::eval(const double* x, double* f, double* J) const {
  const int n = dim();
  for (int i = 0; i < n; ++i) f[i] = f_[static_cast<size_t>(i)].eval(x);
  if (J)
    for (int k = 0; k < n * n; ++k) J[k] = df_[static_cast<size_t>(k)].eval(x);
}

void MPolySystem::evalBounds(const Interval* box, Interval* f, Interval* J) const {
  const int n = dim();
  for (int i = 0; i < n; ++i) f[i] = f_[static_cast<size_t>(i)].eval(box);
  if (J)
    for (int k = 0; k < n * n; ++k) J[k] = df_[static_cast<size_t>(k)].eval(box);
}

}  // namespace canny::algebra

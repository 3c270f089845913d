#include "canny_planner/algebra/box_solver.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Dense>

namespace canny::algebra {

namespace {

namespace magic {
// Off-centre bisection so that zeros at "round" coordinates (0, 1/2 of the
// box) do not land on a split face.
constexpr double kSplitRatio = 0.4990234375;
// A contraction K(X) ∩ X smaller than this fraction of X (widest side) is
// iterated on instead of bisecting.
constexpr double kContractionGain = 0.7;
// Boxes narrower than this fraction of the input box (or deeper than
// kInflateDepth) also try Krawczyk on an inflated box, which certifies zeros
// lying on a split face or on the input box boundary.
constexpr double kInflateRelWidth = 1e-3;
constexpr int kInflateDepth = 24;
// Least inflation, relative to the input scale: several ulps, so that the
// rounding width of K fits strictly inside.
constexpr double kInflateFloor = 1e-12;
}  // namespace magic

using Box = std::vector<Interval>;

double maxWidth(const Box& X) {
  double w = 0;
  for (const Interval& x : X) w = std::max(w, x.width());
  return w;
}

bool contains(const Box& outer, const Box& inner) {
  for (size_t i = 0; i < outer.size(); ++i)
    if (!outer[i].contains(inner[i])) return false;
  return true;
}

bool overlap(const Box& a, const Box& b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (!overlaps(a[i], b[i])) return false;
  return true;
}

struct KrawczykOut {
  Certainty verdict = Certainty::Undecided;
  Box K;          // K(X) ∩ X (valid unless Refuted)
  Box fX;         // F(X)
};

// One Krawczyk step. Refuted: no zero in X. Proven: K(X) ⊂ int X.
KrawczykOut krawczykStep(const SquareSystem& F, const Box& X) {
  const int n = F.dim();
  KrawczykOut out;
  out.fX.assign(n, Interval());
  std::vector<Interval> J(static_cast<size_t>(n) * n);
  F.evalBounds(X.data(), out.fX.data(), J.data());
  for (const Interval& f : out.fX)
    if (!f.containsZero()) {
      out.verdict = Certainty::Refuted;
      return out;
    }
  out.K = X;
  Eigen::MatrixXd Jm(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Interval& e = J[i * n + j];
      if (!e.isFinite()) return out;
      Jm(i, j) = e.mid();
    }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(Jm);
  if (!lu.isInvertible()) return out;
  Eigen::MatrixXd Y = lu.inverse();
  if (!Y.allFinite()) return out;
  Box m(n);
  for (int i = 0; i < n; ++i) m[i] = Interval(X[i].mid());
  Box fm(n);
  F.evalBounds(m.data(), fm.data(), nullptr);
  Box K(n);
  bool inside = true;
  for (int i = 0; i < n; ++i) {
    Interval acc = m[i];
    for (int j = 0; j < n; ++j) acc -= Interval(Y(i, j)) * fm[j];
    for (int j = 0; j < n; ++j) {
      Interval c = Interval(i == j ? 1.0 : 0.0);
      for (int k = 0; k < n; ++k) c -= Interval(Y(i, k)) * J[k * n + j];
      acc += c * (X[j] - m[j]);
    }
    if (!X[i].interiorContains(acc)) inside = false;
    Interval cut = intersect(acc, X[i]);
    if (cut.isEmpty()) {
      out.verdict = Certainty::Refuted;
      return out;
    }
    K[i] = cut;
  }
  out.K = K;
  out.verdict = inside ? Certainty::Proven : Certainty::Undecided;
  return out;
}

// Shrinks a certified enclosure by iterating K(X) ∩ X.
Box refine(const SquareSystem& F, Box X, const BoxSolverOptions& opt) {
  for (int it = 0; it < opt.refineIterations; ++it) {
    double before = maxWidth(X);
    if (before <= opt.refineWidth) break;
    KrawczykOut k = krawczykStep(F, X);
    if (k.verdict == Certainty::Refuted) break;  // cannot happen for a certified box
    double after = maxWidth(k.K);
    X = k.K;
    if (!(after < before)) break;
  }
  return X;
}

struct Work {
  Box X;
  int depth;
};

class Solver {
public:
  Solver(const SquareSystem& F, const Box& input, const BoxSolverOptions& opt,
         const BoxExclusion& exclude)
      : F_(F), input_(input), opt_(opt), exclude_(exclude) {
    scale_ = std::max(maxWidth(input), std::numeric_limits<double>::min());
  }

  BoxSolveResult run() {
    std::vector<Work> stack{{input_, 0}};
    while (!stack.empty()) {
      Work w = std::move(stack.back());
      stack.pop_back();
      if (result_.boxesProcessed >= opt_.maxBoxes) {
        result_.undecided.push_back({w.X, UndecidedReason::BoxBudget});
        continue;
      }
      ++result_.boxesProcessed;
      process(w, stack);
    }
    return std::move(result_);
  }

private:
  void process(Work w, std::vector<Work>& stack) {
    if (exclude_ && exclude_(w.X.data())) {
      ++result_.boxesExcluded;
      return;
    }
    KrawczykOut k = krawczykStep(F_, w.X);
    if (k.verdict == Certainty::Refuted) {
      ++result_.boxesExcluded;
      return;
    }
    if (k.verdict == Certainty::Proven) {
      addSolution(refine(F_, k.K, opt_), w.X);
      return;
    }
    double wBefore = maxWidth(w.X);
    double wAfter = maxWidth(k.K);
    bool small = wBefore < magic::kInflateRelWidth * scale_ || w.depth >= magic::kInflateDepth;
    if (small && tryInflated(w.X)) return;
    if (w.depth >= opt_.maxDepth) {
      result_.undecided.push_back({w.X, UndecidedReason::DepthLimit});
      return;
    }
    if (wAfter < magic::kContractionGain * wBefore) {
      stack.push_back({k.K, w.depth + 1});
      return;
    }
    // bisect the widest side (relative to the input box)
    int best = -1;
    double bestRel = -1;
    for (size_t i = 0; i < w.X.size(); ++i) {
      double rel = w.X[i].width() / std::max(input_[i].width(), std::numeric_limits<double>::min());
      if (rel > bestRel) bestRel = rel, best = static_cast<int>(i);
    }
    const Interval& s = k.K[best];
    double cut = s.lo() + magic::kSplitRatio * (s.hi() - s.lo());
    if (wAfter < opt_.minRelativeWidth * scale_ || !(cut > s.lo() && cut < s.hi())) {
      result_.undecided.push_back({k.K, UndecidedReason::MinWidth});
      return;
    }
    Work a{k.K, w.depth + 1}, b{k.K, w.depth + 1};
    a.X[best] = Interval(s.lo(), cut);
    b.X[best] = Interval(cut, s.hi());
    stack.push_back(std::move(b));
    stack.push_back(std::move(a));
  }

  // Krawczyk on X inflated around itself: a zero unique in the inflated box
  // accounts for every zero of X.
  bool tryInflated(const Box& X) {
    Box big(X.size());
    for (size_t i = 0; i < X.size(); ++i) {
      double r = std::max(X[i].width(), magic::kInflateFloor * (scale_ + X[i].mag()));
      big[i] = Interval(X[i].lo() - r, X[i].hi() + r);
    }
    KrawczykOut k = krawczykStep(F_, big);
    if (k.verdict == Certainty::Refuted) {
      ++result_.boxesExcluded;
      return true;
    }
    if (k.verdict != Certainty::Proven) return false;
    Box K = refine(F_, k.K, opt_);
    if (!overlap(K, X)) {
      ++result_.boxesExcluded;  // the only candidate zero lies outside X
      return true;
    }
    if (!contains(input_, K)) {
      // The unique zero of `big` may lie just outside the input box. If the
      // clamped centre is an exact zero (F evaluates to [0,0]) it is that zero.
      Box p(K.size());
      for (size_t i = 0; i < K.size(); ++i)
        p[i] = Interval(std::min(std::max(K[i].mid(), input_[i].lo()), input_[i].hi()));
      Box fp(K.size());
      F_.evalBounds(p.data(), fp.data(), nullptr);
      bool exact = std::all_of(fp.begin(), fp.end(), [](const Interval& f) {
        return f.lo() == 0.0 && f.hi() == 0.0;
      });
      if (exact) {
        addSolution(p, big);
      } else {
        result_.undecided.push_back({K, UndecidedReason::NearBoundary});
      }
      return true;
    }
    addSolution(K, big);
    return true;
  }

  void addSolution(const Box& K, const Box& unique) {
    for (SolutionBox& s : result_.solutions) {
      if (!overlap(s.enclosure, K)) continue;
      if (contains(s.uniqueBox, K) || contains(unique, s.enclosure)) {
        // the same zero, found twice (e.g. on a shared face): keep the tighter one
        if (maxWidth(K) < maxWidth(s.enclosure)) s.enclosure = K;
        return;
      }
    }
    if (exclude_ && exclude_(K.data())) {
      ++result_.boxesExcluded;
      return;
    }
    SolutionBox s;
    s.enclosure = K;
    s.uniqueBox = unique;
    for (const Interval& k : K) s.point.push_back(k.mid());
    result_.solutions.push_back(std::move(s));
  }

  const SquareSystem& F_;
  const Box& input_;
  const BoxSolverOptions& opt_;
  const BoxExclusion& exclude_;
  double scale_;
  BoxSolveResult result_;
};

}  // namespace

const char* toString(UndecidedReason r) {
  switch (r) {
    case UndecidedReason::MinWidth: return "min-width";
    case UndecidedReason::DepthLimit: return "depth-limit";
    case UndecidedReason::BoxBudget: return "box-budget";
    default: return "near-boundary";
  }
}

Certainty krawczykTest(const SquareSystem& F, const std::vector<Interval>& X,
                       std::vector<Interval>* K) {
  if (static_cast<int>(X.size()) != F.dim())
    throw Error("krawczykTest: box has " + std::to_string(X.size()) + " sides, system dimension " +
                std::to_string(F.dim()));
  KrawczykOut k = krawczykStep(F, X);
  if (K && k.verdict != Certainty::Refuted) *K = k.K;
  return k.verdict;
}

BoxSolveResult solveBox(const SquareSystem& F, const std::vector<Interval>& box,
                        const BoxSolverOptions& options, const BoxExclusion& exclude) {
  if (static_cast<int>(box.size()) != F.dim())
    throw Error("solveBox: box has " + std::to_string(box.size()) + " sides, system dimension " +
                std::to_string(F.dim()));
  for (size_t i = 0; i < box.size(); ++i)
    if (box[i].isEmpty() || !box[i].isFinite())
      throw Error("solveBox: side " + std::to_string(i) + " of the box is empty or infinite");
  Solver s(F, box, options, exclude);
  return s.run();
}

}  // namespace canny::algebra

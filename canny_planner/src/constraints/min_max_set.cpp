#include "canny_planner/constraints/min_max_set.h"

#include <algorithm>
#include <limits>
#include <string>

namespace canny::constraints {

double radiusAbout(const algebra::Interval& x, const algebra::Interval& c) {
  return std::max((algebra::Interval(x.hi()) - c).hi(), (c - algebra::Interval(x.lo())).hi());
}

OwnMappedBox::OwnMappedBox(const algebra::Interval* x, int n)
    : centre(n), map(static_cast<size_t>(n) * n, algebra::Interval(0.0)), radius(n) {
  for (int i = 0; i < n; ++i) {
    centre[i] = algebra::Interval(x[i].mid());
    radius[i] = radiusAbout(x[i], centre[i]);
    map[static_cast<size_t>(i) * n + i] = algebra::Interval(1.0);
  }
  box.hull = x;
  box.centre = centre.data();
  box.map = map.data();
  box.radius = radius.data();
  box.k = n;
}

double MinMaxSet::rhoAt(const double* x) const {
  // Groups the broad phase leaves out at the point are apart there (> 0).
  const int n = dimension();
  std::vector<algebra::Interval> point(x, x + n);
  std::vector<int> groups;
  candidateGroups(point.data(), groups);
  double rho = std::numeric_limits<double>::infinity();
  for (int g : groups) {
    double best = -std::numeric_limits<double>::infinity();
    for (int l = 0; l < numLeaves(g) && !(best > rho); ++l) best = std::max(best, value(g, l, x));
    rho = std::min(rho, best);
  }
  return rho;
}

void MappedBox::key(int n, bool withMap, std::vector<double>& out) const {
  out.clear();
  for (int i = 0; i < n; ++i) {
    out.push_back(hull[i].lo());
    out.push_back(hull[i].hi());
    out.push_back(centre[i].lo());
    out.push_back(centre[i].hi());
  }
  if (!withMap) return;
  for (int i = 0; i < n * k; ++i) {
    out.push_back(map[i].lo());
    out.push_back(map[i].hi());
  }
  out.insert(out.end(), radius, radius + k);
}

bool MappedPieceTable::holds(std::uint64_t set, int g, const MappedBox& b, int n, bool claim, int pieces) {
  thread_local std::vector<double> asked;
  b.key(n, true, asked);
  if (owner == set && group == g && key == asked) return true;
  if (!claim) return false;
  owner = 0;
  group = g;
  key = asked;
  k = b.k;
  radius.assign(b.radius, b.radius + b.k);
  bounds.resize(pieces);
  centres.assign(pieces, algebra::Interval::entire());
  slopes.assign(static_cast<size_t>(pieces) * b.k, algebra::Interval::entire());
  return false;
}

bool MappedPieceTable::above(int p, int q) const {
  if (bounds[p].lo() > bounds[q].hi()) return true;
  algebra::Interval d = centres[p] - centres[q];
  for (int j = 0; j < k; ++j)
    d = d + (slopes[p * k + j] - slopes[q * k + j]) * algebra::Interval(-radius[j], radius[j]);
  return d.certainlyPositive();
}

algebra::Interval MinMaxSet::equalityBound(int k, const algebra::Interval* box) const {
  return algebra::Interval(0.0);
}

void MinMaxSet::candidateGroups(const algebra::Interval* box, std::vector<int>& out) const {
  out.clear();
  for (int i = 0; i < numGroups(); ++i) out.push_back(i);
}

void MinMaxSet::groupBounds(int group, const algebra::Interval* box, algebra::Interval* out) const {
  for (int j = 0; j < numLeaves(group); ++j) out[j] = bound(group, j, box);
}

void MinMaxSet::hessianBound(int group, int leaf, const algebra::Interval* box, algebra::Interval* hess) const {
  const int n = dimension();
  for (int i = 0; i < n * n; ++i) hess[i] = algebra::Interval::entire();
}

void MinMaxSet::candidatePieces(int group, int leaf, const algebra::Interval* box, std::vector<int>& out,
                                bool* degenerate) const {
  out.assign(1, leaf);
  if (degenerate) *degenerate = false;
}

std::string MinMaxSet::leafName(int group, int leaf) const {
  return "group " + std::to_string(group) + " leaf " + std::to_string(leaf);
}

} // namespace canny::constraints

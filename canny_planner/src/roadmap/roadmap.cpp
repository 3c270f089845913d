#include "canny_planner/roadmap/roadmap.h"

#include <algorithm>

#include <chrono>
#include <optional>

#include "canny_planner/algebra/error.h"
#include "canny_planner/roadmap/line_check.h"

namespace canny::roadmap {

using algebra::Interval;

const char* toString(QueryStatus s) {
  const char* n[] = {"path_found", "proven_no_path", "not_found", "start_invalid", "goal_invalid"};
  return n[static_cast<int>(s)];
}

std::shared_ptr<const Roadmap> Roadmap::build(std::shared_ptr<const constraints::MinMaxSet> set,
                                              const BuildOptions& opt) {
  if (!set) throw Error("Roadmap::build: null set");
  auto t0 = std::chrono::steady_clock::now();
  auto r = std::shared_ptr<Roadmap>(new Roadmap());
  r->opt_ = opt;
  r->wrap(set);
  LevelResult lr = buildLevel(r->rotated_, {}, opt, 0);
  r->graphRotated_ = std::move(lr.graph);
  r->stats_ = lr.stats;
  r->buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

std::shared_ptr<const Roadmap> Roadmap::restore(std::shared_ptr<const constraints::MinMaxSet> set,
                                                const BuildOptions& opt, RoadmapGraph rotatedGraph,
                                                BuildStats stats, double buildSeconds) {
  if (!set) throw Error("Roadmap::restore: null set");
  auto r = std::shared_ptr<Roadmap>(new Roadmap());
  r->opt_ = opt;
  r->wrap(set);
  for (const auto& n : rotatedGraph.nodes())
    if (n.x.size() != set->dimension())
      throw Error("Roadmap::restore: node of dimension " + std::to_string(n.x.size()) + ", set has " +
                  std::to_string(set->dimension()));
  r->graphRotated_ = std::move(rotatedGraph);
  r->stats_ = std::move(stats);
  r->buildSeconds_ = buildSeconds;
  return r;
}

void Roadmap::wrap(std::shared_ptr<const constraints::MinMaxSet> set) {
  const bool charted = std::find(opt_.quarterAngle.begin(), opt_.quarterAngle.end(), true) != opt_.quarterAngle.end();
  if (charted) {
    chart_ = std::make_shared<QuarterAngleSet>(set, opt_.quarterAngle);
    set = chart_;
  }
  rotated_ = std::make_shared<RotatedSet>(set, genericRotation(set->dimension(), opt_.seed));
}

Eigen::VectorXd Roadmap::toOriginal(const Eigen::VectorXd& y) const {
  return chart_ ? chart_->toBase(rotated_->toBase(y)) : rotated_->toBase(y);
}

Eigen::VectorXd Roadmap::fromOriginal(const Eigen::VectorXd& x) const {
  return rotated_->fromBase(chart_ ? chart_->fromBase(x) : x);
}

const RoadmapGraph& Roadmap::graph() const {
  std::call_once(mapped_, [this] { mapToOriginal(); });
  return graphOriginal_;
}

void Roadmap::mapToOriginal() const {
  RoadmapGraph g;
  for (auto n : graphRotated_.nodes()) {
    n.x = toOriginal(n.x);
    g.addNode(std::move(n));
  }
  for (auto e : graphRotated_.edges()) {
    for (auto& p : e.polyline) p = toOriginal(p);
    g.addEdge(std::move(e));
  }
  graphOriginal_ = std::move(g);
}

int Roadmap::numComponents() const {
  // A node on no edge (a critical point whose curve leaves S on both sides,
  // kept for its critical value) is no component: in general position S has
  // no isolated points, and its slices carry the change it marks.
  const RoadmapGraph& g = graphRotated_;  // the topology of graph()
  const std::vector<char> onEdge = g.nodesOnEdges();
  const std::vector<int> label = g.componentLabels();
  std::vector<int> seen;
  for (size_t i = 0; i < label.size(); ++i)
    if (onEdge[i] || g.nodes()[i].kind == NodeKind::Query) seen.push_back(label[i]);
  std::sort(seen.begin(), seen.end());
  return static_cast<int>(std::unique(seen.begin(), seen.end()) - seen.begin());
}

namespace {

Certainty pointInSet(const constraints::MinMaxSet& set, const Eigen::VectorXd& y) {
  std::vector<Interval> X(y.size());
  for (int i = 0; i < y.size(); ++i) X[i] = Interval(y[i]);
  Interval rho = rhoBound(set, X.data());
  if (rho.certainlyNonNegative()) return Certainty::Proven;
  if (rho.certainlyNegative()) return Certainty::Refuted;
  return Certainty::Undecided;
}

/// Point linking by a straight segment (Algorithm 4.5 links a point to the
/// roadmap by the roadmap of its slice; any path in S will do): the roadmap
/// node on an edge nearest to y whose closed segment to y the line check
/// proves inside S (rho >= 0 certified), or -1. Such a node lies in y's
/// component of S, so with a certified roadmap (connected in every
/// component) the components of the linked nodes decide the query as the
/// slices through the points would. Most nodes lie on the boundary of S,
/// where rho >= 0 cannot be proven at the node itself: of the kLinkNearest
/// nearest, those whose point is proven inside are tried, at most
/// kDirectLinks of them (on the 2R narrow bench scene, 3 of the nearest
/// without that test left 16 of 50 queries to slices; with it none of the
/// 37 that reach the roadmap needs one).
constexpr int kDirectLinks = 4;
constexpr int kLinkNearest = 16;
/// The line check's pieces per leaf for a link (a segment that needs more is
/// left to the slice).
constexpr int kLinkPiecesPerLeaf = 48;

int directLink(const constraints::MinMaxSet& set, const RoadmapGraph& g, const std::vector<char>& onEdge,
               const Eigen::VectorXd& y) {
  std::vector<std::pair<double, int>> near;
  near.reserve(g.nodes().size());
  for (size_t i = 0; i < g.nodes().size(); ++i)
    if (onEdge[i]) near.push_back({(g.nodes()[i].x - y).squaredNorm(), static_cast<int>(i)});
  const size_t k = std::min<size_t>(kLinkNearest, near.size());
  std::partial_sort(near.begin(), near.begin() + static_cast<long>(k), near.end());
  LineOptions lo;
  lo.maxPiecesPerLeaf = kLinkPiecesPerLeaf;
  int tries = 0;
  for (size_t j = 0; j < k && tries < kDirectLinks; ++j) {
    const Eigen::VectorXd& x = g.nodes()[near[j].second].x;
    if (pointInSet(set, x) != Certainty::Proven) continue;
    ++tries;
    if (segmentInSet(set, y, x, 0.0, lo) == Certainty::Proven) return near[j].second;
  }
  return -1;
}

}  // namespace

QueryResult Roadmap::query(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, bool checkSegments) const {
  QueryResult res;
  const int n = rotated_->dimension();
  if (start.size() != n || goal.size() != n)
    throw Error("Roadmap::query: start/goal have " + std::to_string(start.size()) + "/" + std::to_string(goal.size()) +
                " entries, the set has dimension " + std::to_string(n));
  Eigen::VectorXd ys = fromOriginal(start), yg = fromOriginal(goal);
  if (pointInSet(*rotated_, ys) != Certainty::Proven) {
    res.status = QueryStatus::StartInvalid;
    res.reason = "start is not (certifiably) inside the set";
    return res;
  }
  if (pointInSet(*rotated_, yg) != Certainty::Proven) {
    res.status = QueryStatus::GoalInvalid;
    res.reason = "goal is not (certifiably) inside the set";
    return res;
  }
  // Each point is linked by a certified straight segment to a roadmap node
  // where one is found, else (Algorithm 4.5) by the roadmap of the slice
  // through it, joined to a copy of the roadmap.
  BuildStats qs;
  int nodes[2];
  bool direct[2];
  const Eigen::VectorXd* pts[2] = {&ys, &yg};
  {
    const std::vector<char> onEdge = graphRotated_.nodesOnEdges();
    for (int k = 0; k < 2; ++k) {
      nodes[k] = directLink(*rotated_, graphRotated_, onEdge, *pts[k]);
      direct[k] = nodes[k] >= 0;
    }
  }
  std::optional<RoadmapGraph> merged;
  if (!direct[0] || !direct[1]) merged = graphRotated_;
  const RoadmapGraph& g = merged ? *merged : graphRotated_;
  // The slices are independent (built in parallel when threads allow); they
  // join the graph in order, so the graph does not depend on it.
  std::vector<int> sliced;
  for (int k = 0; k < 2; ++k)
    if (!direct[k]) sliced.push_back(k);
  std::vector<LevelResult> children(sliced.size());
  parallelFor(sliced.size(), opt_.threads, nullptr, [&](size_t j, bool) {
    const Eigen::VectorXd& p = *pts[sliced[j]];
    auto slice = std::make_shared<SliceSet>(rotated_, p[0]);
    BuildOptions o = opt_;
    o.threads = 1;
    o.progress = nullptr;
    children[j] = buildLevel(slice, {p.tail(n - 1)}, o, 1);
  });
  for (size_t j = 0; j < sliced.size(); ++j) {
    const int k = sliced[j];
    qs.merge(children[j].stats);
    std::vector<int> qn = mergeSlice(*rotated_, *merged, (*pts[k])[0], children[j], qs);
    nodes[k] = qn.empty() ? -1 : qn[0];
  }
  bool certified = this->certified() && qs.undecided == 0;
  if (nodes[0] < 0 || nodes[1] < 0) {
    res.status = QueryStatus::NotFound;
    res.reason = "could not link start or goal to the roadmap";
    return res;
  }
  std::vector<int> edgePath;
  if (nodes[0] != nodes[1] && !g.shortestPath(nodes[0], nodes[1], edgePath)) {
    if (certified) {
      res.status = QueryStatus::ProvenNoPath;
      res.reason = "start and goal lie in different roadmap components; every decision certified";
    } else {
      res.status = QueryStatus::NotFound;
      std::string why = qs.firstUndecided();
      if (why.empty()) why = stats_.firstUndecided();
      res.reason = "different roadmap components, but the roadmap is not certified: " +
                   (why.empty() ? std::string("undecided decisions") : why);
    }
    return res;
  }
  // Polyline in rotated coordinates, then the original ones.
  std::vector<Eigen::VectorXd> path{ys};
  if (direct[0]) path.push_back(g.nodes()[nodes[0]].x);
  int at = nodes[0];
  for (int ei : edgePath) {
    const RoadmapEdge& e = g.edges()[ei];
    if (e.a == at) {
      for (size_t i = 1; i < e.polyline.size(); ++i) path.push_back(e.polyline[i]);
      at = e.b;
    } else {
      for (size_t i = e.polyline.size() - 1; i-- > 0;) path.push_back(e.polyline[i]);
      at = e.a;
    }
  }
  if (direct[1]) path.push_back(yg);
  std::vector<Eigen::VectorXd> clean{path[0]};
  for (size_t i = 1; i < path.size(); ++i)
    if ((path[i] - clean.back()).norm() > 1e-14) clean.push_back(path[i]);
  if (!checkSegments) res.uncertifiedSegments = -1;
  // The direct links were proven when they were chosen.
  for (size_t i = direct[0] ? 1 : 0; checkSegments && i + 1 + (direct[1] ? 1 : 0) < clean.size(); ++i)
    if (segmentInSet(*rotated_, clean[i], clean[i + 1]) != Certainty::Proven) ++res.uncertifiedSegments;
  for (auto& p : clean) p = toOriginal(p);
  for (size_t i = 0; i + 1 < clean.size(); ++i) res.length += (clean[i + 1] - clean[i]).norm();
  res.path = std::move(clean);
  res.status = QueryStatus::PathFound;
  if (res.uncertifiedSegments > 0)
    res.reason = std::to_string(res.uncertifiedSegments) + " segment(s) along boundary curves not proven inside S";
  return res;
}

} // namespace canny::roadmap

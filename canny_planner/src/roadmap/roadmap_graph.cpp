#include "canny_planner/roadmap/roadmap_graph.h"

#include <iomanip>
#include <limits>
#include <numeric>
#include <queue>
#include <sstream>

#include "canny_planner/algebra/error.h"

namespace canny::roadmap {

const char* toString(NodeKind k) {
  const char* s[] = {"event", "critical", "link", "query", "join"};
  return s[static_cast<int>(k)];
}
const char* toString(EdgeKind k) {
  const char* s[] = {"silhouette", "slice", "link"};
  return s[static_cast<int>(k)];
}

double RoadmapEdge::length() const {
  double L = 0;
  for (size_t i = 1; i < polyline.size(); ++i) L += (polyline[i] - polyline[i - 1]).norm();
  return L;
}

int RoadmapGraph::addNode(RoadmapNode n) {
  nodes_.push_back(std::move(n));
  return static_cast<int>(nodes_.size()) - 1;
}

int RoadmapGraph::addEdge(RoadmapEdge e) {
  if (e.a < 0 || e.b < 0 || e.a >= static_cast<int>(nodes_.size()) || e.b >= static_cast<int>(nodes_.size()))
    throw Error("RoadmapGraph::addEdge: endpoint " + std::to_string(e.a) + "-" + std::to_string(e.b) +
                " is not a node");
  edges_.push_back(std::move(e));
  return static_cast<int>(edges_.size()) - 1;
}

void RoadmapGraph::splitEdge(int e, int segment, const Eigen::VectorXd& p, int node) {
  RoadmapEdge second = edges_[e];
  RoadmapEdge& first = edges_[e];
  std::vector<Eigen::VectorXd> pl = first.polyline;
  first.polyline.assign(pl.begin(), pl.begin() + segment + 1);
  first.polyline.push_back(p);
  second.polyline.assign(1, p);
  second.polyline.insert(second.polyline.end(), pl.begin() + segment + 1, pl.end());
  second.a = node;
  first.b = node;
  edges_.push_back(std::move(second));
}

std::vector<int> RoadmapGraph::componentLabels(int* count) const {
  std::vector<int> parent(nodes_.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& e : edges_) parent[find(e.a)] = find(e.b);
  std::vector<int> label(nodes_.size(), -1), rootLabel(nodes_.size(), -1);
  int k = 0;
  for (size_t i = 0; i < nodes_.size(); ++i) {
    int r = find(static_cast<int>(i));
    if (rootLabel[r] < 0) rootLabel[r] = k++;
    label[i] = rootLabel[r];
  }
  if (count) *count = k;
  return label;
}

std::vector<char> RoadmapGraph::nodesOnEdges() const {
  std::vector<char> on(nodes_.size(), 0);
  for (const auto& e : edges_) on[e.a] = on[e.b] = 1;
  return on;
}

bool RoadmapGraph::shortestPath(int s, int t, std::vector<int>& edgePath) const {
  edgePath.clear();
  if (s == t) return true;
  std::vector<std::vector<std::pair<int, int>>> adj(nodes_.size());
  for (size_t i = 0; i < edges_.size(); ++i) {
    adj[edges_[i].a].push_back({edges_[i].b, static_cast<int>(i)});
    adj[edges_[i].b].push_back({edges_[i].a, static_cast<int>(i)});
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(nodes_.size(), inf);
  std::vector<int> via(nodes_.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g[s] = 0;
  open.push({(nodes_[s].x - nodes_[t].x).norm(), s});
  while (!open.empty()) {
    auto [f, u] = open.top();
    open.pop();
    if (u == t) break;
    if (f > g[u] + (nodes_[u].x - nodes_[t].x).norm() + 1e-12) continue;
    for (auto [v, ei] : adj[u]) {
      double w = g[u] + edges_[ei].length();
      if (w < g[v]) {
        g[v] = w;
        via[v] = ei;
        open.push({w + (nodes_[v].x - nodes_[t].x).norm(), v});
      }
    }
  }
  if (g[t] == inf) return false;
  for (int v = t; v != s;) {
    int ei = via[v];
    edgePath.push_back(ei);
    v = edges_[ei].a == v ? edges_[ei].b : edges_[ei].a;
  }
  std::reverse(edgePath.begin(), edgePath.end());
  return true;
}

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

namespace {
void writeVec(std::ostream& os, const Eigen::VectorXd& x) {
  for (int i = 0; i < x.size(); ++i) os << ' ' << x[i];
}
Eigen::VectorXd readVec(std::istream& is, int n) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) is >> x[i];
  return x;
}
}  // namespace

std::string RoadmapGraph::serialize() const {
  std::ostringstream os;
  os << std::setprecision(17);
  int dim = nodes_.empty() ? 0 : static_cast<int>(nodes_[0].x.size());
  os << "canny_roadmap 1 " << dim << ' ' << nodes_.size() << ' ' << edges_.size() << '\n';
  for (const auto& n : nodes_) {
    os << "n " << static_cast<int>(n.kind) << ' ' << static_cast<int>(n.certainty) << ' ' << n.leaves.size();
    for (const auto& l : n.leaves) os << ' ' << l.group << ' ' << l.leaf;
    writeVec(os, n.x);
    os << '\n';
  }
  for (const auto& e : edges_) {
    os << "e " << e.a << ' ' << e.b << ' ' << static_cast<int>(e.kind) << ' '
       << (e.stratum.empty() ? "-" : e.stratum) << ' ' << e.polyline.size();
    for (const auto& p : e.polyline) writeVec(os, p);
    os << '\n';
  }
  std::string body = os.str();
  return body + "checksum " + std::to_string(fnv1a(body)) + "\n";
}

RoadmapGraph RoadmapGraph::deserialize(const std::string& text) {
  size_t pos = text.rfind("checksum ");
  if (pos == std::string::npos) throw Error("roadmap file: no checksum line");
  std::string body = text.substr(0, pos);
  std::uint64_t want = std::stoull(text.substr(pos + 9));
  if (fnv1a(body) != want) throw Error("roadmap file: checksum mismatch (file corrupted or edited)");
  std::istringstream is(body);
  std::string magic;
  int version, dim;
  size_t nn, ne;
  is >> magic >> version >> dim >> nn >> ne;
  if (magic != "canny_roadmap" || version != 1) throw Error("roadmap file: bad header '" + magic + "'");
  RoadmapGraph g;
  for (size_t i = 0; i < nn; ++i) {
    std::string tag;
    int kind, cert;
    size_t nl;
    is >> tag >> kind >> cert >> nl;
    if (tag != "n" || !is || kind < 0 || kind > static_cast<int>(NodeKind::Join))
      throw Error("roadmap file: node record " + std::to_string(i) + " malformed");
    RoadmapNode n;
    n.kind = static_cast<NodeKind>(kind);
    n.certainty = static_cast<Certainty>(cert);
    for (size_t k = 0; k < nl; ++k) {
      LeafId l;
      is >> l.group >> l.leaf;
      n.leaves.push_back(l);
    }
    n.x = readVec(is, dim);
    g.nodes_.push_back(std::move(n));
  }
  for (size_t i = 0; i < ne; ++i) {
    std::string tag, stratum;
    RoadmapEdge e;
    int kind;
    size_t np;
    is >> tag >> e.a >> e.b >> kind >> stratum >> np;
    if (tag != "e" || !is) throw Error("roadmap file: edge record " + std::to_string(i) + " malformed");
    e.kind = static_cast<EdgeKind>(kind);
    e.stratum = stratum == "-" ? "" : stratum;
    for (size_t k = 0; k < np; ++k) e.polyline.push_back(readVec(is, dim));
    if (e.a < 0 || e.b < 0 || e.a >= static_cast<int>(nn) || e.b >= static_cast<int>(nn))
      throw Error("roadmap file: edge " + std::to_string(i) + " names a missing node");
    g.edges_.push_back(std::move(e));
  }
  return g;
}

} // namespace canny::roadmap

#include "canny_planner/roadmap/roadmap_graph.h"

#include <cctype>
#include <charconv>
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

std::uint64_t fnv1a(std::string_view s) {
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

/// The text form read token by token (blanks and newlines separate them);
/// numbers by std::from_chars (correctly rounded, as the stream's were).
class Tokens {
public:
  explicit Tokens(std::string_view text) : t_(text) {}
  std::string_view next() {
    while (at_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[at_]))) ++at_;
    const size_t from = at_;
    while (at_ < t_.size() && !std::isspace(static_cast<unsigned char>(t_[at_]))) ++at_;
    return t_.substr(from, at_ - from);
  }
  template <class T>
  bool read(T& v) {
    const std::string_view w = next();
    const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
    return !w.empty() && r.ec == std::errc() && r.ptr == w.data() + w.size();
  }
  bool readVec(Eigen::VectorXd& x, int n) {
    x.resize(n);
    for (int i = 0; i < n; ++i)
      if (!read(x[i])) return false;
    return true;
  }

private:
  std::string_view t_;
  size_t at_ = 0;
};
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

RoadmapGraph RoadmapGraph::deserialize(std::string_view text) {
  size_t pos = text.rfind("checksum ");
  if (pos == std::string_view::npos) throw Error("roadmap file: no checksum line");
  const std::string_view body = text.substr(0, pos);
  std::uint64_t want = 0;
  {
    Tokens sum(text.substr(pos + 9));
    if (!sum.read(want)) throw Error("roadmap file: malformed checksum line");
  }
  if (fnv1a(body) != want) throw Error("roadmap file: checksum mismatch (file corrupted or edited)");
  Tokens in(body);
  const std::string_view magic = in.next();
  int version = 0, dim = 0;
  size_t nn = 0, ne = 0;
  if (magic != "canny_roadmap" || !in.read(version) || version != 1 || !in.read(dim) || dim < 0 || !in.read(nn) ||
      !in.read(ne))
    throw Error("roadmap file: bad header '" + std::string(magic) + "'");
  RoadmapGraph g;
  g.nodes_.reserve(nn);
  g.edges_.reserve(ne);
  for (size_t i = 0; i < nn; ++i) {
    int kind = -1, cert = 0;
    size_t nl = 0;
    const bool head = in.next() == "n" && in.read(kind) && in.read(cert) && in.read(nl);
    if (!head || kind < 0 || kind > static_cast<int>(NodeKind::Join))
      throw Error("roadmap file: node record " + std::to_string(i) + " malformed");
    RoadmapNode n;
    n.kind = static_cast<NodeKind>(kind);
    n.certainty = static_cast<Certainty>(cert);
    bool ok = true;
    for (size_t k = 0; k < nl && ok; ++k) {
      LeafId l;
      ok = in.read(l.group) && in.read(l.leaf);
      n.leaves.push_back(l);
    }
    if (!ok || !in.readVec(n.x, dim)) throw Error("roadmap file: node record " + std::to_string(i) + " malformed");
    g.nodes_.push_back(std::move(n));
  }
  for (size_t i = 0; i < ne; ++i) {
    RoadmapEdge e;
    int kind = -1;
    size_t np = 0;
    const bool head = in.next() == "e" && in.read(e.a) && in.read(e.b) && in.read(kind);
    const std::string_view stratum = in.next();
    if (!head || stratum.empty() || !in.read(np) || kind < 0 || kind > static_cast<int>(EdgeKind::Link))
      throw Error("roadmap file: edge record " + std::to_string(i) + " malformed");
    e.kind = static_cast<EdgeKind>(kind);
    e.stratum = stratum == "-" ? std::string() : std::string(stratum);
    e.polyline.resize(np);
    for (size_t k = 0; k < np; ++k)
      if (!in.readVec(e.polyline[k], dim)) throw Error("roadmap file: edge record " + std::to_string(i) + " malformed");
    if (e.a < 0 || e.b < 0 || e.a >= static_cast<int>(nn) || e.b >= static_cast<int>(nn))
      throw Error("roadmap file: edge " + std::to_string(i) + " names a missing node");
    g.edges_.push_back(std::move(e));
  }
  return g;
}

} // namespace canny::roadmap

#include "canny_planner/planner/roadmap_service.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "canny_planner/algebra/error.h"

namespace canny::planner {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "canny_roadmap 1";

std::string hex(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string encode(const roadmap::Roadmap& rm, const std::string& key) {
  const auto& s = rm.stats();
  std::ostringstream o;
  o.precision(17);
  o << kMagic << "\n"
    << "key " << key << "\n"
    << "stats " << s.strata << " " << s.silhouetteCurves << " " << s.criticalPoints << " " << s.slices
    << " " << s.undecided << " " << s.freeBoxes << " " << s.blockedBoxes << " " << s.boundaryBoxes << " "
    << (s.cancelled ? 1 : 0) << "\n"
    << "build_s " << rm.buildSeconds() << "\n"
    << "notes " << s.notes.size() << "\n";
  for (const auto& n : s.notes) {
    std::string line = n;
    for (char& c : line)
      if (c == '\n') c = ' ';
    o << line << "\n";
  }
  o << "graph\n" << rm.rotatedGraph().serialize();
  std::string body = o.str();
  if (body.back() != '\n') body += '\n';
  return body + "checksum " + hex(roadmap::fnv1a(body)) + "\n";
}

std::shared_ptr<const roadmap::Roadmap> decode(const std::string& text, const std::string& expectedKey,
                                               std::shared_ptr<const constraints::MinMaxSet> set,
                                               const roadmap::BuildOptions& opt, const std::string& source) {
  const auto pos = text.rfind("checksum ");
  if (pos == std::string::npos) throw Error(source + ": no checksum line (truncated file)");
  const std::string body = text.substr(0, pos);
  std::string sum = text.substr(pos + 9);
  while (!sum.empty() && std::isspace(static_cast<unsigned char>(sum.back()))) sum.pop_back();
  if (sum != hex(roadmap::fnv1a(body))) throw Error(source + ": checksum mismatch (corrupted file)");
  std::istringstream in(body);
  std::string line;
  std::getline(in, line);
  if (line != kMagic) throw Error(source + ": not a roadmap file (first line '" + line + "')");
  std::string word, key;
  in >> word >> key;
  if (word != "key") throw Error(source + ": missing key line");
  if (key != expectedKey)
    throw Error(source + ": roadmap was built for another robot/scene (key " + key + ", expected " +
                expectedKey + ")");
  roadmap::BuildStats st;
  int cancelled = 0;
  in >> word >> st.strata >> st.silhouetteCurves >> st.criticalPoints >> st.slices >> st.undecided >>
      st.freeBoxes >> st.blockedBoxes >> st.boundaryBoxes >> cancelled;
  if (word != "stats" || !in) throw Error(source + ": malformed stats line");
  st.cancelled = cancelled != 0;
  double seconds = 0.0;
  size_t notes = 0;
  in >> word >> seconds;
  if (word != "build_s" || !in) throw Error(source + ": malformed build_s line");
  in >> word >> notes;
  if (word != "notes" || !in) throw Error(source + ": malformed notes line");
  std::getline(in, line);
  for (size_t i = 0; i < notes; ++i) {
    std::getline(in, line);
    st.notes.push_back(line);
  }
  std::getline(in, line);
  if (line != "graph") throw Error(source + ": missing graph section");
  std::stringstream rest;
  rest << in.rdbuf();
  roadmap::RoadmapGraph g = roadmap::RoadmapGraph::deserialize(rest.str());
  return roadmap::Roadmap::restore(std::move(set), opt, std::move(g), st, seconds);
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string cachePath(const RoadmapServiceOptions& opt, const std::string& key) {
  return (fs::path(opt.cacheDir) / (key + ".roadmap")).string();
}

} // namespace

std::string RoadmapServiceOptions::defaultCacheDir() {
  if (const char* d = std::getenv("CANNY_CACHE_DIR"); d && *d) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/canny_planner";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/canny_planner";
  return "/tmp/canny_planner_cache";
}

std::string roadmapKey(const constraints::Constraints& problem, const RoadmapServiceOptions& opt) {
  std::string k = problem.contentHash() + "-" + opt.planner + "-s" + std::to_string(opt.build.seed);
  for (char& c : k)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return k;
}

void saveRoadmapFile(const roadmap::Roadmap& rm, const std::string& key, const std::string& path) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write roadmap file '" + tmp + "'");
    out << encode(rm, key);
    out.flush();
    if (!out) throw Error("writing roadmap file '" + tmp + "' failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error("cannot move roadmap file into place at '" + path + "'");
  }
}

RoadmapHandle loadRoadmapFile(std::shared_ptr<const constraints::Constraints> problem, const std::string& path,
                              const RoadmapServiceOptions& opt) {
  const std::string text = readAll(path);
  if (text.empty()) throw Error("roadmap file '" + path + "' is missing or empty");
  RoadmapHandle h;
  h.key = roadmapKey(*problem, opt);
  h.roadmap = decode(text, h.key, problem, opt.build, path);
  h.fromCache = true;
  return h;
}

RoadmapHandle loadCachedRoadmap(std::shared_ptr<const constraints::Constraints> problem,
                                const RoadmapServiceOptions& opt) {
  RoadmapHandle h;
  h.key = roadmapKey(*problem, opt);
  if (opt.cacheDir.empty()) return h;
  const std::string path = cachePath(opt, h.key);
  const std::string text = readAll(path);
  if (text.empty()) return h;
  try {
    h.roadmap = decode(text, h.key, problem, opt.build, path);
    h.fromCache = true;
  } catch (const Error& e) {
    h.cacheNote = std::string("cached roadmap rejected: ") + e.what();
  }
  return h;
}

RoadmapHandle obtainRoadmap(std::shared_ptr<const constraints::Constraints> problem,
                            const RoadmapServiceOptions& opt) {
  RoadmapHandle h = loadCachedRoadmap(problem, opt);
  if (h.roadmap) return h;
  h.roadmap = roadmap::Roadmap::build(problem, opt.build);
  h.fromCache = false;
  if (!opt.cacheDir.empty() && !h.roadmap->stats().cancelled) {
    std::error_code ec;
    fs::create_directories(opt.cacheDir, ec);
    if (ec) throw Error("cannot create cache folder '" + opt.cacheDir + "': " + ec.message());
    saveRoadmapFile(*h.roadmap, h.key, cachePath(opt, h.key));
  }
  return h;
}

} // namespace canny::planner

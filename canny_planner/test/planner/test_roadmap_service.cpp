#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "canny_planner/algebra/error.h"
#include "canny_planner/planner/problem.h"
#include "canny_planner/planner/roadmap_service.h"

// The roadmap cache across crashes: whatever a killed writer or a damaged disk
// leaves at the cache path is either loaded as the exact structure that was
// written, or rejected (checksum, key) and rebuilt -- never used half-read.

namespace canny::planner {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = CANNY_SOURCE_DIR;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

class RoadmapCache : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("canny_cache_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    problem_ = buildProblem(loadProblemFiles(kSrc + "/config/robots/planar_2r.urdf", kSrc + "/test/data/one_box.yaml"));
    opt_.cacheDir = dir_;
    opt_.planner = "cells";
    opt_.cells.maxDepth = 4;
    opt_.cells.maxCells = 1000;
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path() const { return dir_ + "/" + roadmapKey(*problem_, opt_) + ".roadmap"; }

  std::string dir_;
  std::shared_ptr<const constraints::Constraints> problem_;
  RoadmapServiceOptions opt_;
};

TEST_F(RoadmapCache, BuildWritesAFileThatLoadsBackIdentically) {
  const RoadmapHandle built = obtainRoadmap(problem_, opt_);
  ASSERT_TRUE(built.cells);
  EXPECT_FALSE(built.fromCache);
  ASSERT_TRUE(fs::exists(path()));
  const RoadmapHandle again = obtainRoadmap(problem_, opt_);
  ASSERT_TRUE(again.cells);
  EXPECT_TRUE(again.fromCache);
  EXPECT_TRUE(again.cacheNote.empty());
  EXPECT_EQ(again.cells->serialize(), built.cells->serialize());
  // No temporary file is left behind by a completed write.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().extension(), ".roadmap") << e.path();
}

// A writer killed mid-write with a non-atomic scheme would leave a prefix of
// the file; every prefix (the checksum line is the last) must be rejected.
TEST_F(RoadmapCache, EveryTruncationIsRejectedAndRebuilt) {
  const std::string good = readFile((obtainRoadmap(problem_, opt_), path()));
  ASSERT_GT(good.size(), 100u);
  std::vector<size_t> cuts;
  for (size_t k = 1; k < 32; ++k) cuts.push_back(good.size() * k / 32);
  for (size_t k = 1; k <= 40 && k < good.size(); ++k) cuts.push_back(good.size() - k);
  for (size_t cut : cuts) {
    writeFile(path(), good.substr(0, cut));
    const RoadmapHandle h = loadCachedRoadmap(problem_, opt_);
    // The trailing newline alone is not content: a file cut just before it loads intact.
    if (cut == good.size() - 1) {
      ASSERT_TRUE(h.cells) << "cut at " << cut;
      EXPECT_EQ(h.cells->serialize() , obtainRoadmap(problem_, opt_).cells->serialize());
      continue;
    }
    EXPECT_FALSE(h) << "a file cut at byte " << cut << " of " << good.size() << " was loaded";
    EXPECT_NE(h.cacheNote.find("rejected"), std::string::npos) << h.cacheNote;
  }
  // The next request rebuilds and puts a valid file back in place.
  writeFile(path(), good.substr(0, good.size() / 2));
  const RoadmapHandle rebuilt = obtainRoadmap(problem_, opt_);
  ASSERT_TRUE(rebuilt.cells);
  EXPECT_FALSE(rebuilt.fromCache);
  const RoadmapHandle back = loadCachedRoadmap(problem_, opt_);
  ASSERT_TRUE(back.cells) << back.cacheNote;
  EXPECT_EQ(back.cells->stats().freeCells, rebuilt.cells->stats().freeCells);
  EXPECT_EQ(back.cells->stats().blockedCells, rebuilt.cells->stats().blockedCells);
  EXPECT_EQ(back.cells->stats().undecidedCells, rebuilt.cells->stats().undecidedCells);
}

TEST_F(RoadmapCache, FlippedBytesAreRejected) {
  const std::string good = readFile((obtainRoadmap(problem_, opt_), path()));
  for (size_t k = 0; k < 48; ++k) {
    std::string bad = good;
    const size_t at = (k * 7919) % (good.size() - 1);
    bad[at] = static_cast<char>(bad[at] ^ (1 << (k % 7)));
    writeFile(path(), bad);
    const RoadmapHandle h = loadCachedRoadmap(problem_, opt_);
    EXPECT_FALSE(h) << "a file with byte " << at << " flipped was loaded";
  }
}

TEST_F(RoadmapCache, EmptyGarbageAndForeignFilesAreNotLoaded) {
  const std::string good = readFile((obtainRoadmap(problem_, opt_), path()));
  writeFile(path(), "");
  EXPECT_FALSE(loadCachedRoadmap(problem_, opt_));
  writeFile(path(), std::string(5000, '\0'));
  EXPECT_FALSE(loadCachedRoadmap(problem_, opt_));
  // A valid file of another problem (the empty scene) renamed into place.
  RoadmapServiceOptions other = opt_;
  other.cacheDir = dir_ + "/other";
  auto empty = buildProblem(loadProblemFiles(kSrc + "/config/robots/planar_2r.urdf", ""));
  obtainRoadmap(empty, other);
  fs::copy_file(other.cacheDir + "/" + roadmapKey(*empty, other) + ".roadmap", path(),
                fs::copy_options::overwrite_existing);
  const RoadmapHandle h = loadCachedRoadmap(problem_, opt_);
  EXPECT_FALSE(h);
  EXPECT_NE(h.cacheNote.find("another"), std::string::npos) << h.cacheNote;
  EXPECT_THROW(loadRoadmapFile(problem_, path(), opt_), Error);
}

// What a writer killed between open and rename leaves: its temporary file.
// The cache path still holds the old valid file, which keeps loading; a later
// save replaces it atomically.
TEST_F(RoadmapCache, AKilledWriterLeavesTheOldFileInPlace) {
  const RoadmapHandle built = obtainRoadmap(problem_, opt_);
  const std::string good = readFile(path());
  writeFile(path() + ".tmp.999999", good.substr(0, good.size() / 3));
  const RoadmapHandle h = loadCachedRoadmap(problem_, opt_);
  ASSERT_TRUE(h.cells);
  EXPECT_EQ(h.cells->serialize(), built.cells->serialize());
  saveRoadmapFile(built, path());
  EXPECT_EQ(readFile(path()), good);
}

// The next write removes temporaries of writers that no longer run, and
// leaves those of live processes (a concurrent writer) alone.
TEST_F(RoadmapCache, OrphanedTemporariesAreRemovedOnTheNextWrite) {
  const RoadmapHandle built = obtainRoadmap(problem_, opt_);
  // A pid beyond the kernel's limit (pid_max <= 2^22) cannot be running.
  const std::string dead = path() + ".tmp.99999999", live = path() + ".tmp." + std::to_string(::getppid());
  writeFile(dead, "torn");
  writeFile(live, "in progress");
  writeFile(path() + ".tmp.notapid", "kept");
  saveRoadmapFile(built, path());
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(path() + ".tmp.notapid"));
  const RoadmapHandle again = loadCachedRoadmap(problem_, opt_);
  ASSERT_TRUE(again.cells);
  EXPECT_EQ(again.cells->serialize(), built.cells->serialize());
}

} // namespace
} // namespace canny::planner

// canny_plan info / check end to end: JSON keys, exit codes, error messages.
#include <array>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace {

struct CliRun {
  int status;
  std::string out;
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(CANNY_PLAN_EXE) + " " + args + " 2>/dev/null";
  CliRun r{0, ""};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

const std::string kRobots = std::string(CANNY_SOURCE_DIR) + "/config/robots/";

} // namespace

TEST(CliInfo, DefaultArm) {
  const CliRun r = run("info --urdf " + kRobots + "default_arm.urdf");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"dimension\": 3"), std::string::npos);
  EXPECT_NE(r.out.find("\"parametrization\": \"tan_half\""), std::string::npos);
  EXPECT_NE(r.out.find("\"primitive_predicates\""), std::string::npos);
  EXPECT_NE(r.out.find("\"convex_pieces\": 4"), std::string::npos);
}

TEST(CliInfo, FloatingNeedsBoundsAndTakesThemFromFlags) {
  // free_box.yaml gives bounds; --group pointing at an empty group drops them.
  EXPECT_EQ(run("info --urdf " + kRobots + "free_box.urdf").status, 0);
  const CliRun r = run("info --urdf " + kRobots + "free_box.urdf --group " + kRobots + "default_arm.yaml --joints free");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("free"), std::string::npos);
  const CliRun r2 = run("info --urdf " + kRobots + "free_box.urdf --joints free --bounds=-1,-1,0,1,1,1");
  EXPECT_EQ(r2.status, 0) << r2.out;
  EXPECT_NE(r2.out.find("\"dimension\": 7"), std::string::npos);
}

TEST(CliCheck, FreeAndBlocked) {
  const std::string scene = std::string(CANNY_SOURCE_DIR) + "/config/scenes/six_obstacles.yaml";
  const CliRun home = run("check --urdf " + kRobots + "default_arm.urdf --scene " + scene + " --joint-values=0,0,0");
  EXPECT_EQ(home.status, 0) << home.out;
  EXPECT_NE(home.out.find("\"free\""), std::string::npos);
  EXPECT_NE(home.out.find("\"rho\""), std::string::npos);
  EXPECT_NE(home.out.find("\"critical\": [{"), std::string::npos);
  // Folded onto itself: link3 crosses link1.
  const CliRun folded = run("check --urdf " + kRobots + "default_arm.urdf --scene " + scene + " --joint-values=0,2.7,2.7");
  EXPECT_EQ(folded.status, 0) << folded.out;
  EXPECT_NE(folded.out.find("\"free\": false"), std::string::npos) << folded.out;
}

TEST(CliCheck, BadInputIsAnErrorNamingTheElement) {
  const std::string scene = std::string(CANNY_SOURCE_DIR) + "/config/scenes/six_obstacles.yaml";
  CliRun r = run("check --urdf " + kRobots + "default_arm.urdf --scene " + scene + " --joint-values=0,3.1,0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("joint2"), std::string::npos) << r.out;
  r = run("check --urdf " + kRobots + "default_arm.urdf --scene " + scene + " --joint-values=0,0");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("\"error\""), std::string::npos);
  r = run("info --urdf " + kRobots + "default_arm.urdf --joints joint1,elbow");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("elbow"), std::string::npos);
  r = run("info --urdf /nonexistent.urdf");
  EXPECT_EQ(r.status, 1);
  r = run("check --urdf " + kRobots + "default_arm.urdf --joint-values=0,0,0");
  EXPECT_EQ(r.status, 2); // --scene missing
}

TEST(CliVoronoi, PlanPlotAndRefusal) {
  const std::string robot = "--urdf " + kRobots + "planar_slider.urdf --scene " + std::string(CANNY_SOURCE_DIR) +
                            "/config/scenes/polygons.yaml --no-cache --planner voronoi";
  const CliRun p = run("plan " + robot + " --start -1.7,-1.5 --goal 1.6,1.6");
  EXPECT_EQ(p.status, 0) << p.out;
  EXPECT_NE(p.out.find("\"status\": \"success\""), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("simplified Voronoi diagram"), std::string::npos) << p.out;
  // The figure pair: the diagram and the Euclidean Voronoi diagram of the same C-obstacles.
  const std::string png = testing::TempDir() + "voronoi_cli.png", epng = testing::TempDir() + "voronoi_cli_e.png";
  const CliRun f = run("plot " + robot + " --roadmap --out " + png + " --euclidean " + epng);
  EXPECT_EQ(f.status, 0) << f.out;
  const size_t at = f.out.find("\"edges\": ");
  ASSERT_NE(at, std::string::npos) << f.out;
  EXPECT_GT(std::stoi(f.out.substr(at + 9)), 20) << f.out;
  std::remove(png.c_str());
  std::remove(epng.c_str());
  // A 3-DOF revolute arm: a clear error naming a revolute coordinate, not a crash.
  const CliRun r = run("roadmap --urdf " + kRobots + "default_arm.urdf --no-cache --planner voronoi");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("revolute"), std::string::npos) << r.out;
  // Type C normalized: the same answer on the slider (its constraints have
  // no type C), a key of its own; refused with another planner, naming it.
  const CliRun n = run("plan " + robot + " --normalize-type-c --start -1.7,-1.5 --goal 1.6,1.6");
  EXPECT_EQ(n.status, 0) << n.out;
  EXPECT_NE(n.out.find("\"status\": \"success\""), std::string::npos) << n.out;
  EXPECT_NE(n.out.find("normalized_c"), std::string::npos) << n.out;
  EXPECT_EQ(p.out.find("normalized_c"), std::string::npos) << p.out;
  const CliRun bad = run("roadmap --urdf " + kRobots + "planar_slider.urdf --no-cache --planner cells --normalize-type-c");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("'cells'"), std::string::npos) << bad.out;
}

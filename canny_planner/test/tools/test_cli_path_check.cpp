// canny_plan path-check: the JSON report of a segment through a thin wall,
// both interpolations, and error handling.
#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>

namespace {

struct PathCheckRun {
  int status;
  std::string out;
};

PathCheckRun run(const std::string& args) {
  const std::string cmd = std::string(CANNY_PLAN_EXE) + " path-check " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p.get())) > 0) out.append(buf.data(), n);
  const int st = pclose(p.release());
  return {WEXITSTATUS(st), out};
}

const std::string kRobot = std::string("--urdf ") + CANNY_SOURCE_DIR + "/config/robots/free_box.urdf --scene " +
                           CANNY_SOURCE_DIR + "/canny_planner/test/collision/data/thin_wall.yaml";

double field(const std::string& json, const std::string& key) {
  const size_t k = json.find("\"" + key + "\": ");
  if (k == std::string::npos) return -1;
  return std::stod(json.substr(k + key.size() + 4));
}

TEST(CliPathCheck, ThinWallReportedWithEntryParameter) {
  // free_box is 0.3 m long in x: it enters the 2 mm wall at x = -0.151.
  const PathCheckRun r = run(kRobot + " --from=-0.5,0,0.5,0,0,0,1 --to 0.5,0,0.5,0,0,0,1");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"colliding\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"certified\": true"), std::string::npos) << r.out;
  EXPECT_NEAR(field(r.out, "first_contact"), 0.349, 1e-9) << r.out;
  EXPECT_NE(r.out.find("\"obstacle\": \"thin_wall\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"type\": \""), std::string::npos) << r.out;
}

TEST(CliPathCheck, JointLinearAndFree) {
  const PathCheckRun a = run(kRobot + " --from=-0.5,0,0.5,0,0,0,1 --to=0.5,0,0.5,0,0,0,1 --joint-linear");
  ASSERT_EQ(a.status, 0) << a.out;
  EXPECT_NE(a.out.find("\"interpolation\": \"joint-linear\""), std::string::npos) << a.out;
  EXPECT_NEAR(field(a.out, "first_contact"), 0.349, 1e-8) << a.out;
  const PathCheckRun f = run(kRobot + " --from=-0.5,0,0.5,0,0,0,1 --to=-0.5,0.5,0.5,0,0,0,1");
  ASSERT_EQ(f.status, 0) << f.out;
  EXPECT_NE(f.out.find("\"colliding\": false"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("\"first_contact\": null"), std::string::npos) << f.out;
}

TEST(CliPathCheck, BadInputIsAnError) {
  EXPECT_NE(run(kRobot + " --from=0,0 --to=0,0").status, 0);
  EXPECT_NE(run(kRobot + " --to=0,0,0.5,0,0,0,1").status, 0);
}

} // namespace

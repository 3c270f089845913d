// The canny_plan command line: flag forms, negative values, errors, and the
// binary's help listing.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "cli.h"

namespace canny::cli {
namespace {

TEST(CliArgs, BothFlagFormsAndNegativeValues) {
  Args a({"--start=-1.2,0.4", "--goal", "-0.5,-3e-1", "--joint-linear", "--urdf", "r.urdf"},
         {"joint-linear"});
  EXPECT_EQ(a.doubles("start"), (std::vector<double>{-1.2, 0.4}));
  EXPECT_EQ(a.doubles("goal"), (std::vector<double>{-0.5, -0.3}));
  EXPECT_TRUE(a.has("joint-linear"));
  EXPECT_EQ(a.required("urdf"), "r.urdf");
  EXPECT_FALSE(a.has("scene"));
  EXPECT_FALSE(a.optional("scene").has_value());
}

TEST(CliArgs, ErrorsNameTheFlag) {
  Args a({"--start=1,abc,3", "--x=nan"}, {});
  try {
    a.doubles("start");
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--start"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("abc"), std::string::npos);
  }
  EXPECT_THROW(a.doubles("x"), UsageError);
  EXPECT_THROW(a.required("urdf"), UsageError);
  EXPECT_THROW(Args({"--urdf"}, {}), UsageError);
  EXPECT_THROW(Args({"stray"}, {}), UsageError);
  EXPECT_THROW(a.allowOnly({"start"}), UsageError);
  EXPECT_NO_THROW(a.allowOnly({"start", "x"}));
}

TEST(CliJson, StringsAndNumbers) {
  EXPECT_EQ(jsonString("a\"b\\c\n"), "\"a\\\"b\\\\c\\n\"");
  EXPECT_EQ(jsonNumber(0.5), "0.5");
  EXPECT_EQ(jsonNumber(std::nan("")), "null");
  EXPECT_EQ(jsonArray({1.0, -2.0}), "[1,-2]");
}

std::string run(const std::string& cmd, int* status) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  *status = pclose(pipe.release());
  return out;
}

TEST(CliBinary, HelpListsCommandsAndUnknownCommandFails) {
  int status = 0;
  std::string help = run(std::string(CANNY_PLAN_EXE) + " help", &status);
  EXPECT_EQ(status, 0);
  EXPECT_NE(help.find("usage: canny_plan"), std::string::npos);
  run(std::string(CANNY_PLAN_EXE) + " no-such-command 2>/dev/null", &status);
  EXPECT_NE(status, 0);
}

} // namespace
} // namespace canny::cli

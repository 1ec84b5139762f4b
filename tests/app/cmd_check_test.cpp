// cloudrp check, end to end: both halves of the tolerance on a written file. A closed
// cylinder scanned on a grid, and two stacks of it: the true part (exit 0) and one with
// an empty 0.1 mm layer in the middle, which every cloud point forgives (scan -> part
// holds) but whose caps run across the inside (part -> scan fails: exit 3).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "slicer/layers/write_cli.h"
#include "tests/support/brute_force_geometry.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Check : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(CLOUDRP_BINARY_DIR) / "check_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // Radius 5, height 4, closed, points 0.08 mm apart.
    std::ofstream xyz(dir_ / "cyl.xyz");
    const double step = 0.08, R = 5, H = 4;
    const int na = static_cast<int>(std::ceil(2 * std::numbers::pi * R / step));
    for (int j = 0; j <= static_cast<int>(H / step); ++j)
      for (int i = 0; i < na; ++i) {
        const double a = 2 * std::numbers::pi * (i + 0.5 * (j % 2)) / na;
        xyz << R * std::cos(a) << " " << R * std::sin(a) << " " << j * step << "\n";
      }
    for (double z : {0.0, H})
      for (double r = 0.5 * step; r < R; r += step) {
        const int n = std::max(6, static_cast<int>(std::ceil(2 * std::numbers::pi * r / step)));
        for (int i = 0; i < n; ++i)
          xyz << r * std::cos(2 * std::numbers::pi * i / n) << " " << r * std::sin(2 * std::numbers::pi * i / n) << " " << z << "\n";
      }
  }
  void write_stack(const std::string& name, bool empty_middle) {
    LayerStack s;
    auto layer = [](double z, bool full) {
      Layer l;
      l.z_top = z;
      if (full) l.contours.push_back({test::circle_path(0, 0, 5.0, 512), 1});
      return l;
    };
    s.layers = {layer(1.95, true), layer(2.05, !empty_middle), layer(4.0, true)};
    write_cli(s, at(name));
  }
  int check(const std::string& model, std::string& out) {
    const std::string cmd = std::string(CLOUDRP_EXE) + " check " + at(model) + " " + at("cyl.xyz") +
                            " --tol 0.1 --json >" + at("stdout") + " 2>" + at("stderr");
    const int status = std::system(cmd.c_str());
    out = slurp(dir_ / "stdout");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_F(Check, TheTruePartHoldsBothHalves) {
  write_stack("good.cli", false);
  std::string out;
  ASSERT_EQ(check("good.cli", out), 0) << slurp(dir_ / "stderr") << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["totals"]["scan_to_part_within_tol"].get<bool>());
  EXPECT_TRUE(j["totals"]["part_to_scan_within_tol"].get<bool>());
  EXPECT_LE(j["totals"]["part_err_max"].get<double>(), 0.1);
}

TEST_F(Check, AnEmptyMiddleLayerFailsTheSecondHalf) {
  write_stack("empty.cli", true);
  std::string out;
  ASSERT_EQ(check("empty.cli", out), 3) << slurp(dir_ / "stderr");
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["totals"]["scan_to_part_within_tol"].get<bool>());   // the old measure: fine
  EXPECT_FALSE(j["totals"]["part_to_scan_within_tol"].get<bool>());  // the part: cut in two
  EXPECT_FALSE(j["totals"]["within_tol"].get<bool>());
  EXPECT_GT(j["totals"]["part_err_max"].get<double>(), 1.0);
  const nlohmann::json& l1 = j["layers"][1];
  EXPECT_GT(l1["part_err"].get<double>(), 1.0);
  EXPECT_GT(l1["bottom_cap"]["area_over"].get<double>(), 50.0);
  EXPECT_EQ(l1["part_where"].size(), 3u);
}

}  // namespace
}  // namespace cloudrp

// `cloudrp slice --method ansas` through the real executable: an operator who asked for
// ANSAS is told, in one line, which layers use WAS's loops instead (ANSAS closed no loop
// there, or no thickness held with its loops), the same layers the report lists as
// `ansas_fallback_layers`; a WAS slice prints no such line. The thesis's four spheres
// (ε 0.06, min 0.04): ANSAS closes no loop on two thin slabs at the tips.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>

#include "tests/app/run_cloudrp.h"

namespace cloudrp {
namespace {

namespace fs = std::filesystem;
using test::run_cloudrp;

TEST(SliceMethod, AnAnsasSliceNamesTheLayersThatUseWasLoops) {
  const fs::path dir = fs::temp_directory_path() / ("cloudrp_slice_method_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cloud = (dir / "four.ply").string();
  ASSERT_EQ(run_cloudrp({"synth", "four-spheres", "-o", cloud}).exit_code, 0);
  const test::RunResult ansas = run_cloudrp({"slice", cloud, "-o", (dir / "a.cli").string(), "--tol", "0.06",
                                             "--min-layer", "0.04", "--method", "ansas", "--report",
                                             (dir / "a.json").string()});
  ASSERT_EQ(ansas.exit_code, 0) << ansas.err;
  std::ifstream in(dir / "a.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  const auto& fallback = report["ansas_fallback_layers"];
  ASSERT_FALSE(fallback.empty());  // the case exercises the line
  std::string which;
  for (std::size_t k = 0; k < fallback.size() && k < 8; ++k)
    which += (k ? ", " : "") + std::to_string(fallback[k].get<std::size_t>());
  const std::string line = "ANSAS: " + std::to_string(fallback.size()) + " of " +
                           std::to_string(report["layers"].size()) + " layers use WAS's loops";
  EXPECT_NE(ansas.out.find(line), std::string::npos) << ansas.out;
  EXPECT_NE(ansas.out.find("): " + which), std::string::npos) << ansas.out;

  const test::RunResult was = run_cloudrp({"slice", cloud, "-o", (dir / "w.cli").string(), "--tol", "0.06",
                                           "--min-layer", "0.04"});
  ASSERT_EQ(was.exit_code, 0) << was.err;
  EXPECT_EQ(was.out.find("ANSAS:"), std::string::npos) << was.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cloudrp

// Everything that would fail in the middle of a build is found before the first layer is
// sent: content the link cannot carry, coordinates beyond the wire's range, a layer's z
// outside the envelope, a layer larger than the machine takes. Each is refused in one line
// naming the layers, and the machine is never given the job.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

// An ASCII CLI file: one "$$LAYER/z" per entry, each with a 10 mm square at (x0, 0) plus
// the extra lines given for that layer.
fs::path cli(const fs::path& file, const std::vector<double>& z, double x0 = 0.0,
             const std::map<std::size_t, std::string>& extra = {}) {
  std::string t = "$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$VERSION/200\n$$HEADEREND\n$$GEOMETRYSTART\n";
  for (std::size_t i = 0; i < z.size(); ++i) {
    t += fmt::format("$$LAYER/{}\n", z[i]);
    if (std::isnan(x0)) continue;  // empty layer
    t += fmt::format("$$POLYLINE/1,1,5,{0},0,{1},0,{1},10,{0},10,{0},0\n", x0, x0 + 10);
    if (const auto e = extra.find(i); e != extra.end()) t += e->second;
  }
  return write_text(file, t + "$$GEOMETRYEND\n");
}

bool machine_got_a_job(const fs::path& machine_dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(machine_dir, ec))
    if (e.path().extension() == ".journal") return true;  // made by begin_job only
  return false;
}

std::vector<double> tops(std::size_t n, double first = 0.1, double step = 0.1) {
  std::vector<double> z;
  for (std::size_t i = 0; i < n; ++i) z.push_back(first + step * static_cast<double>(i));
  return z;
}

}  // namespace

TEST(SendPrecheck, WhatTheLinkCannotCarryOrTheMachineWouldRefuseIsRefusedNamingTheLayers) {
  TempDir d("precheck");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 1);
  ASSERT_TRUE(sim.ready()) << sim.err();
  struct Case {
    const char* what;
    fs::path job;
    std::vector<std::string> want;
  } cases[] = {
      {"hatches, open polylines, a 2-vertex loop",
       cli(d.path / "content.cli", tops(8), 0.0,
           {{2, "$$HATCHES/1,1,1,1,9,9\n"},
            {3, "$$HATCHES/1,1,1,2,9,8\n"},
            {4, "$$POLYLINE/1,2,3,1,1,5,1,5,5\n"},
            {6, "$$POLYLINE/1,1,3,2,2,4,2,2,2\n"}}),
       {"layers 2..3 of 8 hold hatches", "layer 4 of 8 holds open polylines",
        "layer 6 of 8 holds loops of fewer than 3 vertices"}},
      {"beyond the wire's range",
       cli(d.path / "far.cli", tops(5), 2990.0), {"layers 0..4 of 5 reach 3000.000 mm", "2147.483647"}},
      {"below the platform",
       [&] {
         // an empty platform layer at z = -1: the part starts 1 mm below the platform
         std::string t = "$$HEADERSTART\n$$ASCII\n$$UNITS/1\n$$VERSION/200\n$$HEADEREND\n"
                         "$$GEOMETRYSTART\n$$LAYER/-1\n";
         for (double z : tops(12, -0.9))
           t += fmt::format("$$LAYER/{}\n$$POLYLINE/1,1,5,0,0,10,0,10,10,0,10,0,0\n", z);
         return write_text(d.path / "low.cli", t + "$$GEOMETRYEND\n");
       }(),
       {"layers 0..9 of 12 start below the platform"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const auto r = run_cloudrp({"send", c.job.string(), "--profile", shipped_profile("sim-variable"),
                                "--connect", uri, "--state-dir", (d.path / "state").string()}, d.path);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    for (const auto& w : c.want) EXPECT_NE(r.err.find(w), std::string::npos) << w << "\n" << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_FALSE(machine_got_a_job(d.path / "machine")) << "the machine was given the job";
  }
  EXPECT_FALSE(fs::exists(d.path / "machine" / "build-log.jsonl") &&
               fs::file_size(d.path / "machine" / "build-log.jsonl") > 0);
}

TEST(SendPrecheck, ALayerLargerThanTheMachineTakesIsRefusedBeforeTheFirstLayer) {
  TempDir d("precheck-size");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim sim(d.path, "sim", shipped_profile("sim-variable"), uri, d.path / "machine", 1,
          {"--max-layer-words", "200"});
  ASSERT_TRUE(sim.ready()) << sim.err();
  // Layers 0..2 and 4 are 8-vertex loops (41 words); 3 and 5 have 60 vertices (249 words).
  LayerStack s = variable_job(6);
  for (std::size_t i : {3u, 5u}) s.layers[i].contours[0].points = circle(60, 60, 10, 60);
  for (std::size_t i : {0u, 1u, 2u, 4u}) s.layers[i].contours[0].points = circle(60, 60, 10, 8);
  write_job(s, d.path / "job.cli");
  const auto r = run_cloudrp({"send", (d.path / "job.cli").string(), "--profile",
                              shipped_profile("sim-variable"), "--connect", uri, "--state-dir",
                              (d.path / "state").string()}, d.path);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("layers 3 and 5 of 6 take more than the machine's 200 words per layer"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("largest 249 words"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  EXPECT_FALSE(machine_got_a_job(d.path / "machine")) << "layers 0..2 were sent before the refusal";
  // The same job fits a machine with the usual limit.
  const std::string uri2 = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  Sim big(d.path, "big", shipped_profile("sim-variable"), uri2, d.path / "machine2", 1);
  ASSERT_TRUE(big.ready()) << big.err();
  const auto ok = run_cloudrp({"send", (d.path / "job.cli").string(), "--profile",
                               shipped_profile("sim-variable"), "--connect", uri2, "--state-dir",
                               (d.path / "state2").string()}, d.path);
  EXPECT_EQ(ok.code, 0) << ok.out << ok.err;
  EXPECT_EQ(read_build_log(d.path / "machine2" / "build-log.jsonl").size(), 6u);
}

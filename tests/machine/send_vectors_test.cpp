// Scan vectors end to end (issue 13 items 4-6): `send` with config/profiles/sim-laser.yaml
// makes each layer's vectors and sends them as payload format 2 to the real `cloudrp sim`
// over Modbus TCP; the sim checks them (no hatch outside, raster coverage) and its
// build-log.jsonl gains the vector and jump length, E and scan time of every layer; the
// plan's time is recoat + scan. A job holding hatches is refused before the first layer
// by a machine that does not take vectors (a profile without scan:, or a sim whose
// identity has no capability bit 4).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/machine/send_jobs.h"

using namespace cloudrp;
using namespace cloudrp::machine::testing;

namespace {

// Layers of 0.02 .. 0.08 mm: a 20 mm disc with a 6 mm hole.
LayerStack laser_job() {
  LayerStack s;
  double z = 0.0;
  for (int i = 0; i < 8; ++i) {
    z += 0.02 * (1 + i % 4);
    Layer l;
    l.z_top = std::round(z * 1000.0) / 1000.0;
    l.contours.push_back({circle(60.0, 60.0, 10.0, 90), 1});
    Path hole = circle(60.0, 60.0, 3.0, 40);
    std::reverse(hole.begin(), hole.end());
    l.contours.push_back({hole, 1});
    s.layers.push_back(std::move(l));
  }
  return s;
}

std::vector<nlohmann::json> log_lines(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::istringstream in(read_text(p));
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace

TEST(SendVectors, LaserMachineGetsVectorsAndLogsTheirFigures) {
  TempDir d("send-vectors");
  const LayerStack job = write_job(laser_job(), d.path / "job.cli");
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  const std::string laser = shipped_profile("sim-laser");
  Sim sim(d.path, "sim", laser, uri, d.path / "machine", 1);
  ASSERT_TRUE(sim.ready()) << sim.err();
  const auto r = run_cloudrp({"send", (d.path / "job.cli").string(), "--profile", laser,
                              "--connect", uri, "--state-dir", (d.path / "state").string()},
                             d.path);
  ASSERT_EQ(r.code, 0) << r.out << r.err << "\nsim: " << sim.err();
  EXPECT_NE(r.out.find("scan vectors: made for this machine"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("s per layer to recoat +"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("variable layers save"), std::string::npos) << r.out;
  const auto lines = log_lines(d.path / "machine" / "build-log.jsonl");
  ASSERT_EQ(lines.size(), job.size());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json& l = lines[i];
    SCOPED_TRACE(i);
    ASSERT_TRUE(l.contains("energy_j_mm3")) << l.dump();
    EXPECT_NEAR(l["energy_j_mm3"].get<double>(), 50.0, 0.01);  // mW, µm/s rounding
    EXPECT_GT(l["hatches"].get<std::size_t>(), 100u);
    EXPECT_GT(l["vector_mm"].get<double>(), 0.9 * 3.1416 * (100 - 9) / 0.1);  // ~ area / h
    EXPECT_GT(l["jump_mm"].get<double>(), 0.0);
    EXPECT_GT(l["scan_s"].get<double>(), 0.0);
    EXPECT_GT(l["raster_points"].get<std::size_t>(), 1000u);
    EXPECT_EQ(l["uncovered"].get<std::size_t>(), 0u);  // every raster point within h/2
    EXPECT_DOUBLE_EQ(l["coverage"].get<double>(), 1.0);
  }
}

TEST(SendVectors, HatchesToAMachineWithoutVectorsAreRefusedBeforeTheFirstLayer) {
  TempDir d("send-novectors");
  // The job's own hatches (vectors made beforehand), sent with sim-variable: refused
  // before connecting, naming the layers.
  write_job(laser_job(), d.path / "job.cli");
  ASSERT_EQ(run_cloudrp({"vectors", (d.path / "job.cli").string(), "--profile",
                         shipped_profile("sim-laser"), "-o", (d.path / "hatched.cli").string()},
                        d.path)
                .code,
            0);
  const auto r = run_cloudrp({"send", (d.path / "hatched.cli").string(), "--profile",
                              shipped_profile("sim-variable"), "--dry-run"}, d.path);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("hold hatches"), std::string::npos) << r.err;

  // A laser profile, but the machine on the link has no capability bit 4 (a sim run
  // with a profile without scan:): refused after the probe, before the first layer.
  const std::string uri = "tcp://127.0.0.1:" + std::to_string(free_tcp_port());
  std::string laser_text = read_text(shipped_profile("sim-laser"));
  const std::string plain = laser_text.substr(0, laser_text.find("\nscan:")) + "\n";
  const fs::path plain_profile = write_text(d.path / "plain.yaml", plain);
  Sim sim(d.path, "sim", plain_profile.string(), uri, d.path / "machine", 1);
  ASSERT_TRUE(sim.ready()) << sim.err();
  const auto s = run_cloudrp({"send", (d.path / "job.cli").string(), "--profile",
                              shipped_profile("sim-laser"), "--connect", uri, "--state-dir",
                              (d.path / "state").string()},
                             d.path);
  EXPECT_EQ(s.code, 1) << s.out << s.err;
  EXPECT_NE(s.err.find("does not take"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(d.path / "machine" / "build-log.jsonl") &&
               !read_text(d.path / "machine" / "build-log.jsonl").empty());
}

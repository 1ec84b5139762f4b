// cloudrp vectors — scan vectors for a laser machine: contour passes and hatches for
// every layer of a job, the exposure that keeps the energy density E = P / (v · h · t)
// at the profile's reference on layers of any thickness (issue 13, docs/vectors.md).
//
//   cloudrp vectors JOB.cli --profile P.yaml -o OUT.cli [--binary] [--svg DIR]
//                   [--exposure FILE.json] [--date DDMMYY] [--json]
//
// The job is read as `send` reads it (machine/layer_reading.h); the profile's `scan:`
// section gives spot, hatching and exposure (a profile without one is an error naming
// it). OUT.cli (ASCII unless --binary) holds, per layer, the contour and centre passes
// as closed $$POLYLINEs and the hatches as $$HATCHES (binary: 130 and 132); the
// exposure of each block goes to the sidecar OUT.exposure.json (or --exposure), see
// slicer/vectors/scan_report.h. --svg DIR draws every layer (layer-NNNN.svg, the
// contact sheet) with its passes and hatches, and energy-per-layer.svg and
// scan-time-per-layer.svg. Prints what was made, the layers outside the machine's
// thickness range, the layers the laser's limits cannot give the reference E (with the
// E they get), and thin pieces; --json prints the sidecar's totals as one JSON object
// with the wall-clock times of reading, making the vectors and writing (times_s).
// Every file goes through AtomicFile. Exit 0; 1 for a bad job or profile.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/command_registry.h"
#include "core/units.h"
#include "config/machine_profile.h"
#include "machine/layer_reading.h"
#include "core/atomic_file.h"
#include "slicer/layers/read_cli.h"
#include "slicer/layers/write_cli.h"
#include "slicer/layers/write_svg.h"
#include "slicer/vectors/scan_layers.h"
#include "slicer/vectors/scan_plots.h"
#include "slicer/vectors/scan_report.h"

namespace {

using namespace cloudrp;
namespace fs = std::filesystem;

struct VectorsOptions {
  std::string job;
  std::string profile;
  std::string output;
  bool binary = false;
  std::string svg_dir;
  std::string exposure;
  std::string date;
  bool json = false;
};

void write_text(const fs::path& file, const std::string& text) {
  AtomicFile f(file, false);
  f.stream() << text;
  f.commit();
}

int run_vectors(const VectorsOptions& o) {
  const config::MachineProfile profile = config::load_profile(o.profile);
  if (!profile.scan)
    throw config::ConfigError(o.profile, "scan",
                              "missing: the profile describes no laser scan (see docs/vectors.md)");
  const ScanSettings& s = *profile.scan;
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const auto t0 = Clock::now();
  LayerStack job = read_cli(o.job);
  const machine::LayerReading reading = machine::apply_layer_reading(job);
  const auto t1 = Clock::now();
  const ScanJob scanned = scan_layers(job, s);
  const auto t2 = Clock::now();

  const std::string exposure =
      o.exposure.empty() ? fs::path(o.output).replace_extension(".exposure.json").string() : o.exposure;
  CliWriteOptions w;
  w.binary = o.binary;
  w.date = o.date;
  write_cli(scanned.stack, o.output, w);
  write_scan_report(exposure, scanned, s, fs::path(o.output).filename().string());
  if (!o.svg_dir.empty()) {
    write_layer_svgs(scanned.stack, o.svg_dir);
    write_text(fs::path(o.svg_dir) / "energy-per-layer.svg", energy_per_layer_svg(scanned));
    write_text(fs::path(o.svg_dir) / "scan-time-per-layer.svg", scan_time_per_layer_svg(scanned));
  }
  const auto t3 = Clock::now();

  const nlohmann::json report = scan_report_json(scanned, s, o.output);
  if (o.json) {
    nlohmann::json j = report["totals"];
    j["job"] = o.job;
    j["output"] = o.output;
    j["exposure"] = exposure;
    j["reading"] = reading.describe();
    j["unreached_layers"] = report["unreached"];
    j["times_s"] = {{"read", seconds(t0, t1)}, {"vectors", seconds(t1, t2)}, {"write", seconds(t2, t3)}};
    fmt::print("{}\n", j.dump());
    return 0;
  }
  std::size_t loops = 0, segments = 0, outside = 0;
  double v_lo = 1e300, v_hi = 0;
  for (std::size_t i = 0; i < scanned.layers.size(); ++i) {
    const ScanLayerInfo& in = scanned.layers[i];
    loops += in.contour_loops;
    segments += in.hatch_segments;
    if (in.zero_thickness) continue;
    v_lo = std::min(v_lo, in.hatch.speed_mm_s);
    v_hi = std::max(v_hi, in.hatch.speed_mm_s);
    outside += in.thickness_mm < profile.layers.min_thickness_mm - units::kSameHeight_mm ||
               in.thickness_mm > profile.layers.max_thickness_mm + units::kSameHeight_mm;
  }
  const nlohmann::json& t = report["totals"];
  fmt::print("reading: {}\n", reading.describe());
  fmt::print("vectors: {} layers, {} contour loops, {} hatch segments; {:.1f} mm of contours, "
             "{:.1f} mm of hatches, {:.1f} mm of jumps; scan time {:.1f} s\n",
             scanned.layers.size(), loops, segments, t["contour_mm"].get<double>(),
             t["hatch_mm"].get<double>(), t["jump_mm"].get<double>(), t["scan_s"].get<double>());
  if (!scanned.layers.empty())
    fmt::print("exposure: E = P / (v·h·t) held at {:.4g} J/mm³ (hatches, {} W at {} mm/s, h {} mm, "
               "t {} mm); hatch speed {:.0f}–{:.0f} mm/s\n",
               scanned.layers[0].hatch.reference_j_mm3, s.hatch.power_w, s.hatch.speed_mm_s,
               s.hatch_spacing_mm, s.reference_thickness_mm, v_lo > v_hi ? 0.0 : v_lo, v_hi);
  if (outside)
    fmt::print("warning: {} layers outside {}'s thickness range [{}, {}] mm\n", outside, profile.name,
               profile.layers.min_thickness_mm, profile.layers.max_thickness_mm);
  const nlohmann::json& un = report["unreached"];
  if (!un.empty()) {
    fmt::print("{} layers cannot get the reference E within the laser's limits:\n", un.size());
    for (const nlohmann::json& u : un)
      fmt::print("  layer {:>5}  z {:.4f}  t {:.4f} mm  hatch E {:.4g}  contour E {:.4g} J/mm³\n",
                 u["index"].get<std::size_t>(), u["z_top"].get<double>(),
                 u["thickness_mm"].get<double>(), u["hatch_energy_j_mm3"].get<double>(),
                 u["contour_energy_j_mm3"].get<double>());
  }
  if (t["thin_pieces"].get<std::size_t>() || t["lost_pieces"].get<std::size_t>())
    fmt::print("thin pieces (narrower than the {} mm spot): {} kept as a centre pass, {} too small "
               "for any pass (listed per layer in {})\n",
               s.spot_mm, t["thin_pieces"].get<std::size_t>(), t["lost_pieces"].get<std::size_t>(),
               exposure);
  fmt::print("wrote {} and {}{}\n", o.output, exposure,
             o.svg_dir.empty() ? "" : fmt::format(", drawings in {}", o.svg_dir));
  return 0;
}

}  // namespace

CLOUDRP_COMMAND(vectors, 65, "Scan vectors for a laser machine: contours, hatches, constant energy",
                [](CLI::App& sub) -> cloudrp::app::Runner {
                  auto o = std::make_shared<VectorsOptions>();
                  sub.add_option("job", o->job, "the job, a CLI file")->required()->check(CLI::ExistingFile);
                  sub.add_option("--profile", o->profile, "machine profile with a scan: section")
                      ->required()
                      ->check(CLI::ExistingFile);
                  sub.add_option("-o,--output", o->output, "the scanned job, a CLI file")->required();
                  sub.add_flag("--binary", o->binary, "write binary CLI (default ASCII)");
                  sub.add_option("--svg", o->svg_dir, "draw every layer and the per-layer charts here");
                  sub.add_option("--exposure", o->exposure,
                                 "the exposure sidecar (default OUT.exposure.json)");
                  sub.add_option("--date", o->date, "$$DATE as ddmmyy (reproducible output)");
                  sub.add_flag("--json", o->json, "print one JSON object");
                  return [o] { return run_vectors(*o); };
                });

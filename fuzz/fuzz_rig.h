// fuzz_rig.h — what the machine-side fuzz targets share: a scratch directory of their own
// (on /dev/shm when there is one, so the stores' fsyncs cost nothing), the simulated
// machine's profile without a file, and valid layer payloads made from a few numbers.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "config/machine_profile.h"
#include "drivers/protocol/layer_payload.h"

namespace cloudrp::fuzzing {

// DIR/cloudrp-fuzz-PID-TAG, emptied: one per process and target, so parallel jobs
// (-jobs=N) never share one. Removed when the process exits normally.
inline std::filesystem::path scratch_dir(const std::string& tag) {
  static std::filesystem::path made;  // one per target binary
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code e;
      if (!made.empty()) std::filesystem::remove_all(made, e);
    });
    return true;
  }();
  (void)cleanup;
  std::error_code ec;
  const std::filesystem::path base =
      std::filesystem::is_directory("/dev/shm", ec) && ::access("/dev/shm", W_OK) == 0
          ? std::filesystem::path("/dev/shm")
          : std::filesystem::temp_directory_path();
  const auto dir = base / ("cloudrp-fuzz-" + std::to_string(::getpid()) + "-" + tag);
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir, ec);
  if (ec) std::abort();
  made = dir;
  return dir;
}

// config/profiles/sim-variable.yaml: 0.02..1.0 mm in 1 µm steps, 250 x 250 x 300 mm.
inline const config::MachineProfile& sim_variable() {
  static const config::MachineProfile p = config::parse_profile(
      "name: sim-variable\n"
      "connection: tcp://127.0.0.1:1502\n"
      "layers:\n  variable: true\n  min_thickness: 0.02\n  max_thickness: 1.0\n  step: 0.001\n"
      "build_envelope: [250, 250, 300]\n",
      "fuzz:sim-variable");
  return p;
}

// A square of side 2·half_mm centred at (100, 100) mm, z_top = (layer + 1) · thickness_um,
// `extra` more vertices on its edge: a payload the machine accepts as layer `layer`.
inline std::vector<std::uint16_t> layer_words(std::uint32_t layer, std::uint32_t thickness_um,
                                              std::uint32_t half_um, std::uint32_t extra) {
  protocol::LayerPayload p;
  p.thickness_nm = thickness_um * 1000;
  p.z_top_nm = static_cast<std::int32_t>((layer + 1) * thickness_um * 1000);
  const std::int32_t c = 100'000'000, h = static_cast<std::int32_t>(half_um * 1000);
  std::vector<protocol::Vertex> loop{{c - h, c - h}, {c + h, c - h}, {c + h, c + h}};
  for (std::uint32_t i = 0; i < extra; ++i)
    loop.push_back({c + h - static_cast<std::int32_t>((i + 1) * 2 * static_cast<std::int64_t>(h) / (extra + 1)), c + h});
  loop.push_back({c - h, c + h});
  p.loops.push_back(std::move(loop));
  return protocol::encode_payload(p);
}

}  // namespace cloudrp::fuzzing

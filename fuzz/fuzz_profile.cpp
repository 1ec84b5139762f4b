// fuzz_profile — machine profile YAML from memory (config::parse_profile).
// Property: any input either parses into a profile that satisfies the documented
// invariants or throws ConfigError; nothing else escapes, nothing crashes.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "config/machine_profile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto p = cloudrp::config::parse_profile(text, "fuzz.yaml");
    const auto& L = p.layers;
    if (p.name.empty() || !(L.min_thickness_mm > 0) || L.max_thickness_mm < L.min_thickness_mm ||
        (!L.variable && L.max_thickness_mm != L.min_thickness_mm) || L.step_mm < 0)
      std::abort();
    for (double e : p.build_envelope_mm)
      if (!(e > 0) || e > 2000) std::abort();
    if (!cloudrp::protocol::parse_machine_uri(p.connection)) std::abort();
  } catch (const cloudrp::config::ConfigError&) {
  }
  return 0;
}

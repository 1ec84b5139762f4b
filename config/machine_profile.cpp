#include "config/machine_profile.h"

#include "core/units.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

namespace cloudrp::config {
namespace {

constexpr double kMaxEnvelopeMm = 2000.0;   // int32 nm on the wire reaches 2147 mm
constexpr double kMaxThicknessMm = 10.0;    // no RP machine lays down a thicker layer
constexpr double kMaxLayerSeconds = 3600.0; // an hour of overhead per layer is a typo
constexpr double kMaxRateSeconds = 10.0;    // s per mm² or per mm: 10 is already absurdly slow

// One validation context: the file name and helpers that throw naming the key.
struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw ConfigError(file, key, problem);
  }

  static std::string show(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a mapping";
    return "nothing";
  }

  void only_keys(const YAML::Node& map, const std::string& prefix,
                 std::initializer_list<const char*> known) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(prefix.empty() ? "(top level)" : prefix, "keys must be plain names");
      const std::string key = kv.first.Scalar();
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      bool ok = false;
      std::string list;
      for (const char* k : known) {
        ok = ok || key == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!ok) fail(path, fmt::format("unknown key (known: {})", list));
      if (!seen.insert(key).second) fail(path, "given twice");
    }
  }

  YAML::Node need(const YAML::Node& map, const char* key, const std::string& path) const {
    YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) fail(path, "missing (required)");
    return n;
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, fmt::format("must be a number, got {}", show(n)));
    double v = 0;
    if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      fail(path, fmt::format("must be a number, got {}", show(n)));
    return v;
  }

  int integer(const YAML::Node& n, const std::string& path, int lo, int hi) const {
    if (!n.IsScalar()) fail(path, fmt::format("must be an integer, got {}", show(n)));
    long long v = 0;
    if (!YAML::convert<long long>::decode(n, v))
      fail(path, fmt::format("must be an integer, got {}", show(n)));
    if (v < lo || v > hi) fail(path, fmt::format("must be in {}..{}, got {}", lo, hi, v));
    return static_cast<int>(v);
  }

  bool boolean(const YAML::Node& n, const std::string& path) const {
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
      fail(path, fmt::format("must be true or false, got {}", show(n)));
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, fmt::format("must be a string, got {}", show(n)));
    return n.Scalar();
  }

  // One of two words: false for the first, true for the second.
  bool either(const YAML::Node& n, const std::string& path, const char* first,
              const char* second) const {
    const std::string v = text(n, path);
    if (v != first && v != second)
      fail(path, fmt::format("must be {} or {}, got '{}'", first, second, v));
    return v == second;
  }

  // A length in mm that the registers can carry exactly: whole micrometres.
  double micrometres(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    const double um = v * 1000.0;
    if (std::fabs(um - std::round(um)) > 1e-6)
      fail(path, fmt::format("{} mm is not a whole number of micrometres", n.Scalar()));
    return std::round(um) / 1000.0;
  }
};

void read_layers(const Reader& r, const YAML::Node& n, LayerLimits& out) {
  if (!n.IsMap()) r.fail("layers", fmt::format("must be a mapping, got {}", Reader::show(n)));
  r.only_keys(n, "layers", {"variable", "min_thickness", "max_thickness", "step"});
  out.variable = r.boolean(r.need(n, "variable", "layers.variable"), "layers.variable");
  const YAML::Node mn = r.need(n, "min_thickness", "layers.min_thickness");
  const YAML::Node mx = r.need(n, "max_thickness", "layers.max_thickness");
  out.min_thickness_mm = r.micrometres(mn, "layers.min_thickness");
  out.max_thickness_mm = r.micrometres(mx, "layers.max_thickness");
  if (out.min_thickness_mm <= 0 || out.min_thickness_mm > kMaxThicknessMm)
    r.fail("layers.min_thickness",
           fmt::format("must be in (0, {}] mm, got {}", kMaxThicknessMm, mn.Scalar()));
  if (out.max_thickness_mm <= 0 || out.max_thickness_mm > kMaxThicknessMm)
    r.fail("layers.max_thickness",
           fmt::format("must be in (0, {}] mm, got {}", kMaxThicknessMm, mx.Scalar()));
  if (out.max_thickness_mm < out.min_thickness_mm)
    r.fail("layers.max_thickness", fmt::format("{} is below min_thickness {}", mx.Scalar(),
                                               mn.Scalar()));
  if (!out.variable && out.max_thickness_mm != out.min_thickness_mm)
    r.fail("layers.max_thickness",
           fmt::format("a fixed-thickness machine (variable: false) needs max_thickness == "
                       "min_thickness, got {} and {}", mx.Scalar(), mn.Scalar()));
  out.step_mm = 0.0;
  if (const YAML::Node st = n["step"]; st.IsDefined() && !st.IsNull()) {
    out.step_mm = r.micrometres(st, "layers.step");
    if (out.step_mm < 0) r.fail("layers.step", fmt::format("must be >= 0 mm, got {}", st.Scalar()));
    if (out.variable && out.step_mm > 0) {
      const double span_um = std::round((out.max_thickness_mm - out.min_thickness_mm) * 1000.0);
      const double step_um = std::round(out.step_mm * 1000.0);
      if (span_um > 0 && !units::on_step(span_um, step_um))  // whole µm: exact
        r.fail("layers.step",
               fmt::format("{} mm does not divide max_thickness - min_thickness = {} mm",
                           st.Scalar(), span_um / 1000.0));
      if (step_um > span_um && span_um > 0)
        r.fail("layers.step", fmt::format("{} mm is larger than the thickness range {} mm",
                                          st.Scalar(), span_um / 1000.0));
    }
    if (!out.variable && out.step_mm != 0.0)
      r.fail("layers.step", fmt::format("a fixed-thickness machine takes no step (or 0), got {}",
                                        st.Scalar()));
  }
}

void read_envelope(const Reader& r, const YAML::Node& n, std::array<double, 3>& out) {
  if (!n.IsSequence() || n.size() != 3)
    r.fail("build_envelope",
           fmt::format("must be a list of 3 lengths [x, y, z] in mm, got {}",
                       n.IsSequence() ? fmt::format("{} items", n.size()) : Reader::show(n)));
  static const char* axes[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string path = fmt::format("build_envelope[{}] ({})", i, axes[i]);
    out[i] = r.micrometres(n[i], path);
    if (out[i] <= 0 || out[i] > kMaxEnvelopeMm)
      r.fail(path, fmt::format("must be in (0, {}] mm, got {}", kMaxEnvelopeMm, n[i].Scalar()));
  }
}

// A figure in (lo, hi] (or [lo, hi] when closed_lo).
double ranged(const Reader& r, const YAML::Node& n, const std::string& path, double lo,
              bool closed_lo, double hi, const char* unit) {
  const double v = r.number(n, path);
  if ((closed_lo ? v < lo : v <= lo) || v > hi)
    r.fail(path, fmt::format("must be in {}{}, {}] {}, got {}", closed_lo ? "[" : "(", lo, hi,
                             unit, n.Scalar()));
  return v;
}

void read_timing(const Reader& r, const YAML::Node& n, MachineTiming& out) {
  if (!n.IsMap()) r.fail("timing", fmt::format("must be a mapping, got {}", Reader::show(n)));
  r.only_keys(n, "timing", {"layer_s", "area_s_per_mm2", "contour_s_per_mm"});
  out.layer_s = ranged(r, r.need(n, "layer_s", "timing.layer_s"), "timing.layer_s", 0.0, false,
                       kMaxLayerSeconds, "s");
  if (const YAML::Node a = n["area_s_per_mm2"]; a.IsDefined() && !a.IsNull())
    out.area_s_per_mm2 = ranged(r, a, "timing.area_s_per_mm2", 0.0, true, kMaxRateSeconds, "s/mm²");
  if (const YAML::Node c = n["contour_s_per_mm"]; c.IsDefined() && !c.IsNull())
    out.contour_s_per_mm = ranged(r, c, "timing.contour_s_per_mm", 0.0, true, kMaxRateSeconds, "s/mm");
}

BeamExposure read_beam(const Reader& r, const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) r.fail(path, fmt::format("must be a mapping {{power, speed}}, got {}", Reader::show(n)));
  r.only_keys(n, path, {"power", "speed"});
  BeamExposure b;
  b.power_w = ranged(r, r.need(n, "power", path + ".power"), path + ".power", 0, false, 1e5, "W");
  b.speed_mm_s =
      ranged(r, r.need(n, "speed", path + ".speed"), path + ".speed", 0, false, 1e5, "mm/s");
  return b;
}

void read_scan(const Reader& r, const YAML::Node& n, ScanSettings& s, bool& in_send) {
  if (!n.IsMap()) r.fail("scan", fmt::format("must be a mapping, got {}", Reader::show(n)));
  r.only_keys(n, "scan", {"spot", "hatch_spacing", "reference_thickness", "hatch", "contour",
                          "laser", "contours", "contour_spacing", "hatch_contour_gap",
                          "start_angle", "rotation", "strategy", "stripe_width", "jump_speed",
                          "adjust", "in_send"});
  auto given = [&](const char* key) { return n[key].IsDefined() && !n[key].IsNull(); };
  s.spot_mm = ranged(r, r.need(n, "spot", "scan.spot"), "scan.spot", 0, false, 5, "mm");
  s.hatch_spacing_mm = ranged(r, r.need(n, "hatch_spacing", "scan.hatch_spacing"),
                              "scan.hatch_spacing", 0, false, 5, "mm");
  s.reference_thickness_mm =
      ranged(r, r.need(n, "reference_thickness", "scan.reference_thickness"),
             "scan.reference_thickness", 0, false, kMaxThicknessMm, "mm");
  s.hatch = read_beam(r, r.need(n, "hatch", "scan.hatch"), "scan.hatch");
  s.contour = given("contour") ? read_beam(r, n["contour"], "scan.contour") : s.hatch;

  const YAML::Node laser = r.need(n, "laser", "scan.laser");
  if (!laser.IsMap()) r.fail("scan.laser", fmt::format("must be a mapping, got {}", Reader::show(laser)));
  r.only_keys(laser, "scan.laser", {"min_power", "max_power", "min_speed", "max_speed"});
  auto limit = [&](const char* key, const char* unit) {
    const std::string path = std::string("scan.laser.") + key;
    return ranged(r, r.need(laser, key, path), path, 0, false, 1e5, unit);
  };
  s.min_power_w = limit("min_power", "W");
  s.max_power_w = limit("max_power", "W");
  s.min_speed_mm_s = limit("min_speed", "mm/s");
  s.max_speed_mm_s = limit("max_speed", "mm/s");
  if (s.max_power_w < s.min_power_w)
    r.fail("scan.laser.max_power", fmt::format("{} W is below min_power {} W", s.max_power_w, s.min_power_w));
  if (s.max_speed_mm_s < s.min_speed_mm_s)
    r.fail("scan.laser.max_speed",
           fmt::format("{} mm/s is below min_speed {} mm/s", s.max_speed_mm_s, s.min_speed_mm_s));
  for (const auto& [key, b] : {std::pair<const char*, BeamExposure>{"scan.hatch", s.hatch},
                               std::pair<const char*, BeamExposure>{"scan.contour", s.contour}}) {
    if (b.power_w < s.min_power_w || b.power_w > s.max_power_w)
      r.fail(std::string(key) + ".power",
             fmt::format("{} W is outside the laser's [{}, {}] W", b.power_w, s.min_power_w, s.max_power_w));
    if (b.speed_mm_s < s.min_speed_mm_s || b.speed_mm_s > s.max_speed_mm_s)
      r.fail(std::string(key) + ".speed", fmt::format("{} mm/s is outside the laser's [{}, {}] mm/s",
                                                      b.speed_mm_s, s.min_speed_mm_s, s.max_speed_mm_s));
  }

  s.contour_passes = given("contours") ? r.integer(n["contours"], "scan.contours", 1, 20) : 1;
  s.contour_spacing_mm = given("contour_spacing")
                             ? ranged(r, n["contour_spacing"], "scan.contour_spacing", 0, false, 5, "mm")
                             : s.spot_mm;
  s.hatch_contour_gap_mm =
      given("hatch_contour_gap")
          ? ranged(r, n["hatch_contour_gap"], "scan.hatch_contour_gap", 0, true, 5, "mm")
          : 0.0;
  s.start_angle_deg =
      given("start_angle") ? ranged(r, n["start_angle"], "scan.start_angle", -360, true, 360, "degrees")
                           : 0.0;
  if (given("rotation")) {
    s.rotation_deg = r.number(n["rotation"], "scan.rotation");
    if (s.rotation_deg < 0 || s.rotation_deg >= 180)
      r.fail("scan.rotation", fmt::format("must be in [0, 180) degrees, got {}", n["rotation"].Scalar()));
  } else {
    s.rotation_deg = 67.0;
  }
  s.strategy = given("strategy") && r.either(n["strategy"], "scan.strategy", "meander", "stripes")
                   ? HatchStrategy::stripes
                   : HatchStrategy::meander;
  if (s.strategy == HatchStrategy::stripes) {
    s.stripe_width_mm = ranged(r, r.need(n, "stripe_width", "scan.stripe_width"),
                               "scan.stripe_width", 0, false, 1000, "mm");
  } else if (given("stripe_width")) {
    r.fail("scan.stripe_width", "applies to strategy: stripes only");
  }
  s.jump_speed_mm_s =
      given("jump_speed") ? ranged(r, n["jump_speed"], "scan.jump_speed", 0, false, 1e5, "mm/s") : 5000.0;
  s.adjust = given("adjust") && r.either(n["adjust"], "scan.adjust", "speed", "power")
                 ? ExposureAdjust::power
                 : ExposureAdjust::speed;
  in_send = given("in_send") && r.boolean(n["in_send"], "scan.in_send");
}

}  // namespace

std::uint32_t to_um(double mm) { return static_cast<std::uint32_t>(units::mm_to_um(mm)); }

MachineProfile parse_profile(std::string_view yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source, "",
                      fmt::format("line {}, column {}: YAML syntax error: {}", e.mark.line + 1,
                                  e.mark.column + 1, e.msg));
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", fmt::format("YAML error: {}", e.msg));
  }
  const Reader r{source};
  if (!root.IsMap())
    throw ConfigError(source, "", fmt::format("expected a mapping of profile keys, got {}",
                                              Reader::show(root)));
  MachineProfile p;
  p.source = source;
  try {
    r.only_keys(root, "", {"name", "connection", "timeouts", "layers", "build_envelope", "timing",
                         "scan"});
    p.name = r.text(r.need(root, "name", "name"), "name");
    if (p.name.empty() || p.name.size() > 64)
      r.fail("name", fmt::format("must be 1..64 characters, got {}", p.name.size()));
    for (unsigned char c : p.name)
      if (c < 0x20 || c == 0x7f) r.fail("name", "contains control characters");

    p.connection = r.text(r.need(root, "connection", "connection"), "connection");
    std::string why;
    auto uri = protocol::parse_machine_uri(p.connection, &why);
    if (!uri) r.fail("connection", fmt::format("'{}': {}", p.connection, why));
    p.uri = *uri;

    if (const YAML::Node t = root["timeouts"]; t.IsDefined() && !t.IsNull()) {
      if (!t.IsMap()) r.fail("timeouts", fmt::format("must be a mapping, got {}", Reader::show(t)));
      r.only_keys(t, "timeouts", {"response_ms", "retries"});
      if (t["response_ms"].IsDefined())
        p.timeouts.response_ms = r.integer(t["response_ms"], "timeouts.response_ms", 1, 600000);
      if (t["retries"].IsDefined())
        p.timeouts.retries = r.integer(t["retries"], "timeouts.retries", 0, 100);
    }
    read_layers(r, r.need(root, "layers", "layers"), p.layers);
    read_envelope(r, r.need(root, "build_envelope", "build_envelope"), p.build_envelope_mm);
    if (const YAML::Node t = root["timing"]; t.IsDefined() && !t.IsNull()) {
      MachineTiming timing;
      read_timing(r, t, timing);
      p.timing = timing;
    }
    if (const YAML::Node sc = root["scan"]; sc.IsDefined() && !sc.IsNull()) {
      ScanSettings scan;
      read_scan(r, sc, scan, p.scan_in_send);
      p.scan = scan;
    }
  } catch (const YAML::Exception& e) {  // any conversion we did not foresee
    throw ConfigError(source, "", fmt::format("YAML error: {}", e.msg));
  }
  return p;
}

MachineProfile load_profile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), "", "cannot open profile");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path.string(), "", "cannot read profile");
  return parse_profile(ss.str(), path.string());
}

}  // namespace cloudrp::config

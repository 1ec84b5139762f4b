// cloudrp probe — read a machine's identity and state through the project's driver.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/command_registry.h"
#include "drivers/machine_client.h"

namespace cloudrp::app {
namespace {

struct ProbeOptions {
  std::string uri;
  bool json = false;
  int timeout_ms = 1000;
  int retries = 2;
};

std::string capability_names(std::uint16_t c) {
  namespace cap = protocol::cap;
  std::string s;
  auto add = [&](std::uint16_t bit, const char* name) {
    if (c & bit) s += (s.empty() ? "" : " ") + std::string(name);
  };
  add(cap::variable_thickness, "variable-thickness");
  add(cap::job_protocol, "job-protocol");
  add(cap::pause_resume, "pause-resume");
  add(cap::persistent, "persistent");
  add(cap::fault_injection, "fault-injection");
  add(cap::simulated, "simulated");
  return s.empty() ? "none" : s;
}

// Register 44 as one word for JSON.
const char* pause_word(protocol::PauseCause c) {
  switch (c) {
    case protocol::PauseCause::none: return "none";
    case protocol::PauseCause::command: return "command";
    case protocol::PauseCause::panel: return "panel";
    case protocol::PauseCause::restart: return "restart";
    case protocol::PauseCause::fault_cleared: return "fault_cleared";
    case protocol::PauseCause::interrupted: return "interrupted";
  }
  return "unknown";
}

int run_probe(const ProbeOptions& o) {
  auto link = drivers::open_link(o.uri, {o.timeout_ms, o.retries});
  drivers::MachineClient m(*link);
  const drivers::MachineIdentity id = m.identify();
  const drivers::MachineStatus st = m.status();
  if (o.json) {
    nlohmann::json j;
    j["uri"] = link->describe();
    j["identity"] = {{"magic", id.magic},
                     {"version", fmt::format("{}.{}", id.version >> 8, id.version & 0xFF)},
                     {"capabilities", id.capabilities},
                     {"variable", id.variable()},
                     {"min_thickness_um", id.min_thickness_um},
                     {"max_thickness_um", id.max_thickness_um},
                     {"step_um", id.step_um},
                     {"envelope_um", id.envelope_um}};
    nlohmann::json s = {{"state", std::string(protocol::to_string(st.state))},
                        {"layers_completed", st.layers_completed},
                        {"error_code", static_cast<int>(st.error)},
                        {"error", std::string(protocol::to_string(st.error))},
                        {"job_id", fmt::format("{:016x}", st.job_id)},
                        // the machine never shows the token (protocol 1.2), only this
                        {"owner_fingerprint", st.job_id ? nlohmann::json(fmt::format("{:08x}", st.owner_fingerprint))
                                                        : nlohmann::json()},
                        {"layer_count", st.layer_count},
                        {"queue_depth", st.queue_depth},
                        {"queue_capacity", st.queue_capacity}};
    s["last_committed"] = st.has_committed ? nlohmann::json(st.last_committed) : nlohmann::json();
    s["last_crc"] = fmt::format("{:08x}", st.last_crc);
    s["building"] = st.is_building ? nlohmann::json(st.building) : nlohmann::json();
    // protocol 1.1: why the job is paused ("none" when it is not); null from a 1.0 machine
    s["pause_cause"] = st.pause_cause ? nlohmann::json(pause_word(*st.pause_cause)) : nlohmann::json();
    j["status"] = s;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::string out;
  auto row = [&](const char* k, const std::string& v) { out += fmt::format("{:<13}{}\n", k, v); };
  row("machine", link->describe());
  row("protocol", fmt::format("{}.{} (magic 0x{:04x})", id.version >> 8, id.version & 0xFF, id.magic));
  row("capabilities", fmt::format("0x{:04x} {}", id.capabilities, capability_names(id.capabilities)));
  row("thickness", id.variable()
                       ? fmt::format("{:.3f} .. {:.3f} mm, step {}", id.min_thickness_mm(),
                                     id.max_thickness_mm(),
                                     id.step_um ? fmt::format("{:.3f} mm", id.step_mm()) : "any")
                       : fmt::format("{:.3f} mm (fixed)", id.min_thickness_mm()));
  row("envelope", fmt::format("{:g} x {:g} x {:g} mm", id.envelope_mm(0), id.envelope_mm(1),
                              id.envelope_mm(2)));
  row("state", st.state == protocol::MachineState::paused && st.pause_cause
                   ? fmt::format("paused ({})", protocol::to_string(*st.pause_cause))
                   : std::string(protocol::to_string(st.state)));
  row("completed", fmt::format("{} layers", st.layers_completed));
  row("error", fmt::format("{} ({})", static_cast<int>(st.error), protocol::to_string(st.error)));
  if (st.job_id != 0) {
    row("job", fmt::format("{:016x}, {} layers, held by a controller (owner fingerprint {:08x})",
                           st.job_id, st.layer_count, st.owner_fingerprint));
    row("committed", st.has_committed ? fmt::format("up to layer {} (crc {:08x})", st.last_committed,
                                                    st.last_crc)
                                      : "none");
    row("queue", fmt::format("{} of {}", st.queue_depth, st.queue_capacity));
  }
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace

CLOUDRP_COMMAND(probe, 81, "Read a machine's identity and state (tcp://, rtu://, serial://)",
                [](CLI::App& sub) -> Runner {
                  auto o = std::make_shared<ProbeOptions>();
                  sub.add_option("uri", o->uri, "Machine URI")->required();
                  sub.add_flag("--json", o->json, "One JSON object instead of a table");
                  sub.add_option("--timeout-ms", o->timeout_ms, "Response timeout, ms")
                      ->check(CLI::Range(1, 600000))->capture_default_str();
                  sub.add_option("--retries", o->retries, "Resends per request")
                      ->check(CLI::Range(0, 100))->capture_default_str();
                  return [o] { return run_probe(*o); };
                });

}  // namespace cloudrp::app

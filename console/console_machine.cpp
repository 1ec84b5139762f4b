#include "console/console_machine.h"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "drivers/in_process_link.h"
#include "machine/spec_from_profile.h"
#include "sim/sim_machine.h"

namespace cloudrp::console {
namespace fs = std::filesystem;

ConsoleMachine::ConsoleMachine(const fs::path& profile, const std::string& where,
                               const fs::path& state_dir, int sim_layer_ms)
    : profile_path_(profile.string()),
      profile_(config::load_profile(profile)),
      spec_(machine::spec_from_profile(profile_)),
      uri_(where == "profile" ? profile_.connection : where),
      state_dir_(state_dir) {
  if (uri_ == kInproc) {
    sim::SimOptions so;
    so.state_dir = sim_dir();
    so.layer_time_ms = sim_layer_ms;
    sim_ = std::make_unique<sim::SimMachine>(profile_, so);
  } else {
    std::string why;
    if (!protocol::parse_machine_uri(uri_, &why))
      throw std::invalid_argument(fmt::format("{}: bad machine URI '{}': {}", profile_path_, uri_, why));
  }
}

ConsoleMachine::~ConsoleMachine() = default;

fs::path ConsoleMachine::sim_dir() const { return state_dir_ / "machines" / profile_.name; }

std::unique_ptr<drivers::Link> ConsoleMachine::open_link() {
  if (sim_) return drivers::open_in_process_link(*sim_, profile_.name);
  return drivers::open_link(uri_, {profile_.timeouts.response_ms, profile_.timeouts.retries});
}

std::vector<fs::path> profile_files(const fs::path& arg) {
  std::vector<fs::path> out;
  if (fs::is_directory(arg)) {
    for (const auto& e : fs::directory_iterator(arg)) {
      const auto ext = e.path().extension();
      if (e.is_regular_file() && (ext == ".yaml" || ext == ".yml")) out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    if (out.empty()) throw std::invalid_argument(fmt::format("{}: no machine profiles (*.yaml) in it", arg.string()));
  } else if (fs::is_regular_file(arg)) {
    out.push_back(arg);
  } else {
    throw std::invalid_argument(fmt::format("{}: neither a machine profile nor a directory of them", arg.string()));
  }
  return out;
}

}  // namespace cloudrp::console

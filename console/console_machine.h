// console_machine.h — one machine the console drives: its profile, and how to reach it.
//
// Input: a machine profile (config/machine_profile.h) and where the machine is: "inproc"
// (the default: an embedded simulated machine, sim/sim_machine.h, for the profile, its
// state kept in STATE/machines/ID so that it survives a restart of the console the way a
// real machine survives a restart of its controller) or a machine URI
// (drivers/protocol/machine_uri.h; "profile": the profile's own connection). The id is the
// profile's machine name. open_link() gives a new Link each time (drivers/open_link.h, or
// the in-process link onto the embedded machine). Errors: ConfigError (profile), LinkError
// (bad URI), std::runtime_error (the embedded machine's state directory).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "config/machine_profile.h"
#include "drivers/link.h"
#include "machine/machine_spec.h"

namespace cloudrp::sim {
class SimMachine;
}

namespace cloudrp::console {

inline constexpr const char* kInproc = "inproc";

class ConsoleMachine {
 public:
  // sim_layer_ms: the embedded machine's scaled build time per layer.
  ConsoleMachine(const std::filesystem::path& profile, const std::string& where,
                 const std::filesystem::path& state_dir, int sim_layer_ms);
  ~ConsoleMachine();

  const std::string& id() const { return profile_.name; }
  const std::string& uri() const { return uri_; }   // "inproc" or the URI
  const std::string& profile_path() const { return profile_path_; }
  const config::MachineProfile& profile() const { return profile_; }
  const machine::MachineSpec& spec() const { return spec_; }
  bool embedded() const { return sim_ != nullptr; }
  std::filesystem::path sim_dir() const;   // the embedded machine's state directory

  std::unique_ptr<drivers::Link> open_link();

 private:
  std::string profile_path_;
  config::MachineProfile profile_;
  machine::MachineSpec spec_;
  std::string uri_;
  std::filesystem::path state_dir_;
  std::unique_ptr<sim::SimMachine> sim_;
};

// The profiles a --machines argument names: a YAML file, or every *.yaml / *.yml in a
// directory (sorted). std::invalid_argument when it names neither.
std::vector<std::filesystem::path> profile_files(const std::filesystem::path& arg);

}  // namespace cloudrp::console

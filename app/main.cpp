// cloudrp — one executable, many subcommands (see command_registry.h).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "app/command_registry.h"

namespace cloudrp::app {

std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}

bool register_command(std::string name, int order, std::string help, Setup setup) {
  command_registry().push_back({std::move(name), order, std::move(help), std::move(setup)});
  return true;
}

}  // namespace cloudrp::app

int main(int argc, char** argv) {
  using namespace cloudrp::app;
  CLI::App app{"cloudrp — slice point clouds directly into variable-thickness layers and "
               "build them on an RP machine"};
  app.require_subcommand(1);
  // A usage error is one line on stderr (then exit 2), like every other error here.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("cloudrp: ") + e.what() + " (--help lists the options)\n";
  });
  app.set_version_flag("--version", "cloudrp 0.1.0");

  auto entries = command_registry();
  std::sort(entries.begin(), entries.end(),
            [](const CommandEntry& a, const CommandEntry& b) { return a.order < b.order; });
  std::map<CLI::App*, std::pair<std::string, Runner>> runners;
  for (auto& e : entries) {
    CLI::App* sub = app.add_subcommand(e.name, e.help);
    runners[sub] = {e.name, e.setup(*sub)};
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  for (auto& [sub, named] : runners) {
    if (!sub->parsed()) continue;
    try {
      return named.second();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cloudrp %s: %s\n", named.first.c_str(), e.what());
      return 1;
    }
  }
  return 2;
}

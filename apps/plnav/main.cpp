#include <algorithm>
#include <exception>
#include <iostream>
#include <string>

#include "command.hpp"

namespace plnav::cli {

namespace {
std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}
}  // namespace

bool register_command(Command cmd) {
  registry().push_back(std::move(cmd));
  return true;
}

const std::vector<Command>& commands() {
  return registry();
}

}  // namespace plnav::cli

int main(int argc, char** argv) {
  CLI::App app{
      "plnav: pseudolite-augmented navigation (GNSS/PL least squares, IMU factor graph, "
      "simulation and evaluation)"};
  app.set_version_flag("--version", std::string("plnav ") + PLNAV_VERSION);
  app.require_subcommand(1);
  std::vector<plnav::cli::Command> cmds = plnav::cli::commands();
  std::sort(cmds.begin(), cmds.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& c : cmds)
    c.setup(*app.add_subcommand(c.name, c.description));
  // No command or an unknown first word: CLI11 alone says only "A subcommand is required".
  // Name the word and list the commands (options before the command are only --help and
  // --version, which start with '-').
  const bool known =
      argc > 1 && (argv[1][0] == '-' ||
                   std::any_of(cmds.begin(), cmds.end(),
                               [&](const plnav::cli::Command& c) { return c.name == argv[1]; }));
  if (!known) {
    std::cerr << "plnav: "
              << (argc > 1 ? "unknown command '" + std::string(argv[1]) + "'"
                           : std::string("a command is required"))
              << "; the commands are:\n";
    for (const auto& c : cmds)
      std::cerr << "  " << c.name << std::string(c.name.size() < 10 ? 10 - c.name.size() : 1, ' ')
                << c.description << "\n";
    std::cerr << "(plnav <command> --help for its options)\n";
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    const std::string sub =
        app.get_subcommands().empty() ? "" : app.get_subcommands()[0]->get_name();
    std::cerr << "plnav " << sub << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// lcnp: the command-line face of LCNP Studio. Each subcommand lives in cmd_<name>.cpp.
#include "app/lcnp/cli.h"
#include "core/util/error.h"

#include <cstring>
#include <iostream>

using namespace lcnp;

static void printTopHelp() {
  std::cout << "lcnp — LCNP Studio command line (Local Control around a Nominal Path)\n\n"
               "usage: lcnp <command> [args] [--json]\n\ncommands:\n";
  for (const auto& [name, cmd] : cli::commands()) std::cout << "  " << name << std::string(16 - std::min<size_t>(15, name.size()), ' ') << cmd.summary << "\n";
  std::cout << "\nEvery command has --help. Exit codes: 0 success, 1 the task failed (run, car), 2 bad input,\n"
               "3 a rig fault stopped a run, 4 an internal error, 130 interrupted (bench).\n";
}

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    printTopHelp();
    return argc < 2 ? 2 : 0;
  }
  auto it = cli::commands().find(argv[1]);
  if (it == cli::commands().end()) {
    std::cerr << "lcnp: unknown command '" << argv[1] << "' (see lcnp --help)\n";
    return 2;
  }
  const cli::Command& cmd = it->second;
  for (int i = 2; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::cout << cmd.usage << "\n";
      return 0;
    }
  try {
    cli::Args args = cli::parse(cmd, argc, argv, 2);
    return cmd.run(args);
  } catch (const InputError& e) {
    std::cerr << "lcnp " << cmd.name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lcnp " << cmd.name << ": error: " << e.what() << "\n";
    return 4;  // not the task failing (1): something went wrong inside
  }
}

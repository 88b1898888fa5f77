#pragma once
// The `lcnp` command line: subcommands register themselves (one file each, cmd_<name>.cpp), so the
// dispatcher, --help and the tests all read one list.
#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lcnp::cli {

/// Parsed arguments: positionals in order, --flags with their values ("" for switches).
struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::vector<std::string>> flags;  // a flag may take several values (--action X Y DX DY)

  bool has(const std::string& f) const { return flags.count(f) != 0; }
  /// The flag's single value, or `def` when absent. Throws InputError when it has no value.
  std::string str(const std::string& f, const std::string& def = "") const;
  std::optional<std::string> opt(const std::string& f) const;
  double num(const std::string& f, double def) const;
  long integer(const std::string& f, long def) const;
  /// The flag's values as numbers; exactly `count` of them or InputError.
  std::vector<double> nums(const std::string& f, size_t count) const;
  bool json() const { return has("--json"); }
};

/// How many values each flag of a command takes (0 = switch); unknown flags are an error.
using FlagArity = std::map<std::string, int>;

struct Command {
  std::string name;
  std::string summary;  // one line for `lcnp --help`
  std::string usage;    // the full --help text
  FlagArity flags;
  std::function<int(const Args&)> run;  // returns the exit code
};

/// Registers a command at static-initialisation time.
struct Register {
  explicit Register(Command c);
};
const std::map<std::string, Command>& commands();

/// Parses argv[first..] against a command's flags. Throws InputError on an unknown flag or a
/// missing value.
Args parse(const Command& cmd, int argc, char** argv, int first);

/// The single SCENE positional (a path or a library name); InputError otherwise.
const std::string& sceneArgument(const Args& a);

/// "128x128x60" → {nx, ny, nt}; InputError naming --grid when malformed or too large.
std::array<int, 3> parseGridFlag(const std::string& s);

/// Prints one JSON object (with --json) on stdout, pretty with two-space indent.
void printJson(const nlohmann::json& j);

} // namespace lcnp::cli

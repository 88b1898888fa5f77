#include "app/lcnp/cli.h"
#include "core/cspace/grid.h"
#include "core/util/error.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace lcnp::cli {

static std::map<std::string, Command>& registry() {
  static std::map<std::string, Command> r;
  return r;
}

Register::Register(Command c) { registry()[c.name] = std::move(c); }
const std::map<std::string, Command>& commands() { return registry(); }

std::optional<std::string> Args::opt(const std::string& f) const {
  auto it = flags.find(f);
  if (it == flags.end()) return std::nullopt;
  if (it->second.empty()) throw InputError("", "", f + " needs a value");
  return it->second.front();
}

std::string Args::str(const std::string& f, const std::string& def) const {
  auto v = opt(f);
  return v ? *v : def;
}

static double toNumber(const std::string& flag, const std::string& s) {
  try {
    size_t used = 0;
    double v = std::stod(s, &used);
    if (used != s.size() || !std::isfinite(v)) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw InputError("", "", flag + " expects a number, got '" + s + "'");
  }
}

double Args::num(const std::string& f, double def) const {
  auto v = opt(f);
  return v ? toNumber(f, *v) : def;
}

long Args::integer(const std::string& f, long def) const {
  auto v = opt(f);
  if (!v) return def;
  double d = toNumber(f, *v);
  if (d != std::floor(d)) throw InputError("", "", f + " expects a whole number, got '" + *v + "'");
  return long(d);
}

std::vector<double> Args::nums(const std::string& f, size_t count) const {
  auto it = flags.find(f);
  if (it == flags.end()) return {};
  if (it->second.size() != count)
    throw InputError("", "", f + " expects " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (const std::string& s : it->second) out.push_back(toNumber(f, s));
  return out;
}

Args parse(const Command& cmd, int argc, char** argv, int first) {
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    // A lone "-5" style value is a positional number, not a flag.
    bool looksNumeric = s.size() > 1 && s[0] == '-' && (std::isdigit((unsigned char)s[1]) || s[1] == '.');
    if (s.rfind("--", 0) == 0 || (s.size() > 1 && s[0] == '-' && !looksNumeric)) {
      std::string name = s, inlineValue;
      bool hasInline = false;
      if (auto eq = s.find('='); eq != std::string::npos) {
        name = s.substr(0, eq);
        inlineValue = s.substr(eq + 1);
        hasInline = true;
      }
      auto it = cmd.flags.find(name);
      if (it == cmd.flags.end())
        throw InputError("", "", "unknown option " + name + " for 'lcnp " + cmd.name + "' (see lcnp " + cmd.name + " --help)");
      std::vector<std::string>& vals = a.flags[name];
      if (hasInline) {
        vals.push_back(inlineValue);
        continue;
      }
      for (int n = 0; n < it->second; ++n) {
        if (i + 1 >= argc) throw InputError("", "", name + " needs " + std::to_string(it->second) + " value(s)");
        vals.push_back(argv[++i]);
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

const std::string& sceneArgument(const Args& a) {
  if (a.positional.size() != 1)
    throw InputError("", "", "expects one SCENE (a path or a library name such as peg-in-hole), got " +
                                 std::to_string(a.positional.size()) + " arguments");
  return a.positional[0];
}

std::array<int, 3> parseGridFlag(const std::string& s) {
  constexpr int kMaxGridXY = 4096, kMaxGridT = 3600;
  const std::string bad = "--grid expects NXxNYxNT with positive whole numbers (e.g. 128x128x60), got '" + s + "'";
  std::array<int, 3> v{};
  size_t pos = 0;
  for (int n = 0; n < 3; ++n) {
    size_t end = pos;
    while (end < s.size() && std::isdigit((unsigned char)s[end])) ++end;
    if (end == pos || end - pos > 6) throw InputError("", "", bad);
    v[n] = std::stoi(s.substr(pos, end - pos));
    if (v[n] <= 0) throw InputError("", "", bad);
    pos = end;
    if (n < 2) {
      if (pos >= s.size() || (s[pos] != 'x' && s[pos] != 'X')) throw InputError("", "", bad);
      ++pos;
    }
  }
  if (pos != s.size()) throw InputError("", "", bad);
  if (v[0] > kMaxGridXY || v[1] > kMaxGridXY || v[2] > kMaxGridT || gridSizeProblem(v[0], v[1], v[2]))
    throw InputError("", "", "--grid " + s + " is too large (at most " + std::to_string(kMaxGridXY) + " per side, " +
                                 std::to_string(kMaxGridT) + " slices, 64 Mi cells)");
  return v;
}

void printJson(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

} // namespace lcnp::cli

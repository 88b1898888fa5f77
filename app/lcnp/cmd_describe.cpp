// lcnp describe: the Session's command table (core/session/command.h), as the describe command
// answers it to every face: name, domain, lane, arguments and help.
#include "app/lcnp/cli.h"
#include "core/session/session.h"

#include <cstdio>

using namespace lcnp;
using nlohmann::json;

namespace {

int run(const cli::Args& a) {
  Session s;
  const json table = s.execute({{"cmd", "describe"}});
  if (a.json()) {
    cli::printJson(table);
    return 0;
  }
  for (const json& c : table["commands"]) {
    std::string args;
    for (const json& g : c["args"]) {
      const std::string n = g["name"].get<std::string>() + ": " + g["type"].get<std::string>();
      args += " " + (g["required"].get<bool>() ? n : "[" + n + "]");
    }
    std::printf("%-18s %-5s %-9s%s\n    %s\n", c["name"].get<std::string>().c_str(), c["domain"].get<std::string>().c_str(),
                c["lane"].get<std::string>().c_str(), args.c_str(), c["help"].get<std::string>().c_str());
  }
  return 0;
}

cli::Register reg({"describe", "list the Session's commands (the CLI, studio script, web and WebSocket run these)",
                   "usage: lcnp describe [--json]\n\n"
                   "Lists every Session command once: its name, domain (push, car or any), lane (immediate: runs at\n"
                   "once; queued: on the session's worker; long: on the worker and may take long), its arguments\n"
                   "(name: type, [optional]) and what it does. The web's POST /api/sessions/ID/command and the\n"
                   "WebSocket take these as {\"cmd\": NAME, ...}; GET /api/commands serves the same table.",
                   {{"--json", 0}},
                   run});

} // namespace

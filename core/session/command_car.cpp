// The car commands (§4.3, docs/car.md): plan and track the car scene.
#include "core/session/command.h"
#include "core/session/session_state.h"

namespace lcnp {

void addCarCommands(std::vector<CommandSpec>& out) {
  out.push_back({"car_run", CommandDomain::Car, CommandLane::Long,
                 {{"paths", ArgType::Bool, false, "include the paths' poses in the answer"},
                  {"params", ArgType::Params, false, "parameters to set first ({name: value}, all or none)"}},
                 "plans the car scene by backchaining and tracks the plan under noise (car_* parameters)",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   if (c.contains("params")) s.setParams(c["params"]);
                   nlohmann::json r = carRunToJson(s.doRunCar(), c.value("paths", false));
                   r["ok"] = true;
                   return r;
                 }});
}

} // namespace lcnp

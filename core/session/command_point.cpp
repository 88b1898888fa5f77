// The point-robot commands (§1.2, core/point/point_domain.h): run LCNP, the plain map and the
// behaviours on the chapter-1 scene from one seed.
#include "core/session/command.h"
#include "core/session/session_state.h"

namespace lcnp {

void addPointCommands(std::vector<CommandSpec>& out) {
  out.push_back({"point_run", CommandDomain::Point, CommandLane::Long,
                 {{"seed", ArgType::Integer, false, "the runs' seed (default: the seed parameter)", 0, 2147483647},
                  {"budget", ArgType::Integer, false, "actions before a run counts as failed (default 60)", 1, 100000},
                  {"trails", ArgType::Bool, false, "include the trails and the contexts read in the answer"}},
                 "runs LCNP, the plain map and the behaviours (Figs. 1-8, 1-9) on the point scene from one seed",
                 [](Session& s, const nlohmann::json& c) -> nlohmann::json {
                   const uint64_t seed = uint64_t(c.value("seed", s.st_->params.integer("seed")));
                   const auto runs = s.doRunPoint(seed, c.value("budget", PointRunOptions{}.max_steps));
                   nlohmann::json r = {{"ok", true}, {"seed", seed}, {"scene", s.st_->point_scene_name}};
                   for (const auto& [m, run] : runs) r[pointMethodName(m)] = toJson(run, c.value("trails", false));
                   return r;
                 }});
}

} // namespace lcnp

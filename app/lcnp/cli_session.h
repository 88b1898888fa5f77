#pragma once
// CLI helpers for the commands that drive a Session (plan, run).
#include "core/session/session.h"

#include <nlohmann/json.hpp>
#include <string>

namespace lcnp::cli {

/// Sets a Session parameter from a flag; an error names the flag rather than the parameter's JSON path.
void setParamFromFlag(Session& s, const std::string& flag, const std::string& name, const nlohmann::json& v);

} // namespace lcnp::cli

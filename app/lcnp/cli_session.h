#pragma once
// CLI helpers for the commands that drive a Session (plan, run).
#include "app/lcnp/cli.h"
#include "core/session/session.h"

#include <nlohmann/json.hpp>
#include <string>

namespace lcnp::cli {

/// Sets a Session parameter from a flag; an error names the flag rather than the parameter's JSON path.
void setParamFromFlag(Session& s, const std::string& flag, const std::string& name, const nlohmann::json& v);
/// When `flag` is given, sets the integer parameter `name` from it (else the parameter keeps its value).
void setIntParamIfGiven(Session& s, const Args& a, const std::string& flag, const std::string& name);
/// The value of `--params JSON` parsed as an object (null when the flag is absent); errors name the flag.
nlohmann::json paramsFlag(const Args& a);
/// Applies `--params JSON` to the Session, all or none.
void applyParamsFlag(Session& s, const Args& a);

} // namespace lcnp::cli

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
/// Applies `--profile NAME` (core/session/profiles.h) when given; call before the other parameter flags.
void applyProfileFlag(Session& s, const Args& a);
/// `--profile NAME` checked ("default" when absent); the error names the flag and the known profiles.
std::string profileFlag(const Args& a);
/// {"profile": name, "profile_changes": {…}} of the Session, for JSON answers.
nlohmann::json profileFields(const Session& s);
/// "profile thesis" or "profile thesis + {"seed":2}", for text output.
std::string profileLine(const Session& s);

} // namespace lcnp::cli

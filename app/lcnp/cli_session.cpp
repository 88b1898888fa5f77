#include "app/lcnp/cli_session.h"
#include "core/util/error.h"
#include "core/scene/json_read.h"

namespace lcnp::cli {

void setParamFromFlag(Session& s, const std::string& flag, const std::string& name, const nlohmann::json& v) {
  try {
    s.setParam(name, v);
  } catch (const InputError& e) {
    throw InputError("", "", flag + ": " + e.reason);
  }
}

void setIntParamIfGiven(Session& s, const Args& a, const std::string& flag, const std::string& name) {
  if (a.has(flag)) setParamFromFlag(s, flag, name, a.integer(flag, s.params().integer(name)));
}

nlohmann::json paramsFlag(const Args& a) {
  auto p = a.opt("--params");
  if (!p) return nullptr;
  nlohmann::json j;
  try {
    j = jsonread::parseText(*p, "");
  } catch (const InputError& e) {
    throw InputError("", "", "--params expects a JSON object: " + formatInputError("", e.json_path, e.reason));
  }
  if (!j.is_object()) throw InputError("", "", "--params expects a JSON object");
  return j;
}

void applyParamsFlag(Session& s, const Args& a) {
  nlohmann::json j = paramsFlag(a);
  if (j.is_null()) return;
  try {
    s.setParams(j);
  } catch (const InputError& e) {
    throw InputError("", "", "--params: at " + e.json_path + ": " + e.reason);
  }
}

std::string profileFlag(const Args& a) {
  const std::string name = a.str("--profile", kDefaultProfile);
  if (!findProfile(name)) throw InputError("", "", "--profile: unknown profile '" + name + "' (profiles: " + profileNames() + ")");
  return name;
}

void applyProfileFlag(Session& s, const Args& a) {
  if (a.has("--profile")) s.setProfile(profileFlag(a));
}

nlohmann::json profileFields(const Session& s) {
  auto snap = s.snapshot();
  return {{"profile", snap->profile}, {"profile_changes", snap->profile_changes}};
}

std::string profileLine(const Session& s) {
  auto snap = s.snapshot();
  std::string l = "profile " + snap->profile;
  if (!snap->profile_changes.empty()) l += " + " + snap->profile_changes.dump();
  return l;
}

} // namespace lcnp::cli

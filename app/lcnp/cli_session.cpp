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

} // namespace lcnp::cli

#include "app/lcnp/cli_session.h"
#include "core/util/error.h"

namespace lcnp::cli {

void setParamFromFlag(Session& s, const std::string& flag, const std::string& name, const nlohmann::json& v) {
  try {
    s.setParam(name, v);
  } catch (const InputError& e) {
    throw InputError("", "", flag + ": " + e.reason);
  }
}

} // namespace lcnp::cli

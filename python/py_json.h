#pragma once
// JSON (nlohmann) ↔ Python objects: dicts, lists, str, int, float, bool, None. The Session, the
// snapshots and the results speak JSON, so Python gets plain dicts and lists.
#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace lcnp::py {

pybind11::object toPython(const nlohmann::json& j);
/// Throws InputError("", where, reason) for a value with no JSON form (a set, an object, NaN keys…).
nlohmann::json fromPython(pybind11::handle h, const std::string& where = "");

} // namespace lcnp::py

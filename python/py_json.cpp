#include "python/py_json.h"
#include "core/util/error.h"

namespace lcnp::py {

namespace pyb = pybind11;
using nlohmann::json;

pyb::object toPython(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return pyb::none();
    case json::value_t::boolean: return pyb::bool_(j.get<bool>());
    case json::value_t::number_integer: return pyb::int_(j.get<int64_t>());
    case json::value_t::number_unsigned: return pyb::int_(j.get<uint64_t>());
    case json::value_t::number_float: return pyb::float_(j.get<double>());
    case json::value_t::string: return pyb::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      pyb::list l(j.size());
      for (size_t i = 0; i < j.size(); ++i) l[i] = toPython(j[i]);
      return std::move(l);
    }
    case json::value_t::object: {
      pyb::dict d;
      for (const auto& [k, v] : j.items()) d[pyb::str(k)] = toPython(v);
      return std::move(d);
    }
    default: return pyb::none();  // binary and discarded values never come out of the engine
  }
}

json fromPython(pyb::handle h, const std::string& where) {
  if (h.is_none()) return nullptr;
  if (pyb::isinstance<pyb::bool_>(h)) return h.cast<bool>();
  if (pyb::isinstance<pyb::int_>(h)) return h.cast<int64_t>();
  if (pyb::isinstance<pyb::float_>(h)) return h.cast<double>();
  if (pyb::isinstance<pyb::str>(h)) return h.cast<std::string>();
  if (pyb::isinstance<pyb::dict>(h)) {
    json o = json::object();
    for (auto [k, v] : h.cast<pyb::dict>()) {
      if (!pyb::isinstance<pyb::str>(k)) throw InputError("", where, "dict keys must be strings");
      const std::string key = k.cast<std::string>();
      o[key] = fromPython(v, where + "/" + key);
    }
    return o;
  }
  if (pyb::isinstance<pyb::list>(h) || pyb::isinstance<pyb::tuple>(h)) {
    json a = json::array();
    size_t i = 0;
    for (pyb::handle v : h) a.push_back(fromPython(v, where + "/" + std::to_string(i++)));
    return a;
  }
  // NumPy scalars and other numbers
  if (pyb::hasattr(h, "__index__")) return h.attr("__index__")().cast<int64_t>();
  if (pyb::hasattr(h, "__float__")) return h.attr("__float__")().cast<double>();
  throw InputError("", where, std::string("cannot pass a ") + pyb::str(h.get_type().attr("__name__")).cast<std::string>() +
                                  " as JSON (use dict, list, str, int, float, bool or None)");
}

} // namespace lcnp::py

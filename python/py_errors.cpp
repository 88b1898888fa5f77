#include "python/py_errors.h"
#include "core/cspace/cspace.h"
#include "core/util/error.h"

namespace lcnp::py {

namespace pyb = pybind11;

void registerErrors(pyb::module_& m) {
  static pyb::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() = "Bad input: .file, .json_path and .reason say where and why (str() has all three).";
  static pyb::exception<Cancelled> cancelled(m, "Cancelled", PyExc_RuntimeError);
  cancelled.doc() = "The work was cancelled (Session.cancel(), or Ctrl-C during a long call).";
  pyb::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      pyb::object err = pyb::reinterpret_borrow<pyb::object>(input_error)(e.what());  // an instance
      err.attr("file") = e.file;
      err.attr("json_path") = e.json_path;
      err.attr("reason") = e.reason;
      PyErr_SetObject(input_error.ptr(), err.ptr());
    } catch (const Cancelled& e) {
      PyErr_SetString(cancelled.ptr(), e.what());
    }
  });
}

} // namespace lcnp::py

#pragma once
// Errors and long calls. InputError arrives in Python as lcnp.InputError (a ValueError) with the
// attributes file, json_path and reason; lcnp::Cancelled as lcnp.Cancelled. Long calls run with the
// GIL released and stop on Ctrl-C (KeyboardInterrupt) by cancelling the work.
#include <pybind11/pybind11.h>

#include <chrono>
#include <functional>
#include <future>

namespace lcnp::py {

void registerErrors(pybind11::module_& m);

/// Runs f on a helper thread with the GIL released, waking every 50 ms to check for signals; on
/// KeyboardInterrupt (or any signal handler raising) calls cancel(), waits for f and re-raises.
template <class F>
auto longCall(F f, const std::function<void()>& cancel) -> decltype(f()) {
  auto fut = std::async(std::launch::async, std::move(f));
  bool interrupted = false;
  {
    pybind11::gil_scoped_release nogil;
    while (fut.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      pybind11::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        break;
      }
    }
    if (interrupted) {
      if (cancel) cancel();
      fut.wait();
    }
  }
  if (interrupted) {
    try {
      fut.get();
    } catch (...) {
      // the work's own end (Cancelled) gives way to the KeyboardInterrupt already set
    }
    throw pybind11::error_already_set();
  }
  return fut.get();
}

} // namespace lcnp::py

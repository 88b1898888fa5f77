#pragma once
// Shared by the libFuzzer targets: the contract every reader of outside input keeps is "return a
// value or throw InputError"; anything else (another exception, a crash, a sanitizer report) is a
// finding. `mustHold` turns a broken property into a crash libFuzzer records.
#include "core/util/error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

namespace lcnp::fuzz {

inline std::string text(const uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::abort();
}

inline void mustHold(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

/// Runs f; InputError is the expected refusal, any other exception is a finding.
template <class F>
bool onlyInputError(F&& f) {
  try {
    f();
    return true;
  } catch (const InputError&) {
    return false;
  } catch (const std::exception& e) {
    finding(std::string("threw ") + typeid(e).name() + ": " + e.what());
  } catch (...) {
    finding("threw a non-std exception");
  }
}

} // namespace lcnp::fuzz

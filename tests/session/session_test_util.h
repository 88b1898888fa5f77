#pragma once
// Shared by the Session's tests: small quick settings and a bounded wait.
#include <nlohmann/json.hpp>

#include <chrono>
#include <functional>
#include <thread>

namespace sessiontest {

// A coarse grid, one push length: builds and plans in milliseconds.
inline const nlohmann::json kQuick = {{"grid_nx", 64}, {"grid_ny", 64}, {"grid_nt", 36}, {"push_levels", 1}, {"k", 2}, {"l", 3}};

// Polls f every 5 ms for at most ms milliseconds; its last answer.
inline bool waitFor(const std::function<bool()>& f, int ms) {
  for (int i = 0; i < ms / 5; ++i) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return f();
}

} // namespace sessiontest

#pragma once
#include <chrono>

namespace groove::detail {
inline double now() {  // wall seconds, for the integrator's time statistics
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace groove::detail

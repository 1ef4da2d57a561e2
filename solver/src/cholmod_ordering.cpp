#include "cholmod_ordering.hpp"

namespace groove::detail {

std::mutex& orderingMutex() {
  static std::mutex m;
  return m;
}

}  // namespace groove::detail

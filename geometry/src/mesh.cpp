#include "groove/geometry/mesh.hpp"

namespace groove::group {

int numberOf(const std::string& name) {
  for (const Number& n : numbers)
    if (name == n.name) return n.tag;
  return 0;
}

std::string nameOf(int dim, int tag) {
  for (const Number& n : numbers)
    if (n.dim == dim && n.tag == tag) return n.name;
  return {};
}

}  // namespace groove::group

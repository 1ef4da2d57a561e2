#include "hash.hpp"

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <vector>

#include "groove/core/parameter.hpp"

namespace groove::app {

void Fnv1a64::add(const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h_ ^= static_cast<unsigned char>(data[i]);
    h_ *= 1099511628211ull;
  }
}

std::string Fnv1a64::hex() const {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h_);
  return buf;
}

std::string fnv1a64(const std::string& text) {
  Fnv1a64 h;
  h.add(text.data(), text.size());
  return h.hex();
}

std::string fileHash(const std::string& path, const std::string& parameter) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ParameterError(parameter, "parameter '" + parameter + "' = '" + path + "': cannot read it");
  Fnv1a64 h;
  std::vector<char> buf(1 << 20);
  while (f) {
    f.read(buf.data(), std::streamsize(buf.size()));
    h.add(buf.data(), std::size_t(f.gcount()));
  }
  return h.hex();
}

}  // namespace groove::app

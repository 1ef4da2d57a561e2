#pragma once
// FNV-1a (64 bit): the run cache's key of the resolved inputs, and the identity of
// a mesh file (its bytes), so that a cached run is never taken for another's.
#include <cstddef>
#include <cstdint>
#include <string>

namespace groove::app {

class Fnv1a64 {
 public:
  void add(const char* data, std::size_t n);
  std::string hex() const;  ///< 16 hex digits

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

std::string fnv1a64(const std::string& text);

/// The FNV-1a hash of a file's bytes; throws ParameterError(parameter) when it cannot be read.
std::string fileHash(const std::string& path, const std::string& parameter);

}  // namespace groove::app

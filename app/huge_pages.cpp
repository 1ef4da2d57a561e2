#include "huge_pages.hpp"

#include <cstdlib>
#include <string>

namespace groove::app {
namespace {
constexpr const char* kTunable = "glibc.malloc.hugetlb";

std::string tunables() {
  const char* t = std::getenv("GLIBC_TUNABLES");
  return t ? t : "";
}
}  // namespace

bool askForHugePages() {
  const std::string old = tunables();
  if (old.find(kTunable) != std::string::npos) return false;
  const std::string mine = std::string(kTunable) + "=1";
  setenv("GLIBC_TUNABLES", (old.empty() ? mine : old + ":" + mine).c_str(), 1);
  return true;
}

bool hugePagesAsked() { return tunables().find(std::string(kTunable) + "=1") != std::string::npos; }

}  // namespace groove::app

#include "log.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <ctime>

namespace groove::app {

namespace {
std::atomic<Verbosity> level{Verbosity::Normal};

void vlog(const char* fmt, va_list args) {
  // One write per line, so that lines of concurrent runs do not interleave.
  char text[2048];
  std::vsnprintf(text, sizeof text, fmt, args);
  std::fprintf(stderr, "%s%s\n", logStamp().c_str(), text);
}
}  // namespace

void setVerbosity(Verbosity v) { level = v; }
bool quietLog() { return level == Verbosity::Quiet; }
bool verboseLog() { return level == Verbosity::Verbose; }

std::string logStamp() {
  static const bool tty = isatty(STDERR_FILENO) != 0;
  if (tty) return "";
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const long ms = long(std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm local{};
  localtime_r(&t, &local);
  char date[32], zone[8];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", &local);
  std::strftime(zone, sizeof zone, "%z", &local);  // +0200 -> +02:00 (ISO 8601 extended)
  const std::string z(zone);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s.%03ld%s:%s ", date, ms, z.substr(0, 3).c_str(), z.substr(3).c_str());
  return buf;
}

void logLine(const char* fmt, ...) {
  if (quietLog()) return;
  va_list args;
  va_start(args, fmt);
  vlog(fmt, args);
  va_end(args);
}

void logDetail(const char* fmt, ...) {
  if (!verboseLog()) return;
  va_list args;
  va_start(args, fmt);
  vlog(fmt, args);
  va_end(args);
}

}  // namespace groove::app

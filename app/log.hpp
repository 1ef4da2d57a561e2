#pragma once
// Log lines on stderr (stages, progress, warnings): -q keeps only errors and the
// final result, -v adds detail, for the whole process. When stderr is not a
// terminal (a log file, a pipe, a batch job) every line starts with an ISO-8601
// time stamp, so a long run's log says when it got where; a terminal gets none.
#include <string>

namespace groove::app {

enum class Verbosity { Quiet, Normal, Verbose };
void setVerbosity(Verbosity v);
bool quietLog();    ///< -q
bool verboseLog();  ///< -v

/// "2024-05-01T12:00:00.123+02:00 " when stderr is not a terminal, "" when it is.
std::string logStamp();
/// One stamped line on stderr (printf-style, the newline added), unless -q.
void logLine(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
/// The same, only with -v.
void logDetail(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace groove::app

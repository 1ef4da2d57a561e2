#pragma once
// StopSignals: while a guard lives, SIGINT and SIGTERM ask every run of the process
// to stop at its next checkpoint boundary, with a checkpoint, instead of killing it;
// a command then exits with 128 + the signal and the same command (or --resume)
// continues. Guards nest and may be taken from several threads (a sweep's and its
// concurrent runs'): the handlers go in with the first and come out with the last,
// and a signal stays recorded until then, so that no run of a job misses it.
namespace groove::app {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// The signal received since the outermost guard was taken (0: none).
  static int received();
};

}  // namespace groove::app

#pragma once
// The process's memory, for the implicit integrator's memory plan and the run's report.
namespace groove {

double residentMB();      ///< resident set size now (/proc/self/statm); 0 where unknown
double peakResidentMB();  ///< the process's peak resident set size so far (getrusage)
double availableMB();     ///< memory the system can still give (MemAvailable); 0 where unknown

}  // namespace groove

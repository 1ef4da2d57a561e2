#pragma once
// CHOLMOD's fill-reducing orderings call METIS, whose random-number generator is
// process-wide state: two runs ordering at once in one process interleave its draws,
// get other orderings and so other roundings (seen: the main job's design moved in its
// fifth digit between 1 and 2 threads; test SchurFactor.ConcurrentFactorizationsGive-
// TheSameDigits). Orderings are a few per run, so they take turns under this lock.
#include <mutex>

namespace groove::detail {

std::mutex& orderingMutex();

}  // namespace groove::detail

#pragma once
// Transparent huge pages for malloc, through glibc's tunable glibc.malloc.hugetlb
// (read only when a process starts: main() sets it and starts the process again).
// Every factorization of a fine mesh allocates its gigabytes afresh, and with 4 KiB
// pages the kernel spends seconds faulting them in: z-graded H/24, the first 150
// steps on one thread, 11.3 million page faults and 258 s against 154,000 and 174 s
// with huge pages (the same digits; peak resident 8,745 against 8,782 MB).

namespace groove::app {

/// Adds glibc.malloc.hugetlb=1 to GLIBC_TUNABLES unless the caller set that tunable
/// (=0 turns it off); true if it changed the environment.
bool askForHugePages();
/// Whether this process's malloc was started asking for huge pages.
bool hugePagesAsked();

}  // namespace groove::app

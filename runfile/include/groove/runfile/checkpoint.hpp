#pragma once
// The checkpoint file of a StateArchive (HDF5):
//   /parameters  attributes: the resolved inputs of the run (as in the run file)
//   /state       attributes: scalars and strings; datasets: arrays (flat, double)
// The file is written under a temporary name and renamed, so a reader (or a
// resume after SIGKILL) only ever sees a complete checkpoint. Every value is
// stored bit for bit.
#include <string>

#include "groove/core/state_archive.hpp"

namespace groove {

/// Atomic write (temporary name, then rename). Throws ParameterError("checkpoint", ...)
/// when the location is not writable.
void writeCheckpoint(const StateArchive& a, const std::string& path);
/// Throws ParameterError(parameter, ...) when path is not a groove checkpoint.
StateArchive readCheckpoint(const std::string& path, const std::string& parameter = "resume");

}  // namespace groove

#pragma once
// Checkpoints: the state fields and the time-loop counters in one HDF5 file, written through
// PETSc's HDF5 viewer. DMDA vectors are stored in natural (global grid) ordering, so a
// checkpoint written on N ranks loads on any other number of ranks.
//
// A checkpoint is written to "<name>.tmp" and renamed when complete.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granflow/grid/field.hpp"

namespace granflow {

struct CheckpointHeader {
  double time = 0.0;
  long long step = 0;
  double dt = 0.0;                       // the last step's Δt
  std::map<std::string, double> extras;  // solver-specific scalars (e.g. gate position)
};

// Collective. Writes the fields (by name) and header to `path`.
void writeCheckpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                     const std::vector<const Field*>& fields);

// Collective. Loads the named fields (which must exist in the file with matching sizes) and
// returns the header. Throws std::runtime_error naming the file and the problem.
// `extra_names` lists the header extras to read back.
CheckpointHeader readCheckpoint(const std::filesystem::path& path,
                                const std::vector<Field*>& fields,
                                const std::vector<std::string>& extra_names = {});

}  // namespace granflow

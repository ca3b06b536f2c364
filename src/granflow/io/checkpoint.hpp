#pragma once
// Checkpoints: the state fields and the time-loop counters in one HDF5 file, written through
// PETSc's HDF5 viewer. DMDA vectors are stored in natural (global grid) ordering, so a
// checkpoint written on N ranks loads on any other number of ranks.
//
// A checkpoint carries what it belongs to, so that a restart cannot silently mix runs:
//  - the list of its fields and, per field, a checksum of the values in natural order (the same
//    on any decomposition), checked when the field is read back; values that are not finite are
//    refused with their own message (a damaged file, not a diverging solver);
//  - string labels set by the driver (grid, solver type, run id, digests of the case settings),
//    returned on reading for the driver to compare.
// A checkpoint is written to "<name>.tmp" and renamed when complete.

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/grid/field.hpp"
#include "granflow/util/input_error.hpp"

namespace granflow {

// The labels a checkpoint may carry (CheckpointHeader::labels keys).
inline constexpr const char* kCheckpointLabels[] = {"grid", "solver", "run_id", "settings",
                                                    "case_name"};

struct CheckpointHeader {
  double time = 0.0;
  long long step = 0;
  double dt = 0.0;                            // the last step's Δt
  std::map<std::string, double> extras;       // solver-specific scalars (e.g. gate position)
  std::map<std::string, std::string> labels;  // what the checkpoint belongs to (see above)
};

// A checkpoint file that cannot be used: missing, damaged, or not this run's. Bad input (exit 2).
class CheckpointError : public InputError {
 public:
  using InputError::InputError;
};

// Collective. Order- and decomposition-independent 64-bit checksum of the owned values of
// `field`, each hashed with its natural (global) index. Sets `all_finite` to whether every
// value is finite (on every rank).
std::uint64_t fieldChecksum(const Field& field, bool& all_finite);

// Collective. Writes the fields (by name) and header to `path`. Throws std::runtime_error with
// one line of explanation (e.g. "no space left on device") and leaves no temporary file.
void writeCheckpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                     const std::vector<const Field*>& fields);

// Collective. Reads the labels and counters of a checkpoint without loading any field.
// `extra_names` lists the header extras to read back. Throws CheckpointError naming the file.
CheckpointHeader readCheckpointHeader(const std::filesystem::path& path, MPI_Comm comm,
                                      const std::vector<std::string>& extra_names = {});

// Collective. Loads the named fields, which must be exactly the checkpoint's field list, each
// with its checksum intact and finite values. Throws CheckpointError naming the file and the
// problem.
void readCheckpointFields(const std::filesystem::path& path, const std::vector<Field*>& fields);

// Both of the above.
CheckpointHeader readCheckpoint(const std::filesystem::path& path,
                                const std::vector<Field*>& fields,
                                const std::vector<std::string>& extra_names = {});

}  // namespace granflow

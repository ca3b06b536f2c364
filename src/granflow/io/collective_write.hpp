#pragma once
// Writes that only some ranks do (rank 0's monitors, manifest, profiles, the frame index; each
// rank's VTK piece) must fail on every rank together: a rank that throws alone leaves the others
// waiting in the next collective call for ever (a full disk on a 2-rank run). collectively()
// runs the local part on this rank, then all ranks agree, and if it failed anywhere every rank
// throws std::runtime_error with the first failing rank's message.

#include <mpi.h>

#include <functional>

namespace granflow {

// Collective (one reduction, and a broadcast when something failed).
void collectively(MPI_Comm comm, const std::function<void()>& local_work);

}  // namespace granflow

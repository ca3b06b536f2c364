#pragma once
// Pass/fail bookkeeping for the MPI test programs: a check counts as failed when it fails on any
// rank (so every rank agrees on the tally and the exit status); the ranks where it failed say so.

#include <mpi.h>
#include <petscsys.h>

#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include "granflow/util/petsc_error.hpp"

namespace granflow::test_support {

struct CheckTally {
  int passed = 0, failed = 0;
};

inline CheckTally& tally() {
  static CheckTally counts;
  return counts;
}

// Collective over comm.
inline void expectOnAllRanks(bool ok, const std::string& what, MPI_Comm comm) {
  int local_bad = ok ? 0 : 1, bad = 0, rank = 0;
  MPI_Allreduce(&local_bad, &bad, 1, MPI_INT, MPI_MAX, comm);
  MPI_Comm_rank(comm, &rank);
  if (bad) {
    ++tally().failed;
    if (!ok) std::fprintf(stderr, "rank %d: FAILED %s\n", rank, what.c_str());
  } else {
    ++tally().passed;
  }
}

// The whole main() of an MPI test program: PETSc up, `checks` run, "NAME on N rank(s): P passed,
// F failed" printed by rank 0, PETSc down; the exit status is non-zero on any failure or error.
inline int runChecks(int argc, char** argv, const char* name, const std::function<void()>& checks) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  usePetscExceptions();
  int status = 0;
  try {
    checks();
    int rank = 0, size = 1;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    MPI_Comm_size(PETSC_COMM_WORLD, &size);
    if (rank == 0)
      std::printf("%s on %d rank(s): %d passed, %d failed\n", name, size, tally().passed,
                  tally().failed);
    status = tally().failed == 0 ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", name, error.what());
    status = 1;
  }
  PetscFinalize();
  return status;
}

}  // namespace granflow::test_support

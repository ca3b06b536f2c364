#pragma once
// Pass/fail bookkeeping for the MPI test programs: a check counts as failed when it fails on any
// rank (so every rank agrees on the tally and the exit status); the ranks where it failed say so.

#include <mpi.h>

#include <cstdio>
#include <string>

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

}  // namespace granflow::test_support

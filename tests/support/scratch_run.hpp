#pragma once
// Options for a quiet run of a test program into a scratch folder (emptied first, removed by
// check_harness.hpp's runChecks at the end): TMP/gf_NAME_npRANKS_PID, unique to this process so
// that the 1-rank and 2-rank runs of one check may run at the same time.

#include <mpi.h>
#include <petscsys.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "granflow/sim/simulation.hpp"
#include "support/check_harness.hpp"

namespace granflow::test_support {

// Collective over comm.
inline RunOptions scratchRun(const std::string& name, MPI_Comm comm = PETSC_COMM_WORLD) {
  int size = 1;
  long id = static_cast<long>(getpid());
  MPI_Comm_size(comm, &size);
  MPI_Bcast(&id, 1, MPI_LONG, 0, comm);
  RunOptions options;
  options.output_folder = std::filesystem::temp_directory_path() /
                          ("gf_" + name + "_np" + std::to_string(size) + "_" + std::to_string(id));
  tally().scratch_folders.push_back(options.output_folder);
  options.force = true;
  options.echo_log = false;
  options.progress = false;
  return options;
}

// Runs sim from its initial state to its end time.
inline void runToEnd(Simulation& sim) {
  sim.initialise();
  while (!sim.finished()) sim.step();
  sim.finish();
}

}  // namespace granflow::test_support

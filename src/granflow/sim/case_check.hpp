#pragma once
// What can be checked of a case before any grid is allocated, by `granflow check` and at the
// start of every run: the fields the solver can write, the PETSc options of solver_options, and
// whether the run fits in this machine's memory. Each refusal is a CaseError naming the key.

#include <mpi.h>

#include <string>
#include <vector>

#include "granflow/case/case_config.hpp"

namespace granflow {

struct CaseEstimate {
  long long cells = 0;
  double bytes = 0;            // memory of the whole run (all ranks), estimated
  double available_bytes = 0;  // this machine's available memory (MemAvailable), 0 if unknown
};

// The memory a run of `config` on `ranks` ranks needs: per cell by solver and dimension, as
// measured (peak resident size of 40k- and 160k-cell runs, bench/README.md), plus a fixed part
// per rank (PETSc, MPI, the program).
double estimatedRunBytes(const CaseConfig& config, int ranks);

// The output field names the case's solver can write (without building the solver).
std::vector<std::string> solverOutputFields(const CaseConfig& config);

// Collective. Throws CaseError for an output field the solver does not produce
// (output.fields), PETSc options that PETSc refuses (solver_options.PREFIX), and a run that
// needs more memory than this machine has available (grid.cells). Applies solver_options to
// PETSc's options database (as a run does).
CaseEstimate checkCase(MPI_Comm comm, const CaseConfig& config);

// "1.5 GiB", "320 MiB".
std::string formatBytes(double bytes);

}  // namespace granflow

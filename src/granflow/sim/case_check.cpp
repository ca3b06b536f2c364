#include "granflow/sim/case_check.hpp"

#include <petscksp.h>
#include <petscsnes.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "granflow/case/case_parser.hpp"
#include "granflow/linear/multigrid_pc.hpp"
#include "granflow/solvers/coupled_mixture.hpp"
#include "granflow/solvers/kinematic_vof.hpp"
#include "granflow/solvers/richards.hpp"
#include "granflow/solvers/two_phase/two_phase_solver.hpp"
#include "granflow/util/input_error.hpp"
#include "granflow/util/petsc_error.hpp"
#include "granflow/util/petsc_options.hpp"
#include "granflow/util/text.hpp"

namespace granflow {
namespace {

// Peak resident bytes per cell, measured on 2-D runs of 40k and 160k cells (the slope between
// the two: bench/memory_per_cell.py, figures in bench/README.md), with a margin of a quarter for
// the larger ghost share of small blocks. 3-D (three face grids, wider stencils; measured 3224
// for mu(I)): half as much again.
double bytesPerCell(const CaseConfig& config) {
  double measured = 2100;  // two_phase, granular (newtonian: 1900)
  if (config.solver.type == SolverType::Advection) measured = 400;
  if (config.solver.type == SolverType::CoupledMixture) measured = 4600;
  if (config.solver.type == SolverType::Richards) measured = 1500;
  if (config.grid.dimension == 3) measured *= 1.5;
  return 1.25 * measured;
}

constexpr double kBytesPerRank = 60.0 * (1 << 20);  // measured: about 48 MiB at a few cells

double availableMemory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kilobytes = 0;
  std::string unit;
  while (meminfo >> key >> kilobytes >> unit)
    if (key == "MemAvailable:") return kilobytes * 1024.0;
  return 0.0;
}

// A PETSc message without our " in EXPRESSION at FILE:LINE" tail and, where it says something
// specific, without PETSc's generic text: "PETSc error 86: Unable to find requested KSP type x".
std::string petscReason(const PetscFailure& failure) {
  std::string text = failure.what();
  const auto tail = text.find(" in ");
  if (tail != std::string::npos) text.resize(tail);
  const auto generic = text.find(" (");
  const auto specific = text.find("): ", generic == std::string::npos ? 0 : generic);
  if (generic != std::string::npos && specific != std::string::npos)
    text.erase(generic, specific + 1 - generic);
  return text;
}

// PETSc's KSPCreate / SNESCreate on one rank, with the object type named for tryOptions below.
template <typename T>
struct Maker {
  using Object = T;
  PetscErrorCode (*create)(MPI_Comm, T*);
  PetscErrorCode make(T* object) const { return create(PETSC_COMM_SELF, object); }
};

// Sets a solver object of each prefix up from PETSc's options, as the run will: an unknown KSP,
// PC or SNES type is refused here, before anything is allocated, naming the case's
// solver_options entry or, for an option given on the command line, the option.
void checkSolverOptions(const CaseConfig& config) {
  registerMultigridPC();  // -<prefix>pc_type granflow_mg is known before a KSP reads it
  for (const std::string& prefix : solverOptionPrefixes()) {
    const std::string with_underscore = prefix + "_";
    // Creates a solver object with the prefix, reads the options into it, destroys it.
    const auto tryOptions = [&](auto create, auto set_prefix, auto from_options, auto destroy) {
      typename decltype(create)::Object object = nullptr;
      GF_PETSC(create.make(&object));
      PetscErrorCode code = set_prefix(object, with_underscore.c_str());
      if (code == 0) code = from_options(object);
      destroy(&object);
      GF_PETSC(code);
    };
    try {
      if (prefix == "richards")
        tryOptions(Maker<SNES>{SNESCreate}, SNESSetOptionsPrefix, SNESSetFromOptions, SNESDestroy);
      else
        tryOptions(Maker<KSP>{KSPCreate}, KSPSetOptionsPrefix, KSPSetFromOptions, KSPDestroy);
    } catch (const PetscFailure& failure) {
      const auto in_case = config.solver_options.find(prefix);
      if (in_case != config.solver_options.end())
        throw CaseError(
            config.source_path, config.lineOf("solver_options." + prefix),
            "solver_options." + prefix,
            "PETSc refuses the options \"" + in_case->second + "\": " + petscReason(failure));
      throw InputError("PETSc refuses the command line's -" + with_underscore +
                       "... options: " + petscReason(failure));
    }
  }
}

}  // namespace

std::string formatBytes(double bytes) {
  char text[32];
  if (bytes >= 1024.0 * 1024 * 1024)
    std::snprintf(text, sizeof text, "%.1f GiB", bytes / (1024.0 * 1024 * 1024));
  else
    std::snprintf(text, sizeof text, "%.0f MiB", bytes / (1024.0 * 1024));
  return text;
}

double estimatedRunBytes(const CaseConfig& config, int ranks) {
  double cells = 1;
  for (int a = 0; a < config.grid.dimension; ++a) cells *= config.grid.cells[a];
  return cells * bytesPerCell(config) + kBytesPerRank * ranks;
}

std::vector<std::string> solverOutputFields(const CaseConfig& config) {
  switch (config.solver.type) {
    case SolverType::Advection:
      return KinematicVofSolver::outputFieldsFor(config);
    case SolverType::TwoPhase:
      return TwoPhaseSolver::outputFieldsFor(config);
    case SolverType::CoupledMixture:
      return CoupledMixtureSolver::outputFieldsFor(config);
    case SolverType::Richards:
      return RichardsSolver::outputFieldsFor(config);
  }
  throw std::invalid_argument("unknown solver type '" + toString(config.solver.type) + "'");
}

CaseEstimate checkCase(MPI_Comm comm, const CaseConfig& config) {
  const auto available = solverOutputFields(config);
  for (const std::string& name : config.output.fields)
    if (std::find(available.begin(), available.end(), name) == available.end())
      throw CaseError(config.source_path, config.lineOf("output.fields"), "output.fields",
                      "field '" + name + "' is not produced by solver '" +
                          toString(config.solver.type) + "' (allowed: " + joinedNames(available) +
                          ")");
  applyCaseSolverOptions(config.solver_options);
  checkSolverOptions(config);

  int ranks = 1, rank = 0;
  MPI_Comm_size(comm, &ranks);
  MPI_Comm_rank(comm, &rank);
  CaseEstimate estimate;
  estimate.cells = 1;
  for (int a = 0; a < config.grid.dimension; ++a) estimate.cells *= config.grid.cells[a];
  estimate.bytes = estimatedRunBytes(config, ranks);
  // The ranks on this machine share its memory: compare their part with what it has free.
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
  int local_ranks = 1;
  MPI_Comm_size(node, &local_ranks);
  MPI_Comm_free(&node);
  estimate.available_bytes = availableMemory();
  const double here = estimate.bytes * local_ranks / ranks;
  if (estimate.available_bytes > 0 && here > estimate.available_bytes) {
    std::ostringstream problem;
    problem << estimate.cells << " cells need about " << formatBytes(here) << " of memory on this "
            << "machine (solver " << toString(config.solver.type) << ", " << config.grid.dimension
            << "-D), more than its " << formatBytes(estimate.available_bytes)
            << " available: use fewer cells or more machines";
    throw CaseError(config.source_path, config.lineOf("grid.cells"), "grid.cells", problem.str());
  }
  return estimate;
}

}  // namespace granflow

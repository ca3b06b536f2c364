// Richards benchmark (issue 6), Picard and Newton side by side, interleaved repetitions:
//   celia2  Celia et al. (1990) problem 2 at 1 mm cells (600 cells), to 95 ks
//   urea    the urea transient drainage (cases/urea_drainage_richards.yaml), 1 cm, 40 min
// Prints per run: wall s (solver loop, MPI_Wtime), steps (driver), substeps, rejected substeps,
// nonlinear and linear iterations, mass-balance ratio; then the median wall per (case, method).
// Usage: build/bench/bench_richards [-reps N] [-cases celia2,urea] [PETSc options]
// Targets from the issue: Celia 2 under 2 s, urea under 60 s serial.

#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "granflow/case/case_parser.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/solvers/richards.hpp"
#include "granflow/util/petsc_error.hpp"

using namespace granflow;

namespace {

CaseConfig benchCase(const std::string& name) {
  const std::string source = GRANFLOW_SOURCE_DIR;
  if (name == "celia2") {
    CaseConfig config = loadCase(source + "/cases/celia_problem2.yaml");
    config.grid.cells[1] = 600;
    config.grid.extent[0] = 0.001;
    config.richards.profiles.front().at[0] = 0.0005;
    config.output.field_interval = 0;
    return config;
  }
  CaseConfig config = loadCase(source + "/cases/urea_drainage_richards.yaml");
  config.output.field_interval = 0;
  return config;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  usePetscExceptions();
  try {
    PetscInt reps = 3;
    GF_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-reps", &reps, nullptr));
    char list[256] = "celia2,urea";
    GF_PETSC(PetscOptionsGetString(nullptr, nullptr, "-cases", list, sizeof list, nullptr));
    std::vector<std::string> cases;
    for (std::string text = list; !text.empty();) {
      const auto comma = text.find(',');
      cases.push_back(text.substr(0, comma));
      text = comma == std::string::npos ? "" : text.substr(comma + 1);
    }
    std::map<std::string, std::vector<double>> walls;
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank == 0)
      std::printf("%-7s %-7s %4s %9s %6s %8s %8s %9s %10s %16s\n", "case", "method", "rep",
                  "wall s", "steps", "substeps", "rejected", "nonlinear", "linear", "mass balance");
    for (PetscInt rep = 0; rep < reps; ++rep)
      for (const std::string& name : cases)
        for (const char* method : {"picard", "newton"}) {
          CaseConfig config = benchCase(name);
          config.richards.numerics.iteration = method;
          RunOptions options;
          options.output_folder =
              std::filesystem::temp_directory_path() / ("bench_richards_" + name + "_" + method);
          options.force = true;
          options.echo_log = false;
          options.progress = false;
          Simulation sim(PETSC_COMM_WORLD, config, options);
          sim.initialise();
          auto& solver = dynamic_cast<RichardsSolver&>(sim.solver());
          long long linear = 0;
          const double start = MPI_Wtime();
          while (!sim.finished()) {
            sim.step();
            linear += static_cast<long long>(solver.monitor("linear_iterations").value_or(0));
          }
          const double wall = MPI_Wtime() - start;
          sim.finish();
          walls[name + " " + method].push_back(wall);
          if (rank == 0)
            std::printf("%-7s %-7s %4d %9.3f %6lld %8lld %8lld %9lld %10lld %16.12f\n",
                        name.c_str(), method, static_cast<int>(rep), wall, sim.stepCount(),
                        solver.substepsTotal(), solver.rejectedTotal(),
                        solver.nonlinearIterationsTotal(), linear, solver.massBalanceRatio());
          if (rank == 0) std::filesystem::remove_all(options.output_folder);
        }
    if (rank == 0) {
      std::printf("\nmedian wall s\n");
      for (auto& [key, values] : walls) {
        std::sort(values.begin(), values.end());
        std::printf("  %-15s %8.3f  (%zu runs)\n", key.c_str(), values[values.size() / 2],
                    values.size());
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_richards: %s\n", error.what());
    PetscFinalize();
    return 1;
  }
  PetscFinalize();
  return 0;
}

// Richards benchmark (issue 6), Picard and Newton side by side, interleaved repetitions:
//   celia2  Celia et al. (1990) problem 2 at 1 mm cells (600 cells), to 95 ks
//   urea    the urea transient drainage (cases/urea_drainage_richards.yaml), 1 cm, 40 min
// Prints per run: wall s (solver loop, MPI_Wtime), steps (driver), substeps, rejected substeps,
// nonlinear and linear iterations, mass-balance ratio, and for celia2 the largest front error
// against the reference profiles (mm, h = -2/-5/-8 m at 17/50/95 ks); then the median wall per
// (case, method). Usage: build/bench/bench_richards [-reps N] [-cases celia2,urea] [-methods
// picard,newton]
//        [PETSc options]
// Targets from the issue: Celia 2 under 2 s, urea under 60 s serial.

#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

// Numerics overrides for exploring the Δt control and tolerances: -head_tolerance X,
// -residual_tolerance X, -iterations_low N, -iterations_high N, -dt_increase X, -max_dt X,
// -predictor BOOL, -form mixed|pressure_head|switching.
void applyOverrides(CaseConfig& config) {
  RichardsNumericsConfig& n = config.richards.numerics;
  PetscReal value = 0;
  PetscInt count = 0;
  PetscBool set = PETSC_FALSE;
  const auto real = [&](const char* name, double& target) {
    GF_PETSC(PetscOptionsGetReal(nullptr, nullptr, name, &value, &set));
    if (set) target = value;
  };
  const auto integer = [&](const char* name, int& target) {
    GF_PETSC(PetscOptionsGetInt(nullptr, nullptr, name, &count, &set));
    if (set) target = static_cast<int>(count);
  };
  real("-head_tolerance", n.head_tolerance);
  real("-residual_tolerance", n.residual_tolerance);
  real("-dt_increase", n.dt_increase);
  real("-max_dt", config.time.max_dt);
  integer("-iterations_low", n.iterations_low);
  integer("-iterations_high", n.iterations_high);
  char form[32] = "";
  GF_PETSC(PetscOptionsGetString(nullptr, nullptr, "-form", form, sizeof form, &set));
  if (set) n.form = valueNamed(kRichardsFormNames, form);
  PetscBool flag = PETSC_FALSE;
  GF_PETSC(PetscOptionsGetBool(nullptr, nullptr, "-predictor", &flag, &set));
  if (set) n.predictor = flag;
}

// Celia 2: the largest distance (m) between the simulated and reference fronts at h = -2, -5,
// -8 m over 17, 50, 95 ks (as tests/integration/richards_checks.cpp celia2).
double celia2FrontError(const Grid& grid, const std::map<double, std::vector<double>>& columns) {
  double worst = 0.0;
  for (const auto& [time, h] : columns) {
    std::ifstream in(std::string(GRANFLOW_SOURCE_DIR) +
                     "/tests/data/reference/richards/celia1990_p2_si_" +
                     std::to_string(static_cast<int>(time / 1000)) + "ks.csv");
    std::vector<std::pair<double, double>> reference;
    double depth = 0, value = 0;
    while (in >> depth >> value) reference.push_back({depth, value});
    std::sort(reference.begin(), reference.end());
    const double top = grid.origin(1) + grid.cells(1) * grid.spacing(1);
    std::vector<std::pair<double, double>> simulated{{0.0, -0.75}};
    for (int j = grid.cells(1) - 1; j >= 0; --j)
      simulated.push_back({top - grid.cellCentre(1, j), h[static_cast<std::size_t>(j)]});
    simulated.push_back({top - grid.origin(1), -10.0});
    for (double level : {-2.0, -5.0, -8.0})
      worst = std::max(
          worst, std::fabs(firstCrossing(simulated, level) - firstCrossing(reference, level)));
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  usePetscExceptions();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // one line per run, also into a file
  try {
    PetscInt reps = 3;
    GF_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-reps", &reps, nullptr));
    char list[256] = "celia2,urea";
    GF_PETSC(PetscOptionsGetString(nullptr, nullptr, "-cases", list, sizeof list, nullptr));
    char method_list[64] = "picard,newton";
    GF_PETSC(PetscOptionsGetString(nullptr, nullptr, "-methods", method_list, sizeof method_list,
                                   nullptr));
    const auto split = [](std::string text) {
      std::vector<std::string> items;
      while (!text.empty()) {
        const auto comma = text.find(',');
        items.push_back(text.substr(0, comma));
        text = comma == std::string::npos ? "" : text.substr(comma + 1);
      }
      return items;
    };
    const std::vector<std::string> cases = split(list), methods = split(method_list);
    std::map<std::string, std::vector<double>> walls;
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank == 0)
      std::printf("%-7s %-7s %4s %9s %6s %8s %8s %9s %10s %16s %9s\n", "case", "method", "rep",
                  "wall s", "steps", "substeps", "rejected", "nonlinear", "linear", "mass balance",
                  "front mm");
    for (PetscInt rep = 0; rep < reps; ++rep)
      for (const std::string& name : cases)
        for (const std::string& method : methods) {
          CaseConfig config = benchCase(name);
          config.richards.numerics.iteration = valueNamed(kRichardsIterationNames, method);
          applyOverrides(config);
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
          std::map<double, std::vector<double>> columns;  // celia2: h at the profile times
          const double start = MPI_Wtime();
          while (!sim.finished()) {
            sim.step();
            linear += static_cast<long long>(solver.monitor("linear_iterations").value_or(0));
            for (double t : config.output.profile_times)
              if (name == "celia2" && std::fabs(sim.time() - t) < 1e-6)
                columns[t] = solver.columnHeads({sim.grid().cellCentre(0, 0), 0.0});
          }
          const double wall = MPI_Wtime() - start;
          sim.finish();
          walls[name + " " + method].push_back(wall);
          if (rank == 0)
            std::printf("%-7s %-7s %4d %9.3f %6lld %8lld %8lld %9lld %10lld %16.12f %9.2f\n",
                        name.c_str(), method.c_str(), static_cast<int>(rep), wall, sim.stepCount(),
                        solver.substepsTotal(), solver.rejectedTotal(),
                        solver.nonlinearIterationsTotal(), linear, solver.massBalanceRatio(),
                        name == "celia2" ? 1000.0 * celia2FrontError(sim.grid(), columns) : NAN);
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

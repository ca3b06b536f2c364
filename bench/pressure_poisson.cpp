// Benchmark (not a test) of the pressure Poisson solve with a matrix that changes every step.
//
// 320 x 100 cells on a 1.6 x 0.5 m tank, open top, walls elsewhere; a 0.2 x 0.4 m water column
// (rho 1000) in air (rho 1) that moves one cell along x every step, beta = dt / rho_face
// (arithmetic mean density), dt = 1e-3. Each step: u* = u + dt g on the vertical faces (not the
// bed), assemble, solve from the previous p, project. Prints, per preconditioner candidate, the
// median milliseconds per step of assembly, preconditioner set-up and CG solve (process CPU time,
// so a busy shared machine distorts less), and iterations. Candidates (e) are the structured
// multigrid (PressurePreconditioner::StructuredMultigrid, the default); run one with -only N
// (its options prefix is cN_, e.g. -only 22 -c22_pc_smg_smooths 3) and interleave repeats, the
// machine is noisy.
//   build-pp/bench/bench_pressure_poisson [-steps 50] [-only N] [PETSc options]
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "granflow/grid/field.hpp"
#include "granflow/linear/pressure_poisson.hpp"
#include "granflow/numerics/projection.hpp"
#include "granflow/util/petsc_error.hpp"

using namespace granflow;

namespace {

struct Candidate {
  std::string name;
  PressureSolverSettings settings;
  std::vector<std::pair<std::string, std::string>> options;  // without the prefix
};

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void fillBeta(const Grid& grid, int shift, double dt, std::array<Field*, 3> beta) {
  auto density = [&](int i, int j) {
    const int column_cells = static_cast<int>(std::lround(0.2 / grid.spacing(0)));
    const int height_cells = static_cast<int>(std::lround(0.4 / grid.spacing(1)));
    return (i >= shift && i < shift + column_cells && j < height_cells) ? 1000.0 : 1.0;
  };
  for (int a = 0; a < 2; ++a) {
    auto out = beta[a]->writeOwned();
    const int n = grid.cells(a);
    forEach(beta[a]->owned(), [&](int i, int j, int k) {
      std::array<int, 2> left{i, j}, right{i, j};
      left[a] -= 1;
      const int face = a == 0 ? i : j;
      double rho = 0.0;
      if (face == 0)
        rho = density(right[0], right[1]);
      else if (face == n)
        rho = density(left[0], left[1]);
      else
        rho = 0.5 * (density(left[0], left[1]) + density(right[0], right[1]));
      out(i, j, k) = dt / rho;
    });
  }
}

struct Row {
  std::string name;
  double assembly, setup, solve, total, total_all;
  double iterations_median;
  int iterations_max, rebuilds;
};

Row run(const Grid& grid, const Candidate& candidate, int steps, const std::string& prefix) {
  for (const auto& [key, value] : candidate.options) {
    std::string name("-");
    name.append(prefix).append(key);
    GF_PETSC(PetscOptionsSetValue(nullptr, name.c_str(), value.empty() ? nullptr : value.c_str()));
  }
  std::array<BoundaryKind, 6> sides{};
  sides.fill(BoundaryKind::NoSlipWall);
  sides[kSideZMax] = BoundaryKind::Open;
  const double dt = 1e-3, g = -9.81;
  Field bx(grid, Location::faceNormalTo(0), "beta_x"),
      bz(grid, Location::faceNormalTo(1), "beta_z");
  Field ux(grid, Location::faceNormalTo(0), "u"), uz(grid, Location::faceNormalTo(1), "w");
  Field p(grid, Location::cell(), "p"), div(grid, Location::cell(), "div");
  PressurePoisson solver(grid, sides, prefix, candidate.settings);
  std::vector<double> assembly, setup, solve, iterations;
  int rebuilds = 0, max_iterations = 0;
  double total_all = 0.0;
  for (int step = 0; step <= steps; ++step) {  // step 0 warms up (symbolic set-up, allocation)
    fillBeta(grid, 20 + step, dt, {&bx, &bz, nullptr});
    {
      auto w = uz.writeOwned();
      forEach(uz.owned(), [&](int i, int j, int k) {
        if (j > 0) w(i, j, k) += dt * g;
      });
    }
    ux.updateGhosts();
    uz.updateGhosts();
    faceDivergence(grid, {&ux, &uz, nullptr}, div);
    const double t0 = cpuSeconds();
    solver.assemble({&bx, &bz, nullptr});
    const double t1 = cpuSeconds();
    const int its = solver.solve(div, p);
    const double t2 = cpuSeconds();
    projectVelocity({&bx, &bz, nullptr}, p, {&ux, &uz, nullptr}, sides);
    if (step == 0) continue;
    // CPU time of this process (the machine may be shared); the solve's CPU time is split into
    // set-up and CG iterations in the proportion of the solver's own wall-clock timers.
    const double wall_setup = solver.lastSetupSeconds(), wall_solve = solver.lastSolveSeconds();
    const double setup_share = wall_setup / std::max(1e-12, wall_setup + wall_solve);
    assembly.push_back((t1 - t0) * 1e3);
    setup.push_back((t2 - t1) * setup_share * 1e3);
    solve.push_back((t2 - t1) * (1.0 - setup_share) * 1e3);
    iterations.push_back(its);
    max_iterations = std::max(max_iterations, its);
    rebuilds += solver.lastRebuiltPreconditioner() ? 1 : 0;
    total_all += (t2 - t0) * 1e3;
  }
  // Check the result is a projection.
  ux.updateGhosts();
  uz.updateGhosts();
  faceDivergence(grid, {&ux, &uz, nullptr}, div);
  PetscReal max_div = 0.0;
  GF_PETSC(VecNorm(div.global(), NORM_INFINITY, &max_div));
  if (grid.rank() == 0 && max_div > 1e-6)
    std::printf("  warning: %s leaves max |div u| = %.3g 1/s\n", candidate.name.c_str(), max_div);
  Row row{candidate.name,    median(assembly),   median(setup),  median(solve), 0,
          total_all / steps, median(iterations), max_iterations, rebuilds};
  std::vector<double> totals(assembly.size());
  for (std::size_t s = 0; s < totals.size(); ++s) totals[s] = assembly[s] + setup[s] + solve[s];
  row.total = median(totals);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  usePetscExceptions();
  int status = 0;
  try {
    PetscInt steps = 50;
    GF_PETSC(PetscOptionsGetInt(nullptr, nullptr, "-steps", &steps, nullptr));
    char only[256] = "";
    PetscBool only_set = PETSC_FALSE;
    GF_PETSC(PetscOptionsGetString(nullptr, nullptr, "-only", only, sizeof only, &only_set));
    GridSpec spec;
    spec.dimension = 2;
    spec.extent = {1.6, 0.5, 1.0};
    spec.cells = {320, 100, 1};
    Grid grid(PETSC_COMM_WORLD, spec);

    using P = PressurePreconditioner;
    auto with = [](P pc, int interval) {
      PressureSolverSettings s;
      s.preconditioner = pc;
      s.rebuild_interval = interval;
      return s;
    };
    PressureSolverSettings q0_galerkin = with(P::GeometricMultigrid, 1);
    q0_galerkin.multigrid_overcorrection = 1.0;
    PressureSolverSettings ssor = with(P::GeometricMultigrid, 1);
    ssor.multigrid_split_sweeps = false;
    PressureSolverSettings linear = q0_galerkin;
    linear.multigrid_interpolation = MultigridInterpolation::Linear;
    PressureSolverSettings smg = with(P::StructuredMultigrid, 1);
    PressureSolverSettings smg_lex = smg;
    smg_lex.multigrid_red_black = false;
    smg_lex.multigrid_smoothing_steps = 1;
    PressureSolverSettings smg_three = smg_lex;
    smg_three.multigrid_levels = 3;
    smg_three.multigrid_semi_coarsening = false;
    smg_three.multigrid_odd_aggregation = false;
    PressureSolverSettings smg_full = smg_three;
    smg_full.multigrid_levels = 0;
    PressureSolverSettings smg_semi = smg_full;
    smg_semi.multigrid_semi_coarsening = true;
    smg_semi.multigrid_coarse_cells = 32;
    std::vector<Candidate> candidates{
        {"(a) BoomerAMG, PETSc defaults, rebuilt", with(P::FromOptions, 1), {{"pc_type", "hypre"}}},
        {"(a) BoomerAMG HMIS/ext+i/Pmax4, rebuilt", with(P::BoomerAMG, 1), {}},
        {"(b) BoomerAMG defaults, reused <= 10", with(P::FromOptions, 10), {{"pc_type", "hypre"}}},
        {"(b) BoomerAMG HMIS/ext+i, reused <= 10", with(P::BoomerAMG, 10), {}},
        {"(c) PCMG Q0, Galerkin (overcorr. 1)", q0_galerkin, {}},
        {"(c) PCMG Q0, overcorrection 1.5",
         with(P::GeometricMultigrid, 1),
         {{"pc_mg_overcorrection", "1.5"}}},
        {"(c) PCMG Q0, overcorr. 2, GS (old default)", with(P::GeometricMultigrid, 1), {}},
        {"(c) PCMG Q0, overcorr. 2, SSOR", ssor, {}},
        {"(c) PCMG Q0, overcorr. 2, Cheb(2)/Jacobi",
         ssor,
         {{"mg_levels_ksp_type", "chebyshev"},
          {"mg_levels_pc_type", "jacobi"},
          {"mg_levels_ksp_max_it", "2"},
          {"mg_levels_ksp_chebyshev_esteig", "0,0,0,0"},
          {"mg_levels_ksp_chebyshev_eigenvalues", "0.3,2.1"}}},
        {"(c) PCMG Q0, overcorr. 2, Cheb(3)/Jacobi",
         ssor,
         {{"mg_levels_ksp_type", "chebyshev"},
          {"mg_levels_pc_type", "jacobi"},
          {"mg_levels_ksp_max_it", "3"},
          {"mg_levels_ksp_chebyshev_esteig", "0,0,0,0"},
          {"mg_levels_ksp_chebyshev_eigenvalues", "0.3,2.1"}}},
        {"(c) PCMG Q0, overcorr. 2, W-cycle",
         with(P::GeometricMultigrid, 1),
         {{"pc_mg_cycle_type", "w"}}},
        {"(c) PCMG Q0, overcorr. 2, AMG coarse",
         with(P::GeometricMultigrid, 1),
         {{"mg_coarse_pc_type", "hypre"}}},
        {"(c) PCMG Q0, overcorr. 2, reused <= 10", with(P::GeometricMultigrid, 10), {}},
        {"(c) PCMG linear interp., Galerkin", linear, {}},
        {"(d) GAMG, rebuilt", with(P::FromOptions, 1), {{"pc_type", "gamg"}}},
        {"(d) GAMG reuse interpolation, rebuilt", with(P::GAMG, 1), {}},
        {"(d) GAMG, reused <= 10", with(P::GAMG, 10), {}},
        {"(e) SMG 3 levels, lex. V(1,1) (= c default)", smg_three, {}},
        {"(e) SMG even semi-coarsening to 5x25, lex.", smg_semi, {}},
        {"(e) SMG odd aggr. to <= 256 cells, lex.", smg_lex, {}},
        {"(e) SMG odd aggr., lex. V(2,2)", smg_lex, {{"pc_smg_smooths", "2"}}},
        {"(e) SMG odd aggr., red-black V(1,1)", smg, {{"pc_smg_smooths", "1"}}},
        {"(e) SMG odd aggr., red-black V(2,2) (default)", smg, {}},
        {"(e) SMG odd aggr., red-black V(3,3)", smg, {{"pc_smg_smooths", "3"}}},
        {"(e) SMG RB V(2,2), coarse <= 64 cells", smg, {{"pc_smg_coarse_cells", "64"}}},
        {"(e) SMG RB V(2,2), coarse <= 1024 cells", smg, {{"pc_smg_coarse_cells", "1024"}}},
        {"(e) SMG RB V(2,2), overcorrection 1.8", smg, {{"pc_mg_overcorrection", "1.8"}}},
        {"(e) SMG RB V(2,2), overcorrection 2.2", smg, {{"pc_mg_overcorrection", "2.2"}}},
        {"(e) SMG RB V(2,2), reused <= 10", with(P::StructuredMultigrid, 10), {}},
    };
    std::vector<Row> rows;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (only_set && std::to_string(c) != only) continue;
      std::string prefix("c");
      prefix.append(std::to_string(c)).append("_");
      rows.push_back(run(grid, candidates[c], static_cast<int>(steps), prefix));
    }
    if (grid.rank() == 0) {
      std::printf(
          "pressure solve, 320 x 100, water column moving 1 cell/step, %d steps, %d rank(s)\n",
          static_cast<int>(steps), grid.ranks());
      std::printf("%-42s %8s %8s %8s %8s %8s %6s %5s %8s\n", "candidate", "assemble", "setup",
                  "solve", "total", "mean", "its", "max", "rebuilds");
      std::printf("%-42s %8s %8s %8s %8s %8s %6s %5s\n", "", "ms(med)", "ms(med)", "ms(med)",
                  "ms(med)", "ms", "(med)", "its");
      for (const Row& r : rows)
        std::printf("%-42s %8.2f %8.2f %8.2f %8.2f %8.2f %6.1f %5d %8d\n", r.name.c_str(),
                    r.assembly, r.setup, r.solve, r.total, r.total_all, r.iterations_median,
                    r.iterations_max, r.rebuilds);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_pressure_poisson: %s\n", error.what());
    status = 1;
  }
  PetscFinalize();
  return status;
}

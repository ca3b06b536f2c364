// MPI test of the implicit viscous step's structured multigrid (linear/viscous_diffusion.hpp)
// on 1-4 ranks: a granular block (η varying smoothly from 1e2 to 1e5 Pa s, with 20 % noise from
// cell to cell; ρ 1500) in air (1.8e-5 Pa s, 1.2), Δt 0.05 s (diffusion numbers ~1e5),
// a gate of blocked faces, no-slip walls and an open top, 2-D, 3-D and periodic; for every
// velocity component the default solver
//   - uses the structured V-cycle (the distributed one on several ranks; BoomerAMG with an odd
//     periodic axis there, which has no red-black colouring),
//   - gives BoomerAMG's solution (-<prefix>pc_smg false) to 1e-7 of max |u|,
//   - converges within an iteration bound set from the serial count,
//   - has a symmetric positive preconditioner: |<Bx, y> - <x, By>| <= 1e-12 |Bx| |y| and
//     <Bx, x> > 0 (what CG needs; a wrong ghost exchange or aggregation breaks it),
//   - keeps the blocked (gate) faces at their given value.
// A viscosity that jumps by 6 decades from cell to cell defeats the V-cycle: there the solve
// must fall back to BoomerAMG (once per component) and still give its solution.
// Run under mpirun with 1-4 ranks, one case per run (support/check_harness.hpp).

#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "granflow/grid/field.hpp"
#include "granflow/linear/multigrid_pc.hpp"
#include "granflow/linear/viscous_diffusion.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/solver_checks.hpp"

using namespace granflow;

namespace {

using namespace test_support;

struct Case : BoxCase {
  int max_iterations = 0;  // bound on the default solver's CG iterations per component
  bool multigrid = true;   // the structured V-cycle expected on several ranks
  bool rough = false;      // eta varies over 6 decades from cell to cell
};

constexpr double kPi = 3.14159265358979323846;

void check(const Case& c) {
  Grid grid(PETSC_COMM_WORLD, boxGrid(c, {1.0, 0.6, c.dimension == 3 ? 0.4 : 1.0}));
  const int dim = c.dimension, vertical = dim - 1;
  const std::array<BoundaryKind, 6> sides = boxSides(dim, c.periodic_x, true);

  // The grains fill the lower-left block; their η spans three decades cell by cell.
  const int gate = c.cells[0] / 2;
  auto grains = [&](int i, int j, int k) {
    return i < gate && (dim == 2 ? j : k) < c.cells[vertical] / 2;
  };
  Field eta(grid, Location::cell(), "eta");
  setOwned(eta, [&](int i, int j, int k) {
    if (!grains(i, j, k)) return 1.8e-5;
    if (c.rough) return std::pow(10.0, 2.0 + 3.0 * hashed(i, j, k, 5));
    const double x = (i + 0.5) / c.cells[0], z = ((dim == 2 ? j : k) + 0.5) / c.cells[vertical];
    const double smooth = 0.5 + 0.5 * std::sin(2.0 * kPi * x) * std::cos(kPi * z);
    return std::pow(10.0, 2.0 + 3.0 * smooth) * (1.0 + 0.2 * hashed(i, j, k, 5));
  });
  std::array<std::unique_ptr<Field>, 3> rho, u, blocked;
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    const Location where = Location::faceNormalTo(a);
    rho[slot] = std::make_unique<Field>(grid, where, "rho");
    u[slot] = std::make_unique<Field>(grid, where, "u");
    const int n = c.cells[slot];
    setOwned(*rho[slot], [&](int i, int j, int k) {  // the mean of the two cells' densities
      std::array<int, 3> low{i, j, k}, high{i, j, k};
      const bool wrap = c.periodic_x && a == 0;
      low[slot] = wrap ? (low[slot] - 1 + n) % n : std::max(low[slot] - 1, 0);
      high[slot] = wrap ? high[slot] % n : std::min(high[slot], n - 1);
      return 0.5 * ((grains(low[0], low[1], low[2]) ? 1500.0 : 1.2) +
                    (grains(high[0], high[1], high[2]) ? 1500.0 : 1.2));
    });
    setOwned(*u[slot], [&](int i, int j, int k) {
      const int index = std::array<int, 3>{i, j, k}[slot];
      const bool wall = !(c.periodic_x && a == 0) && (index == 0 || index == n);
      return wall ? 0.0 : hashed(i, j, k, 20 + a) - 0.5;
    });
  }
  // The gate: the x faces at `gate` below 0.4 of the height are blocked, held at 0.25 m/s.
  blocked[0] = std::make_unique<Field>(grid, Location::faceNormalTo(0), "blocked");
  auto isGate = [&](int i, int j, int k) {
    return i == gate && (dim == 2 ? j : k) < 2 * c.cells[vertical] / 5;
  };
  setOwned(*blocked[0], [&](int i, int j, int k) { return isGate(i, j, k) ? 1.0 : 0.0; });
  {
    auto out = u[0]->writeOwned();
    forEach(u[0]->owned(), [&](int i, int j, int k) {
      if (isGate(i, j, k)) out(i, j, k) = 0.25;
    });
  }
  auto copyVelocity = [&](std::array<std::unique_ptr<Field>, 3>& into) {
    for (int a = 0; a < dim; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      into[slot] = std::make_unique<Field>(grid, Location::faceNormalTo(a), "u_copy");
      into[slot]->copyFrom(*u[slot]);
    }
  };
  std::array<std::unique_ptr<Field>, 3> u_amg;
  copyVelocity(u_amg);
  auto pointers = [&](std::array<std::unique_ptr<Field>, 3>& fields) {
    return std::array<Field*, 3>{fields[0].get(), fields[1].get(), fields[2].get()};
  };
  const std::array<const Field*, 3> rho_in{rho[0].get(), rho[1].get(), rho[2].get()};
  const std::array<const Field*, 3> blocked_in{blocked[0].get(), nullptr, nullptr};

  const std::string prefix = "vr_" + c.name + "_";
  GF_PETSC(PetscOptionsSetValue(nullptr, ("-" + prefix + "amg_pc_smg").c_str(), "false"));
  ViscousDiffusion viscous(grid, sides, prefix);
  ViscousDiffusion amg(grid, sides, prefix + "amg_");
  const double dt = 0.05;  // diffusion numbers ~1e5: above the Jacobi range
  viscous.solve(dt, eta, rho_in, pointers(u), blocked_in);
  amg.solve(dt, eta, rho_in, pointers(u_amg), blocked_in);

  const bool several = grid.ranks() > 1;
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    const std::string what = c.name + " u_" + std::to_string(a);
    PC pc = nullptr, pc_amg = nullptr;
    GF_PETSC(KSPGetPC(viscous.ksp(a), &pc));
    GF_PETSC(KSPGetPC(amg.ksp(a), &pc_amg));
    PCType type = nullptr, type_amg = nullptr;
    GF_PETSC(PCGetType(pc, &type));
    GF_PETSC(PCGetType(pc_amg, &type_amg));
    const bool shell = std::strcmp(type, kMultigridPCType) == 0;
    expect(shell == (!c.rough && (!several || c.multigrid)),
           what + (c.rough ? ": BoomerAMG took over" : ": structured V-cycle in use"), grid);
    expect(std::strcmp(type_amg, kMultigridPCType) != 0, what + ": -pc_smg false leaves it", grid);
    PetscInt iterations = 0;
    GF_PETSC(KSPGetIterationNumber(viscous.ksp(a), &iterations));

    const double scale = maxAbs(u_amg[slot]->global());
    Vec difference = nullptr;
    GF_PETSC(VecDuplicate(u[slot]->global(), &difference));
    GF_PETSC(VecWAXPY(difference, -1.0, u_amg[slot]->global(), u[slot]->global()));
    const double relative = maxAbs(difference) / scale;
    GF_PETSC(VecDestroy(&difference));

    // Symmetry and positivity of the preconditioner B.
    const auto [asymmetry, bxx] =
        test_support::preconditionerProperties(pc, grid, Location::faceNormalTo(a));

    double gate_error = 0.0;
    if (a == 0) {
      auto values = u[0]->readOwned();
      forEach(u[0]->owned(), [&](int i, int j, int k) {
        if (isGate(i, j, k)) gate_error = std::max(gate_error, std::abs(values(i, j, k) - 0.25));
      });
      gate_error = grid.max(gate_error);
    }

    if (grid.rank() == 0)
      std::printf(
          "%s on %d rank(s): PC %s, %d CG iterations, diffusion number %.2e, "
          "|u - u_AMG| / |u| = %.2e, asymmetry %.2e, <Bx, x> = %.3e, gate error %.1e\n",
          what.c_str(), grid.ranks(), type, static_cast<int>(iterations),
          viscous.lastDiffusionNumber(), relative, asymmetry, bxx, gate_error);
    expect(relative <= 5e-9, what + ": same solution as BoomerAMG", grid);
    expect(iterations > 0 && iterations <= c.max_iterations, what + ": iterations", grid);
    expect(asymmetry <= 1e-12, what + ": symmetric preconditioner", grid);
    expect(bxx > 0.0, what + ": positive preconditioner", grid);
    expect(gate_error <= 1e-12, what + ": gate faces hold their value", grid);
  }
  const long fallbacks = viscous.multigridFallbacks();
  if (grid.rank() == 0) std::printf("%s: %ld fallbacks to BoomerAMG\n", c.name.c_str(), fallbacks);
  expect(fallbacks == (c.rough && (!several || c.multigrid) ? dim : 0),
         c.name + ": a fallback per component exactly where the V-cycle fails", grid);
}

// Iteration bounds: the serial V-cycle's count on the case plus a margin for the rank-local
// aggregation (measured: see the printed counts). rough2d: a viscosity that jumps by up to 6
// decades from cell to cell defeats the piecewise-constant aggregation: the V-cycle's solve fails
// and BoomerAMG redoes it.
const std::vector<Case> kCases{
    {{"open2d", 2, {96, 60, 1}, false}, 16, true},
    {{"periodic2d", 2, {64, 30, 1}, true}, 16, true},
    {{"open3d", 3, {24, 18, 12}, false}, 16, true},
    {{"odd_periodic2d", 2, {45, 27, 1}, true}, 16, false},
    {{"rough2d", 2, {96, 60, 1}, false}, 16, true, true},
};

}  // namespace

int main(int argc, char** argv) {
  return test_support::runChecks(argc, argv, "viscous_ranks",
                                 test_support::checksOf(kCases, check));
}

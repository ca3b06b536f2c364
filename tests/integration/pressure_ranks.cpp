// MPI test of the pressure Poisson preconditioners on several ranks (numerics/
// distributed_multigrid.hpp): for 2-D and 3-D systems with a 1000:1 coefficient jump, open and
// closed (null space), periodic axes, and a level gathered early or late (-<prefix>
// pc_smg_gather_cells), the default solver
//   - uses the distributed structured multigrid on several ranks (the serial one on one),
//   - has the same operator as PCMG's assembled matrix (1e-14; it is matrix-free on several
//     ranks) and gives the PCMG preconditioner's solution to 1e-7 relative,
//   - converges in fewer iterations than a bound set from the serial V-cycle's count,
//   - leaves a divergence-free velocity after the projection (1e-9 of the initial one),
//   - is a symmetric positive preconditioner: |<Bx, y> - <x, By>| <= 1e-12 |Bx| |y| and
//     <Bx, x> > 0 for random x, y (what CG needs; a wrong ghost exchange breaks it).
// An odd periodic axis (no red-black colouring) falls back to PCMG and still projects.
// Run under mpirun with 1, 2, 3 and 4 ranks, one case per run (support/check_harness.hpp).

#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "granflow/grid/field.hpp"
#include "granflow/linear/pressure_poisson.hpp"
#include "granflow/numerics/projection.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/solver_checks.hpp"

using namespace granflow;

namespace {

using namespace test_support;

struct Case : BoxCase {
  bool open_top = true;
  int gather_cells = 0;     // 0: the default
  int max_iterations = 0;   // bound on the default solver's CG iterations
  bool distributed = true;  // expected on several ranks
};

void check(const Case& c) {
  Grid grid(PETSC_COMM_WORLD, boxGrid(c, {1.0, 0.7, c.dimension == 3 ? 0.5 : 1.0}));
  const int dim = c.dimension;
  const std::array<BoundaryKind, 6> sides = boxSides(dim, c.periodic_x, c.open_top);

  // beta = dt / rho_face: a block of water (1000) in air (1), plus some noise.
  auto rho = [&](int i, int j, int k) {
    const bool water = i < c.cells[0] / 2 && (dim == 2 ? j : k) < c.cells[dim - 1] / 2 &&
                       (dim == 2 || j < 2 * c.cells[1] / 3);
    return water ? 1000.0 : 1.0;
  };
  std::array<std::unique_ptr<Field>, 3> beta, u;
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    beta[slot] = std::make_unique<Field>(grid, Location::faceNormalTo(a), "beta");
    u[slot] = std::make_unique<Field>(grid, Location::faceNormalTo(a), "u");
    const int n = c.cells[slot];
    setOwned(*beta[slot], [&](int i, int j, int k) {
      std::array<int, 3> lo{i, j, k}, hi{i, j, k};
      lo[slot] = c.periodic_x && a == 0 ? (lo[slot] - 1 + n) % n : std::max(lo[slot] - 1, 0);
      hi[slot] = c.periodic_x && a == 0 ? hi[slot] % n : std::min(hi[slot], n - 1);
      const double r = 0.5 * (rho(lo[0], lo[1], lo[2]) + rho(hi[0], hi[1], hi[2]));
      return 1e-3 / r * (1.0 + 0.2 * hashed(i, j, k, 10 + a));
    });
    setOwned(*u[slot], [&](int i, int j, int k) {
      const int index = std::array<int, 3>{i, j, k}[slot];
      const bool wall = !(c.periodic_x && a == 0) && (index == 0 || index == n);
      return wall ? 0.0 : hashed(i, j, k, 20 + a);
    });
  }
  std::array<const Field*, 3> beta_in{nullptr, nullptr, nullptr};
  std::array<Field*, 3> u_out{nullptr, nullptr, nullptr};
  std::array<const Field*, 3> u_in{nullptr, nullptr, nullptr};
  for (int a = 0; a < dim; ++a) {
    beta_in[static_cast<std::size_t>(a)] = beta[static_cast<std::size_t>(a)].get();
    u_out[static_cast<std::size_t>(a)] = u[static_cast<std::size_t>(a)].get();
    u_in[static_cast<std::size_t>(a)] = u[static_cast<std::size_t>(a)].get();
  }
  Field div(grid, Location::cell(), "div"), p(grid, Location::cell(), "p"),
      p_mg(grid, Location::cell(), "p_mg");
  auto divergence = [&] {
    for (int a = 0; a < dim; ++a) u[static_cast<std::size_t>(a)]->updateGhosts();
    faceDivergence(grid, u_in, div);
    return maxAbs(div.global());
  };
  const double initial = divergence();

  const std::string prefix = "pr_" + c.name + "_";
  if (c.gather_cells > 0)
    GF_PETSC(PetscOptionsSetValue(nullptr, ("-" + prefix + "pc_smg_gather_cells").c_str(),
                                  std::to_string(c.gather_cells).c_str()));
  PressurePoisson poisson(grid, sides, prefix);
  PressureSolverSettings pcmg_settings;
  pcmg_settings.preconditioner = PressurePreconditioner::GeometricMultigrid;
  PressurePoisson pcmg(grid, sides, prefix + "mg_", pcmg_settings);
  const bool several = grid.ranks() > 1;
  expect(poisson.usesDistributedMultigrid() == (several && c.distributed),
         c.name + ": distributed multigrid in use on several ranks", grid);
  expect(poisson.usesStructuredMultigrid() == !several,
         c.name + ": serial structured multigrid on one rank", grid);
  poisson.assemble(beta_in, 0.0);
  pcmg.assemble(beta_in, 0.0);
  const int iterations = poisson.solve(div, p);
  pcmg.solve(div, p_mg);
  const double scale = maxAbs(p_mg.global());
  if (poisson.hasNullSpace()) {  // p is defined up to a constant
    PetscScalar sum = 0.0, sum_mg = 0.0;
    GF_PETSC(VecSum(p.global(), &sum));
    GF_PETSC(VecSum(p_mg.global(), &sum_mg));
    GF_PETSC(VecShift(p_mg.global(), (sum - sum_mg) / static_cast<double>(grid.totalCells())));
  }
  GF_PETSC(VecAXPY(p_mg.global(), -1.0, p.global()));
  const double difference = maxAbs(p_mg.global()) / scale;
  projectVelocity(beta_in, p, u_out, sides);
  const double final_divergence = divergence();

  // The solver's operator (matrix-free with the distributed multigrid) is PCMG's AIJ matrix.
  Field fx(grid, Location::cell(), "x");
  setOwned(fx, [](int i, int j, int k) { return hashed(i, j, k, 31); });
  Vec ax = nullptr, ax_mg = nullptr;
  GF_PETSC(VecDuplicate(fx.global(), &ax));
  GF_PETSC(VecDuplicate(fx.global(), &ax_mg));
  GF_PETSC(MatMult(poisson.matrix(), fx.global(), ax));
  GF_PETSC(MatMult(pcmg.matrix(), fx.global(), ax_mg));
  const double product_norm = maxAbs(ax_mg);
  GF_PETSC(VecAXPY(ax, -1.0, ax_mg));
  const double operator_difference = maxAbs(ax) / product_norm;
  GF_PETSC(VecDestroy(&ax));
  GF_PETSC(VecDestroy(&ax_mg));
  // Symmetry and positivity of the preconditioner B.
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(poisson.ksp(), &pc));
  const auto [asymmetry, bxx] = test_support::preconditionerProperties(pc, grid, Location::cell());

  if (grid.rank() == 0)
    std::printf(
        "%s on %d rank(s): %d levels, %d CG iterations, |p - p_PCMG| / |p| = %.2e, "
        "divergence %.2e -> %.2e, asymmetry %.2e, <Bx, x> = %.3e, |Ax - A_PCMG x| %.1e\n",
        c.name.c_str(), grid.ranks(), poisson.multigridLevels(), iterations, difference, initial,
        final_divergence, asymmetry, bxx, operator_difference);
  expect(operator_difference <= 1e-14, c.name + ": same operator as PCMG's matrix", grid);
  expect(difference <= 1e-7, c.name + ": same solution as PCMG", grid);
  expect(iterations > 0 && iterations <= c.max_iterations, c.name + ": iterations", grid);
  expect(final_divergence <= 1e-9 * initial, c.name + ": projection divergence-free", grid);
  expect(asymmetry <= 1e-12, c.name + ": symmetric preconditioner", grid);
  expect(bxx > 0.0, c.name + ": positive preconditioner", grid);
}

// Iteration bounds: the serial V-cycle's count on the case plus a margin for the rank-local
// aggregation (measured: see the printed counts).
const std::vector<Case> kCases{
    {{"open2d", 2, {96, 60, 1}, false}, true, 0, 14, true},
    {{"open2d_deep", 2, {96, 60, 1}, false}, true, 100, 14, true},
    {{"closed_periodic2d", 2, {64, 30, 1}, true}, false, 100, 16, true},
    {{"open3d", 3, {24, 18, 12}, false}, true, 200, 14, true},
    {{"odd_periodic2d", 2, {45, 27, 1}, true}, false, 100, 40, false},
};

}  // namespace

int main(int argc, char** argv) {
  return test_support::runChecks(argc, argv, "pressure_ranks",
                                 test_support::checksOf(kCases, check));
}

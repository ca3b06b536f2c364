// Pressure Poisson solve and projection (linear/pressure_poisson.hpp, numerics/projection.hpp):
// second-order convergence to manufactured solutions (closed box with the constant null space;
// open top with p = p_atm at the face), projection of random velocity fields to zero discrete
// divergence, the discrete hydrostatic balance of water under air, and a blocked face column.
// Every assertion uses collective reductions, so the tests also run under mpirun -np 2.

#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "granflow/linear/pressure_poisson.hpp"
#include "granflow/numerics/projection.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/hashed.hpp"

namespace granflow {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<Grid> makeGrid(int nx, int nz, double lx, double lz) {
  GridSpec spec;
  spec.dimension = 2;
  spec.extent = {lx, lz, 1.0};
  spec.cells = {nx, nz, 1};
  return std::make_unique<Grid>(PETSC_COMM_WORLD, spec);
}

std::array<BoundaryKind, 6> walls(bool open_top) {
  std::array<BoundaryKind, 6> sides{};
  sides.fill(BoundaryKind::NoSlipWall);
  if (open_top) sides[kSideZMax] = BoundaryKind::Open;
  return sides;
}

// A reproducible number in [-1, 1] from global indices: the same on any decomposition.
double hashed(int i, int j, int salt) {
  return test_support::hashed(i, j, 0, salt);
}

template <typename F>
void setOwned(Field& field, F&& value) {
  auto out = field.writeOwned();
  forEach(field.owned(), [&](int i, int j, int k) { out(i, j, k) = value(i, j); });
}

double maxAbs(const Field& field) {
  PetscReal norm = 0.0;
  GF_PETSC(VecNorm(field.global(), NORM_INFINITY, &norm));
  return norm;
}

double mean(const Field& field) {
  PetscScalar sum = 0.0;
  GF_PETSC(VecSum(field.global(), &sum));
  return sum / static_cast<double>(field.grid().totalCells());
}

struct Faces {
  explicit Faces(const Grid& grid, const char* name)
      : x(grid, Location::faceNormalTo(0), std::string(name) + "_x"),
        z(grid, Location::faceNormalTo(1), std::string(name) + "_z") {}
  Field x, z;
  std::array<const Field*, 3> in() const { return {&x, &z, nullptr}; }
  std::array<Field*, 3> out() { return {&x, &z, nullptr}; }
};

double divergenceMax(const Grid& grid, Faces& u, Field& div) {
  u.x.updateGhosts();
  u.z.updateGhosts();
  faceDivergence(grid, u.in(), div);
  return maxAbs(div);
}

// Max-norm error of the solution of -div(grad p) = f for p_exact on an n x n unit box.
double manufacturedError(int n, bool open_top) {
  auto grid = makeGrid(n, n, 1.0, 1.0);
  const double p_atm = open_top ? 100.0 : 0.0;
  // Closed: cos(pi x) cos(pi z) (zero normal gradient on every wall).
  // Open top: p_atm + cos(pi x) cos(pi z / 2) (p = p_atm at z = 1, zero gradient elsewhere).
  const double kz = open_top ? 0.5 * kPi : kPi;
  auto exact = [&](int i, int j) {
    return (open_top ? p_atm : 0.0) +
           std::cos(kPi * grid->cellCentre(0, i)) * std::cos(kz * grid->cellCentre(1, j));
  };
  Faces beta(*grid, "beta");
  beta.x.fill(1.0);
  beta.z.fill(1.0);
  Field div(*grid, Location::cell(), "div"), p(*grid, Location::cell(), "p");
  Field p_exact(*grid, Location::cell(), "p_exact");
  setOwned(p_exact, exact);
  // A p = -div: the source -div(grad p) = (pi^2 + kz^2)(p - p_atm) enters as div = -source.
  setOwned(div, [&](int i, int j) { return -(kPi * kPi + kz * kz) * (exact(i, j) - p_atm); });
  PressurePoisson poisson(*grid, walls(open_top));
  EXPECT_EQ(poisson.hasNullSpace(), !open_top);
  poisson.assemble(beta.in(), p_atm);
  poisson.solve(div, p);
  double shift = 0.0;
  if (!open_top) shift = mean(p) - mean(p_exact);  // p is defined up to a constant
  GF_PETSC(VecAXPY(p.global(), -1.0, p_exact.global()));
  GF_PETSC(VecShift(p.global(), -shift));
  return maxAbs(p);
}

void expectSecondOrder(bool open_top, const std::array<double, 3>& measured) {
  const std::array<int, 3> n{16, 32, 64};
  std::array<double, 3> error{};
  for (std::size_t r = 0; r < 3; ++r) error[r] = manufacturedError(n[r], open_top);
  for (std::size_t r = 0; r < 3; ++r) {
    EXPECT_NEAR(error[r], measured[r], 0.02 * measured[r]) << "n = " << n[r];
    if (r > 0) {
      EXPECT_GT(std::log2(error[r - 1] / error[r]), 1.8) << "n = " << n[r];
    }
    std::printf("[ manufactured %s n = %d: max error %.6e ]\n", open_top ? "open" : "closed", n[r],
                error[r]);
  }
}

TEST(PressurePoisson, ClosedBoxManufacturedSolutionConvergesAtSecondOrder) {
  expectSecondOrder(false, {3.188e-3, 8.016e-4, 2.007e-4});  // measured: orders 1.99, 2.00
}

TEST(PressurePoisson, OpenTopManufacturedSolutionConvergesAtSecondOrder) {
  expectSecondOrder(true, {2.719e-3, 6.819e-4, 1.706e-4});  // measured: orders 2.00, 2.00
}

// Random interior face velocities and wall-face velocities with zero net flux (the same value on
// opposite walls), variable beta: the projection leaves no divergence and keeps the wall faces.
TEST(PressurePoisson, ProjectionOfRandomFieldIsDivergenceFree) {
  const int nx = 32, nz = 24;
  auto grid = makeGrid(nx, nz, 1.6, 1.2);
  const auto sides = walls(false);
  Faces beta(*grid, "beta"), u(*grid, "u"), u0(*grid, "u0");
  setOwned(beta.x, [](int i, int j) { return 1.0 + 0.9 * hashed(i, j, 1); });
  setOwned(beta.z, [](int i, int j) { return 1.0 + 0.9 * hashed(i, j, 2); });
  setOwned(u.x,
           [&](int i, int j) { return (i == 0 || i == nx) ? hashed(0, j, 3) : hashed(i, j, 4); });
  setOwned(u.z,
           [&](int i, int j) { return (j == 0 || j == nz) ? hashed(i, 0, 5) : hashed(i, j, 6); });
  u0.x.copyFrom(u.x);
  u0.z.copyFrom(u.z);
  Field div(*grid, Location::cell(), "div"), p(*grid, Location::cell(), "p");
  const double initial = divergenceMax(*grid, u, div);
  PressurePoisson poisson(*grid, sides);
  poisson.assemble(beta.in());
  const int iterations = poisson.solve(div, p);
  projectVelocity(beta.in(), p, u.out(), sides);
  const double final_divergence = divergenceMax(*grid, u, div);
  EXPECT_LE(final_divergence, 1e-9 * initial);
  EXPECT_GT(iterations, 0);
  EXPECT_LT(iterations, 40);
  double wall_change = 0.0;
  {
    auto now = u.x.readOwned();
    auto before = u0.x.readOwned();
    forEach(u.x.owned(), [&](int i, int j, int k) {
      if (i == 0 || i == nx)
        wall_change = std::max(wall_change, std::abs(now(i, j, k) - before(i, j, k)));
    });
  }
  {
    auto now = u.z.readOwned();
    auto before = u0.z.readOwned();
    forEach(u.z.owned(), [&](int i, int j, int k) {
      if (j == 0 || j == nz)
        wall_change = std::max(wall_change, std::abs(now(i, j, k) - before(i, j, k)));
    });
  }
  EXPECT_EQ(grid->max(wall_change), 0.0);
}

// Water (rho 1000) under air (rho 1), open top: one step from rest with gravity is exactly
// balanced by the discrete hydrostatic pressure.
TEST(PressurePoisson, HydrostaticWaterUnderAirStaysAtRest) {
  const int nx = 16, nz = 40;
  const double lx = 0.4, lz = 1.0, water_depth = 0.6, dt = 1e-3, g = -9.81;
  auto grid = makeGrid(nx, nz, lx, lz);
  const auto sides = walls(true);
  auto rho = [&](int j) { return grid->cellCentre(1, j) < water_depth ? 1000.0 : 1.0; };
  auto rho_face = [&](int j) {  // face j of the vertical axis; boundary faces take the inside cell
    if (j == 0) return rho(0);
    if (j == nz) return rho(nz - 1);
    return 0.5 * (rho(j - 1) + rho(j));
  };
  Faces beta(*grid, "beta"), u(*grid, "u");
  setOwned(beta.x, [&](int, int j) { return dt / rho(j); });
  setOwned(beta.z, [&](int, int j) { return dt / rho_face(j); });
  setOwned(u.z, [&](int, int j) { return j == 0 ? 0.0 : dt * g; });  // not the bed (a wall)
  Field div(*grid, Location::cell(), "div"), p(*grid, Location::cell(), "p");
  divergenceMax(*grid, u, div);
  PressurePoisson poisson(*grid, sides);
  poisson.assemble(beta.in());
  poisson.solve(div, p);
  projectVelocity(beta.in(), p, u.out(), sides);
  const double speed = std::max(maxAbs(u.x), maxAbs(u.z));
  EXPECT_LE(speed, 1e-11);  // measured 4.3e-13 m/s (1 rank), 1.8e-13 (2 ranks); g dt = 9.8e-3
  // Discrete hydrostatics: p_top = p_atm - g rho (h/2), p_{j-1} = p_j - g rho_face(j) h.
  const double h = grid->spacing(1);
  double p_bed = -g * rho(nz - 1) * 0.5 * h;
  for (int j = nz - 1; j > 0; --j) p_bed -= g * rho_face(j) * h;
  double error = 0.0;
  {
    auto pv = p.readOwned();
    forEach(p.owned(), [&](int i, int j, int k) {
      if (j == 0) error = std::max(error, std::abs(pv(i, j, k) - p_bed));
    });
  }
  EXPECT_LE(grid->max(error), 1e-10 * p_bed);
}

// beta = 0 on a column of x-faces (a thin gate): no flux through it after the projection, and
// the rest is divergence-free. Closed box with a gate of 3/4 height, and open top with a gate
// over the full height (two basins joined only through the open top).
TEST(PressurePoisson, BlockedFaceColumnKeepsZeroFlux) {
  const int nx = 32, nz = 16, gate = 12;
  for (bool open_top : {false, true}) {
    auto grid = makeGrid(nx, nz, 2.0, 1.0);
    const auto sides = walls(open_top);
    const int gate_top = open_top ? nz : 12;
    auto blocked = [&](int i, int j) { return i == gate && j < gate_top; };
    Faces beta(*grid, "beta"), u(*grid, "u");
    setOwned(beta.x, [&](int i, int j) { return blocked(i, j) ? 0.0 : 1.0; });
    beta.z.fill(1.0);
    setOwned(u.x, [&](int i, int j) {
      return (i == 0 || i == nx || blocked(i, j)) ? 0.0 : hashed(i, j, 7);
    });
    setOwned(u.z, [&](int i, int j) {
      return (j == 0 || (j == nz && !open_top)) ? 0.0 : hashed(i, j, 8);
    });
    Field div(*grid, Location::cell(), "div"), p(*grid, Location::cell(), "p");
    const double initial = divergenceMax(*grid, u, div);
    PressurePoisson poisson(*grid, sides);
    poisson.assemble(beta.in());
    poisson.solve(div, p);
    projectVelocity(beta.in(), p, u.out(), sides);
    EXPECT_LE(divergenceMax(*grid, u, div), 1e-9 * initial) << "open top " << open_top;
    double gate_flux = 0.0;
    {
      auto ux = u.x.readOwned();
      forEach(u.x.owned(), [&](int i, int j, int k) {
        if (blocked(i, j)) gate_flux = std::max(gate_flux, std::abs(ux(i, j, k)));
      });
    }
    EXPECT_EQ(grid->max(gate_flux), 0.0) << "open top " << open_top;
  }
}

// Odd cell counts leave the multigrid a single level (a direct solve); x periodic.
TEST(PressurePoisson, OddCellCountsAndPeriodicSidesProject) {
  GridSpec spec;
  spec.dimension = 2;
  spec.extent = {1.5, 0.9, 1.0};
  spec.cells = {15, 9, 1};
  spec.periodic = {true, false, false};
  Grid grid(PETSC_COMM_WORLD, spec);
  auto sides = walls(true);
  sides[kSideXMin] = sides[kSideXMax] = BoundaryKind::Periodic;
  Faces beta(grid, "beta"), u(grid, "u");
  setOwned(beta.x, [](int i, int j) { return 1.0 + 0.5 * hashed(i, j, 9); });
  setOwned(beta.z, [](int i, int j) { return 1.0 + 0.5 * hashed(i, j, 10); });
  setOwned(u.x, [](int i, int j) { return hashed(i, j, 11); });
  setOwned(u.z, [](int i, int j) { return j == 0 ? 0.0 : hashed(i, j, 12); });
  Field div(grid, Location::cell(), "div"), p(grid, Location::cell(), "p");
  const double initial = divergenceMax(grid, u, div);
  PressurePoisson poisson(grid, sides);
  EXPECT_EQ(poisson.multigridLevels(), 1);
  poisson.assemble(beta.in());
  poisson.solve(div, p);
  projectVelocity(beta.in(), p, u.out(), sides);
  EXPECT_LE(divergenceMax(grid, u, div), 1e-9 * initial);
}

// The structured multigrid default (one rank; PCMG on more) and the PCMG preconditioner solve
// the same system: water under air with a 1000:1 jump, open top, odd aggregation (50 x 45 ->
// 25 x 22 -> 12 x 11).
TEST(PressurePoisson, StructuredMultigridAgreesWithPcmg) {
  const int nx = 50, nz = 45;
  auto grid = makeGrid(nx, nz, 1.0, 0.9);
  const auto sides = walls(true);
  auto rho = [&](int i, int j) { return (i < 20 && j < 30) ? 1000.0 : 1.0; };
  Faces beta(*grid, "beta");
  setOwned(beta.x, [&](int i, int j) {
    const int l = std::max(i - 1, 0), r = std::min(i, nx - 1);
    return 1e-3 / (0.5 * (rho(l, j) + rho(r, j)));
  });
  setOwned(beta.z, [&](int i, int j) {
    const int l = std::max(j - 1, 0), r = std::min(j, nz - 1);
    return 1e-3 / (0.5 * (rho(i, l) + rho(i, r)));
  });
  Field div(*grid, Location::cell(), "div");
  setOwned(div, [](int i, int j) { return hashed(i, j, 13); });
  Field p_default(*grid, Location::cell(), "p_default"), p_mg(*grid, Location::cell(), "p_mg");
  PressurePoisson structured(*grid, sides, "smg_test_");
  PressureSolverSettings pcmg_settings;
  pcmg_settings.preconditioner = PressurePreconditioner::GeometricMultigrid;
  PressurePoisson pcmg(*grid, sides, "pcmg_test_", pcmg_settings);
  EXPECT_EQ(structured.usesStructuredMultigrid(), grid->ranks() == 1);
  EXPECT_FALSE(pcmg.usesStructuredMultigrid());
  if (grid->ranks() == 1) {
    EXPECT_EQ(structured.multigridLevels(), 3);  // 50 x 45, 25 x 22, 12 x 11
  }
  structured.assemble(beta.in(), 5.0);
  pcmg.assemble(beta.in(), 5.0);
  const int its = structured.solve(div, p_default);
  EXPECT_GT(its, 0);
  EXPECT_LT(its, 30);
  pcmg.solve(div, p_mg);
  const double scale = maxAbs(p_mg);
  GF_PETSC(VecAXPY(p_mg.global(), -1.0, p_default.global()));
  EXPECT_LE(maxAbs(p_mg), 1e-7 * scale);
  // The same matrix (the one-rank assembly writes the AIJ arrays directly), to rounding.
  Mat difference = nullptr;
  GF_PETSC(MatDuplicate(structured.matrix(), MAT_COPY_VALUES, &difference));
  GF_PETSC(MatAXPY(difference, -1.0, pcmg.matrix(), SAME_NONZERO_PATTERN));
  PetscReal norm = 0.0, difference_norm = 0.0;
  GF_PETSC(MatNorm(pcmg.matrix(), NORM_INFINITY, &norm));
  GF_PETSC(MatNorm(difference, NORM_INFINITY, &difference_norm));
  GF_PETSC(MatDestroy(&difference));
  EXPECT_LE(difference_norm, 1e-14 * norm);
  // A second solve from the converged p takes (almost) no iterations and keeps p.
  EXPECT_LE(structured.solve(div, p_default), 1);
}

// Odd periodic counts (no proper red-black colouring), aggregation on odd axes, closed box with
// the null space: the projection still leaves no divergence.
TEST(PressurePoisson, StructuredMultigridPeriodicOddClosedBoxProjects) {
  GridSpec spec;
  spec.dimension = 2;
  spec.extent = {1.5, 0.9, 1.0};
  spec.cells = {45, 27, 1};
  spec.periodic = {true, false, false};
  Grid grid(PETSC_COMM_WORLD, spec);
  auto sides = walls(false);
  sides[kSideXMin] = sides[kSideXMax] = BoundaryKind::Periodic;
  Faces beta(grid, "beta"), u(grid, "u");
  setOwned(beta.x, [](int i, int j) {
    return (i > 10 && i < 20 && j < 9 ? 1e-3 : 1.0) + 0.1 * hashed(i, j, 14);
  });
  setOwned(beta.z, [](int i, int j) { return 1.0 + 0.5 * hashed(i, j, 15); });
  setOwned(u.x, [](int i, int j) { return hashed(i, j, 16); });
  setOwned(u.z, [](int i, int j) { return (j == 0 || j == 27) ? 0.0 : hashed(i, j, 17); });
  Field div(grid, Location::cell(), "div"), p(grid, Location::cell(), "p");
  const double initial = divergenceMax(grid, u, div);
  PressurePoisson poisson(grid, sides);
  EXPECT_TRUE(poisson.hasNullSpace());
  if (grid.ranks() == 1) {
    EXPECT_GT(poisson.multigridLevels(), 1);
  }
  poisson.assemble(beta.in());
  const int iterations = poisson.solve(div, p);
  EXPECT_LT(iterations, 40);
  projectVelocity(beta.in(), p, u.out(), sides);
  EXPECT_LE(divergenceMax(grid, u, div), 1e-9 * initial);
}

TEST(PressurePoisson, RejectsSidesThatDisagreeWithTheGrid) {
  auto grid = makeGrid(8, 8, 1.0, 1.0);
  auto sides = walls(true);
  sides[kSideXMin] = BoundaryKind::Periodic;
  EXPECT_THROW(PressurePoisson(*grid, sides), std::invalid_argument);
}

}  // namespace
}  // namespace granflow

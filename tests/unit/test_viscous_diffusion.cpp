// Implicit viscous step (linear/viscous_diffusion.hpp): plane Poiseuille flow (2-D with a
// convergence study, 3-D), two-layer Couette flow across a 1e4 viscosity jump, a stiff
// granular/air block, operator symmetry, blocked faces, the explicit transposed part and the
// failure path. Every check compares reduced (collective) values, so the tests also run on
// several MPI ranks.

#include <gtest/gtest.h>
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "granflow/linear/viscous_diffusion.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Point = std::array<double, 3>;

// A grid with the inputs of a viscous step: cell viscosity, face densities and velocities.
struct ViscousFlow {
  explicit ViscousFlow(const GridSpec& spec)
      : grid(PETSC_COMM_WORLD, spec), eta(grid, Location::cell(), "eta") {
    for (int a = 0; a < grid.dimension(); ++a) {
      const auto s = static_cast<std::size_t>(a);
      rho[s] = std::make_unique<Field>(grid, Location::faceNormalTo(a), "rho_face");
      u[s] = std::make_unique<Field>(grid, Location::faceNormalTo(a), "u");
      rho[s]->fill(1.0);
    }
  }
  std::array<const Field*, 3> densities() const {
    return {rho[0].get(), rho[1].get(), rho[2].get()};
  }
  std::array<Field*, 3> velocities() { return {u[0].get(), u[1].get(), u[2].get()}; }

  Grid grid;
  Field eta;
  std::array<std::unique_ptr<Field>, 3> rho, u;
};

// Position of point (i, j, k) of a field: face coordinate along its own axis, cell centres else.
Point positionOf(const Field& field, int i, int j, int k) {
  const Grid& g = field.grid();
  const std::array<int, 3> index{i, j, k};
  Point x{0, 0, 0};
  for (int s = 0; s < g.dimension(); ++s) {
    const auto ss = static_cast<std::size_t>(s);
    const bool along_face = field.location().face && field.location().axis == s;
    x[ss] = along_face ? g.faceCoordinate(s, index[ss]) : g.cellCentre(s, index[ss]);
  }
  return x;
}

template <typename F>
void setField(Field& field, F&& f) {
  auto out = field.writeOwned();
  forEach(field.owned(),
          [&](int i, int j, int k) { out(i, j, k) = f(positionOf(field, i, j, k)); });
}

// Collective max over owned points of |field - f(x)|.
template <typename F>
double maxDeviation(const Field& field, F&& f) {
  auto in = field.readOwned();
  double local = 0.0;
  forEach(field.owned(), [&](int i, int j, int k) {
    local = std::max(local, std::abs(in(i, j, k) - f(positionOf(field, i, j, k))));
  });
  return field.grid().max(local);
}

std::array<BoundaryKind, 6> channelSides(int dimension) {
  std::array<BoundaryKind, 6> sides;
  sides.fill(BoundaryKind::NoSlipWall);
  for (int a = 0; a + 1 < dimension; ++a) {
    sides[static_cast<std::size_t>(sideOf(a, false, dimension))] = BoundaryKind::Periodic;
    sides[static_cast<std::size_t>(sideOf(a, true, dimension))] = BoundaryKind::Periodic;
  }
  return sides;
}

// Plane Poiseuille flow between no-slip walls z = 0, H driven by a body force G along x, run to
// steady state with dt = 10 H^2 rho / eta. Returns max |u_x - G/(2 eta) z (H - z)| / u_max.
double poiseuilleError(int dimension, int vertical_cells) {
  const double height = 1.0, eta = 1e-3, rho = 1.0, force = 1e-3;
  GridSpec spec;
  spec.dimension = dimension;
  spec.extent = {1.0, 1.0, 1.0};
  spec.cells = {4, 4, 4};
  spec.periodic = {true, dimension == 3, false};
  spec.cells[static_cast<std::size_t>(dimension - 1)] = vertical_cells;
  spec.extent[static_cast<std::size_t>(dimension - 1)] = height;
  ViscousFlow flow(spec);
  flow.eta.fill(eta);
  ViscousDiffusion viscous(flow.grid, channelSides(dimension));
  const double dt = 10.0 * height * height * rho / eta;
  for (int step = 0; step < 8; ++step) {
    GF_PETSC(VecShift(flow.u[0]->global(), dt * force / rho));  // u* = u^n + dt G / rho
    viscous.solve(dt, flow.eta, flow.densities(), flow.velocities());
  }
  const int vertical = dimension - 1;
  const double u_max = force * height * height / (8.0 * eta);
  for (int a = 1; a < dimension; ++a)
    EXPECT_LT(maxDeviation(*flow.u[static_cast<std::size_t>(a)], [](const Point&) { return 0.0; }),
              1e-10 * u_max);
  return maxDeviation(*flow.u[0],
                      [&](const Point& x) {
                        const double z = x[static_cast<std::size_t>(vertical)];
                        return force / (2.0 * eta) * z * (height - z);
                      }) /
         u_max;
}

TEST(ViscousDiffusion, PlanePoiseuilleConvergesAtSecondOrder) {
  const double e8 = poiseuilleError(2, 8), e16 = poiseuilleError(2, 16),
               e32 = poiseuilleError(2, 32);
  const double order_coarse = std::log2(e8 / e16), order_fine = std::log2(e16 / e32);
  PetscPrintf(PETSC_COMM_WORLD,
              "[viscous] Poiseuille 2-D max-norm error / u_max: %.3e %.3e %.3e, orders %.3f %.3f\n",
              e8, e16, e32, order_coarse, order_fine);
  EXPECT_LT(e32, 0.01);
  EXPECT_GT(order_coarse, 1.8);
  EXPECT_GT(order_fine, 1.8);
}

TEST(ViscousDiffusion, PlanePoiseuille3D) {
  const double error = poiseuilleError(3, 16);
  PetscPrintf(PETSC_COMM_WORLD, "[viscous] Poiseuille 3-D (4x4x16) error / u_max: %.3e\n", error);
  EXPECT_LT(error, 0.01);
}

enum class CutCellMixture { None, Harmonic, Arithmetic };

// Two-layer Couette flow: no-slip bottom at rest, no-slip top moving at U, viscosity eta_low
// below z = H/2 and eta_high = 1e4 eta_low above. A cell cut by the interface gets the harmonic
// or arithmetic mixture of gamma = 1/2.
struct CouetteErrors {
  double velocity = 0.0;  // max |u - u_exact| / U outside the cut cell
  double cut_cell = 0.0;  // |u - u_exact(z_centre)| / U in the cut cell (0 if none)
  double stress = 0.0;    // max relative error of the shear stress near either wall
};

CouetteErrors couetteErrors(int vertical_cells, CutCellMixture cut) {
  const double height = 1.0, eta_low = 1e-3, eta_high = 10.0, wall_speed = 1.0;
  GridSpec spec;
  spec.dimension = 2;
  spec.cells = {4, vertical_cells, 1};
  spec.periodic = {true, false, false};
  ViscousFlow flow(spec);
  const double h = flow.grid.spacing(1);
  auto cutCell = [&](double z_centre) {
    return z_centre - 0.5 * h < 0.5 * height - 1e-12 && z_centre + 0.5 * h > 0.5 * height + 1e-12;
  };
  setField(flow.eta, [&](const Point& x) {
    if (cutCell(x[1]))
      return cut == CutCellMixture::Harmonic ? 1.0 / (0.5 / eta_low + 0.5 / eta_high)
                                             : mixtureViscosity(0.5, eta_high, eta_low);
    return x[1] < 0.5 * height ? eta_low : eta_high;
  });
  ViscousDiffusion viscous(flow.grid, channelSides(2));
  viscous.setWallVelocity(sideOf(1, true, 2), {wall_speed, 0.0, 0.0});
  const double dt = 10.0 * height * height / eta_low;
  for (int step = 0; step < 8; ++step)
    viscous.solve(dt, flow.eta, flow.densities(), flow.velocities());

  const double stress = wall_speed / (0.5 * height / eta_low + 0.5 * height / eta_high);
  auto exact = [&](double z) {
    return z < 0.5 * height ? stress * z / eta_low
                            : stress * (0.5 * height / eta_low + (z - 0.5 * height) / eta_high);
  };
  CouetteErrors errors;
  double local_velocity = 0.0, local_cut = 0.0, local_stress = 0.0;
  {
    auto u = flow.u[0]->readOwned();
    const IndexBox& box = flow.u[0]->owned();
    forEach(box, [&](int i, int j, int k) {
      const double z = flow.grid.cellCentre(1, j);
      const double error = std::abs(u(i, j, k) - exact(z)) / wall_speed;
      (cutCell(z) ? local_cut : local_velocity) =
          std::max(cutCell(z) ? local_cut : local_velocity, error);
    });
    // Shear stress between the centres of the two lowest cells, and of the two highest.
    for (int j : {0, vertical_cells - 2}) {
      if (j < box.lo[1] || j + 1 >= box.hi(1)) continue;
      const double eta = j == 0 ? eta_low : eta_high;
      const double tau = eta * (u(box.lo[0], j + 1) - u(box.lo[0], j)) / h;
      local_stress = std::max(local_stress, std::abs(tau - stress) / stress);
    }
  }
  errors.velocity = flow.grid.max(local_velocity);
  errors.cut_cell = flow.grid.max(local_cut);
  errors.stress = flow.grid.max(local_stress);
  return errors;
}

TEST(ViscousDiffusion, TwoLayerCouetteAcrossViscosityJump) {
  // 20 cells: the interface is the face between cells 9 and 10; 21 cells: it halves cell 10.
  const CouetteErrors aligned = couetteErrors(20, CutCellMixture::None);
  const CouetteErrors harmonic = couetteErrors(21, CutCellMixture::Harmonic);
  const CouetteErrors arithmetic = couetteErrors(201, CutCellMixture::Arithmetic);
  PetscPrintf(PETSC_COMM_WORLD,
              "[viscous] Couette 1e4 jump, error / U (cut cell, stress): aligned %.2e (-, %.2e), "
              "21 cells harmonic cut cell %.2e (%.2e, %.2e), 201 cells arithmetic cut cell %.2e "
              "(%.2e, %.2e)\n",
              aligned.velocity, aligned.stress, harmonic.velocity, harmonic.cut_cell,
              harmonic.stress, arithmetic.velocity, arithmetic.cut_cell, arithmetic.stress);
  EXPECT_LT(aligned.velocity, 1e-8);
  EXPECT_LT(aligned.stress, 1e-6);
  // A harmonic cut-cell mixture keeps the series resistance, so the stress and every velocity
  // outside the cut cell are exact; the cut cell's own value sits a quarter cell off (O(h)).
  EXPECT_LT(harmonic.velocity, 1e-8);
  EXPECT_LT(harmonic.stress, 1e-6);
  EXPECT_LT(harmonic.cut_cell, 0.5 * 1.0 / 21 + 1e-8);
  // The arithmetic mixture loses half a cell of the soft layer: stress error ~ h / H.
  EXPECT_LT(arithmetic.velocity, 0.01);
  EXPECT_LT(arithmetic.cut_cell, 0.01);
  EXPECT_LT(arithmetic.stress, 0.01);
}

// A granular block (eta 1e5 Pa s, rho 1000) inside a light phase (eta 1e-5, rho 1); dt = 1e-3.
struct StiffBlock {
  StiffBlock() : flow(spec()) {
    auto granular = [](const Point& x) {
      return x[0] > 0.5 && x[0] < 1.5 && x[1] > 0.25 && x[1] < 0.75;
    };
    setField(flow.eta, [&](const Point& x) { return granular(x) ? 1e5 : 1e-5; });
    // Face density: mean of the two cells beside the face (the inside cell on the boundary).
    for (int a = 0; a < 2; ++a)
      setField(*flow.rho[static_cast<std::size_t>(a)], [&](const Point& x) {
        const double h = flow.grid.spacing(a);
        Point left = x, right = x;
        left[static_cast<std::size_t>(a)] -= 0.5 * h;
        right[static_cast<std::size_t>(a)] += 0.5 * h;
        const double extent = a == 0 ? 2.0 : 1.0;
        left[static_cast<std::size_t>(a)] = std::max(left[static_cast<std::size_t>(a)], 0.25 * h);
        right[static_cast<std::size_t>(a)] =
            std::min(right[static_cast<std::size_t>(a)], extent - 0.25 * h);
        return 0.5 * ((granular(left) ? 1000.0 : 1.0) + (granular(right) ? 1000.0 : 1.0));
      });
  }
  static GridSpec spec() {
    GridSpec s;
    s.dimension = 2;
    s.extent = {2.0, 1.0, 1.0};
    s.cells = {32, 16, 1};
    return s;
  }
  ViscousFlow flow;
};

TEST(ViscousDiffusion, StiffBlockKeepsUniformFlowUniform) {
  StiffBlock block;
  ViscousFlow& flow = block.flow;
  std::array<BoundaryKind, 6> sides;
  sides.fill(BoundaryKind::NoSlipWall);
  sides[static_cast<std::size_t>(sideOf(0, false, 2))] = BoundaryKind::Open;
  sides[static_cast<std::size_t>(sideOf(0, true, 2))] = BoundaryKind::Open;
  // Start CG from zero rather than from u*, so that the solver has to find the uniform field.
  GF_PETSC(PetscOptionsSetValue(nullptr, "-viscousuniform_ksp_initial_guess_nonzero", "0"));
  ViscousDiffusion viscous(flow.grid, sides, "viscousuniform_");
  GF_PETSC(PetscOptionsClearValue(nullptr, "-viscousuniform_ksp_initial_guess_nonzero"));
  // Walls sliding with the flow: the uniform field is the exact solution.
  viscous.setWallVelocity(sideOf(1, false, 2), {1.0, 0.0, 0.0});
  viscous.setWallVelocity(sideOf(1, true, 2), {1.0, 0.0, 0.0});
  flow.u[0]->fill(1.0);
  int iterations = 0;
  for (int step = 0; step < 3; ++step)
    iterations += viscous.solve(1e-3, flow.eta, flow.densities(), flow.velocities());
  const double deviation_x = maxDeviation(*flow.u[0], [](const Point&) { return 1.0; });
  const double deviation_z = maxDeviation(*flow.u[1], [](const Point&) { return 0.0; });
  PetscPrintf(
      PETSC_COMM_WORLD,
      "[viscous] stiff block uniform flow: D = %.2e, deviation %.2e / %.2e, %d iterations\n",
      viscous.lastDiffusionNumber(), deviation_x, deviation_z, iterations);
  EXPECT_GT(viscous.lastDiffusionNumber(), 50.0);
  EXPECT_GT(iterations, 0);
  EXPECT_LT(deviation_x, 1e-8);
  EXPECT_LT(deviation_z, 1e-8);
}

// The adaptive preconditioner (Jacobi at this D ~ 1e2) and the AMG ones, forced by option.
TEST(ViscousDiffusion, StiffBlockConvergesAndKeepsMaximumPrinciple) {
  PetscBool have_hypre = PETSC_FALSE;
  GF_PETSC(PetscHasExternalPackage("hypre", &have_hypre));
  for (const char* pc : {"adaptive", "hypre", "gamg"}) {
    if (std::string(pc) == "hypre" && !have_hypre) continue;
    const std::string prefix = std::string("viscousstiff") + pc + "_";
    const std::string option = "-" + prefix + "pc_type";
    if (std::string(pc) != "adaptive") GF_PETSC(PetscOptionsSetValue(nullptr, option.c_str(), pc));
    StiffBlock block;
    ViscousFlow& flow = block.flow;
    std::array<BoundaryKind, 6> sides;
    sides.fill(BoundaryKind::NoSlipWall);
    ViscousDiffusion viscous(flow.grid, sides, prefix);
    GF_PETSC(PetscOptionsClearValue(nullptr, option.c_str()));
    setField(*flow.u[0],
             [](const Point& x) { return std::sin(2 * kPi * x[0]) * std::sin(kPi * x[1]); });
    setField(*flow.u[1],
             [](const Point& x) { return std::cos(3 * kPi * x[0]) * std::sin(kPi * x[1]); });
    const int iterations = viscous.solve(1e-3, flow.eta, flow.densities(), flow.velocities(),
                                         {nullptr, nullptr, nullptr}, false);
    double residual = 0.0;
    for (int a = 0; a < 2; ++a) {
      Vec rhs = nullptr, product = nullptr;
      GF_PETSC(KSPGetRhs(viscous.ksp(a), &rhs));
      GF_PETSC(VecDuplicate(rhs, &product));
      GF_PETSC(MatMult(viscous.matrix(a), flow.u[static_cast<std::size_t>(a)]->global(), product));
      GF_PETSC(VecAXPY(product, -1.0, rhs));
      double r = 0.0, b = 0.0;
      GF_PETSC(VecNorm(product, NORM_2, &r));
      GF_PETSC(VecNorm(rhs, NORM_2, &b));
      GF_PETSC(VecDestroy(&product));
      residual = std::max(residual, r / b);
    }
    // Without the transposed part each operator is an M-matrix: u** stays in [-1, 1].
    const double overshoot = std::max(maxDeviation(*flow.u[0], [](const Point&) { return 0.0; }),
                                      maxDeviation(*flow.u[1], [](const Point&) { return 0.0; })) -
                             1.0;
    PetscPrintf(PETSC_COMM_WORLD,
                "[viscous] stiff block, pc %s: %d iterations, relative residual %.2e, "
                "max |u| - 1 = %.2e\n",
                pc, iterations, residual, overshoot);
    EXPECT_LT(iterations, 200) << pc;
    EXPECT_LT(residual, 1e-7) << pc;
    EXPECT_LT(overshoot, 1e-9) << pc;
  }
}

TEST(ViscousDiffusion, OperatorsAreSymmetric) {
  for (int dimension : {2, 3}) {
    GridSpec spec;
    spec.dimension = dimension;
    spec.cells = {6, 5, 4};
    spec.periodic = {dimension == 3, false, false};
    ViscousFlow flow(spec);
    setField(flow.eta, [](const Point& x) {
      return std::sin(7 * x[0] + 3 * x[1] + 5 * x[2]) > 0.0 ? 1e5 : 1e-3 * (1.0 + x[0]);
    });
    std::array<std::unique_ptr<Field>, 3> masks;
    std::array<const Field*, 3> blocked{nullptr, nullptr, nullptr};
    for (int a = 0; a < dimension; ++a) {
      const auto s = static_cast<std::size_t>(a);
      setField(*flow.rho[s], [](const Point& x) { return x[0] < 0.5 ? 1000.0 : 1.2; });
      masks[s] = std::make_unique<Field>(flow.grid, Location::faceNormalTo(a), "blocked");
      blocked[s] = masks[s].get();
    }
    // A gate: the x faces at x = 0.5 below mid-height.
    setField(*masks[0],
             [](const Point& x) { return std::abs(x[0] - 0.5) < 1e-9 && x[1] < 0.5 ? 1.0 : 0.0; });
    std::array<BoundaryKind, 6> sides{BoundaryKind::Open,         BoundaryKind::NoSlipWall,
                                      BoundaryKind::FreeSlipWall, BoundaryKind::NoSlipWall,
                                      BoundaryKind::NoSlipWall,   BoundaryKind::FreeSlipWall};
    if (dimension == 3) sides[0] = sides[1] = BoundaryKind::Periodic;
    ViscousDiffusion viscous(flow.grid, sides);
    viscous.solve(1e-3, flow.eta, flow.densities(), flow.velocities(), blocked);
    for (int a = 0; a < dimension; ++a) {
      PetscBool symmetric = PETSC_FALSE;
      GF_PETSC(MatIsSymmetric(viscous.matrix(a), 1e-12, &symmetric));
      EXPECT_TRUE(symmetric) << dimension << "-D, component " << a;
    }
  }
}

TEST(ViscousDiffusion, BlockedFacesHoldTheirValue) {
  GridSpec spec;
  spec.dimension = 2;
  spec.cells = {8, 8, 1};
  spec.periodic = {true, false, false};
  ViscousFlow flow(spec);
  flow.eta.fill(1e-2);
  Field gate(flow.grid, Location::faceNormalTo(0), "gate");
  setField(gate, [](const Point& x) { return std::abs(x[0] - 0.5) < 1e-9 ? 1.0 : 0.0; });
  ViscousDiffusion viscous(flow.grid, channelSides(2));
  const double dt = 0.1;
  for (int step = 0; step < 5; ++step) {
    {
      auto u = flow.u[0]->writeOwned();
      auto blocked = gate.readOwned();
      forEach(flow.u[0]->owned(), [&](int i, int j, int k) {
        if (blocked(i, j, k) < 0.5) u(i, j, k) += dt;  // body force where not blocked
      });
    }
    viscous.solve(dt, flow.eta, flow.densities(), flow.velocities(), {&gate, nullptr, nullptr});
  }
  double local_gate = 0.0, local_flow = 0.0;
  {
    auto u = flow.u[0]->readOwned();
    auto blocked = gate.readOwned();
    forEach(flow.u[0]->owned(), [&](int i, int j, int k) {
      if (blocked(i, j, k) > 0.5)
        local_gate = std::max(local_gate, std::abs(u(i, j, k)));
      else
        local_flow = std::max(local_flow, u(i, j, k));
    });
  }
  EXPECT_EQ(flow.grid.max(local_gate), 0.0);
  EXPECT_GT(flow.grid.max(local_flow), 0.1);
}

TEST(ViscousDiffusion, TransposedPartVanishesForDivergenceFreeFlowAtConstantViscosity) {
  GridSpec spec;
  spec.dimension = 2;
  spec.cells = {16, 16, 1};
  spec.periodic = {true, true, false};
  std::array<BoundaryKind, 6> sides;
  sides.fill(BoundaryKind::Periodic);
  ViscousFlow with(spec), without(spec);
  // u = curl of psi(x, z) = sin(2 pi x) sin(2 pi z) at the cell corners: discretely div-free.
  const double h = 1.0 / 16;
  auto psi = [](double x, double z) { return std::sin(2 * kPi * x) * std::sin(2 * kPi * z); };
  for (ViscousFlow* flow : {&with, &without}) {
    flow->eta.fill(0.3);
    setField(*flow->u[0], [&](const Point& x) {
      return (psi(x[0], x[1] + 0.5 * h) - psi(x[0], x[1] - 0.5 * h)) / h;
    });
    setField(*flow->u[1], [&](const Point& x) {
      return -(psi(x[0] + 0.5 * h, x[1]) - psi(x[0] - 0.5 * h, x[1])) / h;
    });
  }
  ViscousDiffusion viscous_with(with.grid, sides), viscous_without(without.grid, sides);
  viscous_with.solve(0.01, with.eta, with.densities(), with.velocities(), {}, true);
  viscous_without.solve(0.01, without.eta, without.densities(), without.velocities(), {}, false);
  for (int a = 0; a < 2; ++a) {
    const auto s = static_cast<std::size_t>(a);
    Vec difference = nullptr;
    GF_PETSC(VecDuplicate(with.u[s]->global(), &difference));
    GF_PETSC(VecWAXPY(difference, -1.0, without.u[s]->global(), with.u[s]->global()));
    double diff = 0.0, size = 0.0;
    GF_PETSC(VecNorm(difference, NORM_INFINITY, &diff));
    GF_PETSC(VecNorm(without.u[s]->global(), NORM_INFINITY, &size));
    GF_PETSC(VecDestroy(&difference));
    EXPECT_LT(diff, 1e-9 * size) << "component " << a;
  }
}

// Edge viscosity with cell strain rates (setStrainRate): mean stress over mean strain rate of the
// edge's cells. Read off the u_x operator's vertical coupling -eta_e / h^2 on one rank.
TEST(ViscousDiffusion, StrainRateWeightedEdgeViscosity) {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size > 1) GTEST_SKIP() << "reads matrix rows by natural index";
  GridSpec spec;
  spec.dimension = 2;
  spec.extent = {1.0, 1.0, 1.0};
  spec.cells = {2, 4, 1};
  spec.periodic = {true, false, false};
  ViscousFlow flow(spec);
  const std::array<double, 4> eta{1e-2, 1.0, 3.0, 1e4};  // by cell row
  setField(flow.eta, [&](const Point& x) { return eta[static_cast<std::size_t>(x[1] * 4)]; });
  Field rate(flow.grid, Location::cell(), "strain_rate");
  const double h = 0.25, dt = 1.0;
  // Coupling of face (0, j) to (0, j + 1): the edge between cell rows j and j + 1.
  auto edge = [&](ViscousDiffusion& viscous, int j) {
    for (Field* u : flow.velocities())
      if (u) u->fill(0.0);
    viscous.solve(dt, flow.eta, flow.densities(), flow.velocities());
    const PetscInt row = 2 * j, column = 2 * (j + 1);
    PetscScalar entry = 0.0;
    GF_PETSC(MatGetValues(viscous.matrix(0), 1, &row, 1, &column, &entry));
    return -entry * h * h;
  };
  ViscousDiffusion plain(flow.grid, channelSides(2));
  ViscousDiffusion weighted(flow.grid, channelSides(2));
  weighted.setStrainRate(&rate);
  for (int j = 0; j < 3; ++j) {
    const double a = eta[static_cast<std::size_t>(j)], b = eta[static_cast<std::size_t>(j + 1)];
    const double harmonic = 2.0 / (1.0 / a + 1.0 / b);
    EXPECT_NEAR(edge(plain, j), harmonic, 1e-12 * harmonic);
    // One stress in all cells (a Couette stack): the harmonic mean, the series resistance.
    setField(rate, [&](const Point& x) { return 2.0 / eta[static_cast<std::size_t>(x[1] * 4)]; });
    EXPECT_NEAR(edge(weighted, j), harmonic, 1e-12 * harmonic);
    // One strain rate: the arithmetic mean.
    rate.fill(0.5);
    EXPECT_NEAR(edge(weighted, j), 0.5 * (a + b), 1e-12 * (a + b));
    // At rest: back to the harmonic mean.
    rate.fill(0.0);
    EXPECT_NEAR(edge(weighted, j), harmonic, 1e-12 * harmonic);
  }
  // A frictional layer, eta = mu p/‖D‖ ~ sqrt(h - z), s ~ sqrt(h - z) (Bagnold): at the edge
  // below the surface cell the stress mean is exact and eta_e is 3.5 % high; harmonic: 10 % low.
  setField(flow.eta, [](const Point& x) { return std::sqrt(1.0 - x[1]); });
  setField(rate, [](const Point& x) { return std::sqrt(1.0 - x[1]); });
  const double exact = std::sqrt(0.25);
  const double stress_mean = edge(weighted, 2), harmonic_mean = edge(plain, 2);
  EXPECT_NEAR(stress_mean / exact, 1.0352762, 1e-6);
  EXPECT_NEAR(harmonic_mean / exact, 0.8965755, 1e-6);
}

TEST(ViscousDiffusion, FailedSolveThrowsDivergenceError) {
  GF_PETSC(PetscOptionsSetValue(nullptr, "-viscousfail_ksp_max_it", "1"));
  GF_PETSC(PetscOptionsSetValue(nullptr, "-viscousfail_ksp_rtol", "1e-14"));
  GridSpec spec;
  spec.dimension = 2;
  spec.cells = {32, 32, 1};  // above the V-cycle's direct coarse solve (<= 256 cells)
  ViscousFlow flow(spec);
  flow.eta.fill(1.0);
  setField(*flow.u[0],
           [](const Point& x) { return std::sin(kPi * x[0]) * std::sin(3 * kPi * x[1]); });
  std::array<BoundaryKind, 6> sides;
  sides.fill(BoundaryKind::NoSlipWall);
  ViscousDiffusion viscous(flow.grid, sides, "viscousfail_");
  EXPECT_THROW(viscous.solve(10.0, flow.eta, flow.densities(), flow.velocities()), DivergenceError);
  GF_PETSC(PetscOptionsClearValue(nullptr, "-viscousfail_ksp_max_it"));
  GF_PETSC(PetscOptionsClearValue(nullptr, "-viscousfail_ksp_rtol"));
}

}  // namespace
}  // namespace granflow

// Momentum advection (numerics/momentum_advection.hpp) and velocity ghosts
// (numerics/velocity_boundaries.hpp).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granflow/grid/field.hpp"
#include "granflow/numerics/momentum_advection.hpp"
#include "granflow/numerics/velocity_boundaries.hpp"
#include "granflow/physics/phase_properties.hpp"
#include "granflow/solvers/phase_transport.hpp"

using namespace granflow;

TEST(MomentumAdvection, VanLeerIsCentredOnLinearDataAndUpwindAtExtrema) {
  EXPECT_DOUBLE_EQ(vanLeerInterfaceValue(0, 1, 2, 3, 1.0), 1.5);
  EXPECT_DOUBLE_EQ(vanLeerInterfaceValue(0, 1, 2, 3, -1.0), 1.5);
  EXPECT_DOUBLE_EQ(vanLeerInterfaceValue(0, 2, 1, 5, 1.0), 2.0);   // local max upwind: no slope
  EXPECT_DOUBLE_EQ(vanLeerInterfaceValue(0, 2, 1, 3, -1.0), 1.0);  // local min upwind: no slope
}

// On the stagnation flow u = x, w = -z (divergence-free) the conservative term
// A_x = d(uu)/dx + d(wu)/dz = 2x - x = x and A_z = d(uw)/dx + d(ww)/dz = -z + 2z = z exactly:
// the limiter is centred on linear data and every flux is an exact product.
TEST(MomentumAdvection, ExactOnLinearStagnationFlow) {
  GridSpec spec;
  spec.extent = {1.0, 0.8, 1.0};
  spec.cells = {10, 8, 1};
  Grid grid(PETSC_COMM_WORLD, spec);
  Field ux(grid, Location::faceNormalTo(0), "ux"), uz(grid, Location::faceNormalTo(1), "uz");
  {
    auto a = ux.writeGhosted();
    forEach(ux.ghosted(), [&](int i, int j, int k) { a(i, j, k) = grid.faceCoordinate(0, i); });
    auto b = uz.writeGhosted();
    forEach(uz.ghosted(), [&](int i, int j, int k) { b(i, j, k) = -grid.faceCoordinate(1, j); });
  }
  Field ax(grid, Location::faceNormalTo(0), "ax"), az(grid, Location::faceNormalTo(1), "az");
  auto rx = ux.readGhosted();
  auto rz = uz.readGhosted();
  const std::array<ConstFieldView, 3> velocity{rx.view(), rz.view(), ConstFieldView()};
  const std::array<double, 3> h{grid.spacing(0), grid.spacing(1), 1.0};
  {
    auto out = ax.writeOwned();
    momentumAdvection(2, 0, h, ax.owned(), velocity, out.view());
    auto out_z = az.writeOwned();
    momentumAdvection(2, 1, h, az.owned(), velocity, out_z.view());
  }
  double worst = 0.0;
  auto vx = ax.readOwned();
  forEach(ax.owned(), [&](int i, int j, int k) {
    worst = std::max(worst, std::abs(vx(i, j, k) - grid.faceCoordinate(0, i)));
  });
  auto vz = az.readOwned();
  forEach(az.owned(), [&](int i, int j, int k) {
    worst = std::max(worst, std::abs(vz(i, j, k) - grid.faceCoordinate(1, j)));
  });
  EXPECT_LT(grid.max(worst), 1e-13);
}

TEST(VelocityBoundaries, WallAndOpenGhosts) {
  GridSpec spec;
  spec.cells = {6, 5, 1};
  Grid grid(PETSC_COMM_WORLD, spec);
  VelocityBoundaries bc;
  bc.sides[sideOf(0, false, 2)] = BoundaryKind::NoSlipWall;
  bc.sides[sideOf(0, true, 2)] = BoundaryKind::FreeSlipWall;
  bc.sides[sideOf(1, false, 2)] = BoundaryKind::NoSlipWall;
  bc.sides[sideOf(1, true, 2)] = BoundaryKind::Open;
  bc.wall_velocity[sideOf(1, false, 2)] = {2.0, 0.0, 0.0};  // bed moving at 2 m/s
  Field ux(grid, Location::faceNormalTo(0), "ux");
  ux.fill(1.0);
  ux.updateGhosts();
  fillVelocityGhosts(ux, 0, bc);
  auto u = ux.readGhosted();
  const IndexBox& box = ux.ghosted();
  const bool low_x = grid.touchesLow(0), high_x = grid.touchesHigh(0);
  const bool low_z = grid.touchesLow(1), high_z = grid.touchesHigh(1);
  const int j0 = std::max(box.lo[1], 0), i_mid = 3;
  if (low_x) {
    EXPECT_EQ(u(0, j0), 0.0);    // wall face
    EXPECT_EQ(u(-1, j0), -1.0);  // odd mirror of face 1
  }
  if (high_x) {
    EXPECT_EQ(u(6, j0), 0.0);
  }
  if (low_z && box.contains(i_mid, -1, 0)) {
    EXPECT_EQ(u(i_mid, -1), 2.0 * 2.0 - 1.0);  // no-slip at a bed moving at 2 m/s
  }
  if (high_z && box.contains(i_mid, 5, 0)) {
    EXPECT_EQ(u(i_mid, 5), 1.0);  // open: zero gradient
  }
}

// The point of the mass-consistent form: a uniform velocity stays uniform across a 1000:1
// density jump, because the momentum flux is the mass flux times the (uniform) velocity.
TEST(MomentumAdvection, MassConsistentFormKeepsUniformVelocityAcrossADensityJump) {
  GridSpec spec;
  spec.cells = {12, 10, 1};
  spec.periodic = {true, true, false};
  Grid grid(PETSC_COMM_WORLD, spec);
  Field ux(grid, Location::faceNormalTo(0), "ux"), uz(grid, Location::faceNormalTo(1), "uz");
  Field rho(grid, Location::faceNormalTo(0), "rho");
  ux.fill(0.7);
  uz.fill(-0.3);
  {
    auto r = rho.writeOwned();
    forEach(rho.owned(),
            [&](int i, int j, int k) { r(i, j, k) = (i < 6 && j < 4) ? 1000.0 : 1.0; });
  }
  for (Field* f : {&ux, &uz, &rho}) f->updateGhosts();
  Field mass(grid, Location::faceNormalTo(0), "m"), momentum(grid, Location::faceNormalTo(0), "p");
  {
    auto rx = ux.readGhosted();
    auto rz = uz.readGhosted();
    auto rr = rho.readGhosted();
    auto m = mass.writeOwned();
    auto p = momentum.writeOwned();
    const std::array<ConstFieldView, 3> velocity{rx.view(), rz.view(), ConstFieldView()};
    massConsistentMomentumAdvection(2, 0, {grid.spacing(0), grid.spacing(1), 1.0}, mass.owned(),
                                    velocity, rr.view(), m.view(), p.view());
  }
  const double dt = 0.01;
  double worst = 0.0, largest_mass_flux = 0.0;
  auto m = mass.readOwned();
  auto p = momentum.readOwned();
  auto r = rho.readOwned();
  forEach(mass.owned(), [&](int i, int j, int k) {
    const double u_new = (r(i, j, k) * 0.7 - dt * p(i, j, k)) / (r(i, j, k) - dt * m(i, j, k));
    worst = std::max(worst, std::abs(u_new - 0.7));
    largest_mass_flux = std::max(largest_mass_flux, std::abs(m(i, j, k)));
  });
  EXPECT_GT(grid.max(largest_mass_flux), 100.0);  // the jump really moves
  EXPECT_LT(grid.max(worst), 1e-13);
}

// The flux-consistent form (the air jet of issue 4): built from one PLIC VOF step's face fluxes,
// the face control volumes' transported density ρ_fⁿ − Δt M is the face density of the new γ at
// every face, so that no step hands over the energy ½ (ρ_f(γⁿ⁺¹) − ρ_new) u² (the upwind face
// density of the older form left up to 0.1 J/m per 0.4 s on Evangelista's sand A).
TEST(MomentumAdvection, FluxConsistentFormTransportsTheFaceDensityOfTheNewGamma) {
  GridSpec spec;
  spec.cells = {24, 20, 1};
  spec.periodic = {true, true, false};
  Grid grid(PETSC_COMM_WORLD, spec);
  const double hx = grid.spacing(0), hz = grid.spacing(1), dt = 0.01;
  const double rho_heavy = 1000.0, rho_light = 1.2;
  FieldSet fields(grid);
  Field& gamma = fields.add("gamma", Location::cell());
  Field& ux = fields.add(velocityFieldName(0, 2), Location::faceNormalTo(0));
  Field& uz = fields.add(velocityFieldName(1, 2), Location::faceNormalTo(1));
  {
    // A disc of radius 0.3 (cell fractions from 8 x 8 samples) in the cellular flow of
    // ψ = sin(2πx) sin(2πz) / (2π) at the cell corners: u = ∂ψ/∂z, w = −∂ψ/∂x as differences
    // of ψ, so ∇·u = 0 to round-off in every cell.
    auto g = gamma.writeOwned();
    forEach(gamma.owned(), [&](int i, int j, int k) {
      int inside = 0;
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 8; ++b) {
          const double x = (i + (a + 0.5) / 8) * hx - 0.45, z = (j + (b + 0.5) / 8) * hz - 0.4;
          inside += x * x + z * z < 0.09 ? 1 : 0;
        }
      g(i, j, k) = inside / 64.0;
    });
    const auto psi = [&](int i, int j) {
      return std::sin(2 * std::numbers::pi * i * hx) * std::sin(2 * std::numbers::pi * j * hz) /
             (2 * std::numbers::pi);
    };
    auto u = ux.writeOwned();
    forEach(ux.owned(), [&](int i, int j, int) { u(i, j) = (psi(i, j + 1) - psi(i, j)) / hz; });
    auto w = uz.writeOwned();
    forEach(uz.owned(), [&](int i, int j, int) { w(i, j) = -(psi(i + 1, j) - psi(i, j)) / hx; });
  }
  for (Field* f : {&gamma, &ux, &uz}) f->updateGhosts();
  // ρ_f of a γ: the mean of the two cells' γ through the mixture rule (periodic: no boundary).
  const auto faceDensities = [&](int axis, std::vector<double>& out) {
    out.clear();
    auto g = gamma.readGhosted();
    forEach(grid.owned(Location::faceNormalTo(axis)), [&](int i, int j, int k) {
      const double mean = 0.5 * (g(i, j, k) + g(i - (axis == 0), j - (axis == 1), k));
      out.push_back(mixtureDensity(mean, rho_heavy, rho_light));
    });
  };
  std::array<std::vector<double>, 2> old_density, new_density;
  for (int a = 0; a < 2; ++a) faceDensities(a, old_density[static_cast<std::size_t>(a)]);
  Field fx(grid, Location::faceNormalTo(0), "fx"), fz(grid, Location::faceNormalTo(1), "fz");
  const std::array<Field*, 3> fluxes{&fx, &fz, nullptr};
  VolumeFractionTransport transport(grid, VofFluxScheme::Plic);
  transport.advect(fields, dt, 0, nullptr, &fluxes);
  for (int a = 0; a < 2; ++a) faceDensities(a, new_density[static_cast<std::size_t>(a)]);
  // m_b = ρ_light u_b + (ρ_heavy − ρ_light) F_b h_b / Δt.
  for (int a = 0; a < 2; ++a) {
    Field& flux = *fluxes[static_cast<std::size_t>(a)];
    Field& velocity = a == 0 ? ux : uz;
    {
      auto m = flux.writeOwned();
      auto u = velocity.readOwned();
      forEach(flux.owned(), [&](int i, int j, int k) {
        m(i, j, k) =
            rho_light * u(i, j, k) + (rho_heavy - rho_light) * m(i, j, k) * grid.spacing(a) / dt;
      });
    }
    flux.updateGhosts();
  }
  double worst = 0.0, largest_change = 0.0;
  auto rx = ux.readGhosted();
  auto rz = uz.readGhosted();
  auto mx = fx.readGhosted();
  auto mz = fz.readGhosted();
  const std::array<ConstFieldView, 3> velocity{rx.view(), rz.view(), ConstFieldView()};
  const std::array<ConstFieldView, 3> mass_flux{mx.view(), mz.view(), ConstFieldView()};
  for (int a = 0; a < 2; ++a) {
    const Location at = Location::faceNormalTo(a);
    Field mass(grid, at, "m"), momentum(grid, at, "p"), upwind(grid, at, "p_up");
    {
      auto m = mass.writeOwned();
      auto p = momentum.writeOwned();
      auto q = upwind.writeOwned();
      fluxConsistentMomentumAdvection(2, a, {hx, hz, 1.0}, grid.owned(at), velocity, mass_flux,
                                      m.view(), p.view(), q.view());
    }
    auto m = mass.readOwned();
    std::size_t n = 0;
    const auto slot = static_cast<std::size_t>(a);
    forEach(grid.owned(at), [&](int i, int j, int k) {
      const double transported = old_density[slot][n] - dt * m(i, j, k);
      worst = std::max(worst, std::abs(transported - new_density[slot][n]) / rho_heavy);
      largest_change =
          std::max(largest_change, std::abs(new_density[slot][n] - old_density[slot][n]));
      ++n;
    });
  }
  EXPECT_GT(grid.max(largest_change), 50.0);  // the disc really moves
  EXPECT_LT(grid.max(worst), 1e-12);
}

TEST(MomentumAdvection, AdvectedVelocityFallsBackToUpwindOutsideTheNeighbourRange) {
  // Within [lower, upper]: the van Leer update (ρ_old u − Δt P) / ρ_new.
  AdvectedVelocity kept = advectedVelocityWithinBounds(10.0, 5.0, 1.0, 0.1, 20.0, 30.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(kept.value, 1.6);
  EXPECT_FALSE(kept.fell_back);
  // A control volume that empties: van Leer leaves the range, the upwind update is inside it.
  AdvectedVelocity upwind = advectedVelocityWithinBounds(10.0, 1.0, 1.0, 0.1, 50.0, 85.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(upwind.value, 1.5);
  EXPECT_TRUE(upwind.fell_back);
  // Both outside: the upwind one clamped.
  AdvectedVelocity clamped =
      advectedVelocityWithinBounds(10.0, 1.0, 1.0, 0.1, 50.0, 70.0, 0.0, 2.0);
  EXPECT_DOUBLE_EQ(clamped.value, 2.0);
  EXPECT_TRUE(clamped.fell_back);
}

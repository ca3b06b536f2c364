// Momentum advection (numerics/momentum_advection.hpp) and velocity ghosts
// (numerics/velocity_boundaries.hpp).
#include <gtest/gtest.h>
#include <petscsys.h>

#include <cmath>

#include "granflow/grid/field.hpp"
#include "granflow/numerics/momentum_advection.hpp"
#include "granflow/numerics/velocity_boundaries.hpp"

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

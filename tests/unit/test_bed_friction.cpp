// Coulomb wall friction cap (physics/bed_friction.hpp).
#include <gtest/gtest.h>

#include "granflow/physics/bed_friction.hpp"

namespace granflow {
namespace {

TEST(BedFriction, CapGivesTheFrictionStressAtTheSlipShearRate) {
  const double mu = 0.3, sigma = 800.0, slip = 0.2, half_cell = 0.0025;
  const double cap = coulombWallViscosityCap(mu, sigma, slip, half_cell, 1e-6);
  EXPECT_NEAR(cap * slip / half_cell, mu * sigma, 1e-10);  // wall stress = μ σ
  // Sign of the slip does not matter; negative normal stress carries no friction.
  EXPECT_DOUBLE_EQ(coulombWallViscosityCap(mu, sigma, -slip, half_cell, 1e-6), cap);
  EXPECT_EQ(coulombWallViscosityCap(mu, -5.0, slip, half_cell, 1e-6), 0.0);
  EXPECT_EQ(coulombWallViscosityCap(0.0, sigma, slip, half_cell, 1e-6), 0.0);  // free slip
}

TEST(BedFriction, RestUsesTheShearRateFloor) {
  EXPECT_DOUBLE_EQ(coulombWallViscosityCap(0.5, 100.0, 0.0, 0.01, 1e-3), 0.5 * 100.0 / 1e-3);
}

}  // namespace
}  // namespace granflow

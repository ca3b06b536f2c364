// Shear stress of a heavy phase on a no-slip wall from the state at the wall
// (physics/wall_stress.hpp).
#include <gtest/gtest.h>

#include "granflow/physics/wall_stress.hpp"

namespace granflow {
namespace {

constexpr double kAirViscosity = 1.8e-5;

TEST(WallStress, WallPressureCarriesTheCellsWeightThroughTheHalfCell) {
  // Bed (low wall), gravity down: a film cell of γ = 0.06 of grains of 1550 kg/m³ whose centre
  // pressure is half its weight ends at its whole weight on the bed.
  const double h = 0.005, g = -9.81, rho = 0.06 * 1550.0;
  const double weight = rho * 9.81 * h;
  EXPECT_NEAR(wallPressure(0.5 * weight, rho, g, h, false), weight, 1e-12);
  // A ceiling (high wall) under the same gravity: the pressure falls towards it.
  EXPECT_NEAR(wallPressure(0.5 * weight, rho, g, h, true), 0.0, 1e-12);
  // No gravity along the normal (a side wall): the centre's pressure.
  EXPECT_EQ(wallPressure(42.0, rho, 0.0, h, false), 42.0);
}

TEST(WallStress, FrictionalPhaseCarriesMuTimesTheNormalStressWhateverItsCoverage) {
  const RheologyModel grains = ConstantFriction{0.48};
  const double sigma = 31.7, pore = 2.0, shear_rate = 40.0;
  for (const double coverage : {1.0, 0.5, 0.1}) {
    const WallContact contact{coverage, pore + sigma, pore, shear_rate};
    const double eta = wallViscosity(grains, {}, contact, kAirViscosity);
    // μ σ_n from the grains (at s + δ, the regularised shear rate); the air on the uncovered part
    // adds (1 − c) η_air.
    const double grains_eta = 0.48 * sigma / (shear_rate + kDefaultStrainRateFloor);
    EXPECT_NEAR(eta, grains_eta + (1.0 - coverage) * kAirViscosity, 1e-14)
        << "coverage " << coverage;
  }
  // Held: below the cap's shear rate the wall viscosity is the cap, as in the cells.
  const Regularisation regularisation{};
  const WallContact at_rest{1.0, pore + sigma, pore, 0.0};
  EXPECT_DOUBLE_EQ(wallViscosity(grains, regularisation, at_rest, kAirViscosity),
                   regularisation.viscosity_max);
}

TEST(WallStress, MuOfITakesTheInertialNumberOfTheCoveredPart) {
  const MuOfI beads{0.48, 0.73, 0.279, 0.7e-3, 2500.0};
  const double sigma = 30.0, shear_rate = 50.0, coverage = 0.25;
  const double eta = wallViscosity(beads, {}, {coverage, sigma, 0.0, shear_rate}, 0.0);
  const double s = shear_rate + kDefaultStrainRateFloor;  // the regularised shear rate
  const double inertial = inertialNumber(s, sigma / coverage, 0.7e-3, 2500.0);
  EXPECT_NEAR(eta * s, muOfI(inertial, 0.48, 0.73, 0.279) * sigma, 1e-12);
}

TEST(WallStress, NewtonianPhaseIsWeightedByItsCoverageAndAirKeepsItsOwn) {
  const RheologyModel water = Newtonian{1e-3};
  Regularisation loose{};
  loose.viscosity_min = 0.0;
  EXPECT_NEAR(wallViscosity(water, loose, {0.3, 100.0, 0.0, 5.0}, kAirViscosity),
              0.3 * 1e-3 + 0.7 * kAirViscosity, 1e-15);
  // No heavy phase on the wall face: the light phase's viscosity, whatever the pressure.
  EXPECT_EQ(wallViscosity(ConstantFriction{0.5}, {}, {0.0, 500.0, 0.0, 5.0}, kAirViscosity),
            kAirViscosity);
  // Suction (σ_n < 0) gives no friction: the viscosity floor only.
  EXPECT_DOUBLE_EQ(wallViscosity(ConstantFriction{0.5}, {}, {1.0, -10.0, 0.0, 5.0}, 0.0),
                   kDefaultViscosityMin);
}

}  // namespace
}  // namespace granflow

// The atmospheric surface condition (physics/atmospheric_boundary.hpp): the branch a face takes
// and the Green-Ampt ponding time, against closed forms.

#include <gtest/gtest.h>

#include <cmath>

#include "granflow/physics/atmospheric_boundary.hpp"

namespace granflow {
namespace {

// q = clamp(r, q_dry, q_ponded): the potential flux while the limits allow it.
TEST(AtmosphericBoundary, BranchByThePotentialFlux) {
  EXPECT_EQ(atmosphericMode(2e-6, -1e-5, 5e-6), AtmosphericMode::Flux);
  EXPECT_EQ(atmosphericMode(6e-6, -1e-5, 5e-6), AtmosphericMode::Ponded);  // rain the soil refuses
  EXPECT_EQ(atmosphericMode(-2e-5, -1e-5, 5e-6),
            AtmosphericMode::Dry);  // evaporation it cannot feed
  EXPECT_EQ(atmosphericMode(-5e-6, -1e-5, 5e-6), AtmosphericMode::Flux);
  EXPECT_EQ(atmosphericMode(5e-6, -1e-5, 5e-6), AtmosphericMode::Flux);  // at the limit: the flux
}

// Brooks-Corey: K/Ks = (h_b/|h|)^η, η = 3λ + 2, beyond the air entry and 1 within it, so
// G = h_b + h_b (1 − (h_b/|h_i|)^(η−1)) / (η − 1).
TEST(AtmosphericBoundary, CapillaryDriveOfBrooksCorey) {
  SoilHydraulics soil;
  soil.model = RetentionModel::BrooksCorey;
  soil.theta_r = 0.05;
  soil.theta_s = 0.4;
  soil.saturated_conductivity = 1e-5;
  soil.air_entry = 0.2;
  soil.lambda = 0.5;
  const double eta = 3 * soil.lambda + 2, hi = -3.0;
  const double exact = 0.2 + 0.2 * (1.0 - std::pow(0.2 / 3.0, eta - 1.0)) / (eta - 1.0);
  EXPECT_NEAR(capillaryDrive(soil, hi), exact, 1e-6 * exact);
  // t_p = G Δθ / (r/Ks − 1) / r; none at or below Ks.
  const double deficit = 0.4 - waterContent(soil, hi);
  EXPECT_NEAR(greenAmptPondingTime(soil, hi, 4e-5), exact * deficit / 3.0 / 4e-5,
              1e-6 * exact * deficit / 3.0 / 4e-5);
  EXPECT_TRUE(std::isinf(greenAmptPondingTime(soil, hi, 1e-5)));
  EXPECT_TRUE(std::isinf(greenAmptPondingTime(soil, hi, 5e-6)));
}

}  // namespace
}  // namespace granflow

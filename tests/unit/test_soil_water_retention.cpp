// Constitutive relations of the Richards solver (physics/soil_water_retention.hpp): values at
// known heads and the analytic derivatives C = dθ/dh and dK/dh against central differences.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "granflow/physics/soil_water_retention.hpp"

using namespace granflow;

namespace {

// The parameters every model has: θr, θs and Ks (m/s).
SoilHydraulics soil(RetentionModel model, double theta_r, double theta_s, double conductivity) {
  SoilHydraulics s;
  s.model = model;
  s.theta_r = theta_r;
  s.theta_s = theta_s;
  s.saturated_conductivity = conductivity;
  return s;
}

// van Genuchten-Mualem with α (1/m) and n.
SoilHydraulics vanGenuchten(double theta_r, double theta_s, double conductivity, double alpha,
                            double n) {
  SoilHydraulics s = soil(RetentionModel::VanGenuchten, theta_r, theta_s, conductivity);
  s.alpha = alpha;
  s.n = n;
  return s;
}

// Celia et al. (1990) problem 2 sand (SI), n = 2.
SoilHydraulics celiaVanGenuchten() {
  return vanGenuchten(0.102, 0.368, 9.22e-5, 3.35, 2.0);
}

// Urea, dissertation Table 5.2 (steep curve, n = 10).
SoilHydraulics urea() {
  return vanGenuchten(0.01, 0.42, 0.00851, 30.0, 10.0);
}

// Celia et al. (1990) problem 1 (Haverkamp sand, h in cm).
SoilHydraulics celiaHaverkamp() {
  SoilHydraulics s = soil(RetentionModel::Haverkamp, 0.075, 0.287, 9.44e-5);
  s.alpha = 1.611e6;
  s.beta = 3.96;
  s.a = 1.175e6;
  s.gamma = 4.74;
  s.head_scale = 0.01;
  return s;
}

SoilHydraulics brooksCorey() {
  SoilHydraulics s = soil(RetentionModel::BrooksCorey, 0.05, 0.4, 1e-4);
  s.air_entry = 0.2;
  s.lambda = 0.7;
  return s;
}

// Central-difference check of C and dK/dh at heads well inside the unsaturated branch.
void expectDerivatives(const SoilHydraulics& soil, const std::vector<double>& heads) {
  for (double h : heads) {
    const double dh = 1e-6 * std::max(1.0, std::fabs(h));
    const SoilPoint p = evaluateSoil(soil, h);
    const SoilPoint lo = evaluateSoil(soil, h - dh), hi = evaluateSoil(soil, h + dh);
    const double c_fd = (hi.theta - lo.theta) / (2 * dh);
    const double k_fd = (hi.conductivity - lo.conductivity) / (2 * dh);
    EXPECT_NEAR(p.capacity, c_fd, 1e-6 * std::fabs(c_fd) + 1e-12) << "h = " << h;
    EXPECT_NEAR(p.dconductivity, k_fd, 1e-5 * std::fabs(k_fd) + 1e-16) << "h = " << h;
    EXPECT_GT(p.capacity, 0.0) << "h = " << h;
    EXPECT_GT(p.dconductivity, 0.0) << "h = " << h;
  }
}

}  // namespace

TEST(SoilWaterRetention, SaturatedAtNonNegativeHead) {
  for (const SoilHydraulics& s : {celiaVanGenuchten(), celiaHaverkamp(), brooksCorey()})
    for (double h : {0.0, 0.5}) {
      const SoilPoint p = evaluateSoil(s, h);
      EXPECT_DOUBLE_EQ(p.theta, s.theta_s);
      EXPECT_DOUBLE_EQ(p.conductivity, s.saturated_conductivity);
      EXPECT_DOUBLE_EQ(p.capacity, 0.0);
      EXPECT_DOUBLE_EQ(saturation(s, h), 1.0);
    }
}

TEST(SoilWaterRetention, VanGenuchtenValues) {
  const SoilHydraulics s = celiaVanGenuchten();
  // h = −1/α: (α|h|)^n = 1, Se = 2^−1/2.
  const double se = 1.0 / std::sqrt(2.0);
  const SoilPoint p = evaluateSoil(s, -1.0 / 3.35);
  EXPECT_NEAR(p.theta, 0.102 + 0.266 * se, 1e-14);
  const double f = 1.0 - std::pow(1.0 - std::pow(se, 2.0), 0.5);
  EXPECT_NEAR(p.conductivity, 9.22e-5 * std::sqrt(se) * f * f, 1e-18);
  // Dry end: θ → θr, K → 0.
  EXPECT_NEAR(waterContent(s, -1e4), 0.102, 1e-4);
  EXPECT_LT(conductivity(s, -10.0), 1e-9);
}

TEST(SoilWaterRetention, VanGenuchtenDerivativesMatchFiniteDifferences) {
  expectDerivatives(celiaVanGenuchten(), {-10.0, -2.0, -0.75, -0.3, -0.05, -0.01});
  expectDerivatives(urea(), {-0.2, -0.05, -0.033, -0.02, -0.005});
}

// The steep urea curve (n = 10) far from saturation and just below it: (α|h|)^n under- and
// overflows toward 0 and 1e30+, and the three-pow evaluation must stay finite and ordered.
TEST(SoilWaterRetention, VanGenuchtenSteepCurveStaysFinite) {
  for (double h : {-1e-12, -1e-6, -0.4, -3.0, -100.0, -1e4}) {
    const SoilPoint p = evaluateSoil(urea(), h);
    EXPECT_TRUE(std::isfinite(p.theta) && std::isfinite(p.capacity) &&
                std::isfinite(p.conductivity) && std::isfinite(p.dconductivity))
        << "h = " << h;
    EXPECT_GE(p.theta, urea().theta_r) << "h = " << h;
    EXPECT_LE(p.theta, urea().theta_s) << "h = " << h;
    EXPECT_GE(p.capacity, 0.0) << "h = " << h;
    EXPECT_GE(p.conductivity, 0.0) << "h = " << h;
    EXPECT_GE(p.dconductivity, 0.0) << "h = " << h;
  }
}

TEST(SoilWaterRetention, HaverkampValuesAndDerivatives) {
  const SoilHydraulics s = celiaHaverkamp();
  // Celia problem 1 initial and boundary heads: −61.5 cm and −20.7 cm.
  const double s1 = std::pow(61.5, 3.96);
  EXPECT_NEAR(waterContent(s, -0.615), 0.075 + 1.611e6 * 0.212 / (1.611e6 + s1), 1e-14);
  EXPECT_NEAR(conductivity(s, -0.207), 9.44e-5 * 1.175e6 / (1.175e6 + std::pow(20.7, 4.74)), 1e-18);
  expectDerivatives(s, {-0.9, -0.615, -0.4, -0.207, -0.05});
}

TEST(SoilWaterRetention, BrooksCoreyValuesAndDerivatives) {
  const SoilHydraulics s = brooksCorey();
  EXPECT_DOUBLE_EQ(waterContent(s, -0.1), 0.4);  // above the air-entry head
  const double se = std::pow(0.2 / 0.8, 0.7);
  EXPECT_NEAR(waterContent(s, -0.8), 0.05 + 0.35 * se, 1e-14);
  EXPECT_NEAR(conductivity(s, -0.8), 1e-4 * std::pow(se, 3.0 + 2.0 / 0.7), 1e-18);
  expectDerivatives(s, {-5.0, -0.8, -0.25});
}

TEST(SoilWaterRetention, ValidationNamesTheParameter) {
  EXPECT_EQ(validationError(celiaVanGenuchten()), "");
  SoilHydraulics s = celiaVanGenuchten();
  s.n = 1.0;
  EXPECT_NE(validationError(s).find("n must be > 1"), std::string::npos);
  s = celiaHaverkamp();
  s.theta_s = 0.05;
  EXPECT_NE(validationError(s).find("theta_s"), std::string::npos);
  s = brooksCorey();
  s.air_entry = 0.0;
  EXPECT_NE(validationError(s).find("air_entry"), std::string::npos);
}

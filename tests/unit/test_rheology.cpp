// Effective viscosity models, regularisation and the parser table (physics/rheology.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/physics/rheology.hpp"

using namespace granflow;

namespace {

// Bounds far away and δ negligible, so hand-computed values of the raw formulas apply.
const Regularisation kLoose{1e-12, 0.0, 1e12};

RheologyState state(double strain_rate_norm, double pressure, double pore_pressure = 0.0) {
  return {strain_rate_norm, pressure, pore_pressure, 1.0};
}

void expectNoFlags(const RheologyResult& r) {
  EXPECT_FALSE(r.pressure_clipped);
  EXPECT_FALSE(r.capped);
  EXPECT_FALSE(r.floored);
  EXPECT_FALSE(r.invalid_input);
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(RheologyDiagnostics, InertialNumberFrictionAndYieldFunction) {
  const MuOfI beads{0.48, 0.73, 0.279, 0.7e-3, 2500.0};
  const RheologyState state{10.0, 500.0, 0.0, 1.0};
  const double eta = effectiveViscosity(beads, state).eta;
  const RheologyDiagnostics d = rheologyDiagnostics(beads, state, eta);
  const double expected_i = 10.0 * 0.7e-3 / std::sqrt(500.0 / 2500.0);
  EXPECT_NEAR(d.inertial_number, expected_i, 1e-14);
  EXPECT_NEAR(d.friction_coefficient, muOfI(expected_i, 0.48, 0.73, 0.279), 1e-14);
  // Flowing (η = μ p/‖D‖, uncapped): on the yield surface, F = 0 up to the δ regularisation.
  EXPECT_NEAR(d.yield_function, 0.0, 1e-4 * 500.0);
  // A capped (rigid) cell is inside the yield surface: F < 0.
  const RheologyState rest{1e-9, 500.0, 0.0, 1.0};
  const double eta_rest = effectiveViscosity(beads, rest).eta;
  EXPECT_LT(rheologyDiagnostics(beads, rest, eta_rest).yield_function, 0.0);
  // Constant friction: I is 0, μ = tan φ; Newtonian: F = ‖τ‖.
  const ConstantFriction sand = ConstantFriction::fromFrictionAngleDegrees(30.0);
  EXPECT_EQ(rheologyDiagnostics(sand, state, 1.0).inertial_number, 0.0);
  EXPECT_NEAR(rheologyDiagnostics(sand, state, 1.0).yield_function,
              10.0 - std::tan(30.0 * std::numbers::pi / 180.0) * 500.0, 1e-9);
  EXPECT_DOUBLE_EQ(rheologyDiagnostics(Newtonian{2.0}, state, 2.0).yield_function, 20.0);
}

}  // namespace

// ---- values in known states ------------------------------------------------------------------

TEST(Rheology, NewtonianIsConstant) {
  const RheologyModel model = Newtonian{0.7};
  for (double strain_rate : {0.0, 1e-3, 1.0, 1e3}) {
    const RheologyResult r = effectiveViscosity(model, state(strain_rate, 1e4));
    EXPECT_EQ(r.eta, 0.7);
    EXPECT_EQ(r.d_eta_d_strain_rate, 0.0);
    expectNoFlags(r);
  }
}

TEST(Rheology, HerschelBulkleyHandValue) {
  // τ_y = 10 Pa, K = 2 Pa s^0.5, n = 0.5, ‖D‖ = 4 1/s: η = 10/4 + 2/sqrt(4) = 3.5 Pa s,
  // dη/d‖D‖ = −10/16 + 2 (−0.5) 4^(−1.5) = −0.625 − 0.125 = −0.75 Pa s².
  const RheologyResult r =
      effectiveViscosity(HerschelBulkley{10.0, 2.0, 0.5}, state(4.0, kNaN), kLoose);
  EXPECT_NEAR(r.eta, 3.5, 1e-11);
  EXPECT_NEAR(r.d_eta_d_strain_rate, -0.75, 1e-11);
  expectNoFlags(r);
}

TEST(Rheology, BinghamWithoutYieldStressEqualsNewtonian) {
  const RheologyModel bingham = HerschelBulkley::bingham(0.0, 0.7);
  for (double strain_rate : {0.0, 1e-3, 1.0, 1e3}) {
    const RheologyResult b = effectiveViscosity(bingham, state(strain_rate, 0.0));
    const RheologyResult n = effectiveViscosity(Newtonian{0.7}, state(strain_rate, 0.0));
    EXPECT_DOUBLE_EQ(b.eta, n.eta);
    EXPECT_EQ(b.d_eta_d_strain_rate, 0.0);
  }
  // With a yield stress: τ_y/‖D‖ + η_p.
  const RheologyResult r =
      effectiveViscosity(HerschelBulkley::bingham(5.0, 0.7), state(2.0, 0.0), kLoose);
  EXPECT_NEAR(r.eta, 2.5 + 0.7, 1e-11);
}

TEST(Rheology, ConstantFrictionHandValue) {
  // φ = 30°: μ = tan 30° = 0.57735..., p = 1000 Pa, ‖D‖ = 2 1/s: η = μ p/‖D‖ = 288.675... Pa s.
  const ConstantFriction model = ConstantFriction::fromFrictionAngleDegrees(30.0);
  EXPECT_NEAR(model.friction_coefficient, 1.0 / std::sqrt(3.0), 1e-15);
  const RheologyResult r = effectiveViscosity(model, state(2.0, 1000.0), kLoose);
  EXPECT_NEAR(r.eta, 288.67513459481285, 1e-9);
  EXPECT_NEAR(r.d_eta_d_strain_rate, -288.67513459481285 / 2.0, 1e-9);
  expectNoFlags(r);
  EXPECT_NEAR(frictionCoefficientFromAngleDegrees(45.0), 1.0, 1e-15);
}

TEST(Rheology, MuOfIHandValue) {
  // Glass beads (Table 4.1: d = 0.7 mm, ρp = 2500 kg/m³), μs = 0.38, μ2 = 0.64, I0 = 0.3;
  // p = 1000 Pa, ‖D‖ = 10 1/s: I = 10 × 7e-4 / sqrt(0.4) = 0.0110680, μ = 0.389251, η = 38.9251.
  const MuOfI model{0.38, 0.64, 0.3, 0.7e-3, 2500.0};
  const double inertial = inertialNumber(10.0, 1000.0, 0.7e-3, 2500.0);
  EXPECT_NEAR(inertial, 0.011067971810589328, 1e-15);
  // eq 4.19 in the text's own form.
  const double mu = 0.38 + (0.64 - 0.38) / (0.3 / inertial + 1.0);
  EXPECT_NEAR(muOfI(inertial, 0.38, 0.64, 0.3), mu, 1e-15);
  const RheologyResult r = effectiveViscosity(model, state(10.0, 1000.0), kLoose);
  EXPECT_NEAR(r.eta, 38.92509449108617, 1e-9);
  EXPECT_NEAR(r.eta, mu * 1000.0 / 10.0, 1e-9);
  expectNoFlags(r);
}

TEST(Rheology, SaturatedMixtureHandValue) {
  // φ = 35°, c = 0.3 Pa, k = 0.3 Pa s^n, n = 0.33 (§6.1.2); p = 3000 Pa, p_w = 1000 Pa,
  // ‖D‖ = 2 1/s: η = (c + tan35° × 2000)/2 + 0.3 × 2^(−0.67) = 700.546090... Pa s.
  const SaturatedMixture model{ConstantFriction::fromFrictionAngleDegrees(35.0), 0.3, 0.3, 0.33};
  const RheologyResult r = effectiveViscosity(model, state(2.0, 3000.0, 1000.0), kLoose);
  EXPECT_NEAR(r.eta, 700.546090215888, 1e-9);
  expectNoFlags(r);
  // Dry limit (c = 0, k = 0) is the constant friction model on the same p − p_w.
  const SaturatedMixture dry{ConstantFriction{0.6}, 0.0, 0.0, 0.33};
  EXPECT_DOUBLE_EQ(effectiveViscosity(dry, state(3.0, 500.0, 0.0)).eta,
                   effectiveViscosity(ConstantFriction{0.6}, state(3.0, 500.0)).eta);
  // μ(I) friction on p_eff with the grain density: equals MuOfI at p = p_eff.
  const MuOfI mu_of_i{0.38, 0.64, 0.3, 0.7e-3, 2500.0};
  const SaturatedMixture wet{mu_of_i, 0.0, 0.0, 0.5};
  EXPECT_DOUBLE_EQ(effectiveViscosity(wet, state(5.0, 1500.0, 500.0)).eta,
                   effectiveViscosity(mu_of_i, state(5.0, 1000.0)).eta);
}

TEST(Rheology, DryGrainsAreConfinedByThePressureAboveTheAirInTheirPores) {
  // Dry friction on p − p_w (the air at rest in the pores): a grain at the free surface, where
  // p equals the air's pressure, is unconfined (η = η_min); below it only the excess counts.
  const Regularisation reg{};
  for (const RheologyModel& model :
       {RheologyModel{ConstantFriction{0.5}}, RheologyModel{MuOfI{0.32, 0.6, 0.4, 5e-3, 2500.0}}}) {
    SCOPED_TRACE(std::string(rheologyModelName(model)));
    const RheologyResult surface = effectiveViscosity(model, state(2.0, 6.0, 6.0), reg);
    EXPECT_EQ(surface.eta, reg.viscosity_min);
    EXPECT_TRUE(surface.floored);
    EXPECT_DOUBLE_EQ(effectiveViscosity(model, state(2.0, 806.0, 6.0), reg).eta,
                     effectiveViscosity(model, state(2.0, 800.0, 0.0), reg).eta);
    EXPECT_TRUE(effectiveViscosity(model, state(2.0, 5.0, 6.0), reg).pressure_clipped);
    const RheologyDiagnostics d = rheologyDiagnostics(model, state(2.0, 806.0, 6.0), 100.0);
    const RheologyDiagnostics reference = rheologyDiagnostics(model, state(2.0, 800.0, 0.0), 100.0);
    EXPECT_DOUBLE_EQ(d.yield_function, reference.yield_function);
    EXPECT_DOUBLE_EQ(d.inertial_number, reference.inertial_number);
  }
}

// ---- limits --------------------------------------------------------------------------------

TEST(Rheology, MuOfITendsToMuSAndMu2) {
  EXPECT_EQ(muOfI(0.0, 0.38, 0.64, 0.3), 0.38);
  EXPECT_NEAR(muOfI(1e-12, 0.38, 0.64, 0.3), 0.38, 1e-12);
  EXPECT_NEAR(muOfI(1e12, 0.38, 0.64, 0.3), 0.64, 1e-12);
  EXPECT_EQ(muOfI(kInf, 0.38, 0.64, 0.3), 0.64);
  EXPECT_EQ(muOfI(kInertialNumberMax, 0.38, 0.64, 0.3),
            0.38 + 0.26 * kInertialNumberMax / (0.3 + kInertialNumberMax));
  // Through the model: high pressure / slow shear (I → 0) gives μs p/‖D‖, low pressure / fast
  // shear (I → ∞) gives μ2 p/‖D‖.
  const MuOfI model{0.38, 0.64, 0.3, 1e-3, 2500.0};
  const double slow = 1e-4, fast = 1e6;  // I = 5e-9 and 5e7
  EXPECT_NEAR(effectiveViscosity(model, state(slow, 1e6), kLoose).eta / (1e6 / slow), 0.38, 1e-8);
  EXPECT_NEAR(effectiveViscosity(model, state(fast, 1e-6), kLoose).eta / (1e-6 / fast), 0.64, 1e-8);
}

TEST(Rheology, ConstantFrictionEqualsMuOfIWithEqualAngles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> log_strain(-3.0, 3.0), log_pressure(0.0, 5.0);
  const double mu = 0.55;
  const MuOfI flat{mu, mu, 0.3, 1e-3, 2500.0};
  for (int i = 0; i < 100; ++i) {
    const RheologyState s =
        state(std::pow(10.0, log_strain(rng)), std::pow(10.0, log_pressure(rng)));
    const RheologyResult a = effectiveViscosity(ConstantFriction{mu}, s);
    const RheologyResult b = effectiveViscosity(flat, s);
    EXPECT_NEAR(a.eta, b.eta, 1e-13 * a.eta);
    EXPECT_NEAR(a.d_eta_d_strain_rate, b.d_eta_d_strain_rate,
                1e-13 * std::abs(a.d_eta_d_strain_rate));
    EXPECT_EQ(a.capped, b.capped);
  }
}

TEST(Rheology, InertialNumberIsFiniteAtZeroPressure) {
  EXPECT_EQ(inertialNumber(1.0, 0.0, 1e-3, 2500.0), kInertialNumberMax);
  EXPECT_EQ(inertialNumber(1.0, -50.0, 1e-3, 2500.0), kInertialNumberMax);
  EXPECT_EQ(inertialNumber(1.0, 1e-300, 1e-3, 2500.0), kInertialNumberMax);
  EXPECT_EQ(inertialNumber(0.0, 0.0, 1e-3, 2500.0), 0.0);
  EXPECT_EQ(inertialNumber(0.0, 1e-320, 1e-3, 2500.0), 0.0);
  EXPECT_TRUE(std::isfinite(inertialNumber(1e300, 0.0, 1e-3, 2500.0)));
}

// ---- regularisation --------------------------------------------------------------------------

TEST(Rheology, DefaultRegularisationIsValidAndDescribed) {
  const Regularisation r{};
  EXPECT_EQ(r.strain_rate_floor, kDefaultStrainRateFloor);
  EXPECT_EQ(r.viscosity_min, kDefaultViscosityMin);
  EXPECT_EQ(r.viscosity_max, kDefaultViscosityMax);
  EXPECT_EQ(validationError(r), "");
  // ρ g H² / η_max for a 0.3 m PET-like column: ≈ 1.3 cm/s.
  EXPECT_NEAR(creepVelocityScale(1500.0, 9.81, 0.3, r.viscosity_max), 0.0132435, 1e-7);
  const std::string text = describeRegularisation(r);
  EXPECT_NE(text.find("eta_max"), std::string::npos);
  EXPECT_NE(text.find("strain_rate_floor"), std::string::npos);
  EXPECT_NE(validationError(Regularisation{0.0, 1e-3, 1e5}), "");
  EXPECT_NE(validationError(Regularisation{1e-6, 10.0, 1.0}), "");
  EXPECT_NE(validationError(Regularisation{1e-6, 1e-3, kInf}), "");
}

TEST(Rheology, CapIsActiveAtRest) {
  // ‖D‖ = 0: μ p/δ = 0.5 × 1000 / 1e-6 = 5e8 > η_max.
  const Regularisation reg{};
  const RheologyResult r = effectiveViscosity(ConstantFriction{0.5}, state(0.0, 1000.0), reg);
  EXPECT_EQ(r.eta, reg.viscosity_max);
  EXPECT_EQ(r.d_eta_d_strain_rate, 0.0);
  EXPECT_TRUE(r.capped);
  EXPECT_FALSE(r.floored);
  // Just below and above the switch ‖D‖ + δ = μ p/η_max = 5e-3 1/s.
  const double switch_rate = 0.5 * 1000.0 / reg.viscosity_max - reg.strain_rate_floor;
  EXPECT_TRUE(effectiveViscosity(ConstantFriction{0.5}, state(0.99 * switch_rate, 1e3)).capped);
  const RheologyResult above =
      effectiveViscosity(ConstantFriction{0.5}, state(1.01 * switch_rate, 1e3));
  EXPECT_FALSE(above.capped);
  EXPECT_LT(above.eta, reg.viscosity_max);
  EXPECT_LT(above.d_eta_d_strain_rate, 0.0);
  // The cap applies to every model, Newtonian included.
  EXPECT_TRUE(effectiveViscosity(Newtonian{1e6}, state(1.0, 0.0)).capped);
}

TEST(Rheology, FloorIsActiveAtLowViscosity) {
  const Regularisation reg{};
  const RheologyResult newtonian = effectiveViscosity(Newtonian{1e-6}, state(1.0, 0.0), reg);
  EXPECT_TRUE(newtonian.floored);
  EXPECT_EQ(newtonian.eta, reg.viscosity_min);
  // Near the free surface: p = 1e-3 Pa, ‖D‖ = 10 1/s: μ p/‖D‖ = 5e-5 < η_min.
  const RheologyResult surface = effectiveViscosity(ConstantFriction{0.5}, state(10.0, 1e-3), reg);
  EXPECT_TRUE(surface.floored);
  EXPECT_FALSE(surface.pressure_clipped);
  EXPECT_EQ(surface.eta, reg.viscosity_min);
  EXPECT_EQ(surface.d_eta_d_strain_rate, 0.0);
}

TEST(Rheology, StrainRateFloorEntersEverywhere) {
  // η = μ p/(‖D‖ + δ) with a large δ to make it visible.
  const Regularisation reg{0.5, 0.0, 1e12};
  EXPECT_DOUBLE_EQ(effectiveViscosity(ConstantFriction{0.5}, state(1.5, 100.0), reg).eta,
                   0.5 * 100.0 / 2.0);
  EXPECT_DOUBLE_EQ(effectiveViscosity(HerschelBulkley{0.0, 3.0, 0.5}, state(3.5, 0.0), reg).eta,
                   3.0 / 2.0);
}

// ---- clipping and invalid input ----------------------------------------------------------------

TEST(Rheology, NegativePressureIsClippedAndGivesTheViscosityFloor) {
  // p⁺ = 0 makes the frictional viscosity 0, so η = η_min (floored), flagged as clipped.
  const Regularisation reg{};
  for (const RheologyModel& model : {RheologyModel{ConstantFriction{0.5}},
                                     RheologyModel{MuOfI{0.38, 0.64, 0.3, 1e-3, 2500.0}}}) {
    const RheologyResult r = effectiveViscosity(model, state(2.0, -300.0), reg);
    EXPECT_TRUE(r.pressure_clipped);
    EXPECT_TRUE(r.floored);
    EXPECT_FALSE(r.invalid_input);
    EXPECT_EQ(r.eta, reg.viscosity_min);
    EXPECT_EQ(r.d_eta_d_strain_rate, 0.0);
    // Also at rest: no 0/0.
    const RheologyResult rest = effectiveViscosity(model, state(0.0, -300.0), reg);
    EXPECT_EQ(rest.eta, reg.viscosity_min);
    EXPECT_TRUE(rest.pressure_clipped);
  }
  // Zero pressure is not a clip.
  EXPECT_FALSE(effectiveViscosity(ConstantFriction{0.5}, state(2.0, 0.0)).pressure_clipped);
}

TEST(Rheology, NegativeEffectivePressureKeepsCohesionAndViscousParts) {
  // p_w > p: p_eff⁺ = 0, η = c/‖D‖ + k ‖D‖^(n−1).
  const SaturatedMixture model{ConstantFriction{0.7}, 0.5, 0.3, 0.33};
  const RheologyResult r = effectiveViscosity(model, state(2.0, 1000.0, 1200.0), kLoose);
  EXPECT_TRUE(r.pressure_clipped);
  EXPECT_FALSE(r.floored);
  EXPECT_NEAR(r.eta, 0.5 / 2.0 + 0.3 * std::pow(2.0, 0.33 - 1.0), 1e-11);
  // Suction (p_w < 0) raises p_eff and is not a clip.
  const RheologyResult suction = effectiveViscosity(model, state(2.0, 0.0, -100.0), kLoose);
  EXPECT_FALSE(suction.pressure_clipped);
  EXPECT_NEAR(suction.eta, (0.5 + 0.7 * 100.0) / 2.0 + 0.3 * std::pow(2.0, -0.67), 1e-10);
}

TEST(Rheology, InvalidInputIsFlaggedAndNeverNaN) {
  const Regularisation reg{};
  const std::vector<RheologyModel> models{Newtonian{1.0}, HerschelBulkley{1.0, 1.0, 0.5},
                                          ConstantFriction{0.5},
                                          MuOfI{0.38, 0.64, 0.3, 1e-3, 2500.0},
                                          SaturatedMixture{ConstantFriction{0.5}, 0.3, 0.3, 0.33}};
  for (const RheologyModel& model : models) {
    SCOPED_TRACE(std::string(rheologyModelName(model)));
    for (double bad_strain_rate : {kNaN, -1.0, kInf, -kInf}) {
      const RheologyResult r = effectiveViscosity(model, state(bad_strain_rate, 1000.0), reg);
      EXPECT_TRUE(r.invalid_input);
      EXPECT_EQ(r.eta, reg.viscosity_max);
      EXPECT_EQ(r.d_eta_d_strain_rate, 0.0);
    }
    // A default state has every input missing.
    EXPECT_TRUE(effectiveViscosity(model, RheologyState{}, reg).invalid_input);
    // -0.0 is a valid norm.
    EXPECT_FALSE(effectiveViscosity(model, state(-0.0, 1000.0), reg).invalid_input);
  }
  // Pressure is an input of the frictional models only.
  EXPECT_FALSE(effectiveViscosity(Newtonian{1.0}, state(1.0, kNaN), reg).invalid_input);
  EXPECT_TRUE(effectiveViscosity(ConstantFriction{0.5}, state(1.0, kNaN), reg).invalid_input);
  EXPECT_TRUE(effectiveViscosity(ConstantFriction{0.5}, state(1.0, kInf), reg).invalid_input);
  // The pore pressure is required by every frictional model and never silently taken as 0.
  const SaturatedMixture wet{ConstantFriction{0.5}, 0.3, 0.3, 0.33};
  const RheologyState missing_pore_pressure{.strain_rate_norm = 1.0, .pressure = 1000.0};
  EXPECT_TRUE(effectiveViscosity(wet, missing_pore_pressure, reg).invalid_input);
  EXPECT_TRUE(effectiveViscosity(ConstantFriction{0.5}, missing_pore_pressure, reg).invalid_input);
  EXPECT_TRUE(effectiveViscosity(MuOfI{0.38, 0.64, 0.3, 1e-3, 2500.0}, missing_pore_pressure, reg)
                  .invalid_input);
  EXPECT_FALSE(effectiveViscosity(Newtonian{1.0}, missing_pore_pressure, reg).invalid_input);
  // Out-of-range parameters that would give NaN are reported, not passed on.
  const RheologyResult r =
      effectiveViscosity(MuOfI{0.38, 0.64, 0.0, 1e-3, 2500.0}, state(0.0, 0.0));
  EXPECT_FALSE(std::isnan(r.eta));
}

// ---- derivative against finite differences ---------------------------------------------------

TEST(RheologyDerivative, MatchesCentredFiniteDifferences) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, unit(rng)); };
  const Regularisation reg{1e-6, 0.0, 1e12};
  int checked = 0;
  for (int sample = 0; sample < 400; ++sample) {
    const double mu_s = 0.2 + 0.5 * unit(rng);
    const MuOfI mu_of_i{mu_s, mu_s + 0.4 * unit(rng), log_uniform(0.05, 1.0),
                        log_uniform(1e-4, 5e-3), log_uniform(1000.0, 3000.0)};
    const double flow_index = 0.2 + 1.6 * unit(rng);
    const std::vector<RheologyModel> models{
        Newtonian{log_uniform(1e-3, 1e2)},
        HerschelBulkley{log_uniform(0.1, 100.0), log_uniform(0.01, 10.0), flow_index},
        ConstantFriction{0.2 + 0.8 * unit(rng)},
        mu_of_i,
        SaturatedMixture{ConstantFriction{0.3 + 0.5 * unit(rng)}, log_uniform(0.01, 10.0),
                         log_uniform(0.01, 1.0), flow_index},
        SaturatedMixture{mu_of_i, log_uniform(0.01, 10.0), log_uniform(0.01, 1.0), flow_index},
    };
    const double pressure = log_uniform(10.0, 1e4);
    const RheologyState s = state(log_uniform(1e-2, 1e2), pressure, pressure * 0.8 * unit(rng));
    for (const RheologyModel& model : models) {
      const double h = 1e-5 * s.strain_rate_norm;
      RheologyState plus = s, minus = s;
      plus.strain_rate_norm += h;
      minus.strain_rate_norm -= h;
      const RheologyResult centre = effectiveViscosity(model, s, reg);
      const RheologyResult up = effectiveViscosity(model, plus, reg);
      const RheologyResult down = effectiveViscosity(model, minus, reg);
      ASSERT_FALSE(centre.capped || centre.floored || up.capped || down.floored);
      const double finite_difference =
          (up.eta - down.eta) / (plus.strain_rate_norm - minus.strain_rate_norm);
      // Relative 1e-6 of the derivative's natural scale η/‖D‖ (the Newtonian derivative is 0).
      const double scale =
          std::max(std::abs(centre.d_eta_d_strain_rate), 1e-3 * centre.eta / s.strain_rate_norm);
      EXPECT_NEAR(finite_difference, centre.d_eta_d_strain_rate, 1e-6 * scale)
          << rheologyModelName(model) << " at |D| = " << s.strain_rate_norm << ", p = " << pressure;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 400 * 6);
}

TEST(RheologyDerivative, IsZeroWhereABoundIsActive) {
  const Regularisation reg{};
  EXPECT_EQ(effectiveViscosity(MuOfI{0.38, 0.64, 0.3, 1e-3, 2500.0}, state(1e-5, 1e4), reg)
                .d_eta_d_strain_rate,
            0.0);
  EXPECT_EQ(effectiveViscosity(ConstantFriction{0.5}, state(1e3, 1e-2), reg).d_eta_d_strain_rate,
            0.0);
}

// ---- yield function, norms -----------------------------------------------------------------

TEST(Rheology, YieldFunctionAndStressNorm) {
  EXPECT_EQ(yieldFunction(5.0, 0.5, 10.0), 0.0);
  EXPECT_EQ(yieldFunction(4.0, 0.5, 10.0), -1.0);  // at rest
  EXPECT_EQ(yieldFunction(1.0, 0.5, -10.0), 1.0);  // negative pressure clipped: yielded
  // On the constant-friction law the stress sits on the yield surface ‖τ‖ = μ p (to δ/‖D‖).
  const double strain_rate = 3.0, pressure = 800.0, mu = 0.6;
  const double eta = effectiveViscosity(ConstantFriction{mu}, state(strain_rate, pressure)).eta;
  EXPECT_NEAR(yieldFunction(stressNorm(eta, strain_rate), mu, pressure), 0.0, 1e-6 * mu * pressure);
}

TEST(Rheology, StrainRateNormFollowsTheTextsDefinition) {
  // Simple shear u = γ̇ z: D_xz = γ̇/2, ‖D‖ = sqrt(2 D:D) = γ̇.
  EXPECT_DOUBLE_EQ(strainRateNorm(0, 0, 0, 0, 1.5, 0), 3.0);
  // Planar extension D_xx = e, D_zz = −e: ‖D‖ = 2 e.
  EXPECT_DOUBLE_EQ(strainRateNorm(0.5, 0, -0.5, 0, 0, 0), 1.0);
  EXPECT_EQ(strainRateNorm(0, 0, 0, 0, 0, 0), 0.0);
}

// ---- parser-facing table ------------------------------------------------------------------

TEST(RheologyTable, EveryModelBuildsAndNamesAreUnique) {
  std::set<std::string_view> names;
  for (const RheologyModelInfo& info : kRheologyModels) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(findRheologyModel(info.name), &info);
    std::set<std::string_view> parameters;
    for (const RheologyParameterInfo& p : info.parameters) {
      EXPECT_TRUE(parameters.insert(p.name).second) << info.name << "." << p.name;
      EXPECT_FALSE(p.unit.empty());
    }
  }
  EXPECT_EQ(findRheologyModel("no_such_model"), nullptr);

  const std::vector<double> newtonian{1e-3};
  EXPECT_DOUBLE_EQ(std::get<Newtonian>(makeRheologyModel("newtonian", newtonian)).viscosity, 1e-3);
  const std::vector<double> bingham{5.0, 0.7};
  const auto hb = std::get<HerschelBulkley>(makeRheologyModel("bingham", bingham));
  EXPECT_EQ(hb.flow_index, 1.0);
  EXPECT_EQ(hb.consistency, 0.7);
  const std::vector<double> herschel{5.0, 0.7, 0.5};
  EXPECT_EQ(std::get<HerschelBulkley>(makeRheologyModel("herschel_bulkley", herschel)).flow_index,
            0.5);
  const std::vector<double> friction{30.0};
  EXPECT_NEAR(std::get<ConstantFriction>(makeRheologyModel("constant_friction", friction))
                  .friction_coefficient,
              std::tan(std::numbers::pi / 6.0), 1e-15);
  const std::vector<double> mu_of_i{0.38, 0.64, 0.3, 0.7e-3, 2500.0};
  EXPECT_EQ(std::get<MuOfI>(makeRheologyModel("mu_of_i", mu_of_i)).grain_density, 2500.0);
  const std::vector<double> saturated{35.0, 0.3, 0.3, 0.33};
  const RheologyModel wet = makeRheologyModel("saturated_mixture", saturated);
  EXPECT_EQ(rheologyModelName(wet), "saturated_mixture");
  EXPECT_EQ(std::get<SaturatedMixture>(wet).cohesion, 0.3);
  const std::vector<double> saturated_mu{0.38, 0.64, 0.3, 0.7e-3, 2500.0, 0.5, 0.3, 0.33};
  const RheologyModel wet_mu = makeRheologyModel("saturated_mixture_mu_of_i", saturated_mu);
  EXPECT_EQ(rheologyModelName(wet_mu), "saturated_mixture_mu_of_i");
  EXPECT_EQ(std::get<MuOfI>(std::get<SaturatedMixture>(wet_mu).friction).i0, 0.3);
  for (const RheologyModelInfo& info : kRheologyModels) {
    if (info.name == "bingham") continue;  // built as herschel_bulkley
    const std::vector<double> values = info.name == "newtonian"           ? newtonian
                                       : info.name == "herschel_bulkley"  ? herschel
                                       : info.name == "constant_friction" ? friction
                                       : info.name == "mu_of_i"           ? mu_of_i
                                       : info.name == "saturated_mixture" ? saturated
                                                                          : saturated_mu;
    EXPECT_EQ(rheologyModelName(makeRheologyModel(info.name, values)), info.name);
  }
}

TEST(RheologyTable, BadInputThrowsNamingTheParameter) {
  auto message = [](std::string_view name, std::vector<double> values) {
    try {
      makeRheologyModel(name, values);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("granite", {1.0}).find("unknown model"), std::string::npos);
  EXPECT_NE(message("newtonian", {1.0, 2.0}).find("expected 1"), std::string::npos);
  EXPECT_NE(message("newtonian", {-1.0}).find("viscosity"), std::string::npos);
  EXPECT_NE(message("constant_friction", {95.0}).find("friction_angle_deg"), std::string::npos);
  EXPECT_NE(message("mu_of_i", {0.5, 0.4, 0.3, 1e-3, 2500.0}).find("mu_2"), std::string::npos);
  EXPECT_NE(message("mu_of_i", {0.38, 0.64, 0.0, 1e-3, 2500.0}).find("I0"), std::string::npos);
  EXPECT_NE(message("herschel_bulkley", {1.0, 1.0, 0.0}).find("flow_index"), std::string::npos);
  EXPECT_NE(message("saturated_mixture", {30.0, -1.0, 0.3, 0.33}).find("cohesion"),
            std::string::npos);
  EXPECT_NE(message("mu_of_i", {0.38, 0.64, 0.3, kNaN, 2500.0}).find("grain_diameter"),
            std::string::npos);
}

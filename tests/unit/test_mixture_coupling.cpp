// The exchange terms of the coupled mixture solver (physics/mixture_coupling.hpp, eqs 6.3-6.5,
// 6.8, §6.3) and the mixture section of a case file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "granflow/case/case_parser.hpp"
#include "granflow/physics/mixture_coupling.hpp"

namespace granflow {
namespace {

constexpr MixtureComposition kPet{0.66, 1422.0, 1000.0};  // Tables 6.1-6.2

TEST(MixtureCoupling, DensityIsEq64) {
  EXPECT_NEAR(saturatedMixtureDensity(kPet), 0.66 * 1422.0 + 0.34 * 1000.0, 1e-12);
}

TEST(MixtureCoupling, GrainVelocityInvertsEq65) {
  // u = (φs ρs u_s + φf ρf u_f)/ρ must hold for the returned u_s when saturated.
  const double u = 0.8, u_f = 0.5;
  const double u_s = grainVelocity(kPet, u, u_f, 1.0);
  const double rho = saturatedMixtureDensity(kPet);
  EXPECT_NEAR((0.66 * 1422.0 * u_s + 0.34 * 1000.0 * u_f) / rho, u, 1e-14);
  EXPECT_GT(u_s, u);                               // water slower than the mixture: grains faster
  EXPECT_EQ(grainVelocity(kPet, u, u_f, 0.0), u);  // dry pores: the mixture is the grains
  EXPECT_EQ(grainVelocity(kPet, u, u, 1.0), u);    // no slip: all move together
}

TEST(MixtureCoupling, DiffusionStressMatchesEq63) {
  // T′ from (6.3) with u_s from (6.5) equals −C (u − u_f)², component by component.
  const double u = 0.7, u_f = 0.2;
  const double u_s = grainVelocity(kPet, u, u_f, 1.0);
  const double direct =
      -0.66 * 1422.0 * (u_s - u) * (u_s - u) - 0.34 * 1000.0 * (u_f - u) * (u_f - u);
  const double coefficient = diffusionStressCoefficient(kPet, 1.0);
  EXPECT_NEAR(-coefficient * (u - u_f) * (u - u_f), direct, 1e-10 * std::abs(direct));
  EXPECT_EQ(diffusionStressCoefficient(kPet, 0.0), 0.0);
  EXPECT_NEAR(diffusionStressCoefficient(kPet, 0.5), 0.5 * coefficient, 1e-12 * coefficient);
}

TEST(MixtureCoupling, EffectivePressureIsBishopTerzaghi) {
  EXPECT_EQ(effectivePressure(5000.0, 3000.0, 1.0), 2000.0);  // Terzaghi when saturated
  EXPECT_EQ(effectivePressure(5000.0, 3000.0, 0.0), 5000.0);  // dry
  EXPECT_EQ(effectivePressure(5000.0, 3000.0, 0.5), 3500.0);
  EXPECT_EQ(effectivePressure(5000.0, 3000.0, 2.0), 2000.0);  // S clipped to [0, 1]
  // With air at 10 Pa in the pores (Bishop): dry grains feel the air, saturated ones the water.
  EXPECT_EQ(effectivePressure(5000.0, 3000.0, 0.0, 10.0), 4990.0);
  EXPECT_EQ(effectivePressure(5000.0, 3000.0, 1.0, 10.0), 2000.0);
  EXPECT_EQ(effectivePressure(5000.0, 3000.0, 0.5, 10.0), 3495.0);
}

TEST(MixtureCoupling, CohesionFromSuctionStressEq68) {
  // §6.4.1: c = 0.3 and 0.5 Pa at φ = 35° are suction stresses of 0.43 and 0.71 Pa.
  const double mu = std::tan(35.0 * M_PI / 180.0);
  EXPECT_NEAR(cohesionFromSuctionStress(-0.43, mu), 0.3, 0.002);
  EXPECT_NEAR(cohesionFromSuctionStress(-0.71, mu), 0.5, 0.003);
  EXPECT_EQ(cohesionFromSuctionStress(0.0, mu), 0.0);
}

TEST(MixtureCoupling, PoresSwitchAboveTheSpeedThreshold) {
  const MixturePores pores{0.34, 2.4e-9, 0.42, 2.4e-8, 0.01};  // §6.3
  EXPECT_EQ(poreStateAt(pores, 0.0).porosity, 0.34);
  EXPECT_EQ(poreStateAt(pores, 0.01).permeability, 2.4e-9);  // at the threshold: at rest
  EXPECT_EQ(poreStateAt(pores, 0.02).porosity, 0.42);
  EXPECT_EQ(poreStateAt(pores, 0.02).permeability, 2.4e-8);
}

// A saturated dam break with every mixture key but dilatancy (the dilatancy tests append it).
const std::string kSaturatedCase = R"(name: saturated
grid: {origin: [-1, 0], extent: [2.0, 0.5], cells: [20, 5]}
time: {end: 0.1}
materials:
  mix: {model: saturated_mixture, density: 1278.52, friction_angle_deg: 35,
        suction_stress: -0.71, consistency: 0.3, flow_index: 0.33}
  water: {density: 1000.0, viscosity: 1.0e-3}
  air: {density: 1.2, viscosity: 1.8e-5}
initial: {regions: [{type: box, material: mix, min: [-1, 0], max: [0, 0.3]}]}
boundaries: {z_min: {type: coulomb_slip, friction_coefficient: 0.4}, z_max: open}
gate: {position: 0.0, motion: two_stage, acceleration_time: 0.013, speed: 8}
mixture:
  solid_fraction: 0.66
  grain_density: 1422
  water_material: water
  water_regions: [{type: box, min: [-1, 0], max: [0, 0.25]}]
  rest: {porosity: 0.34, permeability: 2.4e-9}
  moving: {porosity: 0.42, permeability: 2.4e-8, speed_threshold: 0.01}
  water_boundaries: {x_max: open}
solver: {type: coupled_mixture}
)";

TEST(MixtureCoupling, CaseSectionParses) {
  const std::string text = kSaturatedCase;
  const CaseConfig config = parseCase(text, "inline.yaml");
  EXPECT_EQ(config.solver.type, SolverType::CoupledMixture);
  EXPECT_EQ(config.mixture.water_material, "water");
  ASSERT_EQ(config.mixture.water_regions.size(), 1u);
  EXPECT_EQ(config.mixture.water_regions[0].max[1], 0.25);
  EXPECT_EQ(config.mixture.permeability_moving, 2.4e-8);
  ASSERT_TRUE(config.mixture.water_boundaries[kSideXMax].has_value());
  EXPECT_EQ(config.mixture.water_boundaries[kSideXMax]->kind, BoundaryKind::Open);
  EXPECT_FALSE(config.mixture.water_boundaries[kSideZMin].has_value());
  EXPECT_FALSE(config.mixture.hold_grains);
  // c = −σ_s tan φ (eq 6.8)
  EXPECT_NEAR(std::get<SaturatedMixture>(*config.materials.at("mix").rheology).cohesion,
              0.71 * std::tan(35.0 * M_PI / 180.0), 1e-12);
}

// The case with `lines` appended to its mixture section (indented under it).
std::string withDilatancy(const std::string& lines) {
  std::string text = kSaturatedCase;
  const std::string anchor = "solver: {type: coupled_mixture}\n";
  text.insert(text.find(anchor), lines);
  return text;
}

CaseError dilatancyError(const std::string& lines) {
  try {
    parseCase(withDilatancy(lines), "inline.yaml");
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a CaseError for:\n" << lines;
  return CaseError("", 0, "", "");
}

TEST(DilatancyCase, AbsentLeavesTheFixedPacking) {
  EXPECT_FALSE(parseCase(kSaturatedCase, "inline.yaml").mixture.dilatancy.has_value());
}

TEST(DilatancyCase, DefaultsFromTheLiterature) {
  const CaseConfig config =
      parseCase(withDilatancy("  dilatancy: {grain_diameter: 2.867e-3}\n"), "inline.yaml");
  ASSERT_TRUE(config.mixture.dilatancy.has_value());
  const DilatancyConfig& d = *config.mixture.dilatancy;
  EXPECT_EQ(d.law.dilatancy_coefficient, 4.09);
  EXPECT_EQ(d.law.critical_solid_fraction, 0.585);
  EXPECT_EQ(d.law.shear_number_coefficient, 1.0);
  EXPECT_EQ(d.law.regime, DilatancyRegime::Viscous);
  EXPECT_EQ(d.permeability, DilatancyConfig::Permeability::CarmanKozeny);
  EXPECT_EQ(d.grain_diameter, 2.867e-3);
}

TEST(DilatancyCase, EveryKeyRead) {
  const CaseConfig config =
      parseCase(withDilatancy("  dilatancy: {K: 40, phi_c: 0.57, b: 0.5, regime: combined,\n"
                              "              permeability: fixed, grain_diameter: 225e-6}\n"),
                "inline.yaml");
  const DilatancyConfig& d = *config.mixture.dilatancy;
  EXPECT_EQ(d.law.dilatancy_coefficient, 40.0);
  EXPECT_EQ(d.law.critical_solid_fraction, 0.57);
  EXPECT_EQ(d.law.shear_number_coefficient, 0.5);
  EXPECT_EQ(d.law.regime, DilatancyRegime::Combined);
  EXPECT_EQ(d.permeability, DilatancyConfig::Permeability::Fixed);
  EXPECT_EQ(d.grain_diameter, 225e-6);
  // K = 0 with fixed permeability needs no diameter (the viscous regime does not use d).
  EXPECT_EQ(parseCase(withDilatancy("  dilatancy: {K: 0, permeability: fixed}\n"), "inline.yaml")
                .mixture.dilatancy->law.dilatancy_coefficient,
            0.0);
}

TEST(DilatancyCase, ErrorsNameFileLineAndKey) {
  // The dilatancy line takes the place of the solver line, the case's last.
  const int line = static_cast<int>(std::count(kSaturatedCase.begin(), kSaturatedCase.end(), '\n'));
  CaseError e = dilatancyError("  dilatancy: {K: -1, grain_diameter: 1e-3}\n");
  EXPECT_EQ(e.file(), "inline.yaml");
  EXPECT_EQ(e.line(), line);
  EXPECT_EQ(e.key(), "mixture.dilatancy.K");
  e = dilatancyError("  dilatancy: {phi_c: 1.0, grain_diameter: 1e-3}\n");
  EXPECT_EQ(e.key(), "mixture.dilatancy.phi_c");
  e = dilatancyError("  dilatancy: {b: -0.1, grain_diameter: 1e-3}\n");
  EXPECT_EQ(e.key(), "mixture.dilatancy.b");
  e = dilatancyError("  dilatancy: {regime: quasi_static, grain_diameter: 1e-3}\n");
  EXPECT_EQ(e.key(), "mixture.dilatancy.regime");
  EXPECT_NE(e.problem().find("allowed: viscous, inertial, combined"), std::string::npos);
  e = dilatancyError("  dilatancy: {permeability: ergun, grain_diameter: 1e-3}\n");
  EXPECT_EQ(e.key(), "mixture.dilatancy.permeability");
  e = dilatancyError("  dilatancy: {grain_diameter: 0}\n");
  EXPECT_EQ(e.key(), "mixture.dilatancy.grain_diameter");
  e = dilatancyError("  dilatancy: {Kk: 1, grain_diameter: 1e-3}\n");
  EXPECT_EQ(e.key(), "mixture.dilatancy.Kk");
  // Carman-Kozeny (the default) and the inertial number need d.
  e = dilatancyError("  dilatancy: {K: 4}\n");
  EXPECT_EQ(e.key(), "mixture.dilatancy");
  EXPECT_EQ(e.line(), line);
  EXPECT_NE(e.problem().find("grain_diameter"), std::string::npos);
  EXPECT_NE(e.problem().find("Carman-Kozeny"), std::string::npos);
  e = dilatancyError("  dilatancy: {permeability: fixed, regime: inertial}\n");
  EXPECT_NE(e.problem().find("inertial number"), std::string::npos);
}

}  // namespace
}  // namespace granflow

#pragma once
// Equations of Pophet (2019) here (docs/equations.md), one a line, and what implements them:
//   eq 4.3   ρ_m = (1 − n) ρ_s + n ρ_f (the law of 6.4, φs = 1 − n)      saturatedMixtureDensity
//   eq 6.3   T′, the diffusion stress                                    diffusionStressCoefficient
//   eq 6.4   ρ = φs ρs + φf ρf                                           saturatedMixtureDensity
//   eq 6.5   u = (φs ρs u_s + φf ρf u_f) / ρ, solved for u_s             grainVelocity
//   eq 6.7   p_eff = p − p_w of the effective viscosity (η: rheology.hpp) effectivePressure
//   eq 6.8   c = −σ_s tan φ                                              cohesionFromSuctionStress
//   eq 6.12  stated below; computed by dragRate (darcy_forchheimer.hpp)  (none here)
// Exchange terms between the grain-water mixture and the pore water (dissertation chapter 6,
// §2.4.2), pure functions. Subscripts: s grains, f (= w) pore water, no subscript the mixture.
//
//   ρ = φs ρs + φf ρf                                              (6.4)   kg/m³
//   u = (φs ρs u_s + φf ρf u_f) / ρ                                (6.5)   m/s
//   T′ = −φs ρs (u_s − u)(u_s − u) − φf ρf (u_f − u)(u_f − u)      (6.3)   Pa
//   F = −(μ n / k)(u_f − u_s) + ρf g                              (6.12)  N/m³
//   c = −σ_s tan φ                                                 (6.8)   Pa
// φs is the solid fraction of the mixture and φf = 1 − φs its water fraction (saturated).
//
// From (6.5), u_s − u = φf ρf (u − u_f) / (φs ρs); substituted in (6.3) with w = u − u_f:
//   T′ = −φf ρf (1 + φf ρf / (φs ρs)) w w = −φf ρf ρ / (φs ρs) · w w
// so the diffusion stress is one coefficient times the dyad of the slip between mixture and
// water (diffusionStressCoefficient).
//
// Partial saturation (the pores above the phreatic surface hold air): the water's share of the
// pore space, the saturation S ∈ [0, 1] (the water solver's volume fraction), weights what the
// water contributes: the effective pressure is Bishop's p_eff = p − [χ p_w + (1 − χ) p_a] with
// χ = S (Bishop 1959; Terzaghi's p − p_w when saturated, p − p_a when dry) and p_a the air at rest
// in the pores (the dry grains' pore pressure, physics/rheology.hpp), and the grain velocity and
// T′ take the water's part in proportion to S (air carries neither momentum nor stress worth
// counting).

#include <algorithm>
#include <cmath>

namespace granflow {

struct MixtureComposition {
  double solid_fraction;  // φs, − (0, 1)
  double grain_density;   // ρs, kg/m³
  double water_density;   // ρf, kg/m³
};

// ρ of the saturated mixture (6.4).
inline double saturatedMixtureDensity(const MixtureComposition& m) {
  return m.solid_fraction * m.grain_density + (1.0 - m.solid_fraction) * m.water_density;
}

// u_s from (6.5) for one velocity component: the mixture velocity u, the pore-water velocity
// u_f, and the saturation S (the water's part scales with it; S = 0 gives u_s = u).
inline double grainVelocity(const MixtureComposition& m, double mixture_velocity,
                            double water_velocity, double saturation) {
  const double water_share = (1.0 - m.solid_fraction) * m.water_density /
                             (m.solid_fraction * m.grain_density);  // φf ρf / (φs ρs)
  return mixture_velocity +
         std::clamp(saturation, 0.0, 1.0) * water_share * (mixture_velocity - water_velocity);
}

// The coefficient C of T′ = −C (u − u_f)(u − u_f) (6.3 with 6.5), Pa s²/m², at saturation S.
inline double diffusionStressCoefficient(const MixtureComposition& m, double saturation) {
  const double phi_f = 1.0 - m.solid_fraction;
  return std::clamp(saturation, 0.0, 1.0) * phi_f * m.water_density * saturatedMixtureDensity(m) /
         (m.solid_fraction * m.grain_density);
}

// χ p_w + (1 − χ) p_a with χ = S (Bishop): the pore pressure that the grains feel, Pa.
inline double porePressureOnGrains(double pore_pressure, double saturation,
                                   double air_pressure = 0.0) {
  const double chi = std::clamp(saturation, 0.0, 1.0);
  return chi * pore_pressure + (1.0 - chi) * air_pressure;
}

// p_eff = p − [S p_w + (1 − S) p_a] (Bishop's χ = S; Terzaghi when saturated), Pa. Not clipped:
// the rheology clips it at 0 before any division (physics/rheology.hpp).
inline double effectivePressure(double pressure, double pore_pressure, double saturation,
                                double air_pressure = 0.0) {
  return pressure - porePressureOnGrains(pore_pressure, saturation, air_pressure);
}

// Cohesion from a suction stress (6.8): σ_s ≤ 0 (tensile) gives c = −σ_s tan φ ≥ 0, Pa.
inline double cohesionFromSuctionStress(double suction_stress, double friction_coefficient) {
  return -suction_stress * friction_coefficient;
}

// The pore space of the moving mixture (§6.3): porosity and permeability switch from their
// values at rest to the loosened ones where the mixture speed exceeds a threshold.
struct MixturePores {
  double porosity_rest, permeability_rest;      // −, m²
  double porosity_moving, permeability_moving;  // −, m²
  double speed_threshold;                       // m/s
};
struct PoreState {
  double porosity, permeability;
};
inline PoreState poreStateAt(const MixturePores& pores, double mixture_speed) {
  if (mixture_speed > pores.speed_threshold)
    return {pores.porosity_moving, pores.permeability_moving};
  return {pores.porosity_rest, pores.permeability_rest};
}

}  // namespace granflow

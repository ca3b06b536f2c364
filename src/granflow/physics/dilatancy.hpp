#pragma once
// Equations of Pophet (2019) here (docs/equations.md): none numbered; the dissertation's first
// open problem (§7.2, item 1: a mixture whose volume changes, with dilation). Issue 23.
// Dilatancy of a granular packing sheared in a fluid, pure functions. φ is the solid volume
// fraction (= 1 − n), ‖D‖ = sqrt(2 D:D) the shear rate (physics/rheology.hpp), p_eff the
// effective (grain) pressure.
//
//   tan ψ = K (φ − φ_eq)                                  Roux & Radjai (1998); Pailha &
//                                                         Pouliquen (2009), their K1
//   φ_eq = φ_c / (1 + b X)                                X the shear number of the regime:
//     viscous    X = I_v = η_f ‖D‖ / p_eff                Boyer, Guazzelli & Pouliquen (2011)
//     inertial   X = I   = ‖D‖ d / sqrt(p_eff / ρ_s)      GDR MiDi (2004); eq 4.20
//     combined   X = I_m = sqrt(I² + 2 I_v)               Baumgarten & Kamrin (2019)
//   Dφ/Dt = −φ ‖D‖ tan ψ                                  (Pailha & Pouliquen 2009)
//   μ = max(μ(I or I_v) + tan ψ, 0)                       (Pailha & Pouliquen 2009; the cap ours)
//   k = d² (1 − φ)³ / (180 φ²)                            Carman-Kozeny (Carman 1937)
//   ∇·u_s = −(1/φ) Dφ/Dt = ‖D‖ tan ψ                      grain mass with constant ρ_s
//
// A dense packing (φ > φ_eq) has tan ψ > 0: it dilates under shear (Dφ/Dt < 0), its grains need
// more room, the fluid must flow in (suction) and the extra friction tan ψ resists the shear; a
// loose one (φ < φ_eq) contracts, expels fluid (excess pore pressure) and is weaker.
//
// At fixed ‖D‖ and p_eff (so fixed φ_eq) the rate law is logistic, dφ/dt = a φ (φ_eq − φ) with
// a = K ‖D‖; its exact solution from φ0 (relaxedSolidFraction) is
//   φ(t) = φ0 / (e^(−x) + φ0 a t (1 − e^(−x))/x),     x = a φ_eq t,
// written so that φ_eq → 0 (unconfined grains) gives φ0 / (1 + φ0 a t) without a division by 0.
// The solver advances φ over a step with it (coefficients frozen over the step), which never
// overshoots φ_eq and stays in (0, 1) for any Δt.
//
// Default parameters (case keys mixture.dilatancy, docs/case-format.md): K = 4.09 (Pailha &
// Pouliquen 2009, glass beads in oil), φ_c = 0.585 (Boyer et al. 2011), b = 1 (Boyer et al.
// 2011's coefficient of I_v^(1/2), used here on I_v as the law writes it; sedFoam's
// Rondon set-up also takes B = 1 on I_v, shared/reference/dilatancy/README.md).

#include <cmath>
#include <limits>

namespace granflow {

// Which shear number sets the equilibrium packing φ_eq.
enum class DilatancyRegime { Viscous, Inertial, Combined };

struct DilatancyLaw {
  double dilatancy_coefficient = 4.09;     // K, −
  double critical_solid_fraction = 0.585;  // φ_c, − (0, 1)
  double shear_number_coefficient = 1.0;   // b, −
  DilatancyRegime regime = DilatancyRegime::Viscous;
};

// I_v = η_f ‖D‖ / p_eff, −. Unconfined grains (p_eff ≤ 0) that are sheared have I_v = +∞ (their
// φ_eq is 0); unsheared ones 0.
inline double viscousNumber(double fluid_viscosity, double strain_rate_norm,
                            double effective_pressure) {
  if (strain_rate_norm == 0.0) return 0.0;
  if (effective_pressure <= 0.0) return std::numeric_limits<double>::infinity();
  return fluid_viscosity * strain_rate_norm / effective_pressure;
}

// I_m = sqrt(I² + 2 I_v) (Baumgarten & Kamrin 2019), −.
inline double combinedShearNumber(double inertial_number, double viscous_number) {
  return std::sqrt(inertial_number * inertial_number + 2.0 * viscous_number);
}

// The shear number X of the law's regime from I and I_v.
inline double shearNumber(const DilatancyLaw& law, double inertial_number, double viscous_number) {
  switch (law.regime) {
    case DilatancyRegime::Inertial:
      return inertial_number;
    case DilatancyRegime::Combined:
      return combinedShearNumber(inertial_number, viscous_number);
    case DilatancyRegime::Viscous:
      break;
  }
  return viscous_number;
}

// φ_eq = φ_c / (1 + b X): the packing that shears without changing volume, −.
inline double equilibriumSolidFraction(const DilatancyLaw& law, double shear_number) {
  if (std::isinf(shear_number)) return 0.0;
  return law.critical_solid_fraction / (1.0 + law.shear_number_coefficient * shear_number);
}

// tan ψ = K (φ − φ_eq), −: > 0 dense (dilates), < 0 loose (contracts).
inline double dilatancyAngleTangent(const DilatancyLaw& law, double solid_fraction,
                                    double equilibrium_solid_fraction) {
  return law.dilatancy_coefficient * (solid_fraction - equilibrium_solid_fraction);
}

// Dφ/Dt = −φ ‖D‖ tan ψ, 1/s.
inline double solidFractionRate(double solid_fraction, double strain_rate_norm,
                                double dilatancy_tangent) {
  return -solid_fraction * strain_rate_norm * dilatancy_tangent;
}

// ∇·u_s = −(1/φ) Dφ/Dt, 1/s: the volume the grains' skeleton gains per volume and time.
inline double grainVolumeSource(double solid_fraction, double solid_fraction_rate) {
  return -solid_fraction_rate / solid_fraction;
}

// max(μ + tan ψ, 0): the friction with the dilatancy's part. A very loose packing (tan ψ < −μ)
// loses its friction but never turns it negative: a negative μ would make the yield stress μ p_eff
// pull the shear along instead of resisting it (a liquefied packing has no friction, no more).
inline double frictionWithDilatancy(double friction_coefficient, double dilatancy_tangent) {
  const double total = friction_coefficient + dilatancy_tangent;
  return total > 0.0 ? total : 0.0;
}

// Carman-Kozeny k = d² (1 − φ)³ / (180 φ²), m², for grains of diameter d (m).
inline double carmanKozenyPermeability(double grain_diameter, double solid_fraction) {
  const double porosity = 1.0 - solid_fraction;
  return grain_diameter * grain_diameter * porosity * porosity * porosity /
         (180.0 * solid_fraction * solid_fraction);
}

// φ after a time t of the logistic law at frozen a = K ‖D‖ (1/s) and φ_eq (exact, see above).
// a t = 0 returns φ0 itself, bit for bit (no dilatancy leaves the packing untouched).
inline double relaxedSolidFraction(double initial_solid_fraction, double equilibrium_solid_fraction,
                                   double relaxation_rate, double time) {
  const double at = relaxation_rate * time;
  if (at == 0.0) return initial_solid_fraction;
  const double x = at * equilibrium_solid_fraction;
  const double growth = x == 0.0 ? 1.0 : -std::expm1(-x) / x;  // (1 − e^(−x))/x, 1 at x = 0
  return initial_solid_fraction / (std::exp(-x) + initial_solid_fraction * at * growth);
}

}  // namespace granflow

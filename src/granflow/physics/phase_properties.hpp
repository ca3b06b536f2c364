#pragma once
// Equations of Pophet (2019) here (docs/equations.md), one a line, and what implements them:
//   eq 4.10  ρ = γ ρ_1 + (1 − γ) ρ_2                            mixtureDensity
//   eq 4.10  η likewise (§4.2: every property a γ-weighted mean)  mixtureViscosity
// Properties of the two-phase medium from the volume fraction γ of the heavy phase (eq 4.10):
//   ρ = γ ρ_heavy + (1 − γ) ρ_light,     η = γ η_heavy + (1 − γ) η_light   (cell centres)
// Face viscosities across the interface use the harmonic mean (design brief §3), which keeps
// the stress continuous where the viscosity jumps by orders of magnitude.

namespace granflow {

inline double mixtureDensity(double gamma, double rho_heavy, double rho_light) {
  return gamma * rho_heavy + (1.0 - gamma) * rho_light;
}

inline double mixtureViscosity(double gamma, double eta_heavy, double eta_light) {
  return gamma * eta_heavy + (1.0 - gamma) * eta_light;
}

// Harmonic mean of the viscosities of the two cells sharing a face (0 if either is 0).
inline double harmonicFaceViscosity(double eta_left, double eta_right) {
  const double sum = eta_left + eta_right;
  return sum > 0.0 ? 2.0 * eta_left * eta_right / sum : 0.0;
}

}  // namespace granflow

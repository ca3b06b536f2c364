#pragma once
// Explicit viscous force on the MAC grid, f_a = [∇·(η (∇u + ∇uᵀ))]_a at the faces of component a
// (eqs 4.6, 4.14), with the same discretisation as the implicit step (viscous_diffusion.hpp):
//   normal stress  τ_aa = 2 η_c ∂_a u_a at the cell centres on either side of the face;
//   shear stress   τ_ab = η_e (∂_b u_a + ∂_a u_b) at the edges F ± e_b/2, η_e the harmonic mean
//                  of the four cells around the edge (continuous stress across an interface).
// Forward Euler with it is stable while the diffusion number (viscousDiffusionNumber) is below
// about 1/2; the two-phase solver uses it only far below that (water and air), and the implicit
// solve otherwise. Reads velocities and η two layers around the owned faces (ghosts filled).

#include <array>
#include <limits>

#include "granflow/grid/field_view.hpp"

namespace granflow {

void viscousForce(int dimension, int axis, const std::array<double, 3>& spacing,
                  const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                  ConstFieldView eta, FieldView force);
// The same with `inverse_eta` = inverseViscosity(eta) (same storage as eta) given: a caller that
// evaluates every component of a step takes the reciprocals once instead of 4 per edge.
void viscousForce(int dimension, int axis, const std::array<double, 3>& spacing,
                  const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                  ConstFieldView eta, ConstFieldView inverse_eta, FieldView force);
// inverse = inverseForHarmonicMean(eta) over eta's whole storage (ghosts included).
void inverseViscosity(ConstFieldView eta, FieldView inverse);

// max over `faces` of Δt · max(η of the two cells) / ρ_f · Σ_b 4 / h_b²: forward Euler on the
// full stress is stable for values below ~1.
double viscousDiffusionNumber(int dimension, int axis, const std::array<double, 3>& spacing,
                              const IndexBox& faces, ConstFieldView eta, ConstFieldView rho_face,
                              double dt);

// Harmonic mean of four viscosities (0 if any is 0).
inline double harmonicMean4(double a, double b, double c, double d) {
  if (a <= 0.0 || b <= 0.0 || c <= 0.0 || d <= 0.0) return 0.0;
  return 4.0 / (1.0 / a + 1.0 / b + 1.0 / c + 1.0 / d);
}
// 1/η for harmonicMean4FromInverses: +inf for η <= 0, whose mean is then 4/inf = 0.
inline double inverseForHarmonicMean(double eta) {
  return eta <= 0.0 ? std::numeric_limits<double>::infinity() : 1.0 / eta;
}
// harmonicMean4 from the four inverseForHarmonicMean values, the same bits for finite η.
inline double harmonicMean4FromInverses(double a, double b, double c, double d) {
  return 4.0 / (a + b + c + d);
}

}  // namespace granflow

#pragma once
// Momentum advection on the MAC grid, conservative form (the convective term of eq 4.10):
//
//   A_a = sum_b d_b (u_b u_a)          at the faces of component a
//
// For component a at face F, the control volume spans the two cells sharing F. Along b = a the
// fluxes sit at those cell centres, with transport velocity U = (u_a(F) + u_a(F ± e_a)) / 2;
// along b != a they sit at the edges F ± e_b/2, with U = the mean of the two u_b faces that
// meet there. The advected u_a at each flux point is reconstructed upwind of U with the van Leer
// limiter (TVD, second order in smooth regions):
//   q = q_up + (d_up d_down) / (d_up + d_down) if d_up d_down > 0, else q_up,
//   d_up = q_up - q_upup, d_down = q_down - q_up.
// Reads each component's ghosted view two layers around the owned faces; fill the physical
// ghosts first (velocity_boundaries.hpp).

#include <array>

#include "granflow/grid/field_view.hpp"

namespace granflow {

// Writes A_a over `faces` (the owned faces of component `axis`) into `advection`.
void momentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                       const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                       FieldView advection);

// Mass-consistent form for large density ratios: the same fluxes carry the face density ρ_f
// (taken from the upwind face, as the VOF flux takes γ from the upwind cell; u is van Leer), so
// momentum and mass move together on the staggered control volume
// (the idea of Rudman 1998 and Vaudor et al. 2017):
//   ρ_f* = ρ_fⁿ − Δt M,   ρ_f* u* = ρ_fⁿ uⁿ − Δt P,
//   M = Σ_b ∂_b(U_b ρ̃),    P = Σ_b ∂_b(U_b ρ̃ ũ_a).
// Without it, light-phase momentum next to the heavy phase is overrun by the heavy phase's and
// spurious air jets grow (they set the time step). `face_density` is ghosted like the velocity.
// With `transport_divergence` (a view with data), also D = Σ_b ∂_b U_b, the divergence of the
// transport velocity over the control volume (the mean of the two cells' ∇·u: 0 to round-off
// where ∇·u = 0; not so at the edge of a porous medium, where ∇·(n u) = 0 instead).
void massConsistentMomentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                                     const IndexBox& faces,
                                     const std::array<ConstFieldView, 3>& velocity,
                                     ConstFieldView face_density, FieldView mass_divergence,
                                     FieldView momentum_divergence,
                                     FieldView transport_divergence = FieldView());

// The advected value at the interface between m1 and p1 for transport velocity U (exposed for
// unit tests): van Leer upwind reconstruction from the four values m2, m1 | p1, p2.
double vanLeerInterfaceValue(double m2, double m1, double p1, double p2, double transport);

}  // namespace granflow

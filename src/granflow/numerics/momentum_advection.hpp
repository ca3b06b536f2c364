#pragma once
// Momentum advection on the MAC grid, conservative form (the convective term of eq 4.5):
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

// Flux-consistent form (solver.momentum_advection: vof_flux, without a porous medium): the mass
// fluxes are those the VOF step moved γ with, so that the control volume's new density is the
// face density of the new γ exactly and a step neither creates nor destroys kinetic energy by
// the mismatch ½ (ρ_f(γⁿ⁺¹) − ρ_new) u² (the upwind ρ̃ above leaves one, up to 0.2 ρ_max per
// face and step: it made air jets grow next to deposits at rest, docs/validation.md). The face mass
// fluxes, per unit area and time,
//   m_b = ρ_light u_b + (ρ_heavy − ρ_light) F_b h_b / Δt    (kg m⁻² s⁻¹; F_b from vofSweep)
// at the faces of every axis b, ghosted like the velocity, move each cell's ρ as
// ρ_cⁿ⁺¹ = ρ_cⁿ − Δt Σ_b ∂_b m_b (γ's flux form; the dilation terms cancel when ∇·u = 0). The face
// density is the mean of its two cells', so the control volume takes the mean of their fluxes:
// through its middle (b = a) the mean of the two a-faces' m_a, through its side at an edge
// (b ≠ a) the mean of the m_b of the two cells beside the face, as the transport velocity is
// formed. Then M = Σ_b ∂_b M_b gives ρ_fⁿ − Δt M = ρ_f(γⁿ⁺¹) at every interior face, and
// P = Σ_b ∂_b(M_b ũ_a) with ũ van Leer upwind of M_b. (At a face on the domain boundary the face
// density is that of the inside cell, which this does not reproduce: those are walls, u = 0, or
// open sides, where the light phase flows.)
// These fluxes may empty a control volume in one step (the last sliver of water leaving a
// surface cell), and then the van Leer correction of the ũ that leaves, divided by the small
// ρ_new, makes an air jet. So the first-order upwind divergence P_up = Σ_b ∂_b(M_b u_up) comes
// out too (`upwind_momentum_divergence`), for the caller to fall back on where the van Leer update
// leaves the bounds of the neighbouring uⁿ (advectedVelocityWithinBounds).
void fluxConsistentMomentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                                     const IndexBox& faces,
                                     const std::array<ConstFieldView, 3>& velocity,
                                     const std::array<ConstFieldView, 3>& face_mass_flux,
                                     FieldView mass_divergence, FieldView momentum_divergence,
                                     FieldView upwind_momentum_divergence);

// The advected u* = (ρ_old u − Δt P)/ρ_new at one face, kept within [lower, upper] (the range of
// uⁿ over the face and its neighbours along every axis, where pure advection must stay): the van
// Leer update where it is within them, else the first-order upwind one (bounded when the outflow
// does not exceed the control volume's mass), else that clamped. Returns the value and whether it
// fell back.
struct AdvectedVelocity {
  double value = 0.0;
  bool fell_back = false;
};
AdvectedVelocity advectedVelocityWithinBounds(double rho_old, double rho_new, double u, double dt,
                                              double momentum_divergence,
                                              double upwind_momentum_divergence, double lower,
                                              double upper);

// The advected value at the interface between m1 and p1 for transport velocity U (exposed for
// unit tests): van Leer upwind reconstruction from the four values m2, m1 | p1, p2.
double vanLeerInterfaceValue(double m2, double m1, double p1, double p2, double transport);

}  // namespace granflow

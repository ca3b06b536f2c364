#pragma once
// Equations of Pophet (2019) here (docs/equations.md), one a line, and what implements them:
//   eq 4.18  η = μ p⁺/‖D‖ at the wall, |τ_w| = μ σ_n   wallViscosity
//   eq 4.10  mixed with the light phase by γ           wallViscosity
// Shear stress of a heavy phase on a no-slip wall, from the state AT the wall (pure functions).
//
// On the MAC grid the wall shear of the tangential face next to a wall is η_w (u − U_wall)/(h/2)
// (linear/viscous_diffusion.hpp). Taking η_w from the two cells beside the face, as inside the
// domain, evaluates the frictional law (eq 4.18, η = μ p⁺/‖D‖) at the cell centre, half a cell
// above the wall, and mixes it with the light phase by the cell's γ (eq 4.10). A cell holding a
// layer of grains thinner than itself then rubs on the wall with γ μ p_centre instead of
// μ σ_n: on a flat bed γ = 0.06–0.3 films spread with an effective friction of 0.02–0.25
// (μ = 0.65), and a sheet one cell thick (γ ≈ 0.9) on a 22° slope, whose centre pressure is half
// its weight, slides with 0.22 where μ = 0.48 (docs/validation.md). Coulomb's law at the wall,
// |τ_w| = μ σ_n where the grains touch it, is what eq 4.18 states there; this module gives it:
//
//   σ_n = p_wall − p_w,wall   the mean effective normal stress on the wall face, Pa, with
//   p_wall = p_c + ρ_c g_n (h_n/2) (±)   the cell-centre pressure carried hydrostatically through
//            the half cell between centre and wall (exact for a layer at rest, whatever its
//            thickness: the cell's grains all press on the wall),
//   c      the fraction of the wall face the heavy phase covers, taken as the γ of the wall
//          cells (the trace of their PLIC planes on the face was tried: in cells with γ = 1 − 1e-13
//          round-off normals point the grains away from the wall and c jumped from 1 to 0),
//   σ_g = σ_n / c   the normal stress under the covered part (the grains carry the whole weight),
//   η_w = c η_heavy(‖D‖ = s_w, σ_g) + (1 − c) η_light,   s_w = |u − U_wall| / (h/2)
//
// so that the wall stress η_w s_w is c μ σ_g = μ σ_n on a frictional phase at the wall's own
// shear rate s_w (η_heavy with the usual regularisation: the cap holds a layer at rest), c η
// on a Newtonian one, and the light phase's on the rest of the face. On a frictional phase c
// cancels (c μ σ_n/c) except in the cap c η_max, the floor c η_min and I(σ_g) of μ(I): a film
// thinner than its cell rubs with μ σ_n all the same. A speck with no weight has no grip; the
// air beyond the grains (c = 0) keeps its own viscosity.

#include "granflow/physics/rheology.hpp"

namespace granflow {

// The pressure at the wall from the cell centre's: p_c + ρ_c g_n h_n/2 towards a high wall,
// p_c − ρ_c g_n h_n/2 towards a low one (g_n the gravity component along the wall normal axis,
// ρ_c the cell's mixture density, h_n the cell size along that axis).
inline double wallPressure(double cell_pressure, double cell_density, double gravity_normal,
                           double cell_size, bool high_wall) {
  const double half_cell = 0.5 * cell_size;
  return cell_pressure + (high_wall ? 1.0 : -1.0) * cell_density * gravity_normal * half_cell;
}

// What the heavy phase sees at the wall face of a tangential velocity face (the means of the two
// cells beside it).
struct WallContact {
  double coverage = 0.0;       // c in [0, 1], −
  double pressure = 0.0;       // p_wall, Pa
  double pore_pressure = 0.0;  // p_w at the wall, Pa (the light phase at rest for dry grains)
  double shear_rate = 0.0;     // s_w = |u − U_wall|/(h/2), 1/s, ≥ 0
};

// η_w above, Pa s: finite, ≥ 0. A heavy phase without a rheology passes its η as a Newtonian.
double wallViscosity(const RheologyModel& heavy, const Regularisation& regularisation,
                     const WallContact& contact, double eta_light);

}  // namespace granflow

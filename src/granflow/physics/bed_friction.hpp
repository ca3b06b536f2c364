#pragma once
// Equations of Pophet (2019) here (docs/equations.md): none numbered. Coulomb slip at a wall
// (§4.10.3, §6.3) is coulombWallViscosityCap.
// Coulomb slip at a wall (design brief §1 "inclined channel, bed friction", dissertation §4.10.3
// and §6.3), pure functions. The wall holds the material (no slip) while the shear stress it
// must carry stays below the friction limit, and lets it slide with exactly that stress once it
// is reached:
//   |τ_w| ≤ μ_w σ_n  →  u_t = U_wall;      otherwise  τ_w = μ_w σ_n · sign(u_t − U_wall)
// with σ_n ≥ 0 the normal stress on the wall (the pressure next to it, clipped at 0) and μ_w the
// wall friction coefficient. On the MAC grid the wall stress is η_w (u_t − U_wall)/(h/2), so the
// condition becomes a cap on the wall-edge viscosity at the current slip shear rate:
//   η_w ≤ μ_w σ_n / max(|u_t − U_wall| / (h/2), s_min)
// (s_min a shear-rate floor, 1/s, that keeps the cap finite where the material is at rest, where
// the wall then acts as no-slip). μ_w = 0 is free slip; a very large μ_w is no slip.

#include <algorithm>
#include <cmath>

namespace granflow {

// Cap on the wall-edge viscosity, Pa s, for wall friction `friction_coefficient` (−, ≥ 0), normal
// stress `normal_stress` (Pa, negative values count as 0), slip speed |u_t − U_wall| (m/s) of the
// face next to the wall at `distance` h/2 (m, > 0) from it, and shear-rate floor (1/s, > 0).
inline double coulombWallViscosityCap(double friction_coefficient, double normal_stress,
                                      double slip_speed, double distance, double shear_rate_floor) {
  const double sigma = normal_stress > 0.0 ? normal_stress : 0.0;
  const double shear_rate = std::max(std::abs(slip_speed) / distance, shear_rate_floor);
  return friction_coefficient * sigma / shear_rate;
}

}  // namespace granflow

#pragma once
// Surfaces of a run with a porous medium, as polylines (x, z) per cell column, collective (the
// full polyline is returned on every rank; in 3-D the columns are averaged over y):
//   free surface      the heavy-phase surface: in each column, j = the highest cell with
//                     γ ≥ ½ and z = z_low(j) + (γ_j + γ_{j+1}) Δz (exact for a flat surface in
//                     cell j or j + 1); columns without such a cell are left out;
//   phreatic surface  inside the medium (cells with porous_mask > ½), where the pore-water
//                     pressure p_w = p − ρ_light |g| (z_top − z) (p less the air's hydrostatic
//                     pressure under the open top) is 0: the highest medium cell j with γ > ½ and
//                     p_w > 0, the zero of p_w interpolated linearly between the centres of j and
//                     j + 1, capped at the medium's top; columns without one are left out.
// Without capillarity (this model) the two agree inside the medium to about a cell.

#include <array>
#include <filesystem>
#include <vector>

#include "granflow/case/case_config.hpp"
#include "granflow/core/field_set.hpp"

namespace granflow {

using Polyline = std::vector<std::array<double, 2>>;

Polyline freeSurface(const FieldSet& fields);
// rho_light: the light phase's density; gravity: |g| (m/s²).
Polyline phreaticSurface(const FieldSet& fields, double rho_light, double gravity);

// Writes profiles/free_surface_t<time>.csv and profiles/phreatic_t<time>.csv ("x,z"; rank 0),
// with the light material and the vertical gravity of the case.
void writeSurfaceProfiles(const FieldSet& fields, const CaseConfig& config,
                          const std::filesystem::path& folder, double at_time, double time);

}  // namespace granflow

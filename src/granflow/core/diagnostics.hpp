#pragma once
// Integral and geometric diagnostics of the heavy phase, computed collectively from the fields:
//   volume           Σ γ V_cell                       (m³; per unit width in 2-D: m²);
//                    in a porous case Σ n γ V_cell (poreVolume)
//   gamma_min/max    extremes of γ
//   kinetic_energy   Σ ½ ρ |u|² V_cell, u averaged from faces to the cell centre
//   front            furthest x where γ > 0.5 on the bed: in the bottom cell row (max over y),
//                    past the last cell i of the first contiguous run with γ > 0.5, the point
//                    where γ interpolated linearly between the centres of i and i + 1 is 0.5,
//                    x_i + Δx (γ_i − 0.5)/(γ_i − γ_{i+1}) (detached blobs and stray grains further
//                    downstream are not the front). Continuous as cells fill; for a vertical
//                    face it is exact when the face is on a cell face or centre and at most
//                    0.09 Δx off in between. (Until session 7: x_{i+1/2} + γ_{i+1} Δx, which
//                    jumped by half a cell or more each time a bed cell passed 0.5.)
//   residual_height  heavy-phase height at the upstream wall: Σ_j γ(0, j) Δz (largest over y)
// and the interface-height profile h(x) = z_0 + Σ_j γ Δz (mean over y in 3-D).

#include <vector>

#include "granflow/core/field_set.hpp"

namespace granflow {

double heavyVolume(const Field& gamma);
// The heavy-phase volume of a porous case, Σ n_c γ V with n_c = 1 − m (1 − n) from the cell
// fields porous_mask m and porosity n (solvers/porous_medium.hpp); heavyVolume(gamma) without
// them. light = true: the light phase's, Σ n_c (1 − γ) V.
double poreVolume(const FieldSet& fields, bool light = false);
double fieldMin(const Field& field);
double fieldMax(const Field& field);
double kineticEnergy(const FieldSet& fields);
double maxFaceSpeed(const FieldSet& fields);  // max |u_a| over all owned faces and axes, m/s
double frontPosition(const Field& gamma);     // collective; owned values only
double residualHeight(const Field& gamma);

// Collective; the full profile (all nx columns) is returned on every rank.
std::vector<double> interfaceHeightProfile(const Field& gamma);

}  // namespace granflow

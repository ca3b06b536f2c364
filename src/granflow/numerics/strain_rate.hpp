#pragma once
// Strain-rate norm ‖D‖ at the cell centres of the MAC grid, from the face velocities: the input
// of the granular rheology (physics/rheology.hpp), which lives at cell centres with p and γ.
//
// Dissertation (Pophet 2019) §4.4:
//   D = (∇u + ∇uᵀ)/2                                               1/s
//   ‖D‖ = sqrt(2 D_ij D_ij)        (simple shear u_x = S z gives ‖D‖ = |S|)   1/s
//   η_eff = μ p / ‖D‖                                              (4.18)  Pa s
// used in τ = 2 η_eff D (4.17), whose divergence the momentum equation (4.5, split as 4.14)
// carries.
//
// Discretisation (h_a the spacing of axis a, c a cell, e_a the unit index step along a):
//   normal   D_aa(c) = (u_a(c + e_a) − u_a(c)) / h_a                         exact on the MAC cell
//   shear    D_ab(n) = ½ [(u_a(n) − u_a(n − e_b)) / h_b + (u_b(n) − u_b(n − e_a)) / h_a]
//            at the edge n between the four cells n − {0, e_a, e_b, e_a + e_b} (in 2-D a cell
//            corner), the same edge value as the shear stress of viscous_stress.cpp;
//   ‖D‖²(c) = 2 Σ_a D_aa(c)² + 4 Σ_{a<b} ¼ Σ_{n ∈ edges(c, a, b)} D_ab(n)²
// where edges(c, a, b) are the four edges c + {0, e_a, e_b, e_a + e_b} bounding c in the (a, b)
// plane. The SQUARES of the four edge values are averaged, not the values:
//   - averaging D_ab itself cancels a shear whose sign alternates around the cell: a shear band
//     u_x = S |z − z_c| centred on a cell row, or the checkerboard u_x = A (−1)^j, would get
//     ‖D‖ = 0 at that row and η = η_max (rigid) although the viscous operator shears it;
//   - the squares average is a sum of squares: nothing cancels, ‖D‖ is real, and its error errs
//     on the side of more shear (a lower η), see below;
//   - it is consistent with the dissipation of the discrete viscous operator: with uniform η and
//     periodic data, Σ_c η ‖D‖²(c) V = −Σ_faces u_a f_a V exactly, f the explicit viscous force
//     of viscous_stress.hpp (each edge is shared by four cells, ¼ each).
// Accuracy (max norm, tests/unit/test_strain_rate.cpp): exact for every linear velocity field
// (uniform gradient: simple shear, extension, rotation). For smooth fields ‖D‖² is second order
// everywhere, and so is ‖D‖ wherever it is bounded away from zero. The squares average exceeds the
// squared centre shear by the variance of the four edge values,
//   ¼ Σ_n D_ab(n)² = D_ab(c)² + (h_a² (∂_a D_ab)² + h_b² (∂_b D_ab)²)/4 + O(h² |D_ab| + h⁴),
// so at a zero of ‖D‖ the norm is only first order, ‖D‖ ≈ sqrt(Σ_{a<b} h_a² (∂_a D_ab)² +
// h_b² (∂_b D_ab)²), an overestimate. That is the price of not cancelling a sign-alternating
// shear, which no four-edge stencil can tell from a steep smooth gradient; near such zeros
// η = μ p / ‖D‖ is usually capped at η_max anyway.
//
// Velocity views are ghosted: component a is read on the faces [lo_a, hi_a] along its own axis
// and on [lo_b − 1, hi_b] along every other in-plane axis b (hi = lo + size), i.e. one ghost
// layer around `cells`, which must be filled (ghost exchange and fillVelocityGhosts(), so that
// at a wall the edge shear is the wall shear of the boundary rule). The output is written over
// `cells` only. 2-D: axes (x, z), k = 0, velocity[2] is not read.

#include <array>

#include "granflow/grid/field_view.hpp"

namespace granflow {

// norm(c) = ‖D‖(c) for every cell c of `cells` (1/s), spacing in m, velocities in m/s.
// Throws std::invalid_argument if dimension is not 2 or 3, a spacing is not positive, or a
// velocity view (or `norm`) does not cover the stencil above.
//
// heavy_fraction (optional, a ghosted cell view of γ with one ghost layer): the strain rate of
// the heavy phase. Each edge's D_ab² is then weighted by the heavy fraction around the edge,
//   ¼ Σ_n D_ab(n)²  →  Σ_n w_n D_ab(n)² / Σ_n w_n,   w_n = max(0, 2 min γ − 1)
// (min over the edge's four cells: an edge touching a cell that is mostly light does not count)
// (the plain average where all four weights are 0), so that the shear of the light phase over
// the interface (air streaming over a granular surface) does not count as shear of the grains
// in the cells under it: unweighted, it lowers η = μ p/‖D‖ of the top grain cells and lets the
// air's shear yield a surface layer that is below its yield stress.
void strainRateNorm(int dimension, const std::array<double, 3>& spacing, const IndexBox& cells,
                    const std::array<ConstFieldView, 3>& velocity, FieldView norm,
                    const ConstFieldView* heavy_fraction = nullptr);

}  // namespace granflow

#pragma once
// Kernels of an implicit linear(ised) face sink on a MAC grid; nothing here knows materials.
//
// A momentum sink −ρ a u with a ≥ 0 per face (1/s), taken implicitly with the pressure gradient
// of the projection (backward Euler):
//   u^{n+1} = (u* − Δt/ρ ∇p) / (1 + Δt a)
// is the ordinary projection of u*/(1 + Δt a) with the face coefficient β/(1 + Δt a), β = Δt/ρ:
// scaleByImplicitSink does exactly that scaling, so the stiff sink (a up to ~5e5 1/s) never
// limits Δt, the projected field is divergence-free, and a = 0 leaves u and β bit for bit.
//
// Index conventions as in projection.hpp: u_a(i) is the velocity at the LOW face of cell i.

#include <array>

#include "granflow/grid/field_view.hpp"

namespace granflow {

// |u| at the faces normal to `axis` in `faces`: the face's own component and, for every other
// axis b, the mean of the four b-faces of the two cells beside the face. u[b] must cover the
// faces' neighbours (ghosts, boundary ghosts filled).
void faceSpeed(int dimension, int axis, const IndexBox& faces,
               const std::array<ConstFieldView, 3>& u, FieldView speed);

// Face values of a cell field: the mean of the two cells beside each face; a boundary face of a
// non-periodic axis (index 0 or `cells`) takes its inside cell. `cell` covers the neighbours.
void cellToFaceMean(int axis, int cells, bool periodic, const IndexBox& faces, ConstFieldView cell,
                    FieldView face);

// u ← u / (1 + Δt a) and β ← β / (1 + Δt a) on `faces`, except where a = 0 or β = 0 (a
// blocked face keeps its prescribed velocity).
void scaleByImplicitSink(const IndexBox& faces, double dt, ConstFieldView rate, FieldView u,
                         FieldView beta);

}  // namespace granflow

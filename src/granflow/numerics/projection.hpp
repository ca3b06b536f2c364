#pragma once
// Discrete divergence and the pressure-gradient correction of a MAC velocity field.
//
// Faces: u_a(i) is the velocity at the LOW face of cell i along axis a (grid.hpp). For cell c,
//   div(u)_c = sum_a (u_a(c + e_a) - u_a(c)) / h_a.
// Projection (the second half of a fractional step; PressurePoisson solves for p):
//   u_f <- u_f - beta_f (p_R - p_L) / h_a       L, R: the cells on the low / high side of face f,
// applied on every face with beta_f > 0 except the boundary faces of wall sides (no-slip or
// free-slip: the normal velocity there is prescribed and kept). Boundary faces of an OPEN side use
// the Dirichlet value p = p_atm AT the face (AtmosphericPressure, at the face centre), i.e. the
// ghost value 2 p_atm - p_inside, so the gradient is (p_atm - p_in) / (h/2) outward. Periodic sides
// wrap. Faces with beta_f = 0 (blocked faces, e.g. a gate) keep their value. With the same beta and
// sides as PressurePoisson::assemble, div(u_new) = -(residual of the pressure solve), cell by cell.
//
// `sides` is indexed by sideOf(axis, high, dimension) (core/boundary_kind.hpp); a side must be
// Periodic exactly when the grid axis is periodic.

#include <array>

#include "granflow/core/boundary_kind.hpp"
#include "granflow/grid/field.hpp"

namespace granflow {

// div_c for the owned cells of `div` (a cell field). The ghosts of u[0..dim-1] must be up to date
// (Field::updateGhosts): the high face of the last owned cell may belong to the next rank.
void faceDivergence(const Grid& grid, const std::array<const Field*, 3>& u, Field& div);

// Applies the correction above to the owned faces of u[0..dim-1]. beta[a] are face fields at the
// same location as u[a] (owned values are read). p is a cell field; only its owned values are read
// (the neighbour values are gathered here, so p's ghosts need not be current).
// The pressure of the atmosphere outside the open sides, at a point x:
//   p_atm(x) = value + w·(x − reference),
// w = ρ_light g (a light phase at rest outside, hydrostatic; 0 along periodic axes) or 0 (a
// uniform p_atm = value). With w = 0 it is `value` exactly. Without the hydrostatic part the
// air at an open vertical side sees p = const against its own hydrostatic pressure inside and
// is driven through the side at ~√(2 g H) (metres per second over half a metre).
struct AtmosphericPressure {
  double value = 0.0;
  std::array<double, 3> weight{0.0, 0.0, 0.0};     // Pa/m per axis
  std::array<double, 3> reference{0.0, 0.0, 0.0};  // where p_atm = value
  AtmosphericPressure() = default;
  AtmosphericPressure(double uniform) : value(uniform) {}  // NOLINT(google-explicit-constructor)
  double at(const std::array<double, 3>& x) const {
    double p = value;
    for (std::size_t a = 0; a < 3; ++a)
      if (weight[a] != 0.0) p += weight[a] * (x[a] - reference[a]);
    return p;
  }
};

// p_atm at the centre of the boundary face of `cell` on the low (high = false) or high side of
// `axis`.
double boundaryFaceAtmosphere(const Grid& grid, const AtmosphericPressure& atmosphere, int axis,
                              bool high, const std::array<int, 3>& cell);

void projectVelocity(const std::array<const Field*, 3>& beta, const Field& p,
                     std::array<Field*, 3> u, const std::array<BoundaryKind, 6>& sides,
                     const AtmosphericPressure& p_atmosphere = {});

// Throws std::invalid_argument unless sides[...] is Periodic exactly on the grid's periodic axes.
void checkSidesMatchGrid(const Grid& grid, const std::array<BoundaryKind, 6>& sides);

}  // namespace granflow

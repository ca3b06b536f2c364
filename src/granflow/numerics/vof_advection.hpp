#pragma once
// Conservative geometric VOF advection of the heavy-phase fraction gamma on a uniform grid.
//
// Scheme "plic" -- Weymouth & Yue (2010, J. Comput. Phys. 229, 2853-2865, "Conservative
// Volume-of-Fluid method for free-surface simulations on Cartesian-grids"): one operator-split
// sweep per axis d, each in flux form plus a dilation term,
//
//   gamma_i <- gamma_i - (F_{i+1/2} - F_{i-1/2}) + c_c,i (C_{i+1/2} - C_{i-1/2}),
//
//   C_{i-1/2} = u_{i-1/2} dt / h_d                   face Courant number of the sweep axis,
//   F_{i-1/2} = C_{i-1/2} f_{i-1/2}                  fluxed volume / cell volume, where f is the
//              fraction of the upwind cell's PLIC reconstruction (plic.hpp, of the gamma the sweep
//              reads) inside the strip of width |C| cells next to the face: the strip [1-C, 1] of
//              cell i-1 when C > 0, the strip [0, -C] of cell i when C < 0;
//   c_c,i     = 1 if gamma_i^n > 1/2 else 0          frozen at the START of the step.
//
// Summed over the sweeps of a step, the c_c terms add c_c dt div_h(u) = 0 to every cell when the
// face velocities are discretely divergence-free, so sum(gamma) is conserved to round-off, and
// W&Y show each sweep then stays in [0, 1] if sum_d max|C_d| <= 1/2 (see vofCourantNumber; the
// strips need |C| <= 1 on every face in any case, which that limit implies). The
// sweep clips what is left -- round-off -- to [0, 1] exactly and counts larger excursions.
// Cells with gamma within 1e-12 of 0 or 1, or with no resolvable normal, flux as if uniform
// (f = gamma): conservative, and it saves reconstructing specks.
//
// Scheme "upwind" (for comparison): f = gamma of the upwind cell. As a split sweep it uses the
// same dilation term; vofUpwindUnsplitUpdate is the plain unsplit first-order update
//   gamma_i <- gamma_i - sum_d (F_{d,i+1/2} - F_{d,i-1/2}),  bounded for sum_d max|C_d| <= 1.
//
// Driver contract (the driver owns ghost exchange and boundary ghosts; nothing here knows PETSc):
//   per step n, with dt and the face velocities fixed for the whole step,
//     computeDilationIndicator(owned, gamma, c_c);              // from gamma^n, owned cells
//     for (int s = 0; s < dimension; ++s) {
//       const int axis = vofSweepOrder(n, dimension)[s];
//       <update gamma's ghosts: 2 layers on every used axis, edges/corners included>;
//       stats.merge(vofSweep({dimension, axis, dt, h, scheme, normal}, owned, gamma,
//                            u[axis], c_c, gamma_new));        // writes owned cells only
//       <copy gamma_new's owned cells into gamma>;
//     }
// Views and index conventions (field_view.hpp): global (i, j, k), x fastest; in 2-D k = 0 and
// axis 1 is vertical.
//   gamma      covers owned +- 2 on every used axis (read at owned +- 2 along the sweep axis,
//              owned +- 1 across it). gamma_new covers the owned box and must not alias gamma.
//   u[axis]    face velocities of that axis: u(i, j, k) is the velocity at the LOW face of cell
//              (i, j, k) along `axis` (x_{i-1/2} for axis 0); read for faces lo..hi (hi = lo +
//              size, one more face than cells) along the axis and the owned cells across it.
//   c_c        covers the owned box.
// The volume of gamma leaving the domain through a face is whatever that face's flux says: a
// wall must have u = 0 on its faces; an inflow face takes its content from the ghost cells.
// With params.low_boundary / high_boundary set (the owned box's first / last face along the
// sweep axis is on the domain boundary), the sweep sums the fluxes through those faces into
// stats.boundary_inflow, so a driver can close the volume balance with open sides exactly.
//
// Porosity-weighted form (a porous medium with the intrinsic velocity of Wang et al. 2015,
// solvers/porous_medium.hpp): n dgamma/dt + div(gamma n u) = 0 with n the porosity (1 in clear
// fluid), n_c per cell and n_f per face, fixed over the step. Each sweep then is
//   gamma_i <- gamma_i + [-(F_{i+1/2} - F_{i-1/2}) + c_c,i (n_f C_{i+1/2} - n_f C_{i-1/2})] /
//   n_c,i, F = n_f C f,  f the donor's PLIC fraction in the strip of width n_f |C| / n_c,donor (the
//   pore
// volume that crosses the face, as a fraction of the donor's pore volume),
// so sum_i n_c gamma_i V is conserved to round-off when div_h(n_f u) = 0. Where n = 1 it is the
// scheme above bit for bit (the kernel without porosity is a separate instantiation).
//
// Face fluxes out: with `heavy_flux` (a view with data, laid out like the face velocity), the
// sweep also writes each face's F (the heavy volume through it this sweep, in cell volumes) for
// the low faces of the owned cells, and for the last face when params.high_boundary is set (the
// rank then owns the domain's last face). The mass-consistent momentum advection builds its
// control-volume mass fluxes from them (numerics/momentum_advection.hpp).

#include <array>
#include <cstddef>

#include "granflow/grid/field_view.hpp"

namespace granflow {

enum class VofFluxScheme { Plic, Upwind };
enum class InterfaceNormalMethod { Youngs, MixedYoungsCentred };

// Excursions beyond this are counted as bound violations (smaller ones are round-off).
inline constexpr double kVofClipTolerance = 1e-12;

struct VofSweepStats {
  std::size_t clipped_cells = 0;  // cells that left [0, 1] by more than kVofClipTolerance
  double max_excursion = 0.0;     // largest distance outside [0, 1] before clipping, any size
  double clipped_volume = 0.0;    // sum of (clipped - unclipped) n_c gamma, in cell volumes
  double boundary_inflow = 0.0;   // flux in through the flagged boundary faces, cell volumes

  void merge(const VofSweepStats& other) {
    clipped_cells += other.clipped_cells;
    max_excursion = max_excursion > other.max_excursion ? max_excursion : other.max_excursion;
    clipped_volume += other.clipped_volume;
    boundary_inflow += other.boundary_inflow;
  }
};

struct VofSweepParams {
  int dimension = 2;
  int axis = 0;  // the sweep direction
  double dt = 0.0;
  std::array<double, 3> spacing{1.0, 1.0, 1.0};  // h per axis
  VofFluxScheme scheme = VofFluxScheme::Plic;
  InterfaceNormalMethod normal = InterfaceNormalMethod::MixedYoungsCentred;
  // The owned box's first / last face along `axis` lies on the domain boundary (not periodic):
  // its fluxes are summed into VofSweepStats::boundary_inflow.
  bool low_boundary = false, high_boundary = false;
};

// Porosity of the porosity-weighted sweep: `cell` covers owned +- 1 along the sweep axis (the
// donors), `face` the faces lo..hi along it (laid out like the face velocity).
struct VofPorosity {
  ConstFieldView cell;
  ConstFieldView face;
};

// c_c = 1 where gamma > 1/2, else 0, over `box`.
void computeDilationIndicator(const IndexBox& box, ConstFieldView gamma, FieldView dilation);

// The sweep axes of step n, in order, in the first `dimension` entries: the axes in order on even
// steps and reversed on odd ones (x-z / z-x in 2-D, x-y-z / z-y-x in 3-D; Strang's symmetric
// alternation, so no axis always goes first or last). A 3-D flow that does not vary in y then
// sweeps x and z exactly as its 2-D twin (the y sweep between them moves nothing); the cyclic
// order used before (x-y-z, y-z-x, z-x-y) put z before x on two steps in three and so differed
// from 2-D at the 1e-5 m level after a few steps (tests/integration/two_phase_checks.cpp).
std::array<int, 3> vofSweepOrder(long long step, int dimension);

// One directional sweep; see the contract above.
// With `porosity` null, the plain sweep; else the porosity-weighted one. With `heavy_flux`, the
// face fluxes F too (see "Face fluxes out" above).
VofSweepStats vofSweep(const VofSweepParams& params, const IndexBox& owned, ConstFieldView gamma,
                       ConstFieldView face_velocity, ConstFieldView dilation, FieldView gamma_new,
                       const VofPorosity* porosity = nullptr, FieldView heavy_flux = FieldView());

// The split CFL number of W&Y: max over owned cells of sum_d max(|u_lo|, |u_hi|) dt / h_d.
double vofCourantNumber(int dimension, const IndexBox& owned,
                        const std::array<ConstFieldView, 3>& face_velocity, double dt,
                        const std::array<double, 3>& spacing);

// Unsplit first-order upwind step over all axes at once (gamma needs 1 ghost layer).
VofSweepStats vofUpwindUnsplitUpdate(int dimension, double dt, const std::array<double, 3>& spacing,
                                     const IndexBox& owned, ConstFieldView gamma,
                                     const std::array<ConstFieldView, 3>& face_velocity,
                                     FieldView gamma_new);

}  // namespace granflow

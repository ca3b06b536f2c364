#pragma once
// Implicit viscous step of the fractional-step two-phase Navier-Stokes solver (eqs 4.5, 4.6, 4.14).
//
// The momentum equation (eq 4.5) carries the viscous stress tau = eta (grad u + (grad u)^T)
// (eq 4.6). Its divergence is split (eq 4.14): the Laplacian-like part backward Euler,
// the transposed-gradient part explicit (eq 4.14), so per velocity component a
//
//   (rho_f/dt) u**_a - sum_b d_b(eta d_b u**_a) = (rho_f/dt) u*_a + sum_b d_b(eta d_a u*_b)   (*)
//
// with the last sum optional (explicit_transpose). Each component is a separate SPD system on the
// face DMDA of axis a (nonzeros: 5 in 2-D, 7 in 3-D), solved by CG.
//
// Where things live (MAC cell, face index i along its axis = LOW face of cell i):
//   u_a, rho_f     faces normal to a;  eta  cell centres (input; the caller's mixture rule).
//   d_a(eta d_a u_a) at face i uses eta of the two cells i-1, i on either side of the face:
//       [eta_i (u_{i+1} - u_i) - eta_{i-1} (u_i - u_{i-1})] / h_a^2.
//   d_b(eta d_b u_a), b != a, uses eta at the edge (2-D: the cell corner) between face (.., j, ..)
//   and its b-neighbour, the HARMONIC mean of the four cells around that edge,
//       eta_e = 4 / (1/eta_1 + 1/eta_2 + 1/eta_3 + 1/eta_4)   (0 if any is 0):
//   the series-resistance mean, so the shear stress is continuous across a cell-aligned
//   interface (exact for piecewise-linear Couette profiles) for jumps up to 1e8:1, where the
//   arithmetic mean would let the stiff phase drag the soft one.
//   With cell strain rates s = ‖D‖ given (setStrainRate; the granular phase, eqs 4.17-4.18), the
//   edge viscosity is instead the mean stress over the mean strain rate of the four cells,
//       eta_e = sum eta_c s_c / sum s_c   (harmonic as above if all s_c = 0 or any eta_c = 0):
//   equal to the harmonic mean where the four cells carry the same stress eta_c s_c (the Couette
//   interface above) and to the arithmetic mean where they share one strain rate. For the
//   frictional eta = mu p/‖D‖ -> 0 at a free surface (eta ~ sqrt(h - z) in a Bagnold layer) the
//   stress mu p is smooth while eta is not: at the edge below the surface cell this mean is
//   3.5 % high, the harmonic one 10 % low, and the Bagnold profile's L2 error at 32 cells is
//   2.7e-3 against 1.29e-2 (tests/integration/bagnold_incline.cpp).
//   The mean strain rate is, at an interior edge, at least the edge's own shear rate
//   |d_b u_a + d_a u_b| (from u*), and the result at least the least viscous of the four cells:
//       eta_e = max(sum eta_c s_c / max(sum s_c, 4 |d_b u_a + d_a u_b|), min eta_c).
//   Where the shear varies faster than the cells' centred differences can follow (under a free
//   surface, ‖D‖ ~ sqrt(h - z); the surface cell's ‖D‖ is about 0.7 of its true value) the
//   cells' mean rate is too low and eta_e too high; the edge rate is the local one. The floor keeps
//   capped (unyielded) cells, whose stress eta_max s_c grows with the rate, at the cap. Bagnold
//   L2 at 8/16/32 cells: 3.9e-3, 1.0e-3, 2.5e-4 against 1.9e-2, 6.7e-3, 2.1e-3 without the
//   edge rate (both with the wall stress of physics/wall_stress.hpp).
//   The explicit part uses the same viscosities: eta_cell for b = a, eta_edge for b != a:
//       [eta_e(j+1) (u_b(i,j+1) - u_b(i-1,j+1)) - eta_e(j) (u_b(i,j) - u_b(i-1,j))] / (h_a h_b)
//   (u_b indexed (a: cell, b: face)). For constant eta it is eta d_a(div u*): zero for a
//   discretely divergence-free u*.
//
// Boundaries (per side, BoundaryKind):
//   normal component, wall (no- or free-slip): the boundary face is Dirichlet (identity row, value
//     kept as given: normally 0); open: the boundary face is an unknown with zero normal gradient
//     (ghost = inside); periodic: wrapped by the DMDA.
//   tangential components (ghost cell centre mirrored about the wall): no-slip ghost =
//     2 U_wall - inside (zero relative velocity at the wall, U_wall from setWallVelocity, default
//     0); free-slip and open ghost = +inside (zero shear). The no-slip wall shear is then
//     eta_w (u - U_wall)/(h/2), eta_w the wall edge's viscosity: the mean of the cells as above,
//     or one the caller gives per face (setWallViscosity), then capped (setWallViscosityCap).
//   Dirichlet couplings are moved to the right-hand side, so every operator stays symmetric.
// Blocked faces (an optional per-axis face mask, 1 = blocked, e.g. a thin gate): Dirichlet at the
//   value given in the velocity field (identity rows), so the gate holds the flow. The tangential
//   components next to a blocked face do NOT see a wall: they stay coupled to each other across
//   the gate through the usual edge viscosity, as if the gate were not there; only the normal
//   velocity through the gate is held. The explicit part reads blocked faces' fixed values.
//
// Assembly: the sparsity pattern (the full star stencil of every row, explicit zeros where a row
// is Dirichlet or a coupling goes to the right-hand side) is given to PETSc once in coordinate
// form (MatSetPreallocationCOOLocal); each step fills the values in the same order and hands
// them over with one MatSetValuesCOO. The edge viscosities are computed once per step into an
// edge array per axis pair, shared by the two components that use them; the row loops walk
// strided pointers (MatSetValuesStencil and per-index reads had cost as much as the CG solves).
//
// Preconditioner (default CG; -<prefix>ksp_type / -<prefix>pc_type etc. override it): chosen per
// solve from the diffusion number D = max over unknown faces of (sum of off-diagonal couplings) /
// (rho_f/dt) ~ 2 sum_b eta dt / (rho h_b^2).
//   D <= kJacobiDiffusionNumber (-<prefix>jacobi_diffusion_number): point Jacobi (no setup; a
//     handful of CG iterations when D << 1, growing like sqrt(D)). With the V-cycle instead of
//     BoomerAMG above it, 30, 300 and 3000 gave the same wall time on the Lagree column to the
//     noise of the machine (14-18 s).
//   Above it: the structured multigrid V-cycle of the pressure solve (numerics/
//     structured_multigrid.hpp on one rank, distributed_multigrid.hpp on several) on the
//     component's face grid, filled from the assembled entries (couplings to the low neighbours;
//     the mass term, the wall terms, the couplings to Dirichlet neighbours and the identity rows
//     as the cell's own diagonal part): piecewise-constant aggregation, red-black Gauss-Seidel
//     V(2,2), overcorrection 2 (-<prefix>pc_smg_overcorrection, _smooths, _coarse_cells,
//     _gather_cells). Its setup is a few array sweeps, where BoomerAMG's costs about six of its
//     own V-cycles per component and step. Rebillout H0 = 0.4 m (600 x 67), serial, to 0.25 s:
//     momentum stage 21.4 s with BoomerAMG (13.5 CG iterations per solve), 10.3 s with the
//     V-cycle (22 per solve); to 1.5 s the whole run 100.2 -> 47.2 s serial, 70.4 -> 34.9 s on
//     2 ranks (bench/README.md).
//   Where the V-cycle fails (no convergence in kMultigridMaxIterations: e.g. a viscosity that
//     jumps by 6 decades from cell to cell, which piecewise-constant aggregation cannot follow)
//     the solve is redone from u* with hypre BoomerAMG (GAMG if PETSc lacks hypre), robust for
//     eta from 1e-5 to 1e5 Pa s side by side (~10 iterations), which then serves that component
//     for kMultigridHoldoffSolves solves; multigridFallbacks() counts these (the manifest's
//     viscous_multigrid_fallbacks). BoomerAMG is also used where the V-cycle does not apply (an
//     odd periodic axis on several ranks, a coarsest grid too big for its banded Cholesky) and
//     with -<prefix>pc_smg false.
// The V-cycle is the PC type granflow_mg (linear/multigrid_pc.hpp). An explicit -<prefix>pc_type
// switches the adaptive choice off (-<prefix>pc_type granflow_mg: the V-cycle for every solve,
// without the BoomerAMG fallback). Tolerance: rtol 1e-10 (relative to
// the preconditioned right-hand side; the initial guess is u*).

#include <petscksp.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "granflow/core/boundary_kind.hpp"
#include "granflow/grid/field.hpp"
#include "granflow/grid/grid.hpp"
#include "granflow/linear/distributed_multigrid.hpp"
#include "granflow/linear/structured_multigrid.hpp"

namespace granflow {

class ViscousDiffusion {
 public:
  // Up to this diffusion number Jacobi-CG is faster than BoomerAMG-CG (measured: see
  // viscous_diffusion.cpp).
  static constexpr double kJacobiDiffusionNumber = 3000.0;
  // A V-cycle solve that has not converged after this many CG iterations is redone with
  // BoomerAMG, which then serves the component for kMultigridHoldoffSolves solves.
  static constexpr int kMultigridMaxIterations = 100;
  static constexpr int kMultigridHoldoffSolves = 20;

  ViscousDiffusion(const Grid& grid, std::array<BoundaryKind, 6> sides,
                   std::string options_prefix = "viscous_");
  ~ViscousDiffusion();
  ViscousDiffusion(const ViscousDiffusion&) = delete;
  ViscousDiffusion& operator=(const ViscousDiffusion&) = delete;

  // Velocity of the wall on `side` (sideOf(axis, high, dim)), by grid axis; only its tangential
  // components are used, by no-slip sides (the normal one is the boundary faces' given value).
  void setWallVelocity(int side, std::array<double, 3> velocity);

  // Friction-limited no-slip side `side`: the viscosity of the wall edge of each tangential face
  // next to it is min(its edge viscosity, cap[a] at that face), so the wall shear stress is at
  // most cap (u − U_wall)/(h/2) (a Coulomb bed: the solver sets cap = μ_bed σ_n / shear rate).
  // cap[a] is a face field normal to a (a tangential to the side; only the faces next to the
  // side are read) that must outlive the solves; {} removes the cap.
  void setWallViscosityCap(int side, std::array<const Field*, 3> cap);

  // Wall edges with a viscosity of their own on the no-slip side `side`: the wall edge of each
  // tangential face next to it takes wall[a] at that face (a face field normal to a, a
  // tangential to the side; only the faces next to the side are read; it must outlive the
  // solves) instead of the mean of the cells around the edge, before any cap above. The solver
  // sets it from the stress at the wall itself (a granular phase: its normal stress on the wall,
  // physics/wall_stress.hpp); {} goes back to the cells' mean.
  void setWallViscosity(int side, std::array<const Field*, 3> wall);

  // Cell strain-rate norms ‖D‖ (1/s, a cell field that must outlive the solves, the one the cell
  // viscosities were computed from) for the stress-weighted edge means above; nullptr: harmonic.
  void setStrainRate(const Field* strain_rate);

  // One implicit step (*): velocity[a] holds u*_a on entry and u**_a on return (owned values; its
  // ghosts are not touched). rho_faces[a] and velocity[a] (and blocked[a] if given) are face
  // fields normal to a, for a < dimension. Returns the KSP iterations summed over components;
  // throws DivergenceError if a component's solve fails.
  int solve(double dt, const Field& eta_cells, const std::array<const Field*, 3>& rho_faces,
            std::array<Field*, 3> velocity,
            const std::array<const Field*, 3>& blocked = {nullptr, nullptr, nullptr},
            bool explicit_transpose = true);

  // After a solve: the operator of component a, its KSP, and the diffusion number D of the step.
  Mat matrix(int axis) const { return components_[static_cast<std::size_t>(axis)].matrix; }
  KSP ksp(int axis) const { return components_[static_cast<std::size_t>(axis)].ksp; }
  double lastDiffusionNumber() const { return last_diffusion_number_; }
  // Solves where the structured V-cycle failed (no convergence in kMultigridMaxIterations) and
  // BoomerAMG took over, since construction.
  long multigridFallbacks() const { return multigrid_fallbacks_; }

 private:
  enum class Preconditioner { Jacobi, Multigrid, Amg };
  // One velocity component's PETSc objects, destroyed with it.
  struct Component {
    Component() = default;
    ~Component();
    Component(const Component&) = delete;
    Component& operator=(const Component&) = delete;
    DM dm = nullptr;  // star stencil, width 1, same sizes and ownership as the Grid's face DMDA
    Mat matrix = nullptr;
    Vec rhs = nullptr;
    KSP ksp = nullptr;
    std::vector<PetscScalar> values;  // the operator's entries in the order of its COO pattern
    // The structured V-cycle of this component's face grid (one rank) or its distributed
    // version (several), built at construction where it applies; null otherwise.
    std::unique_ptr<StructuredMultigrid> multigrid;
    std::unique_ptr<DistributedMultigrid> distributed;
    Preconditioner kind = Preconditioner::Jacobi;  // the PC set up now
    int multigrid_holdoff = 0;  // solves left on BoomerAMG after the V-cycle failed
  };
  // Edge viscosities of the axis pair (a, b), slot 3 - a - b: the edge n lies between the cells
  // n - {0, e_a, e_b, e_a + e_b}; the box covers the owned cells and one more along a and b.
  struct EdgeViscosity {
    IndexBox box;
    std::vector<double> values;
    ConstFieldView view() const { return {values.data(), box}; }
  };

  // Gives component a's star pattern to its matrix (once, at construction).
  void setPattern(int a);
  // Edge viscosities of every axis pair from eta_ (and the strain rates, if set).
  void computeEdgeViscosities();
  // Assembles component Axis's operator and right-hand side; returns its local max of D.
  template <int Dim, int Axis>
  double assemble(double dt, bool explicit_transpose, const Field& rho);
  void fillVelocityGhosts(int component);
  void choosePreconditioner(int a, double diffusion_number);
  // Builds component a's structured (or distributed) V-cycle if its grid allows one.
  void createMultigrid(int a);
  // Fills component a's V-cycle from its assembled entries and sets it up (collective).
  void setupMultigrid(int a);
  // Sets component a's PC (pc) to the PC type granflow_mg applying its V-cycle.
  void attachMultigrid(int a, PC pc);
  void readOptions();  // the members below from the options database (PetscOptionsBegin block)

  const Grid* grid_;
  std::array<BoundaryKind, 6> sides_;
  std::string prefix_;
  std::array<std::array<double, 3>, 6> wall_velocity_{};
  std::array<std::array<const Field*, 3>, 6> wall_viscosity_cap_{};
  std::array<std::array<const Field*, 3>, 6> wall_viscosity_{};
  std::array<Component, 3> components_{};
  std::array<EdgeViscosity, 3> edges_{};
  Field eta_;                           // cell viscosity with ghosts
  Field inverse_eta_;                   // 1 / eta (+inf where eta = 0), for the harmonic edge means
  const Field* strain_rate_ = nullptr;  // s = ‖D‖ of the cells, when set
  std::unique_ptr<Field> weight_;       // s with ghosts
  std::unique_ptr<Field> stress_;       // eta s with ghosts
  std::array<std::unique_ptr<Field>, 3> u_star_;        // u* with boundary ghosts
  std::array<std::unique_ptr<Field>, 3> blocked_mask_;  // copies with ghosts, when given
  std::array<bool, 3> has_mask_{false, false, false};
  bool user_chose_pc_ = false;
  bool user_chose_multigrid_ = false;  // -<prefix>pc_type granflow_mg: the V-cycle throughout
  bool use_multigrid_ = true;          // -<prefix>pc_smg (false: BoomerAMG above Jacobi's range)
  int multigrid_smooths_ = 2;          // -<prefix>pc_smg_smooths
  int multigrid_coarse_cells_ = 256;   // -<prefix>pc_smg_coarse_cells
  int multigrid_gather_cells_ = 1024;  // -<prefix>pc_smg_gather_cells
  double multigrid_overcorrection_ = 2.0;                    // -<prefix>pc_smg_overcorrection
  double jacobi_diffusion_number_ = kJacobiDiffusionNumber;  // -<prefix>jacobi_diffusion_number
  int max_iterations_ = 2000;                                // of a solve (-<prefix>ksp_max_it)
  long multigrid_fallbacks_ = 0;
  bool have_hypre_ = false;
  double last_diffusion_number_ = 0.0;
};

}  // namespace granflow

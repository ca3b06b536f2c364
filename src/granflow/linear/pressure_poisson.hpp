#pragma once
// The variable-coefficient pressure Poisson equation of a fractional-step projection.
//
// Discrete operator (cell-centred, 5-point in 2-D / 7-point in 3-D), for every cell c:
//   (A p)_c = - sum_{faces f of c} beta_f (p_nb(f) - p_c) / h_a(f)^2 = -div(beta grad p)_c,
// symmetric positive (semi-)definite. beta_f >= 0 lives on the faces (typically dt / rho_f);
// beta_f = 0 blocks a face (a gate): no coupling, homogeneous Neumann.
// Boundary faces, by side kind:
//   no-slip / free-slip wall   homogeneous Neumann (the coefficient is dropped);
//   open                       Dirichlet p = p_atm AT the face: ghost p = 2 p_atm - p_c, so the
//                              face adds 2 beta_f / h^2 to the diagonal and 2 beta_f p_atm / h^2
//                              to the right-hand side;
//   periodic                   wraps to the cell on the other side.
// With no open side the constant vector spans the null space: it is attached to the matrix
// (MatSetNullSpace) and removed from every right-hand side (MatNullSpaceRemove); p then keeps the
// mean of the initial guess. A cell whose faces are all blocked gets the identity row.
//
// Sign convention: solve(div_star, p) solves  A p = -div_star + (open-side terms), where div_star
// = faceDivergence(u*). Then projectVelocity(beta, p, u*) (projection.hpp: u -= beta grad p, same
// boundary treatment) gives div(u_new)_c = -(b - A p)_c: the new divergence is minus the linear
// residual, cell by cell.
//
// Solver: CG (unpreconditioned residual norm, so the convergence test bounds the divergence
// directly). Converged when ||b - A p||_2 <= max(rtol ||b||_2, atol) with rtol = 1e-10 (relative
// to the right-hand side, PETSc's rule for a nonzero initial guess; relative to the initial
// residual when b = 0): ||div u_new||_inf <= ||r||_2 <= 1e-10 ||b||_2.
// Default preconditioner, chosen by measurement (bench/pressure_poisson.cpp; 320 x 100, water
// column in air moving a cell per step, one core of the shared 2-core VM, CPU ms per step,
// median over 3 interleaved rounds of 50 steps; "total" = assembly + set-up + CG solve):
//                                                 assemble  setup  solve  total  its
//   PCMG Q0 Galerkin (overcorrection 1)              0.85    0.66   24.6   26.3   25
//   PCMG Q0, overcorrection 2, lex. GS V(1,1)        0.84    0.93   15.0   16.7   15   (old dflt)
//     (with the old MatSetValuesStencil assembly:    2.5     0.63   15.2   18.4   15)
//   structured, the same 3 levels (coarse 80 x 25)   0.45    3.2    14.4   17.9   15   (banded LU)
//   structured, even semi-coarsening to 5 x 25       0.47    0.24   22.1   22.8   28
//   structured, odd aggregation, lex. GS V(1,1)      0.32    0.19   10.8   11.3   16
//   structured, odd aggregation, lex. GS V(2,2)      0.40    0.20   11.5   12.1   11
//   structured, odd aggr., red-black V(1,1)          0.35    0.19    7.2    7.8   17
//   structured, odd aggr., red-black V(2,2)          0.41    0.22    6.7    7.3   10   (default)
//   structured, odd aggr., red-black V(3,3)          0.34    0.19    6.9    7.5    9
//   structured RB V(2,2), coarse <= 64 / 1024 cells  0.40    0.18    6.7    7.3   11 / 10
//   structured RB V(2,2), overcorrection 1.8 / 2.2   0.36    0.19    7.5    8.1   13 / 12
//   structured RB V(2,2), reused <= 10 solves        0.33    0.05   22.4   22.8   41
//   (older rows: BoomerAMG rebuilt 28.3, BoomerAMG reused <= 10 steps 290 (a lagged AMG fails at a
//   moving 1000:1 jump), GAMG 45.) In the water dam break (-log_view) the pressure KSPSolve went
//   from ~23 to ~10 ms per step (wall, busy machine; 12.1 -> 8.9 CG iterations per step).
//
// StructuredMultigrid (the default on one rank; PressurePoisson::usesStructuredMultigrid(),
// linear/structured_multigrid.hpp) is a V-cycle written on the cell arrays (5-/7-point
// coefficients per cell), the same kind of multigrid as the PCMG one below but a few plain array
// sweeps per level:
//   piecewise-constant P with aggregates of 2 cells per coarsened axis, the last one of an odd
//     count taking 3 (25 -> 12), so the grid coarsens to a tiny one: 320 x 100 -> 160 x 50 ->
//     80 x 25 -> 40 x 12 -> 20 x 6 (coarsen while > multigrid_coarse_cells = 256 cells; an axis
//     that cannot halve (< 4 cells, or odd without odd aggregation) stays, semi-coarsening);
//     halving only the even axes (80 x 25 -> 40 x 25 -> ... 5 x 25) costs 28 iterations: point
//     smoothing fails on the stretched cells;
//   coarse operators P^T A_a P / s_a axis by axis, s_a = overcorrection (2) x (n / n_coarse) / 2
//     on a coarsened axis and 1 on one that is not (the rediscretised operator, as below);
//   red-black Gauss-Seidel, 2 sweeps red-then-black before the correction (the first from the
//     zero guess, fused with the restriction of the red-only residual) and 2 black-then-red after
//     (the adjoint order, so the V-cycle is symmetric); lexicographic with
//     multigrid_red_black = false;
//   a banded Cholesky on the coarsest grid (a zero pivot, the constant mode of a closed box,
//     drops its unknown).
// It is the PC type granflow_mg (linear/multigrid_pc.hpp; -<prefix>pc_type granflow_mg selects it
// explicitly, the default where it can serve). Options: -<prefix>pc_smg false (use PCMG instead),
// -<prefix>pc_smg_smooths N,
// -<prefix>pc_smg_coarse_cells N, -<prefix>pc_smg_red_black, -<prefix>pc_smg_odd_aggregation,
// -<prefix>pc_smg_semi_coarsening, -<prefix>pc_mg_overcorrection.
// On several ranks the default is DistributedMultigrid (linear/distributed_multigrid.hpp;
// usesDistributedMultigrid()): the same red-black V-cycle on each rank's block with a ghost
// exchange after each colour, rank-local aggregation, and the level that has at most
// multigrid_gather_cells (1024, -<prefix>pc_smg_gather_cells) cells gathered to every rank, where
// the serial V-cycle finishes redundantly. Urea drainage (324 x 50) on 2 ranks: see
// bench/README.md. With lexicographic smoothing asked for, a periodic axis of odd count, or a
// coarsest grid too big for a banded factorisation, GeometricMultigrid is used instead (and on
// several ranks GAMG where not even one level can be coarsened, so that PCMG would be one level: a
// redundant LU of the whole matrix at every step): geometric multigrid (PCMG V-cycle) on the cell
// DMDA with
//   piecewise-constant prolongation P (fine cell i <- coarse cell min(i/2, n_c − 1): aggregates
//     of 2 cells per axis, the last one of an odd count taking 3, as in the structured V-cycle;
//     every axis coarsens together while the grid has more than multigrid_coarse_cells cells,
//     each axis keeps >= 2 cells and each rank >= 1 coarse cell per axis: 324 x 50 on 2 ranks ->
//     162 x 25 -> 81 x 12 -> 40 x 6), restriction P^T. (Before odd aggregation the levels had
//     to halve exactly: 324 x 50 stopped at 162 x 25 with a 4050-cell LU every step, and odd
//     counts such as 393 x 50 fell back to GAMG; the saturated dam break to 0.4 s on 2 ranks
//     went from 24.5 to 19.4 s wall, its pressure solves from 4.9 to 2.9 s);
//   coarse operators P^T A P / 2 ("overcorrection": with piecewise-constant P this is the
//     rediscretised operator with face-averaged beta; plain Galerkin halves the coarse
//     correction and needs 25 instead of 15 iterations); any factor > 0 keeps the V-cycle SPD
//     since the smoothing is symmetric: -<prefix>pc_mg_overcorrection;
//   one forward Gauss-Seidel sweep before and one backward sweep after the coarse correction
//     (rank-local in parallel);
//   an LU coarse solve (redundant on every rank in parallel; shifted when singular).
// Assembly on one rank writes the AIJ value array directly (slots found once in the DMDA's
// pattern; 2.5 -> 0.4 ms), in parallel it goes through MatSetValuesStencil, except with the
// distributed multigrid, whose fine level is the operator (matrix-free, a MATSHELL: matrix()).
// The preconditioner is rebuilt whenever the matrix changed (structured: ~0.2 ms; PCMG: two sparse
// triple products and the coarse LU). -<prefix>pc_rebuild_interval N reuses any preconditioner for
// up to N solves (a lagged SPD preconditioner keeps CG correct; structured: the fine level always
// follows the matrix, the coarse ones lag), rebuilding earlier when the iteration count grows
// beyond 1.5x + 4 the count right after the last rebuild. All KSP/PC options can be changed with
// the prefix (-ns_ksp_rtol, -ns_pc_type hypre, ...; PressurePreconditioner::FromOptions leaves
// everything to them).

#include <petscdmda.h>
#include <petscksp.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "granflow/core/boundary_kind.hpp"
#include "granflow/grid/field.hpp"
#include "granflow/linear/multigrid_pc.hpp"
#include "granflow/numerics/projection.hpp"

namespace granflow {

enum class PressurePreconditioner {
  StructuredMultigrid,  // our own V-cycle on the cell arrays (default; distributed on several
                        // ranks)
  GeometricMultigrid,   // PCMG on the cell DMDA
  BoomerAMG,            // hypre BoomerAMG (HMIS coarsening, ext+i interpolation, P_max 4)
  GAMG,                 // PETSc smoothed aggregation
  FromOptions,          // only what the options database says (PETSc defaults otherwise)
};

enum class MultigridInterpolation { PiecewiseConstant, Linear };

struct PressureSolverSettings {
  PressurePreconditioner preconditioner = PressurePreconditioner::StructuredMultigrid;
  double rtol = 1e-10;  // relative to ||b||_2 (b: right-hand side after null-space removal)
  double atol = 1e-50;  // absolute floor on ||b - A p||_2
  int max_iterations = 1000;
  int rebuild_interval = 1;  // rebuild the preconditioner at least every N solves (1: every one)
  double rebuild_iteration_growth = 1.5;  // ... and when iterations exceed this x the fresh count
  int multigrid_levels = 0;               // 0: as many as the cell counts allow
  MultigridInterpolation multigrid_interpolation = MultigridInterpolation::PiecewiseConstant;
  // Coarse operator = P^T A P / overcorrection (-<prefix>pc_mg_overcorrection). 2 with piecewise
  // constant P is the rediscretised operator (face-averaged beta) and doubles the coarse
  // correction; the V-cycle stays SPD for any value > 0 (symmetric smoothing).
  double multigrid_overcorrection = 2.0;
  // Smoothing: a forward Gauss-Seidel sweep down and a backward one up (true), or a symmetric
  // SOR sweep both ways (false).
  bool multigrid_split_sweeps = true;
  // StructuredMultigrid only (-<prefix>pc_smg_smooths, -<prefix>pc_smg_coarse_cells,
  // -<prefix>pc_smg_semi_coarsening, -<prefix>pc_smg_red_black):
  int multigrid_smoothing_steps = 2;      // Gauss-Seidel sweeps before and after the correction
  int multigrid_coarse_cells = 256;       // coarsen while the grid has more cells than this
  int multigrid_gather_cells = 1024;      // several ranks: gather a level this small to each
  bool multigrid_semi_coarsening = true;  // coarsen the axes that can be (false: all or none)
  bool multigrid_odd_aggregation = true;  // odd counts coarsen too (last aggregate of 3 cells)
  bool multigrid_red_black = true;        // red-black (false: lexicographic) Gauss-Seidel
};

struct StructuredMultigrid;  // structured_multigrid.hpp
class DistributedMultigrid;  // distributed_multigrid.hpp

// The options the pressure solve reads itself, under its prefix (-ns_pc_smg_smooths, ...; listed
// by -help with their defaults, which come from the PressureSolverSettings). The KSP and PC
// options (-ns_ksp_rtol, -ns_pc_type, ...) are PETSc's own.
struct PressureOptionValues {
  PetscInt rebuild_interval = 1;           // -pc_rebuild_interval
  PetscReal overcorrection = 2.0;          // -pc_mg_overcorrection
  PetscBool structured = PETSC_TRUE;       // -pc_smg (false: PCMG instead of the V-cycle)
  PetscBool odd_aggregation = PETSC_TRUE;  // -pc_smg_odd_aggregation
  PetscBool scale_odd = PETSC_TRUE;        // -pc_smg_scale_odd
  MultigridOptionValues multigrid;         // -pc_smg_smooths, _coarse_cells, _gather_cells
  PetscBool semi_coarsening = PETSC_TRUE;  // -pc_smg_semi_coarsening
  PetscBool red_black = PETSC_TRUE;        // -pc_smg_red_black
};

class PressurePoisson {
 public:
  PressurePoisson(const Grid& grid, std::array<BoundaryKind, 6> sides,
                  std::string options_prefix = "ns_", PressureSolverSettings settings = {});
  ~PressurePoisson();
  PressurePoisson(const PressurePoisson&) = delete;
  PressurePoisson& operator=(const PressurePoisson&) = delete;

  // Fills the matrix from the face coefficients beta[0..dim-1] (owned values are read; their
  // neighbour values are gathered here) and the open-side right-hand-side terms for p_atmosphere.
  void assemble(const std::array<const Field*, 3>& beta,
                const AtmosphericPressure& p_atmosphere = {});

  // Solves A p = -div_star (+ open-side terms) from the initial guess in p (owned values).
  // Returns the CG iterations; throws DivergenceError (sim/simulation.hpp) if the KSP diverged.
  // On return p's ghosts are refreshed (neighbour and periodic values).
  int solve(const Field& divergence_star, Field& p);

  int lastIterations() const { return last_iterations_; }
  double lastResidual() const { return last_residual_; }  // ||b - A p||_2
  bool lastRebuiltPreconditioner() const { return last_rebuilt_; }
  double lastAssemblySeconds() const { return last_assembly_s_; }
  double lastSetupSeconds() const { return last_setup_s_; }  // preconditioner set-up
  double lastSolveSeconds() const { return last_solve_s_; }  // the CG iterations
  bool hasNullSpace() const { return null_space_ != nullptr; }
  int multigridLevels() const { return levels_; }  // 0 unless a default multigrid is in use
  bool usesStructuredMultigrid() const { return structured_ != nullptr; }
  bool usesDistributedMultigrid() const { return distributed_ != nullptr; }
  KSP ksp() const { return ksp_; }
  // The operator of the solve: the assembled AIJ matrix, or with the distributed multigrid a
  // MATSHELL whose product is the multigrid's fine level (the AIJ one is then left empty).
  Mat matrix() const { return operator_ ? operator_ : matrix_; }

 private:
  void readOptions();      // options_ from the options database (a PetscOptionsBegin block)
  void setGamgDefaults();  // option defaults of smoothed aggregation (under the prefix)
  void configurePreconditioner();
  void updateCoarseOperators();

  const Grid* grid_;
  std::array<BoundaryKind, 6> sides_;
  std::string prefix_;
  PressureSolverSettings settings_;
  PressureOptionValues options_;
  DM da_ = nullptr;  // star stencil, width 1, the cell DMDA's ownership ranges
  Mat matrix_ = nullptr;
  Mat operator_ = nullptr;      // matrix-free operator of the distributed multigrid, if in use
  Vec rhs_ = nullptr;           // b of the current solve
  Vec boundary_rhs_ = nullptr;  // open-side terms from the last assembly
  KSP ksp_ = nullptr;
  MatNullSpace null_space_ = nullptr;
  int levels_ = 0;
  bool manages_multigrid_ = false;
  std::unique_ptr<StructuredMultigrid> structured_;    // StructuredMultigrid: levels and arrays
  std::unique_ptr<DistributedMultigrid> distributed_;  // ... on several ranks
  std::vector<PetscInt> row_offsets_;  // serial AIJ fast path: value offsets, 1 + 2 dim per row
  PetscInt value_count_ = 0;           // ... and the number of stored values
  double overcorrection_ = 1.0;
  std::vector<Mat> interpolations_;    // [level]: level - 1 -> level, for levels 1..L-1
  std::vector<Mat> coarse_operators_;  // [level] for levels 0..L-2
  bool assembled_ = false;
  bool preconditioner_built_ = false;
  int solves_since_rebuild_ = 0;
  int iterations_after_rebuild_ = 0;
  int last_iterations_ = 0;
  double last_residual_ = 0.0;
  bool last_rebuilt_ = false;
  double last_assembly_s_ = 0.0, last_setup_s_ = 0.0, last_solve_s_ = 0.0;
};

}  // namespace granflow

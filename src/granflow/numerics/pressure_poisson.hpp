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
// column in air moving a cell per step, one core, CPU ms per step: BoomerAMG rebuilt 28.3,
// BoomerAMG reused <= 10 steps 290 (a lagged AMG fails at a moving 1000:1 jump), GAMG 45,
// PCMG Galerkin Q0 25.8, this one 17.2): geometric multigrid (PCMG V-cycle) on the cell DMDA with
//   piecewise-constant prolongation P (fine cell i <- coarse cell i/2; levels halve every axis,
//     so their number is limited by the powers of 2 dividing every cell count: 320 x 100 -> 3
//     levels, coarse 80 x 25), restriction P^T;
//   coarse operators P^T A P / 2 ("overcorrection": with piecewise-constant P this is the
//     rediscretised operator with face-averaged beta; plain Galerkin halves the coarse
//     correction and needs 25 instead of 15 iterations); any factor > 0 keeps the V-cycle SPD
//     since the smoothing is symmetric: -<prefix>pc_mg_overcorrection;
//   one forward Gauss-Seidel sweep before and one backward sweep after the coarse correction
//     (rank-local in parallel);
//   an LU coarse solve (redundant on every rank in parallel; shifted when singular).
// It is rebuilt whenever the matrix changed (< 1 ms: two sparse triple products and the coarse
// factorisation). -<prefix>pc_rebuild_interval N reuses any preconditioner for up to N solves (a
// lagged SPD preconditioner keeps CG correct), rebuilding earlier when the iteration count grows
// beyond 1.5x + 4 the count right after the last rebuild. All KSP/PC options can be changed with
// the prefix (-ns_ksp_rtol, -ns_pc_type hypre, ...; PressurePreconditioner::FromOptions leaves
// everything to them).

#include <petscdmda.h>
#include <petscksp.h>

#include <array>
#include <string>
#include <vector>

#include "granflow/case/case_config.hpp"
#include "granflow/grid/field.hpp"

namespace granflow {

enum class PressurePreconditioner {
  GeometricMultigrid,  // PCMG on the cell DMDA (default)
  BoomerAMG,           // hypre BoomerAMG (HMIS coarsening, ext+i interpolation, P_max 4)
  GAMG,                // PETSc smoothed aggregation
  FromOptions,         // only what the options database says (PETSc defaults otherwise)
};

enum class MultigridInterpolation { PiecewiseConstant, Linear };

struct PressureSolverSettings {
  PressurePreconditioner preconditioner = PressurePreconditioner::GeometricMultigrid;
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
  void assemble(const std::array<const Field*, 3>& beta, double p_atmosphere = 0.0);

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
  int multigridLevels() const { return levels_; }  // 0 unless PCMG is the default
  KSP ksp() const { return ksp_; }
  Mat matrix() const { return matrix_; }

 private:
  void configurePreconditioner();
  void updateCoarseOperators();

  const Grid* grid_;
  std::array<BoundaryKind, 6> sides_;
  std::string prefix_;
  PressureSolverSettings settings_;
  DM da_ = nullptr;  // star stencil, width 1, the cell DMDA's ownership ranges
  Mat matrix_ = nullptr;
  Vec rhs_ = nullptr;           // b of the current solve
  Vec boundary_rhs_ = nullptr;  // open-side terms from the last assembly
  KSP ksp_ = nullptr;
  MatNullSpace null_space_ = nullptr;
  int levels_ = 0;
  bool manages_multigrid_ = false;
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

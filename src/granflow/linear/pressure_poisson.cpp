// The pressure solve: set-up of the operator and the KSP, and the solve itself. The assembly of
// the matrix is in pressure_assembly.cpp, the choice and set-up of the preconditioner in
// pressure_preconditioner.cpp.
#include "granflow/linear/pressure_poisson.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <stdexcept>

#include "granflow/linear/distributed_multigrid.hpp"
#include "granflow/linear/multigrid_pc.hpp"
#include "granflow/linear/stopwatch.hpp"
#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/numerics/projection.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {

PressurePoisson::PressurePoisson(const Grid& grid, std::array<BoundaryKind, 6> sides,
                                 std::string options_prefix, PressureSolverSettings settings)
    : grid_(&grid), sides_(sides), prefix_(std::move(options_prefix)), settings_(settings) {
  checkSidesMatchGrid(grid, sides_);
  const int dim = grid.dimension();

  // A star-stencil copy of the cell DMDA with the same ownership, so the matrix holds only the
  // 2 dim + 1 couplings (the grid's own DMDA is a width-2 box) and Vec layouts are identical.
  DM cells = grid.dm(Location::cell());
  PetscInt procs[3] = {1, 1, 1};
  GF_PETSC(DMDAGetInfo(cells, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  GF_PETSC(DMDAGetOwnershipRanges(cells, &ranges[0], &ranges[1], &ranges[2]));
  auto boundary = [&](int a) { return grid.periodic(a) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
  if (dim == 2) {
    GF_PETSC(DMDACreate2d(grid.comm(), boundary(0), boundary(1), DMDA_STENCIL_STAR, grid.cells(0),
                          grid.cells(1), procs[0], procs[1], 1, 1, ranges[0], ranges[1], &da_));
  } else {
    GF_PETSC(DMDACreate3d(grid.comm(), boundary(0), boundary(1), boundary(2), DMDA_STENCIL_STAR,
                          grid.cells(0), grid.cells(1), grid.cells(2), procs[0], procs[1], procs[2],
                          1, 1, ranges[0], ranges[1], ranges[2], &da_));
  }
  GF_PETSC(DMDASetInterpolationType(da_, DMDA_Q0));  // cell-centred coarsening: M -> M / 2
  GF_PETSC(DMSetUp(da_));
  GF_PETSC(DMCreateMatrix(da_, &matrix_));
  GF_PETSC(MatSetOption(matrix_, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
  GF_PETSC(MatSetOption(matrix_, MAT_SYMMETRIC, PETSC_TRUE));
  GF_PETSC(MatSetOption(matrix_, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
  GF_PETSC(DMCreateGlobalVector(da_, &rhs_));
  GF_PETSC(VecDuplicate(rhs_, &boundary_rhs_));
  GF_PETSC(VecSet(boundary_rhs_, 0.0));

  bool any_open = false;
  for (int a = 0; a < dim; ++a)
    for (bool high : {false, true}) any_open |= sides_[sideOf(a, high, dim)] == BoundaryKind::Open;
  if (!any_open) {
    GF_PETSC(MatNullSpaceCreate(grid.comm(), PETSC_TRUE, 0, nullptr, &null_space_));
    GF_PETSC(MatSetNullSpace(matrix_, null_space_));
  }

  GF_PETSC(KSPCreate(grid.comm(), &ksp_));
  GF_PETSC(KSPSetOptionsPrefix(ksp_, prefix_.c_str()));
  GF_PETSC(KSPSetOperators(ksp_, matrix_, matrix_));
  GF_PETSC(KSPSetType(ksp_, KSPCG));
  GF_PETSC(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
  GF_PETSC(KSPSetTolerances(ksp_, settings_.rtol, settings_.atol, PETSC_DEFAULT,
                            settings_.max_iterations));
  GF_PETSC(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE));
  registerMultigridPC();
  readOptions();
  configurePreconditioner();
  settings_.rebuild_interval = std::max<int>(1, static_cast<int>(options_.rebuild_interval));
  const PetscReal overcorrection = options_.overcorrection;
  overcorrection_ = overcorrection > 0.0 ? static_cast<double>(overcorrection) : 1.0;
  GF_PETSC(KSPSetFromOptions(ksp_));
  // The options may have replaced the multigrid default by another preconditioner.
  PC pc = nullptr;
  PetscBool is_mg = PETSC_FALSE;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCMG, &is_mg));
  if (isMultigridPC(pc) && !structured_ && !distributed_)
    throw std::invalid_argument("-" + prefix_ + "pc_type " + kMultigridPCType +
                                ": the structured V-cycle cannot serve this pressure solve (" +
                                "lexicographic smoothing on several ranks, a periodic axis of " +
                                "odd count, a coarsest grid too big, or -" + prefix_ +
                                "pc_smg false); leave -" + prefix_ + "pc_type unset");
  if (!isMultigridPC(pc)) {
    structured_.reset();
    distributed_.reset();
    if (operator_) {  // another preconditioner needs the assembled matrix
      GF_PETSC(KSPSetOperators(ksp_, matrix_, matrix_));
      GF_PETSC(MatDestroy(&operator_));
    }
  }
  manages_multigrid_ =
      (settings_.preconditioner == PressurePreconditioner::GeometricMultigrid && is_mg) ||
      structured_ != nullptr || distributed_ != nullptr;
  if (!manages_multigrid_) levels_ = 0;
}

namespace {

PetscErrorCode readPressureOptions(MPI_Comm comm, const char* prefix, PressureOptionValues& v) {
  PetscOptionsBegin(comm, prefix, "granflow pressure solve (linear/pressure_poisson.hpp)", nullptr);
  PetscCall(PetscOptionsInt("-pc_rebuild_interval",
                            "Reuse the preconditioner for up to N solves (1: rebuild every one)",
                            nullptr, v.rebuild_interval, &v.rebuild_interval, nullptr));
  PetscCall(PetscOptionsReal("-pc_mg_overcorrection",
                             "Coarse operators P^T A P / this (multigrid V-cycles and PCMG)",
                             nullptr, v.overcorrection, &v.overcorrection, nullptr));
  PetscCall(PetscOptionsBool("-pc_smg",
                             "The structured V-cycle (PC granflow_mg) by default; false: PCMG",
                             nullptr, v.structured, &v.structured, nullptr));
  PetscCall(PetscOptionsBool("-pc_smg_odd_aggregation",
                             "V-cycle: odd cell counts coarsen too (last aggregate of 3 cells)",
                             nullptr, v.odd_aggregation, &v.odd_aggregation, nullptr));
  PetscCall(
      PetscOptionsBool("-pc_smg_scale_odd",
                       "V-cycle: an odd axis's coarse scale is overcorrection x (n / n_coarse) / 2",
                       nullptr, v.scale_odd, &v.scale_odd, nullptr));
  PetscCall(declareMultigridOptions(PetscOptionsObject, v.multigrid));
  PetscCall(PetscOptionsBool("-pc_smg_semi_coarsening",
                             "V-cycle: coarsen the axes that can be (false: all axes or none)",
                             nullptr, v.semi_coarsening, &v.semi_coarsening, nullptr));
  PetscCall(PetscOptionsBool("-pc_smg_red_black",
                             "V-cycle: red-black Gauss-Seidel (false: lexicographic)", nullptr,
                             v.red_black, &v.red_black, nullptr));
  PetscOptionsEnd();
  return 0;
}

}  // namespace

void PressurePoisson::readOptions() {
  PressureOptionValues& v = options_;
  v.rebuild_interval = settings_.rebuild_interval;
  v.overcorrection = settings_.multigrid_overcorrection;
  v.structured = PETSC_TRUE;
  v.odd_aggregation = settings_.multigrid_odd_aggregation ? PETSC_TRUE : PETSC_FALSE;
  v.scale_odd = PETSC_TRUE;
  v.multigrid.smooths = settings_.multigrid_smoothing_steps;
  v.multigrid.coarse_cells = settings_.multigrid_coarse_cells;
  v.multigrid.gather_cells = settings_.multigrid_gather_cells;
  v.semi_coarsening = settings_.multigrid_semi_coarsening ? PETSC_TRUE : PETSC_FALSE;
  v.red_black = settings_.multigrid_red_black ? PETSC_TRUE : PETSC_FALSE;
  GF_PETSC(readPressureOptions(grid_->comm(), prefix_.c_str(), v));
}

PressurePoisson::~PressurePoisson() {
  for (Mat& m : coarse_operators_)
    if (m) MatDestroy(&m);
  for (Mat& m : interpolations_)
    if (m) MatDestroy(&m);
  if (ksp_) KSPDestroy(&ksp_);
  if (null_space_) MatNullSpaceDestroy(&null_space_);
  if (boundary_rhs_) VecDestroy(&boundary_rhs_);
  if (rhs_) VecDestroy(&rhs_);
  if (operator_) MatDestroy(&operator_);
  if (matrix_) MatDestroy(&matrix_);
  if (da_) DMDestroy(&da_);
}

int PressurePoisson::solve(const Field& divergence_star, Field& p) {
  if (!assembled_) throw std::logic_error("PressurePoisson::solve called before assemble");
  if (divergence_star.location() != Location::cell() || p.location() != Location::cell())
    throw std::invalid_argument("PressurePoisson::solve: divergence and p must be cell fields");
  {
    // b = (open-side terms) - div*: the arrays share the cell DMDA's layout.
    auto divergence = divergence_star.readOwned();
    const PetscScalar* boundary = nullptr;
    PetscScalar* b = nullptr;
    GF_PETSC(VecGetArrayRead(boundary_rhs_, &boundary));
    GF_PETSC(VecGetArray(rhs_, &b));
    const double* d = divergence.view().data();
    const std::size_t count = grid_->ownedCells().count();
    for (std::size_t c = 0; c < count; ++c) b[c] = boundary[c] - d[c];
    GF_PETSC(VecRestoreArray(rhs_, &b));
    GF_PETSC(VecRestoreArrayRead(boundary_rhs_, &boundary));
  }
  if (null_space_) GF_PETSC(MatNullSpaceRemove(null_space_, rhs_));

  const bool rebuild =
      !preconditioner_built_ || solves_since_rebuild_ >= settings_.rebuild_interval ||
      last_iterations_ > settings_.rebuild_iteration_growth * iterations_after_rebuild_ + 4.0;
  GF_PETSC(KSPSetReusePreconditioner(ksp_, rebuild ? PETSC_FALSE : PETSC_TRUE));
  const auto start = std::chrono::steady_clock::now();
  if (rebuild && manages_multigrid_) updateCoarseOperators();
  GF_PETSC(KSPSetUp(ksp_));
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  GF_PETSC(PCSetUp(pc));  // rebuilds only if the matrix changed and reuse is off
  last_setup_s_ = secondsSince(start);
  const auto solve_start = std::chrono::steady_clock::now();
  GF_PETSC(KSPSolve(ksp_, rhs_, p.global()));
  last_solve_s_ = secondsSince(solve_start);

  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  PetscInt iterations = 0;
  PetscReal residual = 0.0;
  GF_PETSC(KSPGetConvergedReason(ksp_, &reason));
  GF_PETSC(KSPGetIterationNumber(ksp_, &iterations));
  GF_PETSC(KSPGetResidualNorm(ksp_, &residual));
  last_iterations_ = static_cast<int>(iterations);
  last_residual_ = static_cast<double>(residual);
  last_rebuilt_ = rebuild;
  preconditioner_built_ = true;
  if (rebuild) {
    solves_since_rebuild_ = 0;
    iterations_after_rebuild_ = last_iterations_;
  }
  ++solves_since_rebuild_;
  if (reason < 0) {
    std::ostringstream message;
    message << "pressure solve (" << prefix_
            << ") did not converge: " << KSPConvergedReasons[reason] << ", " << iterations
            << " iterations, residual " << residual;
    throw DivergenceError(message.str());
  }
  p.updateGhosts();
  return last_iterations_;
}

}  // namespace granflow

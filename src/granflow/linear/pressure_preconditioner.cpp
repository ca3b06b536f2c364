// The pressure solve's preconditioner: the choice between the structured V-cycles, PCMG on the
// cell DMDA, GAMG and BoomerAMG (pressure_poisson.hpp), the PCMG hierarchy, and the coarse
// operators rebuilt when the matrix changed.
#include <petscdmda.h>

#include <algorithm>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "granflow/linear/distributed_multigrid.hpp"
#include "granflow/linear/multigrid_pc.hpp"
#include "granflow/linear/pressure_poisson.hpp"
#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

// Sets a default in the options database under `prefix` unless the user already set it, so
// KSPSetFromOptions applies it and the command line still wins.
void setOptionDefault(const std::string& prefix, const std::string& name, const char* value) {
  PetscBool present = PETSC_FALSE;
  GF_PETSC(PetscOptionsHasName(nullptr, prefix.c_str(), name.c_str(), &present));
  if (present) return;
  const std::string full = "-" + prefix + name.substr(1);
  GF_PETSC(PetscOptionsSetValue(nullptr, full.c_str(), value));
}

// One level of the PCMG hierarchy: cell counts and, per axis, each rank's share of them.
struct MultigridLevelLayout {
  std::array<PetscInt, 3> n{1, 1, 1};
  std::array<std::vector<PetscInt>, 3> counts;  // per axis, cells owned by each rank's slab
};

// The PCMG levels from the fine DMDA down: like the structured V-cycle, every axis is coarsened
// together (floor(n / 2): the last aggregate of an odd count takes 3 cells, if odd_aggregation)
// while the grid has more than coarse_cells cells, each axis keeps >= 2 cells and each rank
// keeps >= 1 coarse cell per axis (coarse cell c belongs to the rank owning fine cell 2c, so
// the prolongation is rank-local but for the aggregates that straddle a rank boundary). An
// axis that cannot halve ends the coarsening: halving the others alone would stretch the cells
// (point smoothing fails there) and make the one scale of the coarse operators wrong.
std::vector<MultigridLevelLayout> multigridHierarchy(const Grid& grid, DM fine, int max_levels,
                                                     int coarse_cells, bool odd_aggregation) {
  const int dim = grid.dimension();
  PetscInt procs[3] = {1, 1, 1};
  GF_PETSC(DMDAGetInfo(fine, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  GF_PETSC(DMDAGetOwnershipRanges(fine, &ranges[0], &ranges[1], &ranges[2]));
  std::vector<MultigridLevelLayout> levels(1);
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    levels[0].n[slot] = grid.cells(a);
    levels[0].counts[slot].assign(ranges[a], ranges[a] + procs[a]);
  }
  for (;;) {
    const MultigridLevelLayout& current = levels.back();
    PetscInt total = 1;
    for (int a = 0; a < dim; ++a) total *= current.n[static_cast<std::size_t>(a)];
    if (total <= std::max(1, coarse_cells)) break;
    if (max_levels > 0 && static_cast<int>(levels.size()) >= max_levels) break;
    MultigridLevelLayout coarse;
    bool can = true;
    for (int a = 0; a < dim && can; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      const PetscInt n = current.n[slot];
      can = n >= 4 && (odd_aggregation || n % 2 == 0);
      coarse.n[slot] = n / 2;
      PetscInt start = 0;
      for (const PetscInt count : current.counts[slot]) {
        // Coarse cells c < n / 2 with 2c in [start, start + count).
        const PetscInt first = (start + 1) / 2;
        const PetscInt end = std::min((start + count + 1) / 2, coarse.n[slot]);
        coarse.counts[slot].push_back(end - first);
        can = can && end - first >= 1;
        start += count;
      }
    }
    if (!can) break;
    levels.push_back(std::move(coarse));
  }
  return levels;
}

DM createCoarseDmda(const Grid& grid, const MultigridLevelLayout& layout) {
  auto boundary = [&](int a) { return grid.periodic(a) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
  auto procs = [&](int a) {
    return static_cast<PetscInt>(layout.counts[static_cast<std::size_t>(a)].size());
  };
  DM dm = nullptr;
  if (grid.dimension() == 2) {
    GF_PETSC(DMDACreate2d(grid.comm(), boundary(0), boundary(1), DMDA_STENCIL_STAR, layout.n[0],
                          layout.n[1], procs(0), procs(1), 1, 1, layout.counts[0].data(),
                          layout.counts[1].data(), &dm));
  } else {
    GF_PETSC(DMDACreate3d(grid.comm(), boundary(0), boundary(1), boundary(2), DMDA_STENCIL_STAR,
                          layout.n[0], layout.n[1], layout.n[2], procs(0), procs(1), procs(2), 1, 1,
                          layout.counts[0].data(), layout.counts[1].data(), layout.counts[2].data(),
                          &dm));
  }
  GF_PETSC(DMSetUp(dm));
  return dm;
}

// Prolongation from a cell-centred coarse DMDA (floor(M / 2) cells on a coarsened axis, M on one
// that is not) to the fine one, as a tensor product of 1-D weights: piecewise constant (fine cell
// i takes coarse cell min(i / 2, M_c − 1), so the last aggregate of an odd count has 3 cells) or
// linear between coarse centres (3/4 from i / 2, 1/4 from its neighbour on i's side; at a
// non-periodic boundary the missing neighbour is replaced by i / 2 itself, a zero-gradient
// extrapolation; only where the axis halves exactly, piecewise constant otherwise).
Mat createCellInterpolation(DM coarse, DM fine, int dim, MultigridInterpolation kind) {
  std::array<PetscInt, 3> mc{1, 1, 1}, mf{1, 1, 1};
  DMBoundaryType bc[3] = {DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE};
  GF_PETSC(DMDAGetInfo(coarse, nullptr, &mc[0], &mc[1], &mc[2], nullptr, nullptr, nullptr, nullptr,
                       nullptr, nullptr, nullptr, nullptr, nullptr));
  GF_PETSC(DMDAGetInfo(fine, nullptr, &mf[0], &mf[1], &mf[2], nullptr, nullptr, nullptr, nullptr,
                       nullptr, &bc[0], &bc[1], &bc[2], nullptr));
  std::array<bool, 3> coarsened{false, false, false}, exact{true, true, true};
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    coarsened[slot] = mc[a] != mf[a];
    exact[slot] = !coarsened[slot] || mf[a] == 2 * mc[a];
    if (coarsened[slot] && mc[a] != mf[a] / 2)
      throw std::logic_error("a multigrid level must halve an axis (floor) or keep it");
  }
  PetscInt xs[3] = {0, 0, 0}, xm[3] = {1, 1, 1};
  GF_PETSC(DMDAGetCorners(fine, &xs[0], &xs[1], &xs[2], &xm[0], &xm[1], &xm[2]));
  PetscInt fine_local = 0, coarse_local = 0;
  {
    Vec v = nullptr;
    GF_PETSC(DMGetGlobalVector(fine, &v));
    GF_PETSC(VecGetLocalSize(v, &fine_local));
    GF_PETSC(DMRestoreGlobalVector(fine, &v));
    GF_PETSC(DMGetGlobalVector(coarse, &v));
    GF_PETSC(VecGetLocalSize(v, &coarse_local));
    GF_PETSC(DMRestoreGlobalVector(coarse, &v));
  }
  const PetscInt per_row = kind == MultigridInterpolation::Linear ? (1 << dim) : 1;
  // Natural (i + M j + M N k) indices of rows and columns, mapped to PETSc's ordering at once.
  std::vector<PetscInt> rows, columns;
  std::vector<PetscScalar> weights;
  rows.reserve(static_cast<std::size_t>(fine_local));
  columns.reserve(static_cast<std::size_t>(fine_local * per_row));
  weights.reserve(columns.capacity());
  for (PetscInt k = xs[2]; k < xs[2] + xm[2]; ++k)
    for (PetscInt j = xs[1]; j < xs[1] + xm[1]; ++j)
      for (PetscInt i = xs[0]; i < xs[0] + xm[0]; ++i) {
        const PetscInt fine_index[3] = {i, j, k};
        rows.push_back(i + mf[0] * (j + mf[1] * k));
        std::array<std::array<PetscInt, 2>, 3> index{};
        std::array<std::array<double, 2>, 3> weight{};
        for (int a = 0; a < 3; ++a) {
          const auto slot = static_cast<std::size_t>(a);
          PetscInt parent = 0;
          if (a < dim)
            parent = coarsened[slot] ? std::min(fine_index[a] / 2, mc[a] - 1) : fine_index[a];
          index[a] = {parent, parent};
          weight[a] = {1.0, 0.0};
          if (a >= dim || kind != MultigridInterpolation::Linear || !coarsened[slot] ||
              !exact[slot])
            continue;
          PetscInt other = fine_index[a] % 2 == 0 ? parent - 1 : parent + 1;
          if (bc[a] == DM_BOUNDARY_PERIODIC)
            other = (other + mc[a]) % mc[a];
          else if (other < 0 || other >= mc[a])
            other = parent;
          index[a] = {parent, other};
          weight[a] = {0.75, 0.25};
        }
        for (int c = 0; c < per_row; ++c) {
          const int bi = c & 1, bj = (c >> 1) & 1, bk = (c >> 2) & 1;
          columns.push_back(index[0][static_cast<std::size_t>(bi)] +
                            mc[0] * (index[1][static_cast<std::size_t>(bj)] +
                                     mc[1] * index[2][static_cast<std::size_t>(bk)]));
          weights.push_back(weight[0][static_cast<std::size_t>(bi)] *
                            (dim > 1 ? weight[1][static_cast<std::size_t>(bj)] : 1.0) *
                            (dim > 2 ? weight[2][static_cast<std::size_t>(bk)] : 1.0));
        }
      }
  AO fine_ao = nullptr, coarse_ao = nullptr;
  GF_PETSC(DMDAGetAO(fine, &fine_ao));
  GF_PETSC(DMDAGetAO(coarse, &coarse_ao));
  GF_PETSC(AOApplicationToPetsc(fine_ao, static_cast<PetscInt>(rows.size()), rows.data()));
  GF_PETSC(AOApplicationToPetsc(coarse_ao, static_cast<PetscInt>(columns.size()), columns.data()));
  Mat p = nullptr;
  GF_PETSC(MatCreateAIJ(PetscObjectComm(reinterpret_cast<PetscObject>(fine)), fine_local,
                        coarse_local, PETSC_DETERMINE, PETSC_DETERMINE, per_row, nullptr, per_row,
                        nullptr, &p));
  for (std::size_t r = 0; r < rows.size(); ++r)
    GF_PETSC(MatSetValues(p, 1, &rows[r], per_row, &columns[r * static_cast<std::size_t>(per_row)],
                          &weights[r * static_cast<std::size_t>(per_row)], ADD_VALUES));
  GF_PETSC(MatAssemblyBegin(p, MAT_FINAL_ASSEMBLY));
  GF_PETSC(MatAssemblyEnd(p, MAT_FINAL_ASSEMBLY));
  return p;
}

// MATSHELL product of the distributed multigrid's fine operator: y = A x.
PetscErrorCode multiplyDistributed(Mat a, Vec x, Vec y) {
  void* context = nullptr;
  PetscCall(MatShellGetContext(a, &context));
  auto* mg = static_cast<DistributedMultigrid*>(context);
  return applyOnArrays(x, y,
                       [mg](const PetscScalar* in, PetscScalar* out) { mg->multiply(in, out); });
}
}  // namespace

void PressurePoisson::setGamgDefaults() {
  setOptionDefault(prefix_, "-pc_gamg_reuse_interpolation", "true");
  // The Chebyshev smoothers' upper eigenvalue bound is a few Krylov steps' estimate times a
  // safety factor (1.1 by default). Where the coefficients jump by 1e3 (water or mixture next to
  // air) the estimate can fall short, and a smoother that amplifies the top of the spectrum makes
  // the preconditioner indefinite for CG (DIVERGED_INDEFINITE_PC, seen on the saturated dam break
  // on 2 ranks). 1.3 costs a little smoothing and holds there.
  setOptionDefault(prefix_, "-mg_levels_ksp_chebyshev_esteig", "0,0.1,0,1.3");
}

void PressurePoisson::configurePreconditioner() {
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  const int dim = grid_->dimension();
  // -<prefix>pc_smg false: the PCMG version instead
  if (!options_.structured &&
      settings_.preconditioner == PressurePreconditioner::StructuredMultigrid)
    settings_.preconditioner = PressurePreconditioner::GeometricMultigrid;
  if (settings_.preconditioner == PressurePreconditioner::StructuredMultigrid) {
    const PetscInt smooths = options_.multigrid.smooths;
    const PetscInt coarse_cells = options_.multigrid.coarse_cells;
    const PetscInt gather_cells = options_.multigrid.gather_cells;
    const PetscBool semi = options_.semi_coarsening;
    const PetscBool red_black = options_.red_black;
    const PetscBool odd = options_.odd_aggregation;
    const PetscBool scale_odd = options_.scale_odd;
    PetscBool is_seqaij = PETSC_FALSE;
    GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(matrix_), MATSEQAIJ, &is_seqaij));
    PetscInt procs[3] = {1, 1, 1};
    GF_PETSC(DMDAGetInfo(da_, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                         nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
    const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
    GF_PETSC(DMDAGetOwnershipRanges(da_, &ranges[0], &ranges[1], &ranges[2]));
    if (grid_->ranks() == 1 && is_seqaij) {
      std::array<bool, 3> periodic{false, false, false};
      for (int a = 0; a < dim; ++a) periodic[static_cast<std::size_t>(a)] = grid_->periodic(a);
      auto mg = std::make_unique<StructuredMultigrid>(
          std::array<int, 3>{grid_->cells(0), grid_->cells(1), dim == 3 ? grid_->cells(2) : 1}, dim,
          periodic, settings_.multigrid_levels, static_cast<int>(coarse_cells), semi, odd);
      // A coarsest grid too large for a banded factorisation goes to PCMG (LU, nested dissection).
      if (mg->coarseSolveCost() <= 50'000'000) {
        mg->smooths = std::max<int>(1, static_cast<int>(smooths));
        mg->red_black = red_black;
        mg->scale_odd = scale_odd;
        levels_ = static_cast<int>(mg->levels.size());
        structured_ = std::move(mg);
        setMultigridPC(pc, *structured_);
        return;
      }
    } else if (grid_->ranks() > 1 && red_black) {
      // Several ranks: the same V-cycle on each rank's block (distributed_multigrid.hpp).
      std::array<std::vector<PetscInt>, 3> slabs;
      for (int a = 0; a < dim; ++a)
        slabs[static_cast<std::size_t>(a)].assign(ranges[a], ranges[a] + procs[a]);
      std::array<bool, 3> periodic{false, false, false};
      for (int a = 0; a < dim; ++a) periodic[static_cast<std::size_t>(a)] = grid_->periodic(a);
      auto mg = std::make_unique<DistributedMultigrid>(
          grid_->comm(), dim,
          std::array<int, 3>{grid_->cells(0), grid_->cells(1), dim == 3 ? grid_->cells(2) : 1},
          slabs, periodic, settings_.multigrid_levels, static_cast<int>(gather_cells),
          static_cast<int>(coarse_cells), static_cast<int>(smooths));
      if (mg->properColouring() && mg->coarseSolveCost() <= 50'000'000) {
        levels_ = mg->levelCount();
        distributed_ = std::move(mg);
        setMultigridPC(pc, *distributed_);
        // The operator too is the multigrid's fine level, matrix-free.
        Vec v = nullptr;
        PetscInt local = 0, global = 0;
        GF_PETSC(DMGetGlobalVector(da_, &v));
        GF_PETSC(VecGetLocalSize(v, &local));
        GF_PETSC(VecGetSize(v, &global));
        GF_PETSC(DMRestoreGlobalVector(da_, &v));
        GF_PETSC(MatCreateShell(grid_->comm(), local, local, global, global, distributed_.get(),
                                &operator_));
        GF_PETSC(MatShellSetOperation(operator_, MATOP_MULT,
                                      reinterpret_cast<void (*)(void)>(multiplyDistributed)));
        GF_PETSC(MatSetOption(operator_, MAT_SYMMETRIC, PETSC_TRUE));
        if (null_space_) GF_PETSC(MatSetNullSpace(operator_, null_space_));
        GF_PETSC(KSPSetOperators(ksp_, operator_, operator_));
        return;
      }
    }
    // Otherwise (lexicographic smoothing asked for on several ranks, an odd periodic axis, a
    // coarsest grid too big for a banded factorisation): PCMG.
    settings_.preconditioner = PressurePreconditioner::GeometricMultigrid;
  }
  switch (settings_.preconditioner) {
    case PressurePreconditioner::StructuredMultigrid:
    case PressurePreconditioner::GeometricMultigrid: {
      const std::vector<MultigridLevelLayout> hierarchy =
          multigridHierarchy(*grid_, da_, settings_.multigrid_levels,
                             settings_.multigrid_coarse_cells, settings_.multigrid_odd_aggregation);
      levels_ = static_cast<int>(hierarchy.size());
      if (levels_ == 1 && grid_->ranks() > 1) {
        // No level can be coarsened (an axis under 4 cells, or a rank's slab under 2): PCMG
        // would be a single level, i.e. a redundant LU of the whole matrix rebuilt at every
        // step. Smoothed aggregation needs no coarsenable grid.
        settings_.preconditioner = PressurePreconditioner::GAMG;
        levels_ = 0;
        GF_PETSC(PCSetType(pc, PCGAMG));
        setGamgDefaults();
        return;
      }
      GF_PETSC(PCSetType(pc, PCMG));
      GF_PETSC(PCMGSetLevels(pc, levels_, nullptr));
      GF_PETSC(PCMGSetType(pc, PC_MG_MULTIPLICATIVE));
      GF_PETSC(PCMGSetCycleType(pc, PC_MG_CYCLE_V));
      // Coarse operators are ours (updateCoarseOperators): P^T A P / overcorrection.
      GF_PETSC(PCMGSetGalerkin(pc, PC_MG_GALERKIN_NONE));
      {
        DM fine = da_;
        GF_PETSC(PetscObjectReference(reinterpret_cast<PetscObject>(fine)));
        interpolations_.assign(static_cast<std::size_t>(levels_), nullptr);
        for (int level = levels_ - 1; level > 0; --level) {
          // hierarchy[0] is the fine grid, PCMG's level levels_ − 1.
          DM coarse_dm =
              createCoarseDmda(*grid_, hierarchy[static_cast<std::size_t>(levels_ - level)]);
          Mat& interpolation = interpolations_[static_cast<std::size_t>(level)];
          interpolation =
              createCellInterpolation(coarse_dm, fine, dim, settings_.multigrid_interpolation);
          GF_PETSC(PCMGSetInterpolation(pc, level, interpolation));  // restriction: P^T
          GF_PETSC(DMDestroy(&fine));
          fine = coarse_dm;
        }
        GF_PETSC(DMDestroy(&fine));
      }
      for (int level = 1; level < levels_; ++level) {
        // One Gauss-Seidel sweep forward before the coarse correction and one backward after it
        // (each the adjoint of the other, so the V-cycle is symmetric), or symmetric SOR both.
        KSP down = nullptr, up = nullptr;
        PC down_pc = nullptr, up_pc = nullptr;
        // (PCMGGetSmootherDown would split the level's single smoother into two.)
        if (settings_.multigrid_split_sweeps)
          GF_PETSC(PCMGGetSmootherDown(pc, level, &down));
        else
          GF_PETSC(PCMGGetSmoother(pc, level, &down));
        GF_PETSC(KSPSetType(down, KSPRICHARDSON));
        GF_PETSC(KSPGetPC(down, &down_pc));
        GF_PETSC(PCSetType(down_pc, PCSOR));
        if (settings_.multigrid_split_sweeps) {
          GF_PETSC(PCSORSetSymmetric(down_pc, SOR_LOCAL_FORWARD_SWEEP));
          GF_PETSC(PCMGGetSmootherUp(pc, level, &up));
          GF_PETSC(KSPSetType(up, KSPRICHARDSON));
          GF_PETSC(KSPGetPC(up, &up_pc));
          GF_PETSC(PCSetType(up_pc, PCSOR));
          GF_PETSC(PCSORSetSymmetric(up_pc, SOR_LOCAL_BACKWARD_SWEEP));
        }
      }
      GF_PETSC(PCMGSetNumberSmooth(pc, 1));
      KSP coarse = nullptr;
      PC coarse_pc = nullptr;
      GF_PETSC(PCMGGetCoarseSolve(pc, &coarse));
      GF_PETSC(KSPSetType(coarse, KSPPREONLY));
      GF_PETSC(KSPGetPC(coarse, &coarse_pc));
      if (grid_->ranks() > 1) {
        GF_PETSC(PCSetType(coarse_pc, PCREDUNDANT));
        KSP inner = nullptr;
        GF_PETSC(PCRedundantGetKSP(coarse_pc, &inner));
        GF_PETSC(KSPGetPC(inner, &coarse_pc));
      }
      GF_PETSC(PCSetType(coarse_pc, PCLU));
      // The Galerkin coarse operator of a pure-Neumann problem is singular too.
      if (null_space_) GF_PETSC(PCFactorSetShiftType(coarse_pc, MAT_SHIFT_NONZERO));
      break;
    }
    case PressurePreconditioner::BoomerAMG:
      GF_PETSC(PCSetType(pc, PCHYPRE));
      GF_PETSC(PCHYPRESetType(pc, "boomeramg"));
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_coarsen_type", "HMIS");
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_interp_type", "ext+i");
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_P_max", "4");
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_strong_threshold", dim == 2 ? "0.25" : "0.5");
      break;
    case PressurePreconditioner::GAMG:
      GF_PETSC(PCSetType(pc, PCGAMG));
      setGamgDefaults();
      break;
    case PressurePreconditioner::FromOptions:
      // Lets -<prefix>pc_type mg build its levels from the DMDA (Q0 interpolation).
      GF_PETSC(KSPSetDM(ksp_, da_));
      GF_PETSC(KSPSetDMActive(ksp_, PETSC_FALSE));
      break;
  }
}

void PressurePoisson::updateCoarseOperators() {
  if (structured_) {
    structured_->setup(overcorrection_);
    return;
  }
  if (distributed_) {
    distributed_->setup(overcorrection_);
    return;
  }
  if (levels_ < 2) return;
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  const bool first = coarse_operators_.empty();
  if (first) coarse_operators_.assign(static_cast<std::size_t>(levels_ - 1), nullptr);
  const double scale = 1.0 / overcorrection_;
  for (int level = levels_ - 1; level > 0; --level) {
    Mat fine = level == levels_ - 1 ? matrix_ : coarse_operators_[static_cast<std::size_t>(level)];
    Mat& coarse = coarse_operators_[static_cast<std::size_t>(level - 1)];
    GF_PETSC(MatPtAP(fine, interpolations_[static_cast<std::size_t>(level)],
                     first ? MAT_INITIAL_MATRIX : MAT_REUSE_MATRIX, PETSC_DEFAULT, &coarse));
    if (scale != 1.0) GF_PETSC(MatScale(coarse, scale));
  }
  if (first) {
    for (int level = 0; level < levels_; ++level) {
      KSP smoother = nullptr;
      GF_PETSC(PCMGGetSmoother(pc, level, &smoother));
      Mat op = level == levels_ - 1 ? matrix_ : coarse_operators_[static_cast<std::size_t>(level)];
      GF_PETSC(KSPSetOperators(smoother, op, op));
      if (level > 0 && settings_.multigrid_split_sweeps) {
        GF_PETSC(PCMGGetSmootherUp(pc, level, &smoother));
        GF_PETSC(KSPSetOperators(smoother, op, op));
      }
    }
  }
}

}  // namespace granflow

#include "granflow/numerics/pressure_poisson.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "granflow/numerics/projection.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Sets a default in the options database under `prefix` unless the user already set it, so
// KSPSetFromOptions applies it and the command line still wins.
void setOptionDefault(const std::string& prefix, const std::string& name, const char* value) {
  PetscBool present = PETSC_FALSE;
  GF_PETSC(PetscOptionsHasName(nullptr, prefix.c_str(), name.c_str(), &present));
  if (present) return;
  const std::string full = "-" + prefix + name.substr(1);
  GF_PETSC(PetscOptionsSetValue(nullptr, full.c_str(), value));
}

// Gathers a face field's owned values with their neighbours into a pooled local vector.
class GatheredFace {
 public:
  GatheredFace(const Field& field) : dm_(field.grid().dm(field.location())) {
    GF_PETSC(DMGetLocalVector(dm_, &local_));
    GF_PETSC(DMGlobalToLocalBegin(dm_, field.global(), INSERT_VALUES, local_));
    GF_PETSC(DMGlobalToLocalEnd(dm_, field.global(), INSERT_VALUES, local_));
    GF_PETSC(VecGetArrayRead(local_, &data_));
    view_ = ConstFieldView(data_, field.ghosted());
  }
  ~GatheredFace() {
    VecRestoreArrayRead(local_, &data_);
    DMRestoreLocalVector(dm_, &local_);
  }
  GatheredFace(const GatheredFace&) = delete;
  GatheredFace& operator=(const GatheredFace&) = delete;
  const ConstFieldView& view() const { return view_; }

 private:
  DM dm_;
  Vec local_ = nullptr;
  const PetscScalar* data_ = nullptr;
  ConstFieldView view_;
};

// Prolongation from a cell-centred coarse DMDA (M / 2 cells per axis) to the fine one, as a
// tensor product of 1-D weights: piecewise constant (fine cell i takes coarse cell i / 2) or
// linear between coarse centres (3/4 from i / 2, 1/4 from its neighbour on i's side; at a
// non-periodic boundary the missing neighbour is replaced by i / 2 itself, a zero-gradient
// extrapolation).
Mat createCellInterpolation(DM coarse, DM fine, int dim, MultigridInterpolation kind) {
  std::array<PetscInt, 3> mc{1, 1, 1}, mf{1, 1, 1};
  DMBoundaryType bc[3] = {DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE};
  GF_PETSC(DMDAGetInfo(coarse, nullptr, &mc[0], &mc[1], &mc[2], nullptr, nullptr, nullptr, nullptr,
                       nullptr, nullptr, nullptr, nullptr, nullptr));
  GF_PETSC(DMDAGetInfo(fine, nullptr, &mf[0], &mf[1], &mf[2], nullptr, nullptr, nullptr, nullptr,
                       nullptr, &bc[0], &bc[1], &bc[2], nullptr));
  for (int a = 0; a < dim; ++a)
    if (mf[a] != 2 * mc[a]) throw std::logic_error("multigrid levels must halve every axis");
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
          const PetscInt parent = a < dim ? fine_index[a] / 2 : 0;
          index[a] = {parent, parent};
          weight[a] = {1.0, 0.0};
          if (a >= dim || kind != MultigridInterpolation::Linear) continue;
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

}  // namespace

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
  configurePreconditioner();
  PetscInt interval = settings_.rebuild_interval;
  PetscBool set = PETSC_FALSE;
  GF_PETSC(PetscOptionsGetInt(nullptr, prefix_.c_str(), "-pc_rebuild_interval", &interval, &set));
  settings_.rebuild_interval = std::max<int>(1, static_cast<int>(interval));
  PetscReal overcorrection = settings_.multigrid_overcorrection;
  GF_PETSC(PetscOptionsGetReal(nullptr, prefix_.c_str(), "-pc_mg_overcorrection", &overcorrection,
                               nullptr));
  overcorrection_ = overcorrection > 0.0 ? static_cast<double>(overcorrection) : 1.0;
  GF_PETSC(KSPSetFromOptions(ksp_));
  // The options may have replaced the multigrid default by another preconditioner.
  PC pc = nullptr;
  PetscBool is_mg = PETSC_FALSE;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCMG, &is_mg));
  manages_multigrid_ =
      settings_.preconditioner == PressurePreconditioner::GeometricMultigrid && is_mg;
  if (!manages_multigrid_) levels_ = 0;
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
  if (matrix_) MatDestroy(&matrix_);
  if (da_) DMDestroy(&da_);
}

void PressurePoisson::configurePreconditioner() {
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  const int dim = grid_->dimension();
  switch (settings_.preconditioner) {
    case PressurePreconditioner::GeometricMultigrid: {
      PetscInt procs[3] = {1, 1, 1};
      GF_PETSC(DMDAGetInfo(da_, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                           nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
      // Coarsen while every cell count halves exactly and each rank keeps a point per axis.
      std::array<int, 3> n{grid_->cells(0), grid_->cells(1), grid_->cells(2)};
      levels_ = 1;
      for (;;) {
        bool can_halve = true;
        for (int a = 0; a < dim; ++a)
          can_halve = can_halve && n[a] % 2 == 0 && n[a] / 2 >= std::max<int>(2, procs[a]);
        if (!can_halve) break;
        if (settings_.multigrid_levels > 0 && levels_ >= settings_.multigrid_levels) break;
        for (int a = 0; a < dim; ++a) n[a] /= 2;
        ++levels_;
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
          DM coarse_dm = nullptr;
          GF_PETSC(DMCoarsen(fine, MPI_COMM_NULL, &coarse_dm));  // Q0 type: M -> M / 2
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
      setOptionDefault(prefix_, "-pc_gamg_reuse_interpolation", "true");
      break;
    case PressurePreconditioner::FromOptions:
      // Lets -<prefix>pc_type mg build its levels from the DMDA (Q0 interpolation).
      GF_PETSC(KSPSetDM(ksp_, da_));
      GF_PETSC(KSPSetDMActive(ksp_, PETSC_FALSE));
      break;
  }
}

void PressurePoisson::updateCoarseOperators() {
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

void PressurePoisson::assemble(const std::array<const Field*, 3>& beta, double p_atmosphere) {
  const auto start = std::chrono::steady_clock::now();
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  std::vector<std::unique_ptr<GatheredFace>> faces;
  for (int a = 0; a < dim; ++a) {
    if (!beta[a] || beta[a]->location() != Location::faceNormalTo(a))
      throw std::invalid_argument("PressurePoisson::assemble: beta[" + std::to_string(a) +
                                  "] must be a field on the faces normal to axis " +
                                  std::to_string(a));
    faces.push_back(std::make_unique<GatheredFace>(*beta[a]));
  }
  std::array<double, 3> inv_h2{0, 0, 0};
  std::array<int, 3> n{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  std::array<BoundaryKind, 3> low{}, high{};
  for (int a = 0; a < dim; ++a) {
    inv_h2[a] = 1.0 / (grid.spacing(a) * grid.spacing(a));
    n[a] = grid.cells(a);
    periodic[a] = grid.periodic(a);
    low[a] = sides_[sideOf(a, false, dim)];
    high[a] = sides_[sideOf(a, true, dim)];
  }

  GF_PETSC(MatZeroEntries(matrix_));
  PetscScalar* boundary_data = nullptr;
  GF_PETSC(VecGetArray(boundary_rhs_, &boundary_data));
  const FieldView boundary_rhs(boundary_data, grid.ownedCells());
  MatStencil row{};
  std::array<MatStencil, 7> columns{};
  std::array<PetscScalar, 7> values{};
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    row.i = i;
    row.j = j;
    row.k = k;
    int count = 1;
    double diagonal = 0.0, rhs = 0.0;
    const std::array<int, 3> cell{i, j, k};
    for (int a = 0; a < dim; ++a) {
      const ConstFieldView& b = faces[static_cast<std::size_t>(a)]->view();
      for (bool up : {false, true}) {
        std::array<int, 3> face = cell;
        if (up) face[a] += 1;
        const double coefficient = b(face[0], face[1], face[2]) * inv_h2[a];
        if (coefficient <= 0.0) continue;  // blocked face: homogeneous Neumann
        const bool on_boundary = !periodic[a] && (up ? cell[a] == n[a] - 1 : cell[a] == 0);
        if (on_boundary) {
          if ((up ? high[a] : low[a]) != BoundaryKind::Open) continue;  // wall: Neumann
          diagonal += 2.0 * coefficient;  // Dirichlet p_atm at the face
          rhs += 2.0 * coefficient * p_atmosphere;
          continue;
        }
        std::array<int, 3> neighbour = cell;
        neighbour[a] += up ? 1 : -1;
        MatStencil& column = columns[static_cast<std::size_t>(count)];
        column.i = neighbour[0];
        column.j = neighbour[1];
        column.k = neighbour[2];
        values[static_cast<std::size_t>(count)] = -coefficient;
        ++count;
        diagonal += coefficient;
      }
    }
    columns[0] = row;
    values[0] = diagonal > 0.0 ? diagonal : 1.0;  // an isolated cell: identity row
    boundary_rhs(i, j, k) = rhs;
    const PetscErrorCode code =
        MatSetValuesStencil(matrix_, 1, &row, count, columns.data(), values.data(), ADD_VALUES);
    if (code != 0) throwPetscFailure(code, "MatSetValuesStencil", __FILE__, __LINE__);
  });
  GF_PETSC(VecRestoreArray(boundary_rhs_, &boundary_data));
  GF_PETSC(MatAssemblyBegin(matrix_, MAT_FINAL_ASSEMBLY));
  GF_PETSC(MatAssemblyEnd(matrix_, MAT_FINAL_ASSEMBLY));
  assembled_ = true;
  last_assembly_s_ = secondsSince(start);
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
    message << "pressure solve did not converge: " << KSPConvergedReasons[reason] << ", "
            << iterations << " iterations, residual " << residual;
    throw DivergenceError(message.str());
  }
  p.updateGhosts();
  return last_iterations_;
}

}  // namespace granflow

// RichardsSolver (richards.hpp): set-up (soils, fixed points, the SNES), checkpoints, the stages
// it attaches, and the time stepping: adaptive substeps, the convergence test of the nonlinear
// iteration and the diagnosis of a failed one. The discrete equations (face fluxes, boundary
// conditions, seepage face, residual, Jacobian) are in richards_equations.cpp; the diagnostic
// fields, mass balance, monitors and profiles in richards_output.cpp.

#include "granflow/solvers/richards.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "granflow/physics/anisotropic_conductivity.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/input_error.hpp"
#include "granflow/util/petsc_error.hpp"
#include "granflow/util/stop_signals.hpp"
#include "granflow/util/text.hpp"

namespace granflow {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool inBox(const SoilRegionConfig& region, const std::array<double, 3>& x, int dim) {
  for (int a = 0; a < dim; ++a)
    if (x[a] < region.min[a] || x[a] > region.max[a]) return false;
  return true;
}

}  // namespace

RichardsSolver::RichardsSolver(const CaseConfig& config, FieldSet& fields)
    : config_(config),
      richards_(config.richards),
      fields_(fields),
      grid_(fields.grid()),
      dim_(fields.grid().dimension()),
      vertical_(fields.grid().verticalAxis()),
      newton_(config.richards.numerics.iteration == RichardsIteration::Newton),
      form_(config.richards.numerics.form),
      face_rule_(config.richards.numerics.face_conductivity) {
  const RichardsNumericsConfig& numerics = richards_.numerics;
  iterations_low_ = numerics.iterations_low > 0 ? numerics.iterations_low : (newton_ ? 5 : 8);
  iterations_high_ = numerics.iterations_high > 0 ? numerics.iterations_high : (newton_ ? 10 : 16);
  if (iterations_high_ <= iterations_low_)
    throw std::invalid_argument(
        std::string("richards.numerics: iterations_high (") + std::to_string(iterations_high_) +
        ") must be greater than iterations_low (" + std::to_string(iterations_low_) + ")");
  h_ = &fields_.add("h", Location::cell());
  h_old_ = &fields_.add("h_old", Location::cell());
  iterate_ = &fields_.add("h_iterate", Location::cell());
  h_previous_ = &fields_.add("h_previous", Location::cell());
  for (const char* name : {"total_head", "theta", "saturation", "conductivity"})
    fields_.add(name, Location::cell());
  for (int a = 0; a < dim_; ++a)
    fields_.add(std::string("darcy_flux_") + (a == vertical_ ? "z" : (a == 0 ? "x" : "y")),
                Location::cell());

  // Soils by index (map order), each ghosted cell's soil from the regions at its centre.
  std::map<std::string, int> index_of;
  for (const auto& [name, soil] : richards_.soils) {
    index_of[name] = static_cast<int>(soils_.size());
    soils_.push_back(soil);
    rotated_ = rotated_ || soil.anisotropy_angle != 0.0;
  }
  // Rotated tensors: the normal factors become A_xx and A_zz, the cross factors A_xz.
  cross_factor_.assign(soils_.size(), 0.0);
  if (rotated_)
    for (std::size_t s = 0; s < soils_.size(); ++s) {
      SoilHydraulics& soil = soils_[s];
      const AnisotropyTensor2d a =
          rotatedAnisotropy(soil.anisotropy[0], soil.anisotropy[1], soil.anisotropy_angle);
      soil.anisotropy[0] = a.xx;
      soil.anisotropy[1] = a.zz;
      cross_factor_[s] = a.xz;
    }
  const IndexBox& ghosted = grid_.ghosted(Location::cell());
  soil_of_.assign(ghosted.count(), index_of.at(richards_.soil));
  point_.assign(ghosted.count(), SoilPoint{});
  forEach(ghosted, [&](int i, int j, int k) {
    const GridIndex p{i, j, k};
    std::array<double, 3> x{0, 0, 0};
    for (int a = 0; a < dim_; ++a) x[a] = grid_.cellCentre(a, p[a]);
    int soil = index_of.at(richards_.soil);
    for (const SoilRegionConfig& region : richards_.soil_regions)
      if (inBox(region, x, dim_)) soil = index_of.at(region.soil);
    soil_of_[ghostedIndex(p)] = soil;
  });

  // Fixed points: the owned cell containing each point.
  const IndexBox& owned = grid_.ownedCells();
  fixed_value_.assign(owned.count(), kNaN);
  mixed_.assign(owned.count(), form_ == RichardsForm::Mixed ? 1 : 0);
  theta_old_.assign(owned.count(), 0.0);
  for (std::size_t p = 0; p < richards_.patches.size(); ++p)
    side_patches_[static_cast<std::size_t>(richards_.patches[p].side)].push_back(
        static_cast<int>(p));
  const std::size_t boundaries = boundaryNames().size();
  inflow_rate_.assign(boundaries, 0.0);
  outflow_rate_.assign(boundaries, 0.0);
  total_ = last_step_ = emptyBalance();
  for (const FixedPointConfig& point : richards_.fixed_points) {
    GridIndex p{0, 0, 0};
    for (int a = 0; a < dim_; ++a)
      p[a] = std::clamp(
          static_cast<int>(std::floor((point.at[a] - grid_.origin(a)) / grid_.spacing(a))), 0,
          grid_.cells(a) - 1);
    if (!owned.contains(p[0], p[1], p[2])) continue;
    fixed_value_[ownedIndex(p)] = point.total_head ? point.value - zOf(p) : point.value;
  }
  // Sources: the owned cells whose centres lie in each region, less the fixed cells (they hold
  // their head), and their count over all ranks, which shares the rate.
  for (const RichardsSourceConfig& source : richards_.sources) {
    std::vector<GridIndex> cells;
    forEach(owned, [&](int i, int j, int k) {
      const GridIndex c{i, j, k};
      Vec3 x{0, 0, 0};
      for (int a = 0; a < dim_; ++a) x[a] = grid_.cellCentre(a, c[a]);
      if (source.region.contains(x, dim_) && std::isnan(fixed_value_[ownedIndex(c)]))
        cells.push_back(c);
    });
    const long long count = grid_.sum(static_cast<long long>(cells.size()));
    if (count == 0)
      throw InputError("richards.sources: every cell of source '" + source.name +
                       "' holds a fixed_points head: it would act nowhere");
    source_cells_.push_back(std::move(cells));
    source_count_.push_back(count);
  }
  buildSolver();
}

SourceFlow RichardsSolver::sourceFlow(std::size_t s, double h) const {
  const RichardsSourceConfig& source = richards_.sources[s];
  if (source.kind == RichardsSourceConfig::Kind::Well)
    return wellFlow(source.meanRate(t_new_ - dt_, t_new_), source_count_[s]);
  return drainFlow(source.conductance, source_count_[s], h, source.head);
}

RichardsSolver::~RichardsSolver() {
  if (snes_) SNESDestroy(&snes_);
  if (jacobian_) MatDestroy(&jacobian_);
  if (residual_vec_) VecDestroy(&residual_vec_);
  if (matrix_dm_) DMDestroy(&matrix_dm_);
}

std::size_t RichardsSolver::ghostedIndex(const GridIndex& p) const {
  const IndexBox& box = grid_.ghosted(Location::cell());
  return (static_cast<std::size_t>(p[2] - box.lo[2]) * static_cast<std::size_t>(box.size[1]) +
          static_cast<std::size_t>(p[1] - box.lo[1])) *
             static_cast<std::size_t>(box.size[0]) +
         static_cast<std::size_t>(p[0] - box.lo[0]);
}

std::size_t RichardsSolver::ownedIndex(const GridIndex& p) const {
  const IndexBox& box = grid_.ownedCells();
  return (static_cast<std::size_t>(p[2] - box.lo[2]) * static_cast<std::size_t>(box.size[1]) +
          static_cast<std::size_t>(p[1] - box.lo[1])) *
             static_cast<std::size_t>(box.size[0]) +
         static_cast<std::size_t>(p[0] - box.lo[0]);
}

int RichardsSolver::patchAt(int side, int axis, const GridIndex& c) const {
  const std::vector<int>& patches = side_patches_[static_cast<std::size_t>(side)];
  if (patches.empty()) return -1;
  std::array<double, 3> centre{0, 0, 0};
  for (int a = 0; a < dim_; ++a) centre[a] = grid_.cellCentre(a, c[a]);
  for (int p : patches)
    if (richards_.patches[static_cast<std::size_t>(p)].covers(centre, axis, dim_)) return p;
  return -1;
}

bool RichardsSolver::inside(const GridIndex& p) const {
  for (int a = 0; a < dim_; ++a)
    if (p[a] < 0 || p[a] >= grid_.cells(a)) return false;
  return true;
}

// A star-stencil DMDA with the cell DMDA's decomposition gives a 5-/7-point matrix (the grid's
// DMDAs have the box stencil of width 2 the flow solvers need) with the same vector layout.
void RichardsSolver::buildSolver() {
  DM cells = grid_.dm(Location::cell());
  PetscInt m = 1, n = 1, p = 1;
  GF_PETSC(DMDAGetInfo(cells, nullptr, nullptr, nullptr, nullptr, &m, &n, &p, nullptr, nullptr,
                       nullptr, nullptr, nullptr, nullptr));
  const PetscInt *lx = nullptr, *ly = nullptr, *lz = nullptr;
  GF_PETSC(DMDAGetOwnershipRanges(cells, &lx, &ly, &lz));
  const MPI_Comm comm = grid_.comm();
  if (dim_ == 2) {
    // A rotated tensor's cross fluxes reach the diagonal neighbours: the 9-point box stencil.
    GF_PETSC(DMDACreate2d(comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE,
                          rotated_ ? DMDA_STENCIL_BOX : DMDA_STENCIL_STAR, grid_.cells(0),
                          grid_.cells(1), m, n, 1, 1, lx, ly, &matrix_dm_));
  } else {
    GF_PETSC(DMDACreate3d(comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE,
                          DMDA_STENCIL_STAR, grid_.cells(0), grid_.cells(1), grid_.cells(2), m, n,
                          p, 1, 1, lx, ly, lz, &matrix_dm_));
  }
  GF_PETSC(DMSetUp(matrix_dm_));
  GF_PETSC(DMCreateMatrix(matrix_dm_, &jacobian_));
  GF_PETSC(DMCreateGlobalVector(matrix_dm_, &residual_vec_));

  GF_PETSC(SNESCreate(comm, &snes_));
  GF_PETSC(SNESSetOptionsPrefix(snes_, "richards_"));
  GF_PETSC(SNESSetType(snes_, SNESNEWTONLS));
  GF_PETSC(SNESSetFunction(snes_, residual_vec_, residualCallback, this));
  GF_PETSC(SNESSetJacobian(snes_, jacobian_, jacobian_, jacobianCallback, this));
  GF_PETSC(SNESSetConvergenceTest(snes_, convergenceCallback, this, nullptr));
  const RichardsNumericsConfig& numerics = richards_.numerics;
  GF_PETSC(SNESSetTolerances(snes_, 0.0, 0.0, 0.0, numerics.max_iterations, -1));
  SNESLineSearch line_search = nullptr;
  GF_PETSC(SNESGetLineSearch(snes_, &line_search));
  // Backtracking for both: with full Picard steps the seepage faces of a saturated block (C = 0,
  // Ss = 0: no storage term however small Δt) switch back and forth and the urea transient
  // cannot start.
  GF_PETSC(SNESLineSearchSetType(line_search, SNESLINESEARCHBT));
  KSP ksp = nullptr;
  GF_PETSC(SNESGetKSP(snes_, &ksp));
  // Saturated zones with Ss = 0 make the Jacobian an elliptic operator that ILU-GMRES cannot
  // solve in reasonable time: a direct solve in serial, BoomerAMG-preconditioned GMRES in
  // parallel (options -richards_ksp_type / -richards_pc_type override both).
  GF_PETSC(KSPSetType(ksp, KSPGMRES));
  GF_PETSC(KSPSetTolerances(ksp, 1e-10, 1e-300, PETSC_DEFAULT, 500));
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp, &pc));
  if (grid_.ranks() == 1) {
    GF_PETSC(KSPSetType(ksp, KSPPREONLY));
    GF_PETSC(PCSetType(pc, PCLU));
  } else {
#if defined(PETSC_HAVE_HYPRE)
    GF_PETSC(PCSetType(pc, PCHYPRE));
#else
    GF_PETSC(PCSetType(pc, PCGAMG));
#endif
  }
  GF_PETSC(SNESSetFromOptions(snes_));
}

bool RichardsSolver::setInitialState(double) {
  auto h = h_->writeOwned();
  forEach(h_->owned(), [&](int i, int j, int k) {
    const GridIndex p{i, j, k};
    double value =
        richards_.initial_total_head ? richards_.initial_value - zOf(p) : richards_.initial_value;
    const double fixed = fixed_value_[ownedIndex(p)];
    if (!std::isnan(fixed)) value = fixed;
    h(i, j, k) = value;
  });
  return true;
}

void RichardsSolver::prepare(double time) {
  h_old_->copyFrom(*h_);
  t_new_ = time;  // boundary series (exit point, diagnostics) at the current time
  if (!restored_) {
    // A fresh start or a rollback: no previous substep to extrapolate from.
    dt_previous_ = 0.0;
    if (dt_next_ <= 0.0 || time == 0.0)
      dt_next_ =
          std::min(config_.time.max_dt, config_.time.initial_dt.value_or(config_.time.max_dt));
  }
  restored_ = false;
  updateDiagnostics();
}

// The adaptive Δt, the predictor's last Δt (h_previous is a state field) and the cumulative
// totals: a restart then takes the same substeps as the uninterrupted run.
std::map<std::string, double> RichardsSolver::checkpointScalars() const {
  std::map<std::string, double> scalars{
      {"richards_dt_next", dt_next_},
      {"richards_dt_previous", dt_previous_},
      {"richards_storage_change", total_.storage_change},
      {"richards_net_inflow", total_.net_inflow},
      {"richards_gross_exchange", total_.gross_exchange},
      {"richards_source_volume", total_.source_volume},
      {"richards_nonlinear_total", static_cast<double>(nonlinear_total_)},
      {"richards_substeps_total", static_cast<double>(substeps_total_)},
      {"richards_rejected_total", static_cast<double>(rejected_total_)}};
  const std::vector<std::string> names = boundaryNames();
  for (std::size_t b = 0; b < names.size(); ++b) {
    scalars["richards_inflow_volume_" + names[b]] = total_.inflow_volume[b];
    scalars["richards_outflow_volume_" + names[b]] = total_.outflow_volume[b];
  }
  return scalars;
}

void RichardsSolver::restoreCheckpointScalars(const std::map<std::string, double>& scalars) {
  const auto get = [&](const std::string& name) {
    const auto found = scalars.find(name);
    if (found == scalars.end())
      throw InputError("the checkpoint has no '" + name +
                       "' (written by an older granflow or for other boundaries): restart "
                       "from a checkpoint of this case written by this version");
    return found->second;
  };
  dt_next_ = get("richards_dt_next");
  dt_previous_ = get("richards_dt_previous");
  total_.storage_change = get("richards_storage_change");
  total_.net_inflow = get("richards_net_inflow");
  total_.gross_exchange = get("richards_gross_exchange");
  total_.source_volume = get("richards_source_volume");
  const std::vector<std::string> names = boundaryNames();
  for (std::size_t b = 0; b < names.size(); ++b) {
    total_.inflow_volume[b] = get("richards_inflow_volume_" + names[b]);
    total_.outflow_volume[b] = get("richards_outflow_volume_" + names[b]);
  }
  nonlinear_total_ = static_cast<long long>(get("richards_nonlinear_total"));
  substeps_total_ = static_cast<long long>(get("richards_substeps_total"));
  rejected_total_ = static_cast<long long>(get("richards_rejected_total"));
  restored_ = true;
}

void RichardsSolver::attach(StagePipeline& pipeline) {
  // The flow equations of a step are solved in the "momentum" stage; the diagnostics follow.
  pipeline.add("momentum", "richards_" + toString(richards_.numerics.iteration),
               [this](const StepContext& c) { advance(c); });
  pipeline.add("post_step", "richards_diagnostics",
               [this](const StepContext&) { updateDiagnostics(); });
}

// Converged when the last update and the residual (as a water-content error over the step) are
// both below their tolerances; non-finite residuals and the iteration limit are failures.
PetscErrorCode RichardsSolver::convergenceCallback(SNES snes, PetscInt it, PetscReal, PetscReal,
                                                   PetscReal fnorm, SNESConvergedReason* reason,
                                                   void* ctx) {
  auto* self = static_cast<RichardsSolver*>(ctx);
  const RichardsNumericsConfig& numerics = self->richards_.numerics;
  *reason = SNES_CONVERGED_ITERATING;
  if (!std::isfinite(fnorm)) {
    *reason = SNES_DIVERGED_FNORM_NAN;
    return 0;
  }
  Vec f = nullptr, dx = nullptr;
  PetscReal r_max = 0.0, dh_max = 0.0;
  PetscCall(SNESGetFunction(snes, &f, nullptr, nullptr));
  PetscCall(VecNorm(f, NORM_INFINITY, &r_max));
  r_max *= self->dt_ / self->grid_.cellVolume();
  if (it > 0) {
    PetscCall(SNESGetSolutionUpdate(snes, &dx));
    PetscCall(VecNorm(dx, NORM_INFINITY, &dh_max));
  }
  if (r_max < numerics.residual_tolerance && (it == 0 || dh_max < numerics.head_tolerance))
    *reason = SNES_CONVERGED_FNORM_ABS;
  else if (it >= numerics.max_iterations)
    *reason = SNES_DIVERGED_MAX_IT;
  return 0;
}

// ---- time stepping ---------------------------------------------------------------------------

bool RichardsSolver::solveStep(double t_new, double dt) {
  t_new_ = t_new;
  dt_ = dt;
  std::fill(mixed_.begin(), mixed_.end(), form_ == RichardsForm::Mixed ? 1 : 0);
  {  // θ(h^n), which every residual evaluation of the substep needs
    const auto h_old = h_old_->readOwned();
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      const GridIndex c{i, j, k};
      theta_old_[ownedIndex(c)] =
          waterContent(soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(c)])], h_old(i, j, k));
    });
  }
  h_->copyFrom(*h_old_);
  // Initial iterate: h^n extrapolated linearly from the last substep (numerics.predictor).
  if (richards_.numerics.predictor && dt_previous_ > 0.0)
    GF_PETSC(VecAXPBYPCZ(h_->global(), dt / dt_previous_, -dt / dt_previous_, 1.0, h_old_->global(),
                         h_previous_->global()));
  GF_PETSC(SNESSolve(snes_, nullptr, h_->global()));
  SNESConvergedReason reason = SNES_CONVERGED_ITERATING;
  PetscInt iterations = 0, linear = 0;
  GF_PETSC(SNESGetConvergedReason(snes_, &reason));
  GF_PETSC(SNESGetIterationNumber(snes_, &iterations));
  GF_PETSC(SNESGetLinearSolveIterations(snes_, &linear));
  step_nonlinear_ += iterations;
  nonlinear_total_ += iterations;
  step_linear_ += linear;
  const bool ok = reason > 0 && !h_->hasNonFinite();
  if (!ok) last_failure_ = failureDiagnosis(reason);
  return ok;
}

// Why the last substep failed, for the message of a run that cannot proceed: PETSc's reason
// (and the linear solver's), and the cell with the largest residual with its soil state. Very
// dry cells of a steep retention curve (C and K vanish for α|h| >> 1) make the Newton matrix
// singular however small Δt is: that case gets its own hint.
std::string RichardsSolver::failureDiagnosis(int snes_reason) const {
  std::string text = std::string("nonlinear solver: ") +
                     SNESConvergedReasons[static_cast<SNESConvergedReason>(snes_reason)];
  if (snes_reason == SNES_DIVERGED_LINEAR_SOLVE) {
    KSP ksp = nullptr;
    PC pc = nullptr;
    KSPConvergedReason ksp_reason = KSP_CONVERGED_ITERATING;
    PCFailedReason pc_reason = PC_NOERROR;
    GF_PETSC(SNESGetKSP(snes_, &ksp));
    GF_PETSC(KSPGetConvergedReason(ksp, &ksp_reason));
    GF_PETSC(KSPGetPC(ksp, &pc));
    GF_PETSC(PCGetFailedReason(pc, &pc_reason));
    text += std::string(" (linear solver: ") + KSPConvergedReasons[ksp_reason];
    if (pc_reason != PC_NOERROR) text += std::string(", ") + PCFailedReasons[pc_reason];
    text += ")";
  }
  // The worst cells of the residual (|R| Δt / V) and of the last update |δh|: position, h, C,
  // K / Ks (the largest over the ranks wins).
  Vec update = nullptr;
  GF_PETSC(SNESGetSolutionUpdate(snes_, &update));
  const auto h = iterate_->readOwned();
  const auto worst = [&](Vec v, double scale) {
    std::array<double, 7> mine{-1.0, 0, 0, 0, 0, 0, 0};
    const Field::Access<const double> values(v, grid_.ownedCells(), true);
    forEach(grid_.ownedCells(), [&](int i, int j, int k) {
      const double value = std::fabs(values(i, j, k)) * scale;
      if (!(value > mine[0])) return;
      const GridIndex c{i, j, k};
      const SoilHydraulics& soil = soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(c)])];
      const SoilPoint p = evaluateSoil(soil, h(i, j, k));
      mine = {value,
              grid_.cellCentre(0, i),
              dim_ == 3 ? grid_.cellCentre(1, j) : 0.0,
              zOf(c),
              h(i, j, k),
              p.capacity,
              p.conductivity / soil.saturated_conductivity};
    });
    std::vector<double> all(7 * static_cast<std::size_t>(grid_.ranks()));
    MPI_Allgather(mine.data(), 7, MPI_DOUBLE, all.data(), 7, MPI_DOUBLE, grid_.comm());
    std::size_t best = 0;
    for (std::size_t r = 0; r < all.size(); r += 7)
      if (all[r] > all[best]) best = r;
    return std::array<double, 7>{all[best],     all[best + 1], all[best + 2], all[best + 3],
                                 all[best + 4], all[best + 5], all[best + 6]};
  };
  const auto describe = [&](const char* what, const std::array<double, 7>& cell) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "; largest %s %.3g at x = %.4g%s, z = %.4g m (h = %.4g m, "
                  "C = %.3g 1/m, K/Ks = %.3g)",
                  what, cell[0], cell[1],
                  dim_ == 3 ? (", y = " + formatShort(cell[2])).c_str() : "", cell[3], cell[4],
                  cell[5], cell[6]);
    return std::string(line);
  };
  const auto residual_cell = worst(residual_vec_, dt_ / grid_.cellVolume());
  text += describe("residual |R| dt / V", residual_cell);
  bool dry = residual_cell[5] < 1e-8 && residual_cell[6] < 1e-8;
  if (update) {
    const auto update_cell = worst(update, 1.0);
    text += describe("head update |dh| (m)", update_cell);
    dry = dry || (update_cell[5] < 1e-8 && update_cell[6] < 1e-8);
  }
  // Cells too dry to respond to h (C and K / Ks below 1e-8): their rows of the Newton matrix
  // are nearly zero (an LU zero pivot, a stalled line search, updates that do not settle).
  long long dry_cells = 0;
  double driest = 0.0;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const GridIndex c{i, j, k};
    const SoilHydraulics& soil = soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(c)])];
    const SoilPoint p = evaluateSoil(soil, h(i, j, k));
    if (p.capacity < 1e-8 && p.conductivity < 1e-8 * soil.saturated_conductivity &&
        h(i, j, k) < 0) {
      ++dry_cells;
      driest = std::min(driest, h(i, j, k));
    }
  });
  dry_cells = grid_.sum(dry_cells);
  driest = -grid_.max(-driest);
  dry = dry || dry_cells > 0;
  if (dry)
    text += ". " + std::to_string(dry_cells) + " cells (down to h = " + formatShort(driest) +
            " m) are so dry that theta and K hardly change with h (a steep retention curve far "
            "from saturation): the Newton matrix is nearly singular there however small dt is. "
            "Start from a wetter state (initial h closer to 0, e.g. above -3/alpha), use a less "
            "steep curve or specific_storage > 0, or try iteration: picard";
  else
    text +=
        ". Try a smaller time.initial_dt or time.max_dt, iteration: picard, or "
        "face_conductivity: upstream";
  // A retention curve that changes over less than a cell (capillary length 1/α for van
  // Genuchten, h_b for Brooks-Corey) makes every cell's θ and K jump: the grid is too coarse.
  const double dz = grid_.spacing(vertical_);
  for (const auto& [name, soil] : richards_.soils) {
    const double length = soil.model == RetentionModel::VanGenuchten  ? 1.0 / soil.alpha
                          : soil.model == RetentionModel::BrooksCorey ? soil.air_entry
                                                                      : 0.0;
    if (length > 0.0 && dz > length)
      text += ". Note: the cells (dz = " + formatShort(dz) +
              " m) are coarse against the capillary length of soil '" + name + "' (" +
              formatShort(length) + " m), so its theta and K jump across a cell: refine the grid";
  }
  return text;
}

void RichardsSolver::advance(const StepContext& context) {
  const RichardsNumericsConfig& numerics = richards_.numerics;
  const double end = context.time + context.dt;
  double t = context.time;
  double dt_try = std::min(dt_next_, context.dt);
  step_nonlinear_ = step_linear_ = step_substeps_ = 0;
  last_step_ = emptyBalance();
  // A step may take thousands of substeps (minutes): a stop signal is looked at before each,
  // and the counters of a step abandoned for it are put back (the driver restores the state).
  const long long substeps_before = substeps_total_, rejected_before = rejected_total_,
                  nonlinear_before = nonlinear_total_;
  while (t < end - 1e-12 * std::max(1.0, std::fabs(end))) {
    if (stopRequested(grid_.comm())) {
      substeps_total_ = substeps_before;
      rejected_total_ = rejected_before;
      nonlinear_total_ = nonlinear_before;
      throw StopRequested();
    }
    double sub = std::min(dt_try, end - t);
    if (end - t - sub < 0.25 * sub) sub = end - t;  // no sliver at the end of the step
    const long long before = step_nonlinear_;
    if (!solveStep(t + sub, sub)) {
      ++rejected_total_;
      h_->copyFrom(*h_old_);
      dt_try = sub * 0.5;
      if (dt_try < numerics.min_dt)
        throw DivergenceError(
            "richards: the nonlinear solve did not converge at t = " + formatShort(t) +
            " s even with dt = " + formatShort(sub) +
            " s (numerics.min_dt = " + formatShort(numerics.min_dt) + " s); " + last_failure_);
      continue;
    }
    const long long iterations = step_nonlinear_ - before;
    accumulateBalance(sub, last_step_);
    h_previous_->copyFrom(*h_old_);
    dt_previous_ = sub;
    h_old_->copyFrom(*h_);
    t += sub;
    ++step_substeps_;
    ++substeps_total_;
    if (iterations <= iterations_low_)
      dt_try = std::min(std::max(dt_try, sub) * numerics.dt_increase, config_.time.max_dt);
    else if (iterations >= iterations_high_)
      dt_try = sub * numerics.dt_decrease;
    if (dt_try < numerics.min_dt)
      throw DivergenceError("richards: dt fell to " + formatShort(dt_try) +
                            " s at t = " + formatShort(t) + " s, below numerics.min_dt = " +
                            formatShort(numerics.min_dt) + " s (substeps converge only in " +
                            std::to_string(iterations) + " iterations at this dt)");
  }
  addBalance(last_step_, total_);
  dt_next_ = dt_try;
}

RichardsSolver::Balance RichardsSolver::emptyBalance() const {
  Balance balance;
  balance.inflow_volume.assign(inflow_rate_.size(), 0.0);
  balance.outflow_volume.assign(inflow_rate_.size(), 0.0);
  return balance;
}

void RichardsSolver::addBalance(const Balance& step, Balance& total) {
  total.storage_change += step.storage_change;
  total.net_inflow += step.net_inflow;
  total.gross_exchange += step.gross_exchange;
  total.source_volume += step.source_volume;
  for (std::size_t b = 0; b < step.inflow_volume.size(); ++b) {
    total.inflow_volume[b] += step.inflow_volume[b];
    total.outflow_volume[b] += step.outflow_volume[b];
  }
}

// Storage change of the substep with the true θ (so the pressure-head form shows its error) and
// the inflow through the same face fluxes the residual uses; fixed cells count as sources. The
// same inflow is also split by term: into and out of each boundary (faces where water enters
// count as inflow, those where it leaves as outflow) and the fixed cells.
void RichardsSolver::accumulateBalance(double dt, Balance& step) const {
  const_cast<RichardsSolver*>(this)->loadIterate(h_->global());
  const auto h = iterate_->readGhosted();
  const auto h_old = h_old_->readOwned();
  const double volume = grid_.cellVolume();
  double storage = 0.0, inflow = 0.0, gross = 0.0, seepage = 0.0, sources = 0.0, runoff = 0.0;
  long long ponded = 0;
  std::array<double, 6> side_q{};
  const std::size_t boundaries = inflow_rate_.size();
  std::vector<double> rates(2 * boundaries, 0.0);  // inflow rates, then outflow rates
  const auto addRate = [&](std::size_t b, double q) {
    rates[q >= 0.0 ? b : boundaries + b] += std::fabs(q);
  };
  long long mixed_cells = 0;
  forEach(grid_.ownedCells(), [&](int i, int j, int k) {
    const GridIndex c{i, j, k};
    const std::size_t o = ownedIndex(c);
    const SoilHydraulics& soil = soils_[static_cast<std::size_t>(soil_of_[ghostedIndex(c)])];
    const SoilPoint& p = point_[ghostedIndex(c)];
    const double hc = h(i, j, k), hn = h_old(i, j, k);
    const double change = volume * (p.theta - theta_old_[o] +
                                    soil.specific_storage * p.theta / soil.theta_s * (hc - hn));
    storage += change;
    mixed_cells += mixed_[o] ? 1 : 0;
    const bool fixed = !std::isnan(fixed_value_[o]);
    double faces = 0.0;
    for (int a = 0; a < dim_; ++a)
      for (bool high : {false, true}) {
        const FaceFlux f = faceFlux(h.view(), c, a, high, t_new_);
        faces += f.q;
        if (!f.boundary) continue;
        inflow += f.q * dt;
        side_q[static_cast<std::size_t>(sideOf(a, high, dim_))] += f.q;
        addRate(static_cast<std::size_t>(f.side), f.q);
        if (f.patch >= 0) addRate(6 + static_cast<std::size_t>(f.patch), f.q);
        gross += std::fabs(f.q) * dt;
        if (f.seepage_active) seepage -= f.q;
        if (f.ponded) {
          ++ponded;
          runoff += f.runoff;
        }
      }
    if (fixed) {
      const double source = change / dt - faces;
      inflow += source * dt;
      gross += std::fabs(source) * dt;
      sources += source * dt;
    }
  });
  for (std::size_t s = 0; s < source_cells_.size(); ++s)
    for (const GridIndex& c : source_cells_[s]) {
      const double q = sourceFlow(s, at(h.view(), c)).q;
      inflow += q * dt;
      gross += std::fabs(q) * dt;
      addRate(sourceBalanceIndex(s), q);
    }
  step.storage_change += grid_.sum(storage);
  step.net_inflow += grid_.sum(inflow);
  step.gross_exchange += grid_.sum(gross);
  auto* self = const_cast<RichardsSolver*>(this);
  self->seepage_outflow_ = grid_.sum(seepage);
  self->runoff_ = grid_.sum(runoff);
  self->ponded_faces_ = grid_.sum(ponded);
  for (std::size_t side = 0; side < 6; ++side) self->side_inflow_[side] = grid_.sum(side_q[side]);
  self->mixed_cells_ = grid_.sum(mixed_cells);
  step.source_volume += grid_.sum(sources);
  std::vector<double> all(rates.size(), 0.0);
  MPI_Allreduce(rates.data(), all.data(), static_cast<int>(rates.size()), MPI_DOUBLE, MPI_SUM,
                grid_.comm());
  for (std::size_t b = 0; b < boundaries; ++b) {
    self->inflow_rate_[b] = all[b];
    self->outflow_rate_[b] = all[boundaries + b];
    step.inflow_volume[b] += all[b] * dt;
    step.outflow_volume[b] += all[boundaries + b] * dt;
  }
}

}  // namespace granflow

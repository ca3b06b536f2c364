// The implicit viscous solve (viscous_diffusion.hpp): set-up of the face DMDAs and KSPs, the
// boundary data, the velocity ghosts and the solve of each component. The assembly of the
// operators is in viscous_assembly.cpp, the choice and set-up of the preconditioner in
// viscous_preconditioner.cpp.
#include "granflow/linear/viscous_diffusion.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/linear/multigrid_pc.hpp"
#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/linear/viscous_stencil.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

using viscous_detail::Index;
using viscous_detail::isWall;

std::string componentName(int axis, int dimension) {
  static const char* const names2[] = {"u_x", "u_z"};
  static const char* const names3[] = {"u_x", "u_y", "u_z"};
  return dimension == 2 ? names2[axis] : names3[axis];
}

// PETSc log event (-log_view): ghost filling and assembly of the operators and right-hand sides.
PetscLogEvent assemblyEvent() {
  static PetscLogEvent event = [] {
    PetscLogEvent e = 0;
    GF_PETSC(PetscLogEventRegister("GfViscAssemble", KSP_CLASSID, &e));
    return e;
  }();
  return event;
}

}  // namespace

ViscousDiffusion::Component::~Component() {
  if (ksp) KSPDestroy(&ksp);
  if (rhs) VecDestroy(&rhs);
  if (matrix) MatDestroy(&matrix);
  if (dm) DMDestroy(&dm);
}

ViscousDiffusion::ViscousDiffusion(const Grid& grid, std::array<BoundaryKind, 6> sides,
                                   std::string options_prefix)
    : grid_(&grid),
      sides_(sides),
      prefix_(std::move(options_prefix)),
      eta_(grid, Location::cell(), "viscous_eta"),
      inverse_eta_(grid, Location::cell(), "viscous_inverse_eta") {
  const int dim = grid.dimension();
  for (int a = 0; a < dim; ++a)
    for (bool high : {false, true}) {
      const bool periodic_side = sides_[sideOf(a, high, dim)] == BoundaryKind::Periodic;
      if (periodic_side != grid.periodic(a))
        throw std::invalid_argument("ViscousDiffusion: periodic sides must match the grid's axes");
    }

  PetscBool flag = PETSC_FALSE;
  GF_PETSC(PetscOptionsHasName(nullptr, prefix_.c_str(), "-pc_type", &flag));
  user_chose_pc_ = flag == PETSC_TRUE;
  GF_PETSC(PetscHasExternalPackage("hypre", &flag));
  have_hypre_ = flag == PETSC_TRUE;
  readOptions();
  registerMultigridPC();

  for (int a = 0; a < dim; ++a) {
    Component& c = components_[static_cast<std::size_t>(a)];
    const Location where = Location::faceNormalTo(a);
    // The Grid's face DMDAs have a width-2 box stencil; a width-1 star DMDA with the same sizes
    // and ownership ranges preallocates exactly the 2 dim + 1 nonzeros per row, and its vectors
    // have the same layout, so the Fields' vectors serve as KSP vectors directly.
    DM face = grid.dm(where);
    PetscInt sizes[3] = {1, 1, 1}, procs[3] = {1, 1, 1};
    DMBoundaryType boundary[3] = {DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE};
    GF_PETSC(DMDAGetInfo(face, nullptr, &sizes[0], &sizes[1], &sizes[2], &procs[0], &procs[1],
                         &procs[2], nullptr, nullptr, &boundary[0], &boundary[1], &boundary[2],
                         nullptr));
    const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
    GF_PETSC(DMDAGetOwnershipRanges(face, &ranges[0], &ranges[1], &ranges[2]));
    if (dim == 2) {
      GF_PETSC(DMDACreate2d(grid.comm(), boundary[0], boundary[1], DMDA_STENCIL_STAR, sizes[0],
                            sizes[1], procs[0], procs[1], 1, 1, ranges[0], ranges[1], &c.dm));
    } else {
      GF_PETSC(DMDACreate3d(grid.comm(), boundary[0], boundary[1], boundary[2], DMDA_STENCIL_STAR,
                            sizes[0], sizes[1], sizes[2], procs[0], procs[1], procs[2], 1, 1,
                            ranges[0], ranges[1], ranges[2], &c.dm));
    }
    GF_PETSC(DMSetUp(c.dm));
    GF_PETSC(DMCreateMatrix(c.dm, &c.matrix));
    setPattern(a);
    createMultigrid(a);
    GF_PETSC(DMCreateGlobalVector(c.dm, &c.rhs));

    GF_PETSC(KSPCreate(grid.comm(), &c.ksp));
    GF_PETSC(KSPSetOptionsPrefix(c.ksp, prefix_.c_str()));
    GF_PETSC(KSPSetType(c.ksp, KSPCG));
    // No divergence test: CG on this SPD operator does not diverge, and PETSc's test (initial
    // residual > 1e5 ‖b‖ with a nonzero guess) fires spuriously on a component at rest, whose
    // ‖b‖ = ρ/Δt ‖u*‖ is round-off while u* meets couplings up to η_max/h² (w of a layer on a
    // slope with the incremental splitting, 32 cells: DIVERGED_DTOL after 0 iterations).
    GF_PETSC(
        KSPSetTolerances(c.ksp, 1e-10, PETSC_DEFAULT, std::numeric_limits<double>::max(), 2000));
    GF_PETSC(KSPSetInitialGuessNonzero(c.ksp, PETSC_TRUE));
    PC pc = nullptr;
    GF_PETSC(KSPGetPC(c.ksp, &pc));
    GF_PETSC(PCSetType(pc, PCJACOBI));
    GF_PETSC(KSPSetFromOptions(c.ksp));
    if (isMultigridPC(pc)) {  // -<prefix>pc_type granflow_mg
      if (!c.multigrid && !c.distributed)
        throw std::invalid_argument("-" + prefix_ + "pc_type " + kMultigridPCType +
                                    ": the structured V-cycle cannot serve the viscous solve of " +
                                    componentName(a, dim) + " (a coarsest grid too big, or -" +
                                    prefix_ + "pc_smg false); leave -" + prefix_ + "pc_type unset");
      attachMultigrid(a, pc);
      c.kind = Preconditioner::Multigrid;
      user_chose_multigrid_ = true;
    }
    PetscInt max_iterations = 0;
    GF_PETSC(KSPGetTolerances(c.ksp, nullptr, nullptr, nullptr, &max_iterations));
    max_iterations_ = static_cast<int>(max_iterations);  // the same for every component

    u_star_[static_cast<std::size_t>(a)] =
        std::make_unique<Field>(grid, where, "viscous_u_star_" + componentName(a, dim));
  }
}

ViscousDiffusion::~ViscousDiffusion() = default;

namespace {

struct ViscousOptionValues {
  PetscReal jacobi_diffusion_number;
  PetscReal overcorrection;
  PetscBool use_multigrid;
  MultigridOptionValues multigrid;
};

PetscErrorCode readViscousOptions(MPI_Comm comm, const char* prefix, ViscousOptionValues& v) {
  PetscOptionsBegin(comm, prefix, "granflow implicit viscous solve (linear/viscous_diffusion.hpp)",
                    nullptr);
  PetscCall(PetscOptionsReal("-jacobi_diffusion_number",
                             "Point Jacobi up to this diffusion number, a V-cycle above", nullptr,
                             v.jacobi_diffusion_number, &v.jacobi_diffusion_number, nullptr));
  PetscCall(PetscOptionsReal("-pc_smg_overcorrection", "V-cycle: coarse operators P^T A P / this",
                             nullptr, v.overcorrection, &v.overcorrection, nullptr));
  PetscCall(PetscOptionsBool("-pc_smg",
                             "The structured V-cycle (PC granflow_mg) above Jacobi's range; "
                             "false: BoomerAMG",
                             nullptr, v.use_multigrid, &v.use_multigrid, nullptr));
  PetscCall(declareMultigridOptions(PetscOptionsObject, v.multigrid));
  PetscOptionsEnd();
  return 0;
}

}  // namespace

void ViscousDiffusion::readOptions() {
  ViscousOptionValues v{jacobi_diffusion_number_,
                        multigrid_overcorrection_,
                        use_multigrid_ ? PETSC_TRUE : PETSC_FALSE,
                        {multigrid_smooths_, multigrid_coarse_cells_, multigrid_gather_cells_}};
  GF_PETSC(readViscousOptions(grid_->comm(), prefix_.c_str(), v));
  jacobi_diffusion_number_ = v.jacobi_diffusion_number;
  multigrid_overcorrection_ = v.overcorrection;
  use_multigrid_ = v.use_multigrid == PETSC_TRUE;
  multigrid_smooths_ = static_cast<int>(v.multigrid.smooths);
  multigrid_coarse_cells_ = static_cast<int>(v.multigrid.coarse_cells);
  multigrid_gather_cells_ = static_cast<int>(v.multigrid.gather_cells);
}

void ViscousDiffusion::setWallVelocity(int side, std::array<double, 3> velocity) {
  if (side < 0 || side >= 6) throw std::out_of_range("ViscousDiffusion: side out of range");
  wall_velocity_[static_cast<std::size_t>(side)] = velocity;
}

void ViscousDiffusion::setStrainRate(const Field* strain_rate) {
  if (strain_rate && strain_rate->location() != Location::cell())
    throw std::invalid_argument("ViscousDiffusion: the strain rate must live at cell centres");
  strain_rate_ = strain_rate;
  if (strain_rate_ && !weight_) {
    weight_ = std::make_unique<Field>(*grid_, Location::cell(), "viscous_strain_rate");
    stress_ = std::make_unique<Field>(*grid_, Location::cell(), "viscous_stress");
  }
}

void ViscousDiffusion::setWallViscosityCap(int side, std::array<const Field*, 3> cap) {
  if (side < 0 || side >= 6) throw std::out_of_range("ViscousDiffusion: side out of range");
  for (int a = 0; a < 3; ++a)
    if (cap[static_cast<std::size_t>(a)] &&
        cap[static_cast<std::size_t>(a)]->location() != Location::faceNormalTo(a))
      throw std::invalid_argument("ViscousDiffusion: wall viscosity cap at the wrong place");
  wall_viscosity_cap_[static_cast<std::size_t>(side)] = cap;
}

void ViscousDiffusion::setWallViscosity(int side, std::array<const Field*, 3> wall) {
  if (side < 0 || side >= 6) throw std::out_of_range("ViscousDiffusion: side out of range");
  for (int a = 0; a < 3; ++a)
    if (wall[static_cast<std::size_t>(a)] &&
        wall[static_cast<std::size_t>(a)]->location() != Location::faceNormalTo(a))
      throw std::invalid_argument("ViscousDiffusion: wall viscosity at the wrong place");
  wall_viscosity_[static_cast<std::size_t>(side)] = wall;
}

// Ghosts of u*_c outside non-periodic sides. Tangential (the component's points along the axis
// are cell centres): mirrored about the wall, ghost = -inside + 2 U_wall (no-slip) or +inside
// (free-slip, open). Normal (the axis is the component's own): a copy of the boundary face, which
// is the open side's zero gradient; on walls the boundary face is Dirichlet and the stencils
// never read beyond it. Edges and corners compose the rules of their axes.
void ViscousDiffusion::fillVelocityGhosts(int component) {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  Field& u = *u_star_[static_cast<std::size_t>(component)];
  const Location where = u.location();
  Index points{1, 1, 1};
  for (int s = 0; s < dim; ++s) points[static_cast<std::size_t>(s)] = grid.points(where, s);
  auto access = u.writeGhosted();
  const FieldView& view = access.view();
  forEach(u.ghosted(), [&](int i, int j, int k) {
    const Index ghost{i, j, k};
    Index inside = ghost;
    double sign = 1.0, offset = 0.0;  // ghost = sign * inside + offset
    bool outside = false;
    for (int s = 0; s < dim; ++s) {
      const auto si = static_cast<std::size_t>(s);
      if (grid.periodic(s) || (ghost[si] >= 0 && ghost[si] < points[si])) continue;
      outside = true;
      const bool high = ghost[si] >= points[si];
      if (s == component) {
        inside[si] = std::clamp(ghost[si], 0, points[si] - 1);
        continue;
      }
      inside[si] =
          std::clamp(high ? 2 * points[si] - 1 - ghost[si] : -1 - ghost[si], 0, points[si] - 1);
      const int side = sideOf(s, high, dim);
      if (sides_[static_cast<std::size_t>(side)] == BoundaryKind::NoSlipWall) {
        offset +=
            sign * 2.0 *
            wall_velocity_[static_cast<std::size_t>(side)][static_cast<std::size_t>(component)];
        sign = -sign;
      }
    }
    if (outside) view(i, j, k) = sign * view(inside[0], inside[1], inside[2]) + offset;
  });
}

int ViscousDiffusion::solve(double dt, const Field& eta_cells,
                            const std::array<const Field*, 3>& rho_faces,
                            std::array<Field*, 3> velocity,
                            const std::array<const Field*, 3>& blocked, bool explicit_transpose) {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  if (!(dt > 0.0)) throw std::invalid_argument("ViscousDiffusion: dt must be positive");
  if (eta_cells.location() != Location::cell())
    throw std::invalid_argument("ViscousDiffusion: eta must live at cell centres");
  for (int a = 0; a < dim; ++a) {
    const auto sa = static_cast<std::size_t>(a);
    const Location where = Location::faceNormalTo(a);
    if (!rho_faces[sa] || !velocity[sa] || rho_faces[sa]->location() != where ||
        velocity[sa]->location() != where || (blocked[sa] && blocked[sa]->location() != where))
      throw std::invalid_argument("ViscousDiffusion: face fields missing or at the wrong place");
  }

  GF_PETSC(PetscLogEventBegin(assemblyEvent(), nullptr, nullptr, nullptr, nullptr));
  eta_.copyFrom(eta_cells);
  eta_.updateGhosts();
  extrapolateBoundaryGhosts(eta_);
  GF_PETSC(VecCopy(eta_.local(), inverse_eta_.local()));
  {
    auto inverse = inverse_eta_.writeGhosted();
    double* data = inverse.view().data();
    const std::size_t n = inverse_eta_.ghosted().count();
    for (std::size_t p = 0; p < n; ++p)
      data[p] = data[p] > 0.0 ? 1.0 / data[p] : std::numeric_limits<double>::infinity();
  }
  if (strain_rate_) {
    weight_->copyFrom(*strain_rate_);
    weight_->updateGhosts();
    extrapolateBoundaryGhosts(*weight_);
    GF_PETSC(VecPointwiseMult(stress_->local(), weight_->local(), eta_.local()));
  }
  for (int a = 0; a < dim; ++a) {
    const auto sa = static_cast<std::size_t>(a);
    u_star_[sa]->copyFrom(*velocity[sa]);
    u_star_[sa]->updateGhosts();
    fillVelocityGhosts(a);
    has_mask_[sa] = blocked[sa] != nullptr;
    if (has_mask_[sa]) {
      if (!blocked_mask_[sa])
        blocked_mask_[sa] = std::make_unique<Field>(grid, Location::faceNormalTo(a),
                                                    "viscous_blocked_" + componentName(a, dim));
      blocked_mask_[sa]->copyFrom(*blocked[sa]);
      blocked_mask_[sa]->updateGhosts();
    }
  }

  computeEdgeViscosities();
  double diffusion_number = 0.0;
  for (int a = 0; a < dim; ++a)
    withDimensionAndAxis(dim, a, [&]<int Dim, int Axis>() {
      diffusion_number =
          std::max(diffusion_number, assemble<Dim, Axis>(dt, explicit_transpose, *rho_faces[Axis]));
    });
  GF_PETSC(PetscLogEventEnd(assemblyEvent(), nullptr, nullptr, nullptr, nullptr));
  last_diffusion_number_ = grid.max(diffusion_number);

  int total_iterations = 0;
  for (int a = 0; a < dim; ++a) {
    const auto sa = static_cast<std::size_t>(a);
    Component& comp = components_[sa];
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    PetscInt iterations = 0;
    for (;;) {
      choosePreconditioner(a, last_diffusion_number_);
      const bool multigrid =
          (!user_chose_pc_ || user_chose_multigrid_) && comp.kind == Preconditioner::Multigrid;
      if (multigrid) setupMultigrid(a);
      GF_PETSC(KSPSetTolerances(
          comp.ksp, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT,
          multigrid ? std::min(max_iterations_, kMultigridMaxIterations) : max_iterations_));
      GF_PETSC(KSPSetOperators(comp.ksp, comp.matrix, comp.matrix));
      GF_PETSC(KSPSolve(comp.ksp, comp.rhs, velocity[sa]->global()));
      GF_PETSC(KSPGetConvergedReason(comp.ksp, &reason));
      GF_PETSC(KSPGetIterationNumber(comp.ksp, &iterations));
      total_iterations += static_cast<int>(iterations);
      if (reason >= 0 || !multigrid || user_chose_pc_) break;  // no fallback from a chosen PC
      // The V-cycle failed this operator: BoomerAMG from u* again, and for the next
      // kMultigridHoldoffSolves solves of this component.
      comp.multigrid_holdoff = kMultigridHoldoffSolves;
      ++multigrid_fallbacks_;
      velocity[sa]->copyFrom(*u_star_[sa]);
    }
    if (comp.multigrid_holdoff > 0 && comp.kind == Preconditioner::Amg) --comp.multigrid_holdoff;
    if (reason < 0)
      throw DivergenceError("viscous solve for " + componentName(a, dim) +
                            " did not converge: KSP reason " + KSPConvergedReasons[reason] + " (" +
                            std::to_string(static_cast<int>(reason)) + ") after " +
                            std::to_string(static_cast<long long>(iterations)) + " iterations");
  }
  return total_iterations;
}

}  // namespace granflow

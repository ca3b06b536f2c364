#include "granflow/linear/viscous_diffusion.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/linear/multigrid_shell.hpp"
#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/petsc_error.hpp"

// Preconditioner threshold (kJacobiDiffusionNumber), measured on 320 x 100 cells (2-D, h = 0.01,
// no-slip box, dt = 1e-3, a 1 x 0.6 m heavy column in air 1.8e-5 Pa s / 1.2 kg/m^3; one core of
// a loaded 2-core machine; ms per solve of both components, CG iterations of both):
//   heavy phase (eta, rho)   D        Jacobi           BoomerAMG        GAMG
//   water 1e-3, 1000         9.4e-3   11 ms,    4 its  16 ms,   2 its   46 ms,  6 its
//   granular 1e1, 1500       8.3e1    13 ms,   19 its  25 ms,   4 its
//   granular 1e2, 1500       8.3e2    18 ms,   47 its  31 ms,   6 its
//   granular 1e3, 1500       8.3e3    34 ms,  136 its  38 ms,  10 its   69 ms, 20 its
//   granular 1e5, 1500       8.3e5   120 ms,  636 its  42 ms,  12 its   75 ms, 26 its
// Jacobi's iterations grow like sqrt(D); BoomerAMG's setup (~10 ms per component here) pays off
// near D ~ 1e4. About 10 ms of each solve is the ghost filling and assembly (GfViscAssemble).
// (Measured before the structured V-cycle replaced BoomerAMG above the threshold and the COO
// assembly replaced MatSetValuesStencil; see the header for the measurements since.)

namespace granflow {
namespace {

using Index = std::array<int, 3>;

// Harmonic mean of the four cell viscosities around an edge from their reciprocals (+inf for a
// zero viscosity, which makes the mean 0).
double harmonicMean4(double inverse1, double inverse2, double inverse3, double inverse4) {
  return 4.0 / (inverse1 + inverse2 + inverse3 + inverse4);
}

// Whether the point index + side along an axis of `points` points exists (wrapped on a periodic
// axis): the neighbours the COO pattern holds, in setPattern, assemble and setupMultigrid alike.
bool hasNeighbour(bool periodic, int index, int side, int points) {
  const int n = index + side;
  return periodic || (n >= 0 && n < points);
}

bool isWall(BoundaryKind kind) {
  return kind == BoundaryKind::NoSlipWall || kind == BoundaryKind::FreeSlipWall;
}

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
  PetscReal threshold = jacobi_diffusion_number_;
  GF_PETSC(PetscOptionsGetReal(nullptr, prefix_.c_str(), "-jacobi_diffusion_number", &threshold,
                               nullptr));
  jacobi_diffusion_number_ = threshold;
  PetscReal overcorrection = multigrid_overcorrection_;
  GF_PETSC(PetscOptionsGetReal(nullptr, prefix_.c_str(), "-pc_smg_overcorrection", &overcorrection,
                               nullptr));
  multigrid_overcorrection_ = overcorrection;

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
    PetscInt max_iterations = 0;
    GF_PETSC(KSPGetTolerances(c.ksp, nullptr, nullptr, nullptr, &max_iterations));
    max_iterations_ = static_cast<int>(max_iterations);  // the same for every component

    u_star_[static_cast<std::size_t>(a)] =
        std::make_unique<Field>(grid, where, "viscous_u_star_" + componentName(a, dim));
  }
}

ViscousDiffusion::~ViscousDiffusion() = default;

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

void ViscousDiffusion::setPattern(int a) {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  Component& comp = components_[static_cast<std::size_t>(a)];
  const Location where = Location::faceNormalTo(a);
  PetscInt gx = 0, gy = 0, gz = 0, gm = 1, gn = 1, gp = 1;
  GF_PETSC(DMDAGetGhostCorners(comp.dm, &gx, &gy, &gz, &gm, &gn, &gp));
  auto local = [&](const Index& f) {
    return static_cast<PetscInt>(((f[2] - gz) * gn + (f[1] - gy)) * gm + (f[0] - gx));
  };
  std::vector<PetscInt> rows, columns;
  const std::size_t per_row = static_cast<std::size_t>(2 * dim + 1);
  rows.reserve(grid.owned(where).count() * per_row);
  columns.reserve(rows.capacity());
  // The order of the values in assemble(): per row the diagonal, then the neighbours by axis,
  // low side first, leaving out those beyond a non-periodic side.
  forEach(grid.owned(where), [&](int i, int j, int k) {
    const Index f{i, j, k};
    rows.push_back(local(f));
    columns.push_back(local(f));
    for (int b = 0; b < dim; ++b)
      for (int side : {-1, 1}) {
        if (!hasNeighbour(grid.periodic(b), f[static_cast<std::size_t>(b)], side,
                          grid.points(where, b)))
          continue;
        rows.push_back(local(f));
        columns.push_back(local(shifted(f, b, side)));
      }
  });
  comp.values.assign(rows.size(), 0.0);
  GF_PETSC(MatSetPreallocationCOOLocal(comp.matrix, static_cast<PetscCount>(rows.size()),
                                       rows.data(), columns.data()));
}

void ViscousDiffusion::computeEdgeViscosities() {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  auto inverse_access = inverse_eta_.readGhosted();
  const ConstFieldView inverse = inverse_access.view();
  std::optional<Field::Access<const double>> weight_access, stress_access;
  if (strain_rate_) {
    weight_access.emplace(weight_->readGhosted());
    stress_access.emplace(stress_->readGhosted());
  }
  for (int a = 0; a < dim; ++a)
    for (int b = a + 1; b < dim; ++b) {
      EdgeViscosity& edge = edges_[static_cast<std::size_t>(3 - a - b)];
      edge.box = grid.ownedCells();
      edge.box.size[static_cast<std::size_t>(a)] += 1;
      edge.box.size[static_cast<std::size_t>(b)] += 1;
      edge.values.resize(edge.box.count());
      const FieldView out(edge.values.data(), edge.box);
      // The cells c00 = n - e_a - e_b, c10 = c00 + e_a, c01 = c00 + e_b, c11 = n, in this order.
      const std::ptrdiff_t ia = inverse.stride(a), ib = inverse.stride(b);
      const int i0 = edge.box.lo[0], count = edge.box.size[0];
      auto ua_access = u_star_[static_cast<std::size_t>(a)]->readGhosted();
      auto ub_access = u_star_[static_cast<std::size_t>(b)]->readGhosted();
      const ConstFieldView ua_view = ua_access.view(), ub_view = ub_access.view();
      const std::ptrdiff_t uab = ua_view.stride(b), uba = ub_view.stride(a);
      const double hb = grid.spacing(b), ha = grid.spacing(a);
      const bool periodic_a = grid.periodic(a), periodic_b = grid.periodic(b);
      const int cells_a = grid.cells(a), cells_b = grid.cells(b);
      forEachRow(edge.box, [&](int j, int k) {
        const double* r = inverse.pointer(i0, j, k);
        double* e = out.pointer(i0, j, k);
        for (int n = 0; n < count; ++n)
          e[n] = harmonicMean4(r[n - ia - ib], r[n - ib], r[n - ia], r[n]);
        if (!weight_access) return;
        // Mean stress over mean strain rate (see the header) where the harmonic mean is not 0.
        const double* s = weight_access->view().pointer(i0, j, k);
        const double* t = stress_access->view().pointer(i0, j, k);
        const std::ptrdiff_t sa = weight_access->view().stride(a);
        const std::ptrdiff_t sb = weight_access->view().stride(b);
        // The edge's own shear rate |d_b u_a + d_a u_b| from u* (interior edges only: on a side
        // the wall's own rules apply).
        const double* ua = ua_view.pointer(i0, j, k);
        const double* ub = ub_view.pointer(i0, j, k);
        // The interior edges of the row: n in [first, last). Along x (a = 0) the row runs along
        // a; otherwise its a- and b-indices are the row's own.
        auto inside = [](bool periodic, int index, int cells) {
          return periodic || (index > 0 && index < cells);
        };
        const int row_b = b == 1 ? j : k;
        int first = 0, last = count;
        if (!inside(periodic_b, row_b, cells_b)) {
          last = 0;
        } else if (a == 0 && !periodic_a) {
          first = std::max(0, 1 - i0);
          last = std::min(count, cells_a - i0);
        } else if (a != 0 && !inside(periodic_a, a == 1 ? j : k, cells_a)) {
          last = 0;
        }
        for (int n = 0; n < count; ++n) {
          if (e[n] == 0.0) continue;
          double rate = s[n - sa - sb] + s[n - sb] + s[n - sa] + s[n];
          if (n >= first && n < last)
            rate = std::max(
                rate, 4.0 * std::abs((ua[n] - ua[n - uab]) / hb + (ub[n] - ub[n - uba]) / ha));
          if (!(rate > 0.0)) continue;
          e[n] = (t[n - sa - sb] + t[n - sb] + t[n - sa] + t[n]) / rate;
          // Never below the least viscous cell: a capped (unyielded) cell's stress η_max ‖D‖
          // grows with the rate, so a larger edge rate must not lower its viscosity.
          e[n] = std::max(e[n], 1.0 / std::max({r[n - ia - ib], r[n - ib], r[n - ia], r[n]}));
        }
      });
    }
}

template <int Dim, int Axis>
double ViscousDiffusion::assemble(double dt, bool explicit_transpose, const Field& rho) {
  const Grid& grid = *grid_;
  Component& comp = components_[Axis];
  const Location where = Location::faceNormalTo(Axis);
  const IndexBox faces = grid.owned(where);
  // Grid constants in locals: the row loop writes through pointers, which would make the compiler
  // reload them from the Grid on every use.
  std::array<int, 3> points{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  std::array<double, 3> spacing{1, 1, 1}, inverse_h2{1, 1, 1};
  for (int s = 0; s < Dim; ++s) {
    points[s] = grid.points(where, s);
    periodic[s] = grid.periodic(s);
    spacing[s] = grid.spacing(s);
    inverse_h2[s] = 1.0 / (spacing[s] * spacing[s]);
  }
  // Sides by (axis, high): no-slip or not, the wall velocity's component Axis, the friction cap.
  std::array<std::array<bool, 2>, 3> no_slip{};
  std::array<std::array<double, 2>, 3> wall_speed{};
  std::array<std::array<std::optional<Field::Access<const double>>, 2>, 3> caps, walls;
  for (int b = 0; b < Dim; ++b)
    for (int high = 0; high < 2; ++high) {
      const auto side = static_cast<std::size_t>(sideOf(b, high == 1, Dim));
      no_slip[b][high] = sides_[side] == BoundaryKind::NoSlipWall;
      wall_speed[b][high] = wall_velocity_[side][Axis];
      if (const Field* cap = wall_viscosity_cap_[side][Axis])
        caps[b][high].emplace(cap->readOwned());
      if (const Field* wall = wall_viscosity_[side][Axis])
        walls[b][high].emplace(wall->readOwned());
    }
  // Boundary faces of this component that are Dirichlet (walls normal to Axis).
  const bool wall_low = !periodic[Axis] && isWall(sides_[sideOf(Axis, false, Dim)]);
  const bool wall_high = !periodic[Axis] && isWall(sides_[sideOf(Axis, true, Dim)]);
  auto wallFace = [&](int index) {
    return (wall_low && index == 0) || (wall_high && index == points[Axis] - 1);
  };

  auto eta_access = eta_.readGhosted();
  const ConstFieldView eta = eta_access.view();
  std::array<std::optional<Field::Access<const double>>, 3> u_access;
  for (int b = 0; b < Dim; ++b) u_access[b].emplace(u_star_[b]->readGhosted());
  const ConstFieldView u = u_access[Axis]->view();
  std::optional<Field::Access<const double>> mask_access;
  if (has_mask_[Axis]) mask_access.emplace(blocked_mask_[Axis]->readGhosted());
  auto rho_access = rho.readOwned();
  const ConstFieldView rho_f = rho_access.view();
  std::array<ConstFieldView, 3> edge{};
  for (int b = 0; b < Dim; ++b)
    if (b != Axis) edge[b] = edges_[static_cast<std::size_t>(3 - Axis - b)].view();

  std::array<std::ptrdiff_t, 3> su{}, se{}, sedge{}, smask{}, sub_b{}, sub_a{};
  for (int b = 0; b < Dim; ++b) {
    su[b] = u.stride(b);
    se[b] = eta.stride(b);
    if (mask_access) smask[b] = mask_access->view().stride(b);
    if (b == Axis) continue;
    sedge[b] = edge[b].stride(b);
    sub_b[b] = u_access[b]->view().stride(b);
    sub_a[b] = u_access[b]->view().stride(Axis);
  }
  const double ha = spacing[Axis];

  PetscScalar* rhs_data = nullptr;
  GF_PETSC(VecGetArray(comp.rhs, &rhs_data));
  const FieldView rhs(rhs_data, faces);
  PetscScalar* v = comp.values.data();
  double max_diffusion_number = 0.0;
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* u_row = u.pointer(i0, j, k);
    const double* eta_row = eta.pointer(i0, j, k);
    const double* rho_row = rho_f.pointer(i0, j, k);
    const double* mask_row = mask_access ? mask_access->view().pointer(i0, j, k) : nullptr;
    std::array<const double*, 3> edge_row{}, ub_row{};
    for (int b = 0; b < Dim; ++b) {
      if (b == Axis) continue;
      edge_row[b] = edge[b].pointer(i0, j, k);
      ub_row[b] = u_access[b]->view().pointer(i0, j, k);
    }
    double* rhs_row = rhs.pointer(i0, j, k);
    for (int n = 0; n < count; ++n) {
      const Index f{i0 + n, j, k};
      const double* up = u_row + n;
      if (wallFace(f[Axis]) || (mask_row && mask_row[n] > 0.5)) {
        // Dirichlet: identity row, zero couplings, the value kept.
        *v++ = 1.0;
        for (int b = 0; b < Dim; ++b)
          for (int side : {-1, 1})
            if (hasNeighbour(periodic[b], f[b], side, points[b])) *v++ = 0.0;
        rhs_row[n] = up[0];
        continue;
      }
      const double mass = rho_row[n] / dt;
      double diagonal = mass;
      double right = mass * up[0];
      PetscScalar* diagonal_slot = v++;
      std::array<std::array<double, 2>, 3> edge_eta{};
      for (int b = 0; b < Dim; ++b)
        for (int side : {-1, 1}) {
          const int high = side > 0 ? 1 : 0;
          double coupling = 0.0;
          if (b == Axis) {
            coupling = eta_row[n - (high ? 0 : se[Axis])] * inverse_h2[b];
          } else {
            edge_eta[b][high] = edge_row[b][n + (high ? sedge[b] : 0)];
            coupling = edge_eta[b][high] * inverse_h2[b];
          }
          const int nb = f[b] + side;
          if (!hasNeighbour(periodic[b], f[b], side, points[b])) {
            // b == Axis: an open side's boundary face, ghost = itself, no flux. b != Axis:
            // tangential ghost = -inside + 2 U_wall (no-slip) or +inside (no flux).
            if (b == Axis || !no_slip[b][high]) continue;
            if (walls[b][high]) coupling = walls[b][high]->view()(f[0], f[1], f[2]) * inverse_h2[b];
            if (caps[b][high])
              coupling =
                  std::min(coupling, caps[b][high]->view()(f[0], f[1], f[2]) * inverse_h2[b]);
            diagonal += 2.0 * coupling;
            right += 2.0 * coupling * wall_speed[b][high];
            continue;
          }
          diagonal += coupling;
          const std::ptrdiff_t to = side * su[b];
          const bool neighbour_fixed =
              (b == Axis && wallFace(nb)) || (mask_row && mask_row[n + side * smask[b]] > 0.5);
          if (neighbour_fixed) {
            right += coupling * up[to];
            *v++ = 0.0;
          } else {
            *v++ = -coupling;
          }
        }
      *diagonal_slot = diagonal;
      if (explicit_transpose) {
        // Explicit transposed part sum_b d_b(eta d_a u*_b) at the face (eq 4.14).
        const double* cell = eta_row + n;  // the cell on the + side; cell[-se] the - side
        double t = (cell[0] * (up[su[Axis]] - up[0]) - cell[-se[Axis]] * (up[0] - up[-su[Axis]])) /
                   (ha * ha);
        for (int b = 0; b < Dim; ++b) {
          if (b == Axis) continue;
          const double* ub = ub_row[b] + n;  // u_b at (Axis: cell f, b: face f)
          for (int side : {-1, 1}) {
            const double* high_cell = ub + (side > 0 ? sub_b[b] : 0);
            const double gradient = (high_cell[0] - high_cell[-sub_a[b]]) / ha;
            t += side * edge_eta[b][side > 0 ? 1 : 0] * gradient / spacing[b];
          }
        }
        right += t;
      }
      rhs_row[n] = right;
      max_diffusion_number = std::max(max_diffusion_number, (diagonal - mass) / mass);
    }
  });
  GF_PETSC(VecRestoreArray(comp.rhs, &rhs_data));
  if (v != comp.values.data() + comp.values.size())
    throw std::logic_error("ViscousDiffusion: the assembled entries do not match the pattern");
  GF_PETSC(MatSetValuesCOO(comp.matrix, comp.values.data(), INSERT_VALUES));
  return max_diffusion_number;
}

void ViscousDiffusion::createMultigrid(int a) {
  PetscBool use = PETSC_TRUE;  // -<prefix>pc_smg false: BoomerAMG (or GAMG) instead
  GF_PETSC(PetscOptionsGetBool(nullptr, prefix_.c_str(), "-pc_smg", &use, nullptr));
  if (!use) return;
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  Component& comp = components_[static_cast<std::size_t>(a)];
  const Location where = Location::faceNormalTo(a);
  std::array<int, 3> points{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  for (int s = 0; s < dim; ++s) {
    points[static_cast<std::size_t>(s)] = grid.points(where, s);
    periodic[static_cast<std::size_t>(s)] = grid.periodic(s);
  }
  PetscInt smooths = 2, coarse_cells = 256, gather_cells = 1024;
  GF_PETSC(PetscOptionsGetInt(nullptr, prefix_.c_str(), "-pc_smg_smooths", &smooths, nullptr));
  GF_PETSC(
      PetscOptionsGetInt(nullptr, prefix_.c_str(), "-pc_smg_coarse_cells", &coarse_cells, nullptr));
  GF_PETSC(
      PetscOptionsGetInt(nullptr, prefix_.c_str(), "-pc_smg_gather_cells", &gather_cells, nullptr));
  // A coarsest grid too large for the banded Cholesky keeps the algebraic multigrid.
  constexpr std::size_t kMaxCoarseSolveCost = 50'000'000;
  if (grid.ranks() == 1) {
    auto mg = std::make_unique<StructuredMultigrid>(points, dim, periodic, 0,
                                                    static_cast<int>(coarse_cells), true, true);
    mg->smooths = std::max<int>(1, static_cast<int>(smooths));
    mg->red_black = true;
    if (mg->coarseSolveCost() <= kMaxCoarseSolveCost) comp.multigrid = std::move(mg);
    return;
  }
  PetscInt procs[3] = {1, 1, 1};
  GF_PETSC(DMDAGetInfo(comp.dm, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  GF_PETSC(DMDAGetOwnershipRanges(comp.dm, &ranges[0], &ranges[1], &ranges[2]));
  std::array<std::vector<PetscInt>, 3> slabs;
  for (int s = 0; s < dim; ++s)
    slabs[static_cast<std::size_t>(s)].assign(ranges[s], ranges[s] + procs[s]);
  auto mg = std::make_unique<DistributedMultigrid>(
      grid.comm(), dim, points, slabs, periodic, 0, static_cast<int>(gather_cells),
      static_cast<int>(coarse_cells), static_cast<int>(smooths));
  if (mg->properColouring() && mg->coarseSolveCost() <= kMaxCoarseSolveCost)
    comp.distributed = std::move(mg);
}

void ViscousDiffusion::choosePreconditioner(int a, double diffusion_number) {
  if (user_chose_pc_) return;
  Component& comp = components_[static_cast<std::size_t>(a)];
  const bool multigrid = comp.multigrid || comp.distributed;
  const Preconditioner wanted =
      diffusion_number <= jacobi_diffusion_number_ ? Preconditioner::Jacobi
      : multigrid && comp.multigrid_holdoff == 0   ? Preconditioner::Multigrid
                                                   : Preconditioner::Amg;
  if (wanted == comp.kind) return;  // the constructor set Jacobi
  comp.kind = wanted;
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(comp.ksp, &pc));
  switch (wanted) {
    case Preconditioner::Jacobi:
      GF_PETSC(PCSetType(pc, PCJACOBI));
      break;
    case Preconditioner::Multigrid:
      GF_PETSC(PCSetType(pc, PCSHELL));
      if (comp.multigrid) {
        GF_PETSC(PCShellSetContext(pc, comp.multigrid.get()));
        GF_PETSC(PCShellSetApply(pc, applyMultigridShell<StructuredMultigrid>));
        GF_PETSC(PCShellSetName(pc, "granflow structured multigrid V-cycle"));
      } else {
        GF_PETSC(PCShellSetContext(pc, comp.distributed.get()));
        GF_PETSC(PCShellSetApply(pc, applyMultigridShell<DistributedMultigrid>));
        GF_PETSC(PCShellSetName(pc, "granflow distributed structured multigrid V-cycle"));
      }
      return;
    case Preconditioner::Amg:
      GF_PETSC(PCSetType(pc, have_hypre_ ? PCHYPRE : PCGAMG));
      if (have_hypre_) GF_PETSC(PCHYPRESetType(pc, "boomeramg"));
      break;
  }
  GF_PETSC(PCSetFromOptions(pc));
}

void ViscousDiffusion::setupMultigrid(int a) {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  Component& comp = components_[static_cast<std::size_t>(a)];
  // The fine level's arrays, in the owned order of the face grid (i fastest), as both V-cycles
  // number it: per axis the coupling to the low neighbour, and the rest of the diagonal (the
  // mass term, the wall and Dirichlet-neighbour terms, the identity of a Dirichlet row).
  std::array<double*, 3> coupling{nullptr, nullptr, nullptr};
  double* identity = nullptr;
  if (comp.multigrid) {
    StructuredMultigrid::Level& fine = comp.multigrid->levels[0];
    for (int b = 0; b < dim; ++b)
      coupling[static_cast<std::size_t>(b)] = fine.w[static_cast<std::size_t>(b)].data();
    identity = fine.iso.data();
  } else {
    comp.distributed->clearFineCoefficients();
    for (int b = 0; b < dim; ++b)
      coupling[static_cast<std::size_t>(b)] = comp.distributed->fineCoupling(b);
    identity = comp.distributed->fineIdentity();
  }
  const Location where = Location::faceNormalTo(a);
  std::array<int, 3> points{1, 1, 1};
  for (int s = 0; s < dim; ++s) points[static_cast<std::size_t>(s)] = grid.points(where, s);
  // The entries in the pattern's order (setPattern): the diagonal, then the neighbours.
  const PetscScalar* v = comp.values.data();
  std::size_t c = 0;
  forEach(grid.owned(where), [&](int i, int j, int k) {
    const Index f{i, j, k};
    double rest = *v++;
    for (int b = 0; b < dim; ++b) {
      const auto sb = static_cast<std::size_t>(b);
      coupling[sb][c] = 0.0;
      for (int side : {-1, 1}) {
        if (!hasNeighbour(grid.periodic(b), f[sb], side, points[sb])) continue;
        const double w = -*v++;
        rest -= w;
        if (side < 0) coupling[sb][c] = w;
      }
    }
    identity[c] = rest;
    ++c;
  });
  if (comp.multigrid) {
    comp.multigrid->computeDiagonal(comp.multigrid->levels[0]);
    comp.multigrid->setup(multigrid_overcorrection_);
  } else {
    comp.distributed->updateFineLevel();
    comp.distributed->setup(multigrid_overcorrection_);
  }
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
      const bool multigrid = !user_chose_pc_ && comp.kind == Preconditioner::Multigrid;
      if (multigrid) setupMultigrid(a);
      GF_PETSC(KSPSetTolerances(
          comp.ksp, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT,
          multigrid ? std::min(max_iterations_, kMultigridMaxIterations) : max_iterations_));
      GF_PETSC(KSPSetOperators(comp.ksp, comp.matrix, comp.matrix));
      GF_PETSC(KSPSolve(comp.ksp, comp.rhs, velocity[sa]->global()));
      GF_PETSC(KSPGetConvergedReason(comp.ksp, &reason));
      GF_PETSC(KSPGetIterationNumber(comp.ksp, &iterations));
      total_iterations += static_cast<int>(iterations);
      if (reason >= 0 || !multigrid) break;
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

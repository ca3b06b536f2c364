#include "granflow/grid/grid.hpp"
#include <algorithm>

#include <stdexcept>
#include <vector>

#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

DMBoundaryType boundaryType(bool periodic) {
  return periodic ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
}

// Reads a DMDA's owned and ghosted corners as IndexBoxes (2-D DMDAs report zs = 0, zm = 1).
void readBoxes(DM da, IndexBox& owned, IndexBox& ghosted) {
  PetscInt xs, ys, zs, xm, ym, zm;
  GF_PETSC(DMDAGetCorners(da, &xs, &ys, &zs, &xm, &ym, &zm));
  owned.lo = {static_cast<int>(xs), static_cast<int>(ys), static_cast<int>(zs)};
  owned.size = {static_cast<int>(xm), static_cast<int>(ym), static_cast<int>(zm)};
  GF_PETSC(DMDAGetGhostCorners(da, &xs, &ys, &zs, &xm, &ym, &zm));
  ghosted.lo = {static_cast<int>(xs), static_cast<int>(ys), static_cast<int>(zs)};
  ghosted.size = {static_cast<int>(xm), static_cast<int>(ym), static_cast<int>(zm)};
}

}  // namespace

Grid::Grid(MPI_Comm comm, const GridSpec& spec) : spec_(spec), comm_(comm) {
  if (spec.dimension != 2 && spec.dimension != 3)
    throw std::invalid_argument("grid dimension must be 2 or 3");
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  for (int a = 0; a < 3; ++a) {
    if (a >= spec.dimension) {
      spec_.cells[a] = 1;
      spec_.periodic[a] = false;
    }
    if (spec_.cells[a] < 1 || spec_.extent[a] <= 0.0)
      throw std::invalid_argument("grid cells and extent must be positive");
    spacing_[a] = a < spec.dimension ? spec_.extent[a] / spec_.cells[a] : 1.0;
  }

  const int dim = spec_.dimension;
  const PetscInt width = spec_.ghost_width;
  if (ranks_ > 1) checkDecomposition();
  DM cell = nullptr;
  if (dim == 2) {
    GF_PETSC(DMDACreate2d(comm_, boundaryType(spec_.periodic[0]), boundaryType(spec_.periodic[1]),
                          DMDA_STENCIL_BOX, spec_.cells[0], spec_.cells[1], PETSC_DECIDE,
                          PETSC_DECIDE, 1, width, nullptr, nullptr, &cell));
  } else {
    GF_PETSC(DMDACreate3d(comm_, boundaryType(spec_.periodic[0]), boundaryType(spec_.periodic[1]),
                          boundaryType(spec_.periodic[2]), DMDA_STENCIL_BOX, spec_.cells[0],
                          spec_.cells[1], spec_.cells[2], PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE,
                          1, width, nullptr, nullptr, nullptr, &cell));
  }
  GF_PETSC(DMSetUp(cell));
  dms_[0] = cell;

  // Face DMDAs copy the cell decomposition; the last rank along the face's own axis takes the
  // extra boundary face.
  PetscInt procs[3] = {1, 1, 1};
  GF_PETSC(DMDAGetInfo(cell, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  GF_PETSC(DMDAGetOwnershipRanges(cell, &ranges[0], &ranges[1], &ranges[2]));
  for (int a = 0; a < dim; ++a) {
    std::array<std::vector<PetscInt>, 3> owned_per_rank;
    std::array<PetscInt, 3> sizes{1, 1, 1};
    for (int b = 0; b < dim; ++b) {
      owned_per_rank[b].assign(ranges[b], ranges[b] + procs[b]);
      sizes[b] = spec_.cells[b];
    }
    if (!spec_.periodic[a]) {
      owned_per_rank[a].back() += 1;
      sizes[a] += 1;
    }
    DM face = nullptr;
    if (dim == 2) {
      GF_PETSC(DMDACreate2d(comm_, boundaryType(spec_.periodic[0]), boundaryType(spec_.periodic[1]),
                            DMDA_STENCIL_BOX, sizes[0], sizes[1], procs[0], procs[1], 1, width,
                            owned_per_rank[0].data(), owned_per_rank[1].data(), &face));
    } else {
      GF_PETSC(DMDACreate3d(comm_, boundaryType(spec_.periodic[0]), boundaryType(spec_.periodic[1]),
                            boundaryType(spec_.periodic[2]), DMDA_STENCIL_BOX, sizes[0], sizes[1],
                            sizes[2], procs[0], procs[1], procs[2], 1, width,
                            owned_per_rank[0].data(), owned_per_rank[1].data(),
                            owned_per_rank[2].data(), &face));
    }
    GF_PETSC(DMSetUp(face));
    dms_[1 + a] = face;
  }
  for (int s = 0; s < 1 + dim; ++s) readBoxes(dms_[s], owned_[s], ghosted_[s]);
}

// PETSc checks each rank's block against the ghost width on that rank alone, so a grid split
// too finely fails on some ranks while the others wait in a collective call for ever. The
// split does not depend on the ghost width: a probe without ghosts shows it to every rank.
void Grid::checkDecomposition() const {
  const int dim = spec_.dimension;
  DM probe = nullptr;
  if (dim == 2)
    GF_PETSC(DMDACreate2d(comm_, boundaryType(spec_.periodic[0]), boundaryType(spec_.periodic[1]),
                          DMDA_STENCIL_STAR, spec_.cells[0], spec_.cells[1], PETSC_DECIDE,
                          PETSC_DECIDE, 1, 0, nullptr, nullptr, &probe));
  else
    GF_PETSC(DMDACreate3d(comm_, boundaryType(spec_.periodic[0]), boundaryType(spec_.periodic[1]),
                          boundaryType(spec_.periodic[2]), DMDA_STENCIL_STAR, spec_.cells[0],
                          spec_.cells[1], spec_.cells[2], PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE,
                          1, 0, nullptr, nullptr, nullptr, &probe));
  std::string problem;
  try {
    GF_PETSC(DMSetUp(probe));
    PetscInt procs[3] = {1, 1, 1};
    GF_PETSC(DMDAGetInfo(probe, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                         nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
    const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
    GF_PETSC(DMDAGetOwnershipRanges(probe, &ranges[0], &ranges[1], &ranges[2]));
    for (int a = 0; a < dim && problem.empty(); ++a) {
      if (procs[a] == 1 && !spec_.periodic[a]) continue;
      const PetscInt thinnest = *std::min_element(ranges[a], ranges[a] + procs[a]);
      if (thinnest < spec_.ghost_width)
        problem = std::to_string(ranks_) + " ranks split the grid into " +
                  std::to_string(procs[a]) + " blocks along axis " + std::to_string(a) + ", some " +
                  std::to_string(thinnest) +
                  " cell(s) wide, fewer than the ghost "
                  "width (" +
                  std::to_string(spec_.ghost_width) + "): run on fewer ranks";
    }
  } catch (const PetscFailure& failure) {  // "partition too fine": said on every rank
    problem = std::to_string(ranks_) + " ranks are too many for this grid (" + failure.what() + ")";
  }
  DMDestroy(&probe);
  if (!problem.empty()) throw std::invalid_argument(problem);
}

Grid::~Grid() {
  for (DM& d : dms_)
    if (d) DMDestroy(&d);
}

double Grid::cellVolume() const {
  double v = 1.0;
  for (int a = 0; a < spec_.dimension; ++a) v *= spacing_[a];
  return v;
}

long long Grid::totalCells() const {
  long long n = 1;
  for (int a = 0; a < spec_.dimension; ++a) n *= spec_.cells[a];
  return n;
}

DM Grid::dm(Location where) const {
  if (where.face && (where.axis < 0 || where.axis >= spec_.dimension))
    throw std::out_of_range("face axis out of range");
  return dms_[slot(where)];
}

int Grid::points(Location where, int axis) const {
  if (axis >= spec_.dimension) return 1;
  const bool extra = where.face && where.axis == axis && !spec_.periodic[axis];
  return spec_.cells[axis] + (extra ? 1 : 0);
}

double Grid::sum(double local) const {
  double global = 0.0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, comm_);
  return global;
}

double Grid::max(double local) const {
  double global = 0.0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return global;
}

double Grid::min(double local) const {
  double global = 0.0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MIN, comm_);
  return global;
}

long long Grid::sum(long long local) const {
  long long global = 0;
  MPI_Allreduce(&local, &global, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  return global;
}

}  // namespace granflow

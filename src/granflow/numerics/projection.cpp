#include "granflow/numerics/projection.hpp"

#include <petscdm.h>

#include <stdexcept>
#include <string>

#include "granflow/util/petsc_error.hpp"

namespace granflow {

void checkSidesMatchGrid(const Grid& grid, const std::array<BoundaryKind, 6>& sides) {
  const int dim = grid.dimension();
  for (int a = 0; a < dim; ++a)
    for (bool high : {false, true}) {
      const bool periodic_side = sides[sideOf(a, high, dim)] == BoundaryKind::Periodic;
      if (periodic_side != grid.periodic(a))
        throw std::invalid_argument("boundary side of axis " + std::to_string(a) +
                                    (periodic_side ? " is periodic but the grid axis is not"
                                                   : " is not periodic but the grid axis is"));
    }
}

void faceDivergence(const Grid& grid, const std::array<const Field*, 3>& u, Field& div) {
  const int dim = grid.dimension();
  std::array<Field::Access<const double>, 3> faces{u[0]->readGhosted(),
                                                   (dim > 1 ? u[1] : u[0])->readGhosted(),
                                                   (dim > 2 ? u[2] : u[0])->readGhosted()};
  std::array<double, 3> inv_h{};
  for (int a = 0; a < dim; ++a) inv_h[a] = 1.0 / grid.spacing(a);
  auto out = div.writeOwned();
  const ConstFieldView ux = faces[0].view(), uy = faces[1].view(), uz = faces[2].view();
  forEach(div.owned(), [&](int i, int j, int k) {
    double sum = (ux(i + 1, j, k) - ux(i, j, k)) * inv_h[0];
    if (dim > 1) sum += (uy(i, j + 1, k) - uy(i, j, k)) * inv_h[1];
    if (dim > 2) sum += (uz(i, j, k + 1) - uz(i, j, k)) * inv_h[2];
    out(i, j, k) = sum;
  });
}

double boundaryFaceAtmosphere(const Grid& grid, const AtmosphericPressure& atmosphere, int axis,
                              bool high, const std::array<int, 3>& cell) {
  if (atmosphere.weight[0] == 0.0 && atmosphere.weight[1] == 0.0 && atmosphere.weight[2] == 0.0)
    return atmosphere.value;
  std::array<double, 3> x{0.0, 0.0, 0.0};
  for (int b = 0; b < grid.dimension(); ++b)
    x[static_cast<std::size_t>(b)] = b == axis
                                         ? grid.faceCoordinate(b, high ? grid.cells(b) : 0)
                                         : grid.cellCentre(b, cell[static_cast<std::size_t>(b)]);
  return atmosphere.at(x);
}

void projectVelocity(const std::array<const Field*, 3>& beta, const Field& p,
                     std::array<Field*, 3> u, const std::array<BoundaryKind, 6>& sides,
                     const AtmosphericPressure& p_atmosphere) {
  const Grid& grid = p.grid();
  checkSidesMatchGrid(grid, sides);
  const int dim = grid.dimension();

  // Neighbour values of p, gathered into a pooled local vector of the cell DMDA (same layout as
  // p.local()); ghosts outside a non-periodic boundary are never read.
  DM cell_dm = grid.dm(Location::cell());
  Vec p_local = nullptr;
  GF_PETSC(DMGetLocalVector(cell_dm, &p_local));
  try {
    GF_PETSC(DMGlobalToLocalBegin(cell_dm, p.global(), INSERT_VALUES, p_local));
    GF_PETSC(DMGlobalToLocalEnd(cell_dm, p.global(), INSERT_VALUES, p_local));
    const PetscScalar* p_data = nullptr;
    GF_PETSC(VecGetArrayRead(p_local, &p_data));
    const ConstFieldView pv(p_data, p.ghosted());

    for (int a = 0; a < dim; ++a) {
      const int n = grid.cells(a);
      const bool periodic = grid.periodic(a);
      const BoundaryKind low = sides[sideOf(a, false, dim)];
      const BoundaryKind high = sides[sideOf(a, true, dim)];
      const double inv_h = 1.0 / grid.spacing(a);
      auto b = beta[a]->readOwned();
      auto out = u[a]->writeOwned();
      forEach(u[a]->owned(), [&](int i, int j, int k) {
        const double coefficient = b(i, j, k);
        if (coefficient <= 0.0) return;
        std::array<int, 3> right{i, j, k};
        std::array<int, 3> left{i, j, k};
        left[a] -= 1;
        const int face = right[a];
        double p_left = 0.0, p_right = 0.0;
        if (!periodic && face == 0) {
          if (low != BoundaryKind::Open) return;  // wall: prescribed normal velocity
          p_right = pv(right[0], right[1], right[2]);
          p_left = 2.0 * boundaryFaceAtmosphere(grid, p_atmosphere, a, false, right) - p_right;
        } else if (!periodic && face == n) {
          if (high != BoundaryKind::Open) return;
          p_left = pv(left[0], left[1], left[2]);
          p_right = 2.0 * boundaryFaceAtmosphere(grid, p_atmosphere, a, true, left) - p_left;
        } else {
          p_left = pv(left[0], left[1], left[2]);
          p_right = pv(right[0], right[1], right[2]);
        }
        out(i, j, k) -= coefficient * (p_right - p_left) * inv_h;
      });
    }
    GF_PETSC(VecRestoreArrayRead(p_local, &p_data));
  } catch (...) {
    DMRestoreLocalVector(cell_dm, &p_local);
    throw;
  }
  GF_PETSC(DMRestoreLocalVector(cell_dm, &p_local));
}

}  // namespace granflow

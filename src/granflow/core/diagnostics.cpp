#include "granflow/core/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow {

double heavyVolume(const Field& gamma) {
  auto g = gamma.readOwned();
  double sum = 0.0;
  forEach(gamma.owned(), [&](int i, int j, int k) { sum += g(i, j, k); });
  return gamma.grid().sum(sum) * gamma.grid().cellVolume();
}

double poreVolume(const FieldSet& fields, bool light) {
  const Field& gamma = fields.get("gamma");
  if (!fields.has("porous_mask") || !fields.has("porosity")) {
    const double heavy = heavyVolume(gamma);
    return light
               ? gamma.grid().cellVolume() * static_cast<double>(gamma.grid().totalCells()) - heavy
               : heavy;
  }
  auto g = gamma.readOwned();
  auto mask = fields.get("porous_mask").readOwned();
  auto porosity = fields.get("porosity").readOwned();
  double sum = 0.0;
  forEach(gamma.owned(), [&](int i, int j, int k) {
    const double m = std::clamp(mask(i, j, k), 0.0, 1.0);
    const double n = 1.0 - m * (1.0 - porosity(i, j, k));
    sum += n * (light ? 1.0 - g(i, j, k) : g(i, j, k));
  });
  return gamma.grid().sum(sum) * gamma.grid().cellVolume();
}

double fieldMin(const Field& field) {
  auto f = field.readOwned();
  double low = std::numeric_limits<double>::infinity();
  forEach(field.owned(), [&](int i, int j, int k) { low = std::min(low, f(i, j, k)); });
  return field.grid().min(low);
}

double fieldMax(const Field& field) {
  auto f = field.readOwned();
  double high = -std::numeric_limits<double>::infinity();
  forEach(field.owned(), [&](int i, int j, int k) { high = std::max(high, f(i, j, k)); });
  return field.grid().max(high);
}

double kineticEnergy(const FieldSet& fields) {
  const Grid& grid = fields.grid();
  const int dim = grid.dimension();
  const Field& density = fields.get("density");
  const GhostedVelocity velocity(fields);
  auto rho = density.readOwned();
  double energy = 0.0;
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    double speed2 = 0.0;
    for (int a = 0; a < dim; ++a) {
      std::array<int, 3> up{i, j, k};
      up[a] += 1;
      const double u = 0.5 * (velocity[a](i, j, k) + velocity[a](up[0], up[1], up[2]));
      speed2 += u * u;
    }
    energy += 0.5 * rho(i, j, k) * speed2;
  });
  return grid.sum(energy) * grid.cellVolume();
}

double frontPosition(const Field& gamma) {
  const Grid& grid = gamma.grid();
  const IndexBox& owned = grid.ownedCells();
  const int nx = grid.cells(0);
  // γ of the bed row along x (max over y in 3-D), gathered on every rank.
  std::vector<double> bed(static_cast<std::size_t>(nx), 0.0);
  if (grid.touchesLow(grid.verticalAxis())) {
    auto g = gamma.readOwned();
    const int y_lo = grid.dimension() == 3 ? owned.lo[1] : 0;
    const int y_hi = grid.dimension() == 3 ? owned.hi(1) : 1;
    for (int y = y_lo; y < y_hi; ++y)
      for (int i = owned.lo[0]; i < owned.hi(0); ++i) {
        const double value = grid.dimension() == 3 ? g(i, y, 0) : g(i, 0, 0);
        bed[static_cast<std::size_t>(i)] = std::max(bed[static_cast<std::size_t>(i)], value);
      }
  }
  MPI_Allreduce(MPI_IN_PLACE, bed.data(), nx, MPI_DOUBLE, MPI_MAX, grid.comm());
  // The end of the first contiguous run of bed cells with γ > 0.5 (a detached blob or grain
  // further on is not the front): where γ, linear between the centres of its last cell i and the
  // next one, falls to 0.5. Continuous in γ, so the front moves smoothly as cells fill.
  int i = 0;
  while (i < nx && bed[static_cast<std::size_t>(i)] <= 0.5) ++i;
  if (i == nx) return grid.origin(0);
  while (i + 1 < nx && bed[static_cast<std::size_t>(i + 1)] > 0.5) ++i;
  if (i + 1 == nx) return grid.faceCoordinate(0, nx);  // the run reaches the end of the domain
  const double last = bed[static_cast<std::size_t>(i)], next = bed[static_cast<std::size_t>(i + 1)];
  return grid.cellCentre(0, i) + grid.spacing(0) * (last - 0.5) / (last - next);
}

double residualHeight(const Field& gamma) {
  const Grid& grid = gamma.grid();
  const int vertical = grid.verticalAxis();
  const IndexBox& owned = grid.ownedCells();
  std::vector<double> column_sums(
      static_cast<std::size_t>(grid.dimension() == 3 ? grid.cells(1) : 1), 0.0);
  if (grid.touchesLow(0)) {
    auto g = gamma.readOwned();
    forEach(owned, [&](int i, int j, int k) {
      if (i != 0) return;
      const std::size_t column = grid.dimension() == 3 ? static_cast<std::size_t>(j) : 0;
      column_sums[column] += g(i, j, k) * grid.spacing(vertical);
    });
  }
  std::vector<double> total(column_sums.size());
  MPI_Allreduce(column_sums.data(), total.data(), static_cast<int>(total.size()), MPI_DOUBLE,
                MPI_SUM, grid.comm());
  return *std::max_element(total.begin(), total.end());
}

double maxFaceSpeed(const FieldSet& fields) {
  const Grid& grid = fields.grid();
  double worst = 0.0;
  for (int a = 0; a < grid.dimension(); ++a) {
    const Field& u = fields.get(velocityFieldName(a, grid.dimension()));
    auto v = u.readOwned();
    forEach(u.owned(), [&](int i, int j, int k) { worst = std::max(worst, std::abs(v(i, j, k))); });
  }
  return grid.max(worst);
}

std::vector<double> interfaceHeightProfile(const Field& gamma) {
  const Grid& grid = gamma.grid();
  const int vertical = grid.verticalAxis();
  const int nx = grid.cells(0);
  const double columns_per_x = grid.dimension() == 3 ? grid.cells(1) : 1;
  std::vector<double> local(static_cast<std::size_t>(nx), 0.0), total(local.size());
  auto g = gamma.readOwned();
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    local[static_cast<std::size_t>(i)] += g(i, j, k) * grid.spacing(vertical) / columns_per_x;
  });
  MPI_Allreduce(local.data(), total.data(), nx, MPI_DOUBLE, MPI_SUM, grid.comm());
  for (double& h : total) h += grid.origin(vertical);
  return total;
}

}  // namespace granflow

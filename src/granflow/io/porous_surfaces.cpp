#include "granflow/io/porous_surfaces.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "granflow/io/profile_writer.hpp"

namespace granflow {

namespace {

// The cell field as an nx × nz array (x fastest), averaged over y in 3-D, on every rank.
std::vector<double> gatherColumns(const Field& field) {
  const Grid& grid = field.grid();
  const int vertical = grid.verticalAxis();
  const int nx = grid.cells(0), nz = grid.cells(vertical);
  const double per_column = grid.dimension() == 3 ? grid.cells(1) : 1;
  std::vector<double> local(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz), 0.0);
  std::vector<double> total(local.size());
  auto v = field.readOwned();
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    const int z = grid.dimension() == 3 ? k : j;
    local[static_cast<std::size_t>(z) * static_cast<std::size_t>(nx) +
          static_cast<std::size_t>(i)] += v(i, j, k) / per_column;
  });
  MPI_Allreduce(local.data(), total.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM,
                grid.comm());
  return total;
}

// `line` as profiles/<stem>_t<at_time>.csv (columns x, z) through io/profile_writer.
void writePolyline(const std::filesystem::path& folder, const std::string& stem, double at_time,
                   const Polyline& line, const std::string& what, double time) {
  ProfileColumn x{"x", {}}, z{"z", {}};
  for (const auto& [px, pz] : line) {
    x.values.push_back(px);
    z.values.push_back(pz);
  }
  char stamp[64];
  std::snprintf(stamp, sizeof stamp, "%.9g", time);
  writeProfileCsv(profilePath(folder, stem, at_time), what + " at t = " + stamp + " s", {x, z});
}

}  // namespace

Polyline freeSurface(const FieldSet& fields) {
  const Grid& grid = fields.grid();
  const int vertical = grid.verticalAxis();
  const int nx = grid.cells(0), nz = grid.cells(vertical);
  const double dz = grid.spacing(vertical);
  const std::vector<double> gamma = gatherColumns(fields.get("gamma"));
  const auto at = [&](int i, int j) {
    return gamma[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) +
                 static_cast<std::size_t>(i)];
  };
  Polyline line;
  for (int i = 0; i < nx; ++i)
    for (int j = nz - 1; j >= 0; --j) {
      if (at(i, j) < 0.5) continue;
      const double above = j + 1 < nz ? at(i, j + 1) : 0.0;
      line.push_back(
          {grid.cellCentre(0, i), grid.faceCoordinate(vertical, j) + (at(i, j) + above) * dz});
      break;
    }
  return line;
}

Polyline phreaticSurface(const FieldSet& fields, double rho_light, double gravity) {
  const Grid& grid = fields.grid();
  const int vertical = grid.verticalAxis();
  const int nx = grid.cells(0), nz = grid.cells(vertical);
  const double dz = grid.spacing(vertical);
  const double z_top = grid.faceCoordinate(vertical, nz);
  const std::vector<double> gamma = gatherColumns(fields.get("gamma"));
  const std::vector<double> pressure = gatherColumns(fields.get("pressure"));
  const std::vector<double> mask = gatherColumns(fields.get("porous_mask"));
  const auto index = [&](int i, int j) {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  };
  const auto pore_pressure = [&](int i, int j) {
    return pressure[index(i, j)] - rho_light * gravity * (z_top - grid.cellCentre(vertical, j));
  };
  Polyline line;
  for (int i = 0; i < nx; ++i) {
    int top = -1;  // the medium's top cell in this column
    for (int j = nz - 1; j >= 0 && top < 0; --j)
      if (mask[index(i, j)] > 0.5) top = j;
    for (int j = top; j >= 0; --j) {
      if (mask[index(i, j)] <= 0.5 || gamma[index(i, j)] <= 0.5 || pore_pressure(i, j) <= 0.0)
        continue;
      double z = grid.faceCoordinate(vertical, top + 1);
      if (j + 1 < nz) {
        const double p0 = pore_pressure(i, j), p1 = pore_pressure(i, j + 1);
        if (p1 < p0) z = std::min(z, grid.cellCentre(vertical, j) + p0 / (p0 - p1) * dz);
      }
      line.push_back({grid.cellCentre(0, i), z});
      break;
    }
  }
  return line;
}

void writeSurfaceProfiles(const FieldSet& fields, const CaseConfig& config,
                          const std::filesystem::path& folder, double at_time, double time) {
  const auto light = config.materials.find(config.physics.light_material);
  const double rho_light = light == config.materials.end() ? 0.0 : light->second.density;
  const double gravity =
      std::abs(config.physics.gravity[static_cast<std::size_t>(fields.grid().verticalAxis())]);
  const Polyline free = freeSurface(fields);
  const Polyline phreatic = phreaticSurface(fields, rho_light, gravity);
  if (fields.grid().rank() != 0) return;
  writePolyline(folder, "free_surface", at_time, free, "free surface", time);
  writePolyline(folder, "phreatic", at_time, phreatic, "phreatic surface (p_w = 0 in the medium)",
                time);
}

}  // namespace granflow

#include "granflow/numerics/vof_advection.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "granflow/numerics/plic.hpp"

namespace granflow {
namespace {

// Below this distance from 0 or 1 a cell is treated as uniform when fluxing.
constexpr double kUniformCellTolerance = 1e-12;

// Clips `value` to [0, 1] and books the excursion.
double clipToUnitInterval(double value, VofSweepStats& stats) {
  const double excursion = value < 0.0 ? -value : (value > 1.0 ? value - 1.0 : 0.0);
  if (excursion == 0.0) return value;
  stats.max_excursion = std::max(stats.max_excursion, excursion);
  if (excursion > kVofClipTolerance) ++stats.clipped_cells;
  const double clipped = std::clamp(value, 0.0, 1.0);
  stats.clipped_volume += clipped - value;
  return clipped;
}

// Distance in storage between neighbours along `axis` (x fastest, then the second axis).
std::ptrdiff_t strideAlong(const IndexBox& storage, int axis) {
  std::ptrdiff_t stride = 1;
  for (int a = 0; a < axis; ++a) stride *= storage.size[static_cast<std::size_t>(a)];
  return stride;
}

// Heavy-phase fraction of the strip [start, start + width] (cell units, along the sweep axis)
// of the donor cell `donor` holding `g`, from its PLIC reconstruction. Only interface cells
// get here; uniform cells are handled inline by the caller.
double reconstructedStripFraction(const VofSweepParams& params, ConstFieldView gamma,
                                  const std::array<int, 3>& donor, double g, double start,
                                  double width) {
  const plic::Stencil stencil =
      plic::gatherStencil(gamma, donor[0], donor[1], donor[2], params.dimension);
  const plic::Vector3 normal = params.normal == InterfaceNormalMethod::Youngs
                                   ? plic::youngsNormal(stencil, params.dimension)
                                   : plic::mixedYoungsCentredNormal(stencil, params.dimension);
  if (normal[0] == 0.0 && normal[1] == 0.0 && normal[2] == 0.0) return g;
  const double alpha = plic::planeConstant(normal, g);
  return plic::subBoxFraction(normal, alpha, params.axis, start, width);
}

}  // namespace

void computeDilationIndicator(const IndexBox& box, ConstFieldView gamma, FieldView dilation) {
  forEach(box, [&](int i, int j, int k) { dilation(i, j, k) = gamma(i, j, k) > 0.5 ? 1.0 : 0.0; });
}

std::array<int, 3> vofSweepOrder(long long step, int dimension) {
  if (step % 2 == 0) return {0, 1, 2};
  if (dimension == 3) return {2, 1, 0};
  if (dimension == 2) return {1, 0, 2};
  return {0, 1, 2};
}

namespace {

// The sweep; kPorous: the porosity-weighted form (vof_advection.hpp). The plain form is its own
// instantiation so that it stays exactly the scheme without porosity.
template <bool kPorous>
VofSweepStats sweepLines(const VofSweepParams& params, const IndexBox& owned, ConstFieldView gamma,
                         ConstFieldView face_velocity, ConstFieldView dilation, FieldView gamma_new,
                         const VofPorosity* porosity, FieldView heavy_flux) {
  VofSweepStats stats;
  const bool write_flux = heavy_flux.data() != nullptr;
  const int axis = params.axis;
  const auto along = static_cast<std::size_t>(axis);
  const auto across1 = static_cast<std::size_t>(axis == 0 ? 1 : 0);
  const auto across2 = static_cast<std::size_t>(axis == 2 ? 1 : 2);
  const double courant_per_velocity = params.dt / params.spacing[along];
  const bool geometric = params.scheme == VofFluxScheme::Plic;
  const int cells = owned.size[along];
  // Walk lines along the sweep axis through raw strided pointers (this loop is the cost of the
  // whole VOF step), computing each face flux once: a cell's high face is the next one's low.
  const std::ptrdiff_t gamma_stride = strideAlong(gamma.storage(), axis);
  const std::ptrdiff_t velocity_stride = strideAlong(face_velocity.storage(), axis);
  const std::ptrdiff_t dilation_stride = strideAlong(dilation.storage(), axis);
  const std::ptrdiff_t out_stride = strideAlong(gamma_new.storage(), axis);
  const std::ptrdiff_t flux_stride = write_flux ? strideAlong(heavy_flux.storage(), axis) : 0;
  std::ptrdiff_t cell_n_stride = 0, face_n_stride = 0;
  if constexpr (kPorous) {
    cell_n_stride = strideAlong(porosity->cell.storage(), axis);
    face_n_stride = strideAlong(porosity->face.storage(), axis);
  }
  double boundary_inflow = 0.0;
  std::array<int, 3> first{};
  for (int t2 = owned.lo[across2]; t2 < owned.hi(static_cast<int>(across2)); ++t2) {
    for (int t1 = owned.lo[across1]; t1 < owned.hi(static_cast<int>(across1)); ++t1) {
      first[across1] = t1;
      first[across2] = t2;
      first[along] = owned.lo[along];
      const double* g = &gamma(first[0], first[1], first[2]);
      const double* u = &face_velocity(first[0], first[1], first[2]);
      const double* c_c = &dilation(first[0], first[1], first[2]);
      double* out = &gamma_new(first[0], first[1], first[2]);
      double* flux_out = write_flux ? &heavy_flux(first[0], first[1], first[2]) : nullptr;
      const double* n_cell = nullptr;
      const double* n_face = nullptr;
      if constexpr (kPorous) {
        n_cell = &porosity->cell(first[0], first[1], first[2]);
        n_face = &porosity->face(first[0], first[1], first[2]);
      }
      // Flux through face n of the line (the low face of its cell n), cell n - 1 upwind if the
      // flow goes +axis: fraction of the donor's strip of width |C| next to the face (porous:
      // the volume Courant number n_f C, the strip n_f |C| / n_donor of the donor's pores).
      auto faceFlux = [&](int n, double courant) {
        if (courant == 0.0) return 0.0;
        const int donor = courant > 0.0 ? n - 1 : n;
        const double donor_gamma = g[donor * gamma_stride];
        double volume_courant = courant, width = std::abs(courant);
        if constexpr (kPorous) {
          volume_courant = n_face[n * face_n_stride] * courant;
          width = std::min(1.0, std::abs(volume_courant) / n_cell[donor * cell_n_stride]);
        }
        if (!geometric || donor_gamma <= kUniformCellTolerance ||
            donor_gamma >= 1.0 - kUniformCellTolerance)
          return volume_courant * donor_gamma;
        std::array<int, 3> donor_cell = first;
        donor_cell[along] += donor;
        const double start = courant > 0.0 ? 1.0 - width : 0.0;
        return volume_courant *
               reconstructedStripFraction(params, gamma, donor_cell, donor_gamma, start, width);
      };
      double courant_low = courant_per_velocity * u[0];
      double flux_low = faceFlux(0, courant_low);
      if (params.low_boundary) boundary_inflow += flux_low;
      for (int n = 0; n < cells; ++n) {
        const double courant_high = courant_per_velocity * u[(n + 1) * velocity_stride];
        const double flux_high = faceFlux(n + 1, courant_high);
        if (write_flux) {
          flux_out[n * flux_stride] = flux_low;
          if (n + 1 == cells && params.high_boundary) flux_out[cells * flux_stride] = flux_high;
        }
        if constexpr (kPorous) {
          const double n_c = n_cell[n * cell_n_stride];
          const double dilation_rate = n_face[(n + 1) * face_n_stride] * courant_high -
                                       n_face[n * face_n_stride] * courant_low;
          const double updated =
              g[n * gamma_stride] +
              (-(flux_high - flux_low) + c_c[n * dilation_stride] * dilation_rate) / n_c;
          const double clipped_before = stats.clipped_volume;
          out[n * out_stride] = clipToUnitInterval(updated, stats);
          stats.clipped_volume = clipped_before + n_c * (stats.clipped_volume - clipped_before);
        } else {
          const double updated = g[n * gamma_stride] - (flux_high - flux_low) +
                                 c_c[n * dilation_stride] * (courant_high - courant_low);
          out[n * out_stride] = clipToUnitInterval(updated, stats);
        }
        courant_low = courant_high;
        flux_low = flux_high;
      }
      if (params.high_boundary) boundary_inflow -= flux_low;
    }
  }
  stats.boundary_inflow = boundary_inflow;
  return stats;
}

}  // namespace

VofSweepStats vofSweep(const VofSweepParams& params, const IndexBox& owned, ConstFieldView gamma,
                       ConstFieldView face_velocity, ConstFieldView dilation, FieldView gamma_new,
                       const VofPorosity* porosity, FieldView heavy_flux) {
  if (porosity)
    return sweepLines<true>(params, owned, gamma, face_velocity, dilation, gamma_new, porosity,
                            heavy_flux);
  return sweepLines<false>(params, owned, gamma, face_velocity, dilation, gamma_new, nullptr,
                           heavy_flux);
}

double vofCourantNumber(int dimension, const IndexBox& owned,
                        const std::array<ConstFieldView, 3>& face_velocity, double dt,
                        const std::array<double, 3>& spacing) {
  double worst = 0.0;
  forEach(owned, [&](int i, int j, int k) {
    double sum = 0.0;
    for (int axis = 0; axis < dimension; ++axis) {
      const auto a = static_cast<std::size_t>(axis);
      const ConstFieldView& u = face_velocity[a];
      const double high = u(i + (axis == 0), j + (axis == 1), k + (axis == 2));
      sum += std::max(std::abs(u(i, j, k)), std::abs(high)) * dt / spacing[a];
    }
    worst = std::max(worst, sum);
  });
  return worst;
}

VofSweepStats vofUpwindUnsplitUpdate(int dimension, double dt, const std::array<double, 3>& spacing,
                                     const IndexBox& owned, ConstFieldView gamma,
                                     const std::array<ConstFieldView, 3>& face_velocity,
                                     FieldView gamma_new) {
  VofSweepStats stats;
  forEach(owned, [&](int i, int j, int k) {
    double change = 0.0;
    for (int axis = 0; axis < dimension; ++axis) {
      const auto a = static_cast<std::size_t>(axis);
      const int di = axis == 0, dj = axis == 1, dk = axis == 2;
      const double courant_low = face_velocity[a](i, j, k) * dt / spacing[a];
      const double courant_high = face_velocity[a](i + di, j + dj, k + dk) * dt / spacing[a];
      const double flux_low =
          courant_low * (courant_low > 0.0 ? gamma(i - di, j - dj, k - dk) : gamma(i, j, k));
      const double flux_high =
          courant_high * (courant_high > 0.0 ? gamma(i, j, k) : gamma(i + di, j + dj, k + dk));
      change -= flux_high - flux_low;
    }
    gamma_new(i, j, k) = clipToUnitInterval(gamma(i, j, k) + change, stats);
  });
  return stats;
}

}  // namespace granflow

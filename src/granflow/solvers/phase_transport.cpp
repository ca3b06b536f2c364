#include "granflow/solvers/phase_transport.hpp"

#include <optional>
#include <stdexcept>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/physics/phase_properties.hpp"

namespace granflow {

PhasePair phasePairOf(const CaseConfig& config) {
  PhasePair phases;
  const auto heavy = config.materials.find(config.physics.heavy_material);
  if (heavy != config.materials.end()) {
    phases.rho_heavy = heavy->second.density;
    phases.eta_heavy = heavy->second.viscosity;
    if (!heavy->second.newtonian()) {
      phases.heavy_rheology = heavy->second.rheology;
      phases.regularisation = heavy->second.regularisation;
    }
  }
  const auto light = config.materials.find(config.physics.light_material);
  if (light != config.materials.end()) {
    phases.rho_light = light->second.density;
    phases.eta_light = light->second.viscosity;
  }
  return phases;
}

VolumeFractionTransport::VolumeFractionTransport(const Grid& grid, VofFluxScheme scheme)
    : grid_(grid), scheme_(scheme), dilation_(grid.ownedCells().count(), 0.0) {}

VofSweepStats VolumeFractionTransport::advect(FieldSet& fields, double dt, long long step,
                                              const Porosity* porosity,
                                              const std::array<Field*, 3>* heavy_flux) {
  const int dim = grid_.dimension();
  Field& gamma = fields.get("gamma");
  const IndexBox& owned = grid_.ownedCells();
  const std::array<double, 3> spacing{grid_.spacing(0), grid_.spacing(1), grid_.spacing(2)};
  {
    auto g = gamma.readOwned();
    computeDilationIndicator(owned, g.view(), FieldView(dilation_.data(), owned));
  }
  VofSweepStats stats;
  const auto order = vofSweepOrder(step, dim);
  for (int s = 0; s < dim; ++s) {
    const int axis = order[static_cast<std::size_t>(s)];
    gamma.updateGhosts();
    extrapolateBoundaryGhosts(gamma);
    VofSweepParams params{dim,     axis,    dt,
                          spacing, scheme_, InterfaceNormalMethod::MixedYoungsCentred};
    if (!grid_.periodic(axis)) {
      params.low_boundary = owned.lo[static_cast<std::size_t>(axis)] == 0;
      params.high_boundary = owned.hi(axis) == grid_.cells(axis);
    }
    auto in = gamma.readGhosted();
    auto out = gamma.writeOwned();  // in place: the sweep reads the ghosted copy
    auto face = fields.get(velocityFieldName(axis, dim)).readGhosted();
    std::optional<Field::Access<double>> flux;
    if (heavy_flux) flux.emplace((*heavy_flux)[static_cast<std::size_t>(axis)]->writeOwned());
    const FieldView flux_view = flux ? flux->view() : FieldView();
    if (porosity) {
      auto n_cell = porosity->cell->readGhosted();
      auto n_face = porosity->face[static_cast<std::size_t>(axis)]->readGhosted();
      const VofPorosity views{n_cell.view(), n_face.view()};
      stats.merge(vofSweep(params, owned, in.view(), face.view(),
                           ConstFieldView(dilation_.data(), owned), out.view(), &views, flux_view));
    } else {
      stats.merge(vofSweep(params, owned, in.view(), face.view(),
                           ConstFieldView(dilation_.data(), owned), out.view(), nullptr,
                           flux_view));
    }
  }
  gamma.updateGhosts();
  extrapolateBoundaryGhosts(gamma);
  return stats;
}

PropertyStats updatePhaseProperties(const Field& gamma, const PhasePair& phases, Field& density,
                                    Field& viscosity, const Field* strain_rate,
                                    const Field* pressure, const Field* pore_pressure) {
  auto g = gamma.readOwned();
  auto rho = density.writeOwned();
  auto eta = viscosity.writeOwned();
  PropertyStats stats;
  if (!phases.heavy_rheology) {
    forEach(gamma.owned(), [&](int i, int j, int k) {
      rho(i, j, k) = mixtureDensity(g(i, j, k), phases.rho_heavy, phases.rho_light);
      eta(i, j, k) = mixtureViscosity(g(i, j, k), phases.eta_heavy, phases.eta_light);
    });
    return stats;
  }
  if (!strain_rate || !pressure)
    throw std::invalid_argument("a non-Newtonian phase needs the strain rate and the pressure");
  auto shear = strain_rate->readOwned();
  auto p = pressure->readOwned();
  std::optional<Field::Access<const double>> p_w;
  if (pore_pressure) p_w.emplace(pore_pressure->readOwned());
  long long clipped = 0, invalid = 0;
  forEach(gamma.owned(), [&](int i, int j, int k) {
    rho(i, j, k) = mixtureDensity(g(i, j, k), phases.rho_heavy, phases.rho_light);
    const double pore = p_w ? (*p_w)(i, j, k) : 0.0;
    const RheologyResult heavy =
        effectiveViscosity(*phases.heavy_rheology, {shear(i, j, k), p(i, j, k), pore, g(i, j, k)},
                           phases.regularisation);
    clipped += heavy.pressure_clipped ? 1 : 0;
    invalid += heavy.invalid_input ? 1 : 0;
    eta(i, j, k) = mixtureViscosity(g(i, j, k), heavy.eta, phases.eta_light);
  });
  stats.pressure_clipped = gamma.grid().sum(clipped);
  stats.invalid_input = gamma.grid().sum(invalid);
  return stats;
}

}  // namespace granflow

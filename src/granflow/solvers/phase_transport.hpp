#pragma once
// What every solver that carries a volume fraction γ shares: one step of split VOF advection on
// the distributed grid (the driver of numerics/vof_advection.hpp: dilation indicator, sweeps in
// alternating order with a ghost exchange before each, zero-gradient ghosts outside the domain),
// and the phase properties from γ, computed here and nowhere else (eq 4.10):
//   ρ = γ ρ_heavy + (1 − γ) ρ_light,   η = γ η_heavy + (1 − γ) η_light   (cell centres),
// where a granular or viscoplastic heavy phase has η_heavy = η_eff(‖D‖, p) from
// physics/rheology.hpp (eqs 4.17-4.20), evaluated with the cell's strain-rate norm and the
// pressure of the previous step (negative pressure clipped to 0 and counted).

#include <array>
#include <optional>
#include <vector>

#include "granflow/grid/field.hpp"
#include "granflow/numerics/vof_advection.hpp"
#include "granflow/physics/rheology.hpp"
#include "granflow/solvers/solver.hpp"

namespace granflow {

struct PhasePair {
  double rho_heavy = 1.0, rho_light = 1.0;      // kg/m³
  double eta_heavy = 0.0, eta_light = 0.0;      // Pa s (Newtonian phases)
  std::optional<RheologyModel> heavy_rheology;  // set for a non-Newtonian heavy phase
  Regularisation regularisation;
};

struct PropertyStats {
  long long pressure_clipped = 0;  // cells whose (effective) pressure was negative
  long long invalid_input = 0;     // cells whose ‖D‖ or p was not finite (η set to η_max)
};

// The heavy and light materials of a case (physics.heavy_material / light_material); a
// material that is not set keeps the defaults above.
PhasePair phasePairOf(const CaseConfig& config);

class VolumeFractionTransport {
 public:
  VolumeFractionTransport(const Grid& grid, VofFluxScheme scheme);
  // Advances γ over dt with the face velocities in `fields` (ghosts up to date), sweep order from
  // the step index. γ's ghosts are fresh on return. Returns the sweeps' bound statistics of this
  // rank (boundary_inflow: the volume in through the domain's non-periodic sides, in cell
  // volumes). With `porosity`, the porosity-weighted form n ∂γ/∂t + ∇·(γ n u) = 0 of
  // vof_advection.hpp: cell n (ghosts fresh) and n at the faces of every axis (ghosts fresh).
  struct Porosity {
    const Field* cell = nullptr;
    std::array<const Field*, 3> face{nullptr, nullptr, nullptr};
  };
  // With `heavy_flux` (face fields of every axis), each sweep's face fluxes F (the heavy volume
  // through the face in the step, in cell volumes) are written there too (owned faces).
  VofSweepStats advect(FieldSet& fields, double dt, long long step,
                       const Porosity* porosity = nullptr,
                       const std::array<Field*, 3>* heavy_flux = nullptr);
  // Weymouth & Yue's dilation indicator c_c of the last step (owned cells, frozen at its start).
  ConstFieldView lastDilation() const {
    return ConstFieldView(dilation_.data(), grid_.ownedCells());
  }

 private:
  const Grid& grid_;
  VofFluxScheme scheme_;
  std::vector<double> dilation_;  // Weymouth & Yue's c_c, frozen at the start of a step
};

// density and viscosity (cell fields) from gamma. A non-Newtonian heavy phase needs the cell
// fields strain_rate (‖D‖) and pressure (throws std::invalid_argument without them). A saturated
// mixture also takes the pore pressure acting on its grains (χ p_w, physics/mixture_coupling.hpp;
// null: 0, dry grains). Collective.
PropertyStats updatePhaseProperties(const Field& gamma, const PhasePair& phases, Field& density,
                                    Field& viscosity, const Field* strain_rate = nullptr,
                                    const Field* pressure = nullptr,
                                    const Field* pore_pressure = nullptr);

}  // namespace granflow

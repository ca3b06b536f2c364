#include "granflow/solvers/two_phase/viscous_step.hpp"

#include <algorithm>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/numerics/viscous_stress.hpp"

namespace granflow {

ViscousStep::ViscousStep(TwoPhaseState& state, const std::string& options_prefix,
                         bool explicit_transposed_stress)
    : state_(state), explicit_transposed_stress_(explicit_transposed_stress) {
  solver_ = std::make_unique<ViscousDiffusion>(state.grid, state.boundaries.sides,
                                               options_prefix + "viscous_");
  inverse_viscosity_ = std::make_unique<Field>(state.grid, Location::cell(), "inverse_viscosity");
  // Granular η = μ p/‖D‖: edge viscosities as mean stress over mean ‖D‖ (viscous_diffusion.hpp).
  if (state.phases.heavy_rheology) solver_->setStrainRate(&state.fields.get("strain_rate"));
}

void ViscousStep::apply(double dt) {
  const Grid& grid = state_.grid;
  const int dim = grid.dimension();
  const std::array<double, 3> spacing{grid.spacing(0), grid.spacing(1), grid.spacing(2)};
  Field& eta = state_.fields.get("viscosity");
  eta.updateGhosts();
  extrapolateBoundaryGhosts(eta);
  double diffusion = 0.0;
  {
    auto eta_view = eta.readGhosted();
    for (int a = 0; a < dim; ++a) {
      auto rho = state_.face_density[static_cast<std::size_t>(a)]->readOwned();
      diffusion =
          std::max(diffusion, viscousDiffusionNumber(dim, a, spacing, state_.velocity(a).owned(),
                                                     eta_view.view(), rho.view(), dt));
    }
  }
  last_diffusion_number_ = grid.max(diffusion);
  state_.refreshVelocityGhosts();
  if (last_diffusion_number_ <= kExplicitLimit && !state_.implicit_viscosity_required) {
    applyExplicit(dt, eta);
    return;
  }
  last_iterations_ =
      solver_->solve(dt, eta, state_.faceFields(state_.face_density), state_.velocities(),
                     state_.faceFields(state_.blocked), explicit_transposed_stress_);
}

void ViscousStep::applyExplicit(double dt, Field& eta) {
  const Grid& grid = state_.grid;
  const int dim = grid.dimension();
  const std::array<double, 3> spacing{grid.spacing(0), grid.spacing(1), grid.spacing(2)};
  {
    const GhostedVelocity u(state_.fields);
    auto eta_view = eta.readGhosted();
    {
      auto inverse = inverse_viscosity_->writeGhosted();
      inverseViscosity(eta_view.view(), inverse.view());
    }
    auto inverse = inverse_viscosity_->readGhosted();
    for (int a = 0; a < dim; ++a) {
      Field& force = *state_.scratch[static_cast<std::size_t>(a)];
      auto out = force.writeOwned();
      viscousForce(dim, a, spacing, force.owned(), u.views(), eta_view.view(), inverse.view(),
                   out.view());
    }
  }
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    auto velocity = state_.velocity(a).writeOwned();
    auto force = state_.scratch[slot]->readOwned();
    auto rho = state_.face_density[slot]->readOwned();
    forEach(state_.velocity(a).owned(),
            [&](int i, int j, int k) { velocity(i, j, k) += dt * force(i, j, k) / rho(i, j, k); });
  }
  for (int a = 0; a < dim; ++a) state_.enforceWallNormalVelocity(a);
  last_iterations_ = 0;
}

}  // namespace granflow

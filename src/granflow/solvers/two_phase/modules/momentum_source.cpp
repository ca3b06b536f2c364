#include "granflow/solvers/two_phase/modules/momentum_source.hpp"

namespace granflow {

void MomentumSource::attach(StagePipeline& pipeline) {
  pipeline.add(
      "momentum", name_, [this](const StepContext& c) { apply(c.dt); }, two_phase_slot::kSources);
}

void MomentumSource::apply(double dt) {
  for (int a = 0; a < state_.grid.dimension(); ++a) {
    const Field* source = force_[static_cast<std::size_t>(a)];
    if (!source) continue;
    Field& velocity = state_.velocity(a);
    auto u = velocity.writeOwned();
    auto f = source->readOwned();
    auto rho = state_.face_density[static_cast<std::size_t>(a)]->readOwned();
    forEach(velocity.owned(),
            [&](int i, int j, int k) { u(i, j, k) += dt * f(i, j, k) / rho(i, j, k); });
    state_.enforceWallNormalVelocity(a);
  }
}

}  // namespace granflow

#pragma once
// An explicit force per unit volume f on the faces of every axis (N/m³), added to the predictor
// before the viscous step: u += Δt f / ρ_f. The coupled mixture solver gives the divergence of
// the diffusion stress, ∇·T′ (dissertation eq 6.3), through it.
//   momentum / <name> (kSources)

#include <array>
#include <string>

#include "granflow/solvers/two_phase/two_phase_module.hpp"
#include "granflow/solvers/two_phase/two_phase_state.hpp"

namespace granflow {

class MomentumSource final : public TwoPhaseModule {
 public:
  // `force`: face fields of every axis (null entries: none); they must outlive the module.
  MomentumSource(TwoPhaseState& state, std::string name, const std::array<const Field*, 3>& force)
      : state_(state), name_(std::move(name)), force_(force) {}
  void attach(StagePipeline& pipeline) override;
  void apply(double dt);

 private:
  TwoPhaseState& state_;
  std::string name_;
  std::array<const Field*, 3> force_;
};

}  // namespace granflow

#pragma once
// The viscous part of the momentum step, ∇·τ with τ of eq 4.6 split as in eq 4.14:
//   ρ_f (u** − u*)/Δt = ∇·(ηⁿ ∇u**) + ∇·(ηⁿ (∇u*)ᵀ)
// implicit (linear/viscous_diffusion.hpp: a granular η as the edges' mean stress over mean
// ‖D‖), or all explicit when the diffusion number Δt η/(ρ h²) is far below forward Euler's
// bound (≤ kExplicitLimit: water and air, no linear solve) and no wall model needs the implicit
// operator. The transposed stress is explicit and needs a solenoidal u*: a splitting whose
// predictor is not (incremental) leaves it out.

#include <memory>
#include <string>

#include "granflow/linear/viscous_diffusion.hpp"
#include "granflow/solvers/two_phase/two_phase_state.hpp"

namespace granflow {

class ViscousStep {
 public:
  ViscousStep(TwoPhaseState& state, const std::string& options_prefix,
              bool explicit_transposed_stress);
  void apply(double dt);
  // The implicit operator, for wall models that set its wall-edge viscosities.
  ViscousDiffusion& operatorSolver() { return *solver_; }
  int lastIterations() const { return last_iterations_; }
  double lastDiffusionNumber() const { return last_diffusion_number_; }
  long long multigridFallbacks() const { return solver_->multigridFallbacks(); }
  static constexpr double kExplicitLimit = 0.1;

 private:
  void applyExplicit(double dt, Field& eta);
  TwoPhaseState& state_;
  std::unique_ptr<ViscousDiffusion> solver_;
  std::unique_ptr<Field> inverse_viscosity_;  // 1/η with ghosts, for the explicit viscous force
  bool explicit_transposed_stress_;
  int last_iterations_ = 0;
  double last_diffusion_number_ = 0.0;
};

}  // namespace granflow

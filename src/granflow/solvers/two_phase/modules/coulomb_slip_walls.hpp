#pragma once
// Coulomb-slip sides (case boundaries with `friction`, physics/bed_friction.hpp): a no-slip
// wall that lets the heavy phase slide once the wall shear stress reaches μ_w σ_n, σ_n the
// effective normal stress p − χ p_w on the wall. It lives in the implicit viscous operator:
// the wall-edge viscosity is capped at μ_w σ_n / (|u_t|/(h/2)), from uⁿ and pⁿ.
//   momentum / coulomb_slip_walls (kWallCaps)   the caps, before the momentum advection
// The strain rate of the rheology sees these sides as free slip (the slip is a jump at the
// wall, not a shear of the material beside it).

#include "granflow/solvers/two_phase/splitting_step.hpp"
#include "granflow/solvers/two_phase/two_phase_module.hpp"
#include "granflow/solvers/two_phase/viscous_step.hpp"

namespace granflow {

class CoulombSlipWalls final : public TwoPhaseModule {
 public:
  CoulombSlipWalls(TwoPhaseState& state, ViscousStep& viscous, const SplittingStep& splitting);
  // Whether the case has a Coulomb-slip side.
  static bool wanted(const CaseConfig& config);
  void attach(StagePipeline& pipeline) override;
  void updateCaps(double dt);

 private:
  TwoPhaseState& state_;
  const SplittingStep& splitting_;
  // Per side, per tangential axis: the cap of the wall-edge viscosity (null elsewhere).
  std::array<FaceFields, 6> caps_;
};

}  // namespace granflow

#pragma once
// The Darcy-Forchheimer drag of a porous medium (dissertation eqs 5.3-5.6; solvers/
// porous_medium.hpp): implicit, through the projection, u ← u*/(1 + Δt a_f) and
// β_f ← β_f/(1 + Δt a_f), so that uⁿ⁺¹ = (u* − Δt/ρ_f ∇p)/(1 + Δt a_f). A coefficient model of
// the projection (it runs in every projection of the step, the predictor's included); its time
// shows as the log event projection/porous_drag.

#include "granflow/solvers/two_phase/pressure_projection.hpp"
#include "granflow/solvers/two_phase/two_phase_module.hpp"

namespace granflow {

class PorousDrag final : public TwoPhaseModule {
 public:
  PorousDrag(TwoPhaseState& state, PressureProjection& projection);
  void attach(StagePipeline&) override {}

 private:
  void apply(double dt);
  TwoPhaseState& state_;
};

}  // namespace granflow

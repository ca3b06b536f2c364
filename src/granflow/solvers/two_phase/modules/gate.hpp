#pragma once
// The gate that holds the reservoir and releases it (dissertation §4.6, eq 4.21; case `gate:`):
// a column of internal faces at x = position, blocked from the lip up, b_f the covered fraction
// of each face (the projection and the predictor scale their flux by 1 − b_f), and no-slip on
// its upstream face: the vertical velocity of the cells touching it relaxes implicitly to the
// lip's velocity through the wall shear η (v_gate − w)/(h/2), η from the heavy phase's
// rheology at that wall shear rate (without the viscosity floor).
//   properties / gate (kInternalWalls)   b_f from the lip height at tⁿ⁺¹ (physics/gate_motion)
//   momentum / gate_drag (kWallDrag)     the implicit wall drag, after the viscous step
// Δt: a moving lip crosses at most CFL cells per step while it is in the domain.

#include "granflow/solvers/two_phase/two_phase_module.hpp"
#include "granflow/solvers/two_phase/two_phase_state.hpp"

namespace granflow {

class GateModule final : public TwoPhaseModule {
 public:
  explicit GateModule(TwoPhaseState& state);
  void attach(StagePipeline& pipeline) override;
  void prepare(double time) override { update(time); }
  double stableDt(double cfl) const override;
  std::map<std::string, std::function<double()>> monitors() const override;
  // b_f of the gate's faces, the lip height and speed at `time` (eq 4.21).
  void update(double time);
  void applyDrag(double dt);

 private:
  TwoPhaseState& state_;
  const GateConfig& gate_;
  int face_ = -1;  // index of the gate's x-face
  double lip_ = 0.0, lip_velocity_ = 0.0;
};

}  // namespace granflow

#pragma once
// The shear stress of a granular heavy phase on its no-slip walls from the state at the wall
// itself (solver.granular_wall_stress: wall; physics/wall_stress.hpp): the wall-edge viscosity
// of every tangential face beside a no-slip side (not a Coulomb-slip one, which has its own
// cap) from the grains' normal stress on the wall, Coulomb's μ σ_n (eq 4.18 at the wall), with
// uⁿ, pⁿ and γ.
//   properties / granular_wall_stress (kWallViscosity)   after the cell viscosities

#include "granflow/solvers/two_phase/two_phase_module.hpp"
#include "granflow/solvers/two_phase/viscous_step.hpp"

namespace granflow {

class GranularWallStressModule final : public TwoPhaseModule {
 public:
  // Whether the case asks for it and has a side it acts on.
  static bool wanted(const TwoPhaseState& state);
  GranularWallStressModule(TwoPhaseState& state, ViscousStep& viscous);
  void attach(StagePipeline& pipeline) override;
  void update();

 private:
  static bool actsOn(const TwoPhaseState& state, int side);
  TwoPhaseState& state_;
  // Per side, per tangential axis: the wall-edge viscosity (null elsewhere).
  std::array<FaceFields, 6> wall_viscosity_;
};

}  // namespace granflow

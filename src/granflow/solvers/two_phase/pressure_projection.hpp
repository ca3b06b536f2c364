#pragma once
// The projection of the two-phase step: continuity (dissertation eq 4.1) for the −∇p of the
// momentum equation (4.5), in Wang et al.'s porous form where there is a medium (eqs 5.2a/5.4a as
// ∇·(n u) = 0, solvers/porous_medium.hpp):
//   ∇·(n_f β_f ∇p) = ∇·(n_f u*) [+ Δn/Δt for a moving medium],   uⁿ⁺¹ = u* − β_f ∇p,
// for p itself or, with an incremental splitting, for δp = pⁿ⁺¹ − pⁿ (0 beyond open sides,
// where pⁿ already holds the atmosphere's value). Models that scale u* and β_f before the solve
// (the porous drag) register as coefficient models.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "granflow/linear/pressure_poisson.hpp"
#include "granflow/solvers/two_phase/two_phase_state.hpp"

namespace granflow {

class PressureProjection {
 public:
  PressureProjection(TwoPhaseState& state, const std::string& options_prefix);
  ~PressureProjection();
  // Called with Δt after β_f is set and before the divergence of u* is taken.
  using CoefficientModel = std::function<void(double dt)>;
  void addCoefficientModel(CoefficientModel model) { models_.push_back(std::move(model)); }
  // Solves and corrects the velocity (ghosts fresh on return); returns the linear iterations.
  int solve(double dt, bool increment);

 private:
  TwoPhaseState& state_;
  std::unique_ptr<PressurePoisson> solver_;
  std::unique_ptr<Field> divergence_, pressure_increment_;
  std::vector<CoefficientModel> models_;
};

}  // namespace granflow

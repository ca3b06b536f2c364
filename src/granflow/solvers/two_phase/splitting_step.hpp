#pragma once
// The pressure splitting of the two-phase step (solver.pressure_splitting), chosen once:
//   standard     u* = uⁿ + Δt (−∇·(uu)); viscous step; + g Δt; project for pⁿ⁺¹
//   incremental  + Δt (g − ∇pⁿ/ρ_f) before the viscous step (implicit part only: the explicit
//                transposed stress would need a solenoidal u*); project for δp = pⁿ⁺¹ − pⁿ
//   projected    + g Δt and a full projection (for p) before the viscous step, which so acts on
//                a solenoidal u* that carries the weight; project for δp after it
// Weight that no pressure balances (along a slope, a heap's face) meets the wall and yield
// stresses in the same step with incremental and projected (a deposit at rest stays at rest);
// with standard it reaches them one step late (a creep of order Δt), but a fluid at rest stays
// exactly at rest (docs/case-format.md, solver).

#include <memory>

#include "granflow/solvers/two_phase/pressure_projection.hpp"

namespace granflow {

class SplittingStep {
 public:
  virtual ~SplittingStep() = default;
  // Gravity is added before the viscous step (by predict()), not after it.
  virtual bool gravityBeforeViscous() const = 0;
  // The projection after the viscous step solves for the increment δp.
  virtual bool solvesIncrement() const = 0;
  virtual bool explicitTransposedStress() const { return true; }
  // The predictor, between the momentum advection and the sources (slot kPredictor).
  virtual void predict(double /*dt*/) {}
  virtual bool hasPredictor() const { return false; }
  // Linear iterations of this step's predictor projection (projected), else 0.
  virtual int predictorIterations() const { return 0; }
  // The end of the momentum stage (slot kBodyForces): gravity if not added yet, blocked faces.
  void finish(double dt);

 protected:
  explicit SplittingStep(TwoPhaseState& state) : state_(state) {}
  TwoPhaseState& state_;
};

std::unique_ptr<SplittingStep> makeSplittingStep(TwoPhaseState& state,
                                                 PressureProjection& projection);

}  // namespace granflow

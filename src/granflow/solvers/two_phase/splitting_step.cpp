#include "granflow/solvers/two_phase/splitting_step.hpp"

#include "granflow/numerics/projection.hpp"

namespace granflow {

void SplittingStep::finish(double dt) {
  // Standard: gravity last, right before the projection that balances it, so a fluid at rest
  // stays exactly at rest. (Before the viscous step, g Δt would shear against the side walls,
  // and its non-solenoidal part would feed the explicit transposed stress, which is unstable at
  // the granular viscosity cap.)
  if (!gravityBeforeViscous()) state_.addGravity(dt);
  state_.applyBlockedFaces();
}

namespace {

class StandardSplitting final : public SplittingStep {
 public:
  explicit StandardSplitting(TwoPhaseState& state) : SplittingStep(state) {}
  bool gravityBeforeViscous() const override { return false; }
  bool solvesIncrement() const override { return false; }
};

// Δt (g − ∇pⁿ/ρ_f) in the predictor: the weight that no pressure balances meets the implicit
// viscous stresses in the same step, so a deposit below its yield stress is held exactly instead
// of receiving g Δt each step.
class IncrementalSplitting final : public SplittingStep {
 public:
  explicit IncrementalSplitting(TwoPhaseState& state) : SplittingStep(state) {}
  bool gravityBeforeViscous() const override { return true; }
  bool solvesIncrement() const override { return true; }
  bool explicitTransposedStress() const override { return false; }
  bool hasPredictor() const override { return true; }
  void predict(double dt) override {
    const int dim = state_.grid.dimension();
    for (int a = 0; a < dim; ++a) {
      const double g = state_.gravity[static_cast<std::size_t>(a)];
      auto u = state_.velocity(a).writeOwned();
      forEach(state_.velocity(a).owned(), [&](int i, int j, int k) { u(i, j, k) += dt * g; });
    }
    state_.updateProjectionCoefficients(dt);
    projectVelocity(state_.faceFields(state_.beta), state_.fields.get("pressure"),
                    state_.velocities(), state_.boundaries.sides, state_.atmosphere);
    for (int a = 0; a < dim; ++a) state_.enforceWallNormalVelocity(a);
  }
};

// g Δt, then a full projection, so that the implicit viscous step acts on a solenoidal velocity
// (the explicit transposed stress stays) that already carries the weight no pressure balances.
class ProjectedSplitting final : public SplittingStep {
 public:
  ProjectedSplitting(TwoPhaseState& state, PressureProjection& projection)
      : SplittingStep(state), projection_(projection) {}
  bool gravityBeforeViscous() const override { return true; }
  bool solvesIncrement() const override { return true; }
  bool hasPredictor() const override { return true; }
  void predict(double dt) override {
    state_.addGravity(dt);
    state_.applyBlockedFaces();
    predictor_iterations_ = projection_.solve(dt, false);
  }
  int predictorIterations() const override { return predictor_iterations_; }

 private:
  PressureProjection& projection_;
  int predictor_iterations_ = 0;
};

}  // namespace

std::unique_ptr<SplittingStep> makeSplittingStep(TwoPhaseState& state,
                                                 PressureProjection& projection) {
  switch (state.config.solver.pressure_splitting) {
    case PressureSplitting::Incremental:
      return std::make_unique<IncrementalSplitting>(state);
    case PressureSplitting::Projected:
      return std::make_unique<ProjectedSplitting>(state, projection);
    case PressureSplitting::Standard:
      break;
  }
  return std::make_unique<StandardSplitting>(state);
}

}  // namespace granflow

#include "granflow/solvers/two_phase/pressure_projection.hpp"

#include "granflow/numerics/projection.hpp"
#include "granflow/solvers/porous_medium.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {

PressureProjection::PressureProjection(TwoPhaseState& state, const std::string& options_prefix)
    : state_(state) {
  const Grid& grid = state.grid;
  divergence_ = std::make_unique<Field>(grid, Location::cell(), "divergence");
  pressure_increment_ = std::make_unique<Field>(grid, Location::cell(), "pressure_increment");
  PressureSolverSettings settings;
  settings.rtol = state.config.solver.pressure_tolerance;
  solver_ = std::make_unique<PressurePoisson>(grid, state.boundaries.sides, options_prefix + "ns_",
                                              settings);
}

PressureProjection::~PressureProjection() = default;

int PressureProjection::solve(double dt, bool increment) {
  const Grid& grid = state_.grid;
  state_.updateProjectionCoefficients(dt);
  const std::array<const Field*, 3> beta = state_.faceFields(state_.beta);
  const std::array<Field*, 3> u = state_.velocities();
  const std::array<const Field*, 3> u_read{u[0], u[1], u[2]};
  for (const CoefficientModel& model : models_) model(dt);
  state_.refreshVelocityGhosts();
  const AtmosphericPressure no_increment;
  const AtmosphericPressure& outside = increment ? no_increment : state_.atmosphere;
  if (state_.porous) {
    // Wang et al.: ∇·(n_f β ∇p) = ∇·(n_f u*), then u = u* − β ∇p (solvers/porous_medium.hpp).
    faceDivergence(grid, state_.porous->weightedFlux(u_read), *divergence_);
    if (state_.porosity_change) {
      // A moving medium: ∇·(n_f u) = −Δn/Δt, the pore fluid fills the pore volume it gains.
      auto div = divergence_->writeOwned();
      auto change = state_.porosity_change->readOwned();
      forEach(grid.ownedCells(),
              [&](int i, int j, int k) { div(i, j, k) += change(i, j, k) / dt; });
    }
    solver_->assemble(state_.porous->weightedCoefficient(beta), outside);
  } else {
    faceDivergence(grid, u_read, *divergence_);
    solver_->assemble(beta, outside);
  }
  Field& pressure = state_.fields.get("pressure");
  int iterations = 0;
  if (increment) {
    GF_PETSC(VecSet(pressure_increment_->global(), 0.0));
    iterations = solver_->solve(*divergence_, *pressure_increment_);
    projectVelocity(beta, *pressure_increment_, u, state_.boundaries.sides);  // δp = 0 outside
    GF_PETSC(VecAXPY(pressure.global(), 1.0, pressure_increment_->global()));
  } else {
    iterations = solver_->solve(*divergence_, pressure);
    projectVelocity(beta, pressure, u, state_.boundaries.sides, state_.atmosphere);
  }
  state_.refreshVelocityGhosts();
  return iterations;
}

}  // namespace granflow

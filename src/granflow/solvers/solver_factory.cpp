#include "granflow/solvers/solver_factory.hpp"

#include <stdexcept>

#include "granflow/solvers/coupled_mixture.hpp"
#include "granflow/solvers/kinematic_vof.hpp"
#include "granflow/solvers/richards.hpp"
#include "granflow/solvers/two_phase/two_phase_solver.hpp"

namespace granflow {

std::unique_ptr<Solver> makeSolver(const CaseConfig& config, FieldSet& fields) {
  switch (config.solver.type) {
    case SolverType::Advection:
      return std::make_unique<KinematicVofSolver>(config, fields);
    case SolverType::TwoPhase:
      return std::make_unique<TwoPhaseSolver>(config, fields);
    case SolverType::CoupledMixture:
      return std::make_unique<CoupledMixtureSolver>(config, fields);
    case SolverType::Richards:
      return std::make_unique<RichardsSolver>(config, fields);
  }
  throw std::invalid_argument("unknown solver type '" + toString(config.solver.type) + "'");
}

}  // namespace granflow

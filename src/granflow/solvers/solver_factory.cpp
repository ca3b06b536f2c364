#include "granflow/solvers/solver_factory.hpp"

#include <stdexcept>

#include "granflow/solvers/coupled_mixture.hpp"
#include "granflow/solvers/kinematic_vof.hpp"
#include "granflow/solvers/richards.hpp"
#include "granflow/solvers/two_phase/two_phase_solver.hpp"

namespace granflow {

std::unique_ptr<Solver> makeSolver(const CaseConfig& config, FieldSet& fields) {
  if (config.solver.type == "advection")
    return std::make_unique<KinematicVofSolver>(config, fields);
  if (config.solver.type == "two_phase") return std::make_unique<TwoPhaseSolver>(config, fields);
  if (config.solver.type == "coupled_mixture")
    return std::make_unique<CoupledMixtureSolver>(config, fields);
  if (config.solver.type == "richards") return std::make_unique<RichardsSolver>(config, fields);
  throw std::invalid_argument("unknown solver type '" + config.solver.type + "'");
}

}  // namespace granflow

#include <stdexcept>

#include "granflow/sim/simulation.hpp"
#include "granflow/solvers/kinematic_vof.hpp"

namespace granflow {

std::unique_ptr<Solver> makeSolver(const CaseConfig& config, FieldSet& fields) {
  if (config.solver.type == "advection")
    return std::make_unique<KinematicVofSolver>(config, fields);
  throw std::invalid_argument("unknown solver type '" + config.solver.type + "'");
}

}  // namespace granflow

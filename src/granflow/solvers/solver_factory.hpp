#pragma once
// The solver table: a solver by its case name (solver.type).

#include <memory>

#include "granflow/case/case_config.hpp"
#include "granflow/solvers/solver.hpp"

namespace granflow {

// Builds the solver named by config.solver.type on `fields` (throws std::invalid_argument).
std::unique_ptr<Solver> makeSolver(const CaseConfig& config, FieldSet& fields);

}  // namespace granflow

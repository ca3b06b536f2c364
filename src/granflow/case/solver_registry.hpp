#pragma once
// The solver registry (docs/case-format.md, "solver"): one entry per solver type with its name,
// the keys of its `solver` section, the top-level sections it accepts beyond the common ones,
// and the reader of its section. The parser reads `solver.type` and the section with it and
// checks the sections against it; toString(SolverType) names a type with it; solvers/
// solver_factory.cpp builds each type's solver; tests/unit/test_case_format_doc.cpp checks that
// docs/case-format.md lists the keys. A new solver is one entry here, its reader and its case
// in makeSolver.

#include <span>
#include <string>
#include <string_view>

#include "granflow/case/case_config.hpp"
#include "granflow/case/case_yaml.hpp"

namespace granflow {

struct SolverRegistration {
  std::string_view name;  // solver.type in a case file
  SolverType type;
  case_detail::Names keys;  // of the solver section, "type" included
  // Top-level sections of its own (gate, porous, richards, mixture): another solver refuses them.
  case_detail::Names sections;
  // A two-phase flow: needs a heavy and a light material, may have Coulomb-slip walls.
  bool two_phases;
  // Reads the section's keys beyond "type" (they are checked against `keys` before).
  void (*read)(const case_detail::Map& section, int dimension, SolverConfig& solver);
};

std::span<const SolverRegistration> solverRegistry();
const SolverRegistration& registrationOf(SolverType type);
// Whether solver `type` accepts the top-level section `section`.
bool acceptsSection(SolverType type, std::string_view section);
// The names of the solvers that accept `section` (or, for "two_phases", the two-phase flows),
// joined by " or ": "two_phase or coupled_mixture", for messages.
std::string solversAccepting(std::string_view section);
std::string twoPhaseSolverNames();

namespace case_detail {
// The solver section (defaults without one: advection with zero velocity).
SolverConfig parseSolver(const Value& v, int dimension);
// A flow solver needs both phases' materials; the light phase must be Newtonian, and the
// saturated-mixture models need the pore pressure of the coupled solver.
void checkSolverMaterials(const Value& solver, const CaseConfig& config);
}  // namespace case_detail

}  // namespace granflow

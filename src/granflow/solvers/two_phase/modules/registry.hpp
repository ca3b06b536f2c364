#pragma once
// The modules a case switches on, in one table (registry.cpp): a new source term or wall model
// is a file of its own and one row there.

#include <memory>
#include <vector>

#include "granflow/solvers/two_phase/two_phase_module.hpp"

namespace granflow {

struct TwoPhaseState;
class PressureProjection;
class ViscousStep;
class SplittingStep;

// The parts of a two-phase solver a module may act on.
struct TwoPhaseParts {
  TwoPhaseState& state;
  PressureProjection& projection;
  ViscousStep& viscous;
  const SplittingStep& splitting;
};

std::vector<std::unique_ptr<TwoPhaseModule>> caseModules(const TwoPhaseParts& parts);

}  // namespace granflow

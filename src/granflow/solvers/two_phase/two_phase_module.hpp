#pragma once
// A module of the two-phase solver (as Basilisk's events or OpenFOAM's fvModels): a model that
// attaches named actions to the stages of the step at the solver's positions (two_phase_slot in
// two_phase_state.hpp) and may bound Δt, prepare the initial state and offer monitors. The
// solver knows modules only through this interface: adding a source term or a wall model is a
// new file and one row in the table of modules/registry.cpp, not an edit of the solver.

#include <functional>
#include <limits>
#include <map>
#include <string>

#include "granflow/core/stage_pipeline.hpp"

namespace granflow {

class TwoPhaseModule {
 public:
  virtual ~TwoPhaseModule() = default;
  virtual void attach(StagePipeline& pipeline) = 0;
  // Before the first step (initial or restarted state at `time`), before the solver's own set-up.
  virtual void prepare(double /*time*/) {}
  // The largest Δt the module allows (Courant number `cfl`).
  virtual double stableDt(double /*cfl*/) const { return std::numeric_limits<double>::infinity(); }
  // Monitors by name (the case's output.monitors).
  virtual std::map<std::string, std::function<double()>> monitors() const { return {}; }
};

}  // namespace granflow

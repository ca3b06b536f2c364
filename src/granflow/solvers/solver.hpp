#pragma once
// What every flow solver offers the simulation driver. A solver owns its physics state (fields in
// the shared FieldSet), plugs its modules into the time-step stages, and answers Δt and monitor
// questions. The driver owns time, outputs, checkpoints and the run folder.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granflow/case/case_config.hpp"
#include "granflow/core/field_set.hpp"
#include "granflow/core/stage_pipeline.hpp"

namespace granflow {

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string type() const = 0;
  // Plugs the solver's modules into the stages of a step.
  virtual void attach(StagePipeline& pipeline) = 0;
  // Called once the state fields hold the initial (or restarted) state at `time`.
  virtual void prepare(double time) = 0;
  // The largest Δt the solver allows for Courant number `cfl` in the current state.
  virtual double stableDt(double cfl) const = 0;
  // Fields saved in checkpoints (everything needed to continue the run exactly).
  virtual std::vector<std::string> stateFields() const = 0;
  // Scalars a checkpoint carries besides the state fields so that a restart continues exactly
  // (an adaptive Δt, cumulative totals), by name; restoreCheckpointScalars gets them back from
  // a checkpoint before prepare().
  virtual std::map<std::string, double> checkpointScalars() const { return {}; }
  // Called before a field frame is written: fill output-only fields that are not state.
  virtual void prepareOutput() {}
  virtual void restoreCheckpointScalars(const std::map<std::string, double>&) {}
  // Output field names (case-file names) this solver can write.
  virtual std::vector<std::string> outputFields() const = 0;
  // Counters over the whole run for the manifest, by key (e.g. linear-solver fallbacks).
  virtual std::map<std::string, long long> runCounters() const { return {}; }
  // A solver-specific monitor value (e.g. linear iterations); nullopt if unknown.
  virtual std::optional<double> monitor(const std::string&) const { return std::nullopt; }
  // A solver whose state is not the heavy-phase fraction set from the initial regions sets its
  // initial state here and returns true.
  virtual bool setInitialState(double /*time*/) { return false; }
  // A solver with profiles of its own writes them into `run_folder`/profiles at
  // output.profile_times and returns true if they replace the interface height, false if the
  // driver should still write that.
  virtual bool writeProfile(double /*time*/, const std::filesystem::path& /*run_folder*/) {
    return false;
  }
};

}  // namespace granflow

#pragma once
// A time step is a fixed sequence of named stages (design brief §4):
//   properties -> interface_advection -> momentum -> projection -> post_step
// Modules (solvers, gate, rheology, ...) plug actions into stages; the pipeline runs them in
// stage order, then in the order they were added, each stage under its own PETSc log stage so
// that -log_view reports the cost of each.

#include <petsclog.h>

#include <functional>
#include <string>
#include <vector>

namespace granflow {

struct StepContext {
  double time = 0.0;  // at the start of the step
  double dt = 0.0;
  long long step = 0;  // index of the step being taken (the first is 1)
};

class StagePipeline {
 public:
  using Action = std::function<void(const StepContext&)>;

  StagePipeline();
  static const std::vector<std::string>& stageNames();

  // Adds `action` of module `module` to stage `stage` (one of stageNames(); else throws).
  void add(const std::string& stage, std::string module, Action action);
  void run(const StepContext& context) const;
  // "stage: module, module" lines, for the log.
  std::vector<std::string> describe() const;
  // "stage/module: seconds (share %)" lines: the wall time spent in each action so far (this
  // rank's clock), for the log at the end of a run.
  std::vector<std::string> timings() const;

 private:
  struct Entry {
    std::string module;
    Action action;
    mutable double seconds = 0.0;
  };
  std::vector<std::vector<Entry>> stages_;
  std::vector<PetscLogStage> log_stages_;
};

}  // namespace granflow

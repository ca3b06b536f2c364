#pragma once
// A time step is a fixed sequence of named stages (design brief §4):
//   properties -> interface_advection -> momentum -> projection -> post_step
// Modules (solvers, gate, rheology, ...) plug named actions into stages; the pipeline runs them in
// stage order, then by their `order` within the stage (ties: the order they were added). Each
// stage runs under its own PETSc log stage and each action under its own log event
// ("stage/module"), so that -log_view reports the cost of both; timings() gives the same per
// action for the run log.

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

  // The step's stages, in order (stageNames()); a sub-pipeline (the coupled solver's pore
  // water) may name its own, and `log_prefix` goes before its PETSc log stages and events.
  StagePipeline();
  StagePipeline(std::vector<std::string> stages, std::string log_prefix);
  static const std::vector<std::string>& stageNames();

  // Adds `action` of module `module` to stage `stage` (one of stageNames(); else throws), at
  // position `order` within the stage (a solver names its positions, e.g. two_phase_slot).
  void add(const std::string& stage, std::string module, Action action, int order = 0);
  // Adds an action that runs `child` (which must outlive this pipeline); describe() and
  // timings() list the child's actions under it.
  void addNested(const std::string& stage, std::string module, const StagePipeline& child,
                 int order = 0);
  void run(const StepContext& context) const;
  // "stage: module, module" lines, for the log.
  std::vector<std::string> describe() const;
  // "stage/module: seconds (share %)" lines: the wall time spent in each action so far (this
  // rank's clock), for the log at the end of a run.
  std::vector<std::string> timings() const;
  double totalSeconds() const;  // the wall time of all the actions so far

 private:
  struct Entry {
    std::string module;
    Action action;
    int order = 0;
    PetscLogEvent event = 0;
    const StagePipeline* child = nullptr;
    mutable double seconds = 0.0;
  };
  Entry& insert(const std::string& stage, std::string module, Action action, int order);
  void appendTimings(const std::string& parent, double total,
                     std::vector<std::string>& lines) const;
  std::vector<std::string> names_;
  std::string log_prefix_;
  std::vector<std::vector<Entry>> stages_;
  std::vector<PetscLogStage> log_stages_;
};

}  // namespace granflow

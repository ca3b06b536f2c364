#include "granflow/core/stage_pipeline.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "granflow/util/petsc_error.hpp"

namespace granflow {

const std::vector<std::string>& StagePipeline::stageNames() {
  static const std::vector<std::string> kNames{"properties", "interface_advection", "momentum",
                                               "projection", "post_step"};
  return kNames;
}

StagePipeline::StagePipeline() : StagePipeline(stageNames(), "") {}

StagePipeline::StagePipeline(std::vector<std::string> stages, std::string log_prefix)
    : names_(std::move(stages)), log_prefix_(std::move(log_prefix)), stages_(names_.size()) {
  for (const std::string& name : names_) {
    // PETSc keeps one registry per process: reuse a stage registered by an earlier pipeline.
    const std::string log_name = log_prefix_ + name;
    PetscLogStage stage = -1;
    GF_PETSC(PetscLogStageGetId(log_name.c_str(), &stage));
    if (stage < 0) GF_PETSC(PetscLogStageRegister(log_name.c_str(), &stage));
    log_stages_.push_back(stage);
  }
}

StagePipeline::Entry& StagePipeline::insert(const std::string& stage, std::string module,
                                            Action action, int order) {
  const auto it = std::find(names_.begin(), names_.end(), stage);
  if (it == names_.end()) throw std::invalid_argument("unknown time-step stage '" + stage + "'");
  const auto index = static_cast<std::size_t>(it - names_.begin());
  // One log event per stage and module; PETSc keeps one registry per process.
  static PetscClassId class_id = 0;
  if (class_id == 0) GF_PETSC(PetscClassIdRegister("granflow step", &class_id));
  const std::string event_name = log_prefix_ + stage + "/" + module;
  PetscLogEvent event = -1;
  GF_PETSC(PetscLogEventGetId(event_name.c_str(), &event));
  if (event < 0) GF_PETSC(PetscLogEventRegister(event_name.c_str(), class_id, &event));
  std::vector<Entry>& entries = stages_[index];
  const auto position =
      std::upper_bound(entries.begin(), entries.end(), order,
                       [](int value, const Entry& entry) { return value < entry.order; });
  return *entries.insert(position, {std::move(module), std::move(action), order, event});
}

void StagePipeline::add(const std::string& stage, std::string module, Action action, int order) {
  insert(stage, std::move(module), std::move(action), order);
}

void StagePipeline::addNested(const std::string& stage, std::string module,
                              const StagePipeline& child, int order) {
  insert(
      stage, std::move(module), [&child](const StepContext& c) { child.run(c); }, order)
      .child = &child;
}

void StagePipeline::run(const StepContext& context) const {
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    if (stages_[s].empty()) continue;
    GF_PETSC(PetscLogStagePush(log_stages_[s]));
    for (const Entry& entry : stages_[s]) {
      const double start = MPI_Wtime();
      GF_PETSC(PetscLogEventBegin(entry.event, 0, 0, 0, 0));
      entry.action(context);
      GF_PETSC(PetscLogEventEnd(entry.event, 0, 0, 0, 0));
      entry.seconds += MPI_Wtime() - start;
    }
    GF_PETSC(PetscLogStagePop());
  }
}

std::vector<std::string> StagePipeline::describe() const {
  std::vector<std::string> lines;
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    std::string line = names_[s] + ":";
    if (stages_[s].empty()) line += " (none)";
    for (std::size_t m = 0; m < stages_[s].size(); ++m)
      line += (m ? ", " : " ") + stages_[s][m].module;
    lines.push_back(line);
    for (const Entry& entry : stages_[s])
      if (entry.child)
        for (const std::string& child_line : entry.child->describe())
          lines.push_back("  " + entry.module + " > " + child_line);
  }
  return lines;
}

double StagePipeline::totalSeconds() const {
  double total = 0.0;
  for (const auto& stage : stages_)
    for (const Entry& entry : stage) total += entry.seconds;
  return total;
}

std::vector<std::string> StagePipeline::timings() const {
  std::vector<std::string> lines;
  appendTimings("", totalSeconds(), lines);
  return lines;
}

void StagePipeline::appendTimings(const std::string& parent, double total,
                                  std::vector<std::string>& lines) const {
  for (std::size_t s = 0; s < stages_.size(); ++s)
    for (const Entry& entry : stages_[s]) {
      const std::string name = parent + names_[s] + "/" + entry.module;
      char line[240];
      std::snprintf(line, sizeof line, "%s: %.3f s (%.1f %%)", name.c_str(), entry.seconds,
                    total > 0.0 ? 100.0 * entry.seconds / total : 0.0);
      lines.emplace_back(line);
      // A sub-pipeline's actions, as shares of the whole step.
      if (entry.child) entry.child->appendTimings(name + " > ", total, lines);
    }
}

}  // namespace granflow

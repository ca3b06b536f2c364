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

StagePipeline::StagePipeline() : stages_(stageNames().size()) {
  for (const std::string& name : stageNames()) {
    // PETSc keeps one registry per process: reuse a stage registered by an earlier pipeline.
    PetscLogStage stage = -1;
    GF_PETSC(PetscLogStageGetId(name.c_str(), &stage));
    if (stage < 0) GF_PETSC(PetscLogStageRegister(name.c_str(), &stage));
    log_stages_.push_back(stage);
  }
}

void StagePipeline::add(const std::string& stage, std::string module, Action action) {
  const auto& names = stageNames();
  const auto it = std::find(names.begin(), names.end(), stage);
  if (it == names.end()) throw std::invalid_argument("unknown time-step stage '" + stage + "'");
  stages_[static_cast<std::size_t>(it - names.begin())].push_back(
      {std::move(module), std::move(action)});
}

void StagePipeline::run(const StepContext& context) const {
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    if (stages_[s].empty()) continue;
    GF_PETSC(PetscLogStagePush(log_stages_[s]));
    for (const Entry& entry : stages_[s]) {
      const double start = MPI_Wtime();
      entry.action(context);
      entry.seconds += MPI_Wtime() - start;
    }
    GF_PETSC(PetscLogStagePop());
  }
}

std::vector<std::string> StagePipeline::describe() const {
  std::vector<std::string> lines;
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    std::string line = stageNames()[s] + ":";
    if (stages_[s].empty()) line += " (none)";
    for (std::size_t m = 0; m < stages_[s].size(); ++m)
      line += (m ? ", " : " ") + stages_[s][m].module;
    lines.push_back(line);
  }
  return lines;
}

std::vector<std::string> StagePipeline::timings() const {
  double total = 0.0;
  for (const auto& stage : stages_)
    for (const Entry& entry : stage) total += entry.seconds;
  std::vector<std::string> lines;
  for (std::size_t s = 0; s < stages_.size(); ++s)
    for (const Entry& entry : stages_[s]) {
      char line[160];
      std::snprintf(line, sizeof line, "%s/%s: %.3f s (%.1f %%)", stageNames()[s].c_str(),
                    entry.module.c_str(), entry.seconds,
                    total > 0.0 ? 100.0 * entry.seconds / total : 0.0);
      lines.emplace_back(line);
    }
  return lines;
}

}  // namespace granflow

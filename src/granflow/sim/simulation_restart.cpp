// Restarts (part of the Simulation class, sim/simulation.hpp): what a checkpoint records about
// the run it belongs to, and the checks that a restart passes before its folder is touched.
#include <sstream>

#include "granflow/case/case_digest.hpp"
#include "granflow/io/run_folder.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/sim/time_schedule.hpp"
#include "granflow/util/text.hpp"

namespace granflow {
namespace fs = std::filesystem;

namespace {

// The grid as a checkpoint label: a checkpoint of another grid must not load.
std::string describeGrid(const Grid& grid) {
  std::string text = std::to_string(grid.dimension()) + "-D, cells";
  char number[40];
  for (int a = 0; a < grid.dimension(); ++a)
    text += (a ? " x " : " ") + std::to_string(grid.cells(a));
  text += ", origin";
  for (int a = 0; a < grid.dimension(); ++a) {
    std::snprintf(number, sizeof number, " %.17g", grid.origin(a));
    text += number;
  }
  text += ", spacing";
  for (int a = 0; a < grid.dimension(); ++a) {
    std::snprintf(number, sizeof number, " %.17g", grid.spacing(a));
    text += number;
  }
  return text;
}

bool sameFolder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}
}  // namespace

std::map<std::string, std::string> Simulation::checkpointLabels() const {
  std::map<std::string, std::string> labels{{"grid", describeGrid(*grid_)},
                                            {"solver", toString(config_.solver.type)},
                                            {"run_id", run_id_},
                                            {"case_name", config_.name}};
  if (!case_text_.empty())
    labels["settings"] = encodeDigests(caseSectionDigests(case_text_, config_.source_path));
  return labels;
}

Simulation::Restart Simulation::validateRestart(const fs::path& checkpoint) {
  Restart restart;
  restart.checkpoint = checkpoint;
  std::vector<std::string> scalars;
  for (const auto& entry : solver_->checkpointScalars()) scalars.push_back(entry.first);
  restart.header = readCheckpointHeader(checkpoint, comm_, scalars);
  const CheckpointHeader& header = restart.header;
  const std::string where = checkpoint.string() + ": ";
  const auto label = [&](const std::string& key) {
    const auto found = header.labels.find(key);
    return found == header.labels.end() ? std::string() : found->second;
  };
  if (label("grid").empty() || label("run_id").empty())
    throw CheckpointError(where +
                          "the checkpoint does not say which grid and run it belongs to (an "
                          "earlier granflow wrote it), so it cannot be checked and is not loaded");
  if (label("solver") != toString(config_.solver.type))
    throw CheckpointError(where + "the checkpoint is of solver '" + label("solver") +
                          "', this case (solver.type) is '" + toString(config_.solver.type) + "'");
  if (label("grid") != describeGrid(*grid_))
    throw CheckpointError(where + "the checkpoint's grid (" + label("grid") +
                          ") is not this case's (" + describeGrid(*grid_) + ")");
  if (!case_text_.empty() && !label("settings").empty()) {
    restart.changed_sections = changedSections(decodeDigests(label("settings")),
                                               caseSectionDigests(case_text_, config_.source_path));
    std::vector<std::string> physics;
    for (const auto& section : restart.changed_sections)
      if (!sectionMayChangeAtRestart(section)) physics.push_back(section);
    if (!physics.empty() && !options_.accept_changed_settings)
      throw CheckpointError(where + "the case's " + joinedNames(physics) +
                            " settings differ from those the checkpoint was written with; "
                            "restart with the case it came from, or pass "
                            "--accept-changed-settings to continue with the new ones");
  }
  if (header.time >= config_.time.end - eps())
    throw CheckpointError(where + "the checkpoint is at t = " + formatTime(header.time) +
                          " s, not before the case's time.end = " + formatTime(config_.time.end) +
                          " s: nothing is left to run (raise time.end to continue)");

  // The folder: a restart continues its own run folder (or a copy of it, which has the same
  // run_id) or goes to a new one; it never writes into another run's folder.
  const fs::path own = checkpoint.parent_path().parent_path();
  if (options_.output_folder.empty() && fs::is_regular_file(own / "manifest.yaml")) folder_ = own;
  std::error_code ec;
  const bool occupied = fs::exists(folder_, ec) && !fs::is_empty(folder_, ec);
  restart.own_folder =
      sameFolder(folder_, own) || readManifestValue(comm_, folder_, "run_id") == label("run_id");
  if (occupied && !restart.own_folder)
    throw CheckpointError("run folder " + folder_.string() +
                          " holds another run than the checkpoint's (" + own.string() +
                          "); continue that run with --output " + own.string() +
                          " or give a new folder");

  // Last, the fields themselves: checksums and finite values.
  std::vector<Field*> state;
  for (const std::string& name : solver_->stateFields()) state.push_back(&fields_->get(name));
  readCheckpointFields(checkpoint, state);
  return restart;
}

}  // namespace granflow

#pragma once
// What every flow solver offers the simulation driver. A solver owns its physics state (fields in
// the shared FieldSet), plugs its modules into the time-step stages, and answers Δt and monitor
// questions. The driver owns time, outputs, checkpoints and the run folder.

#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granflow/case/case_config.hpp"
#include "granflow/grid/field.hpp"
#include "granflow/sim/stage_pipeline.hpp"

namespace granflow {

// Fields by name. Standard names: gamma, density, viscosity, pressure (cells) and
// velocity_x / velocity_y / velocity_z (faces normal to each axis; in 2-D velocity_x, velocity_z).
// A namespace of a set (FieldSet(parent, prefix, renamed)) holds a second flow's fields under
// the standard names, stored in the parent's set as prefix + name or under the name `renamed`
// gives (the coupled solver's pore water: gamma is the parent's water_gamma), so that the
// driver's checkpoints, rollbacks and outputs see them without copies.
class FieldSet {
 public:
  explicit FieldSet(const Grid& grid)
      : grid_(grid), fields_(std::make_shared<std::map<std::string, std::unique_ptr<Field>>>()) {}
  FieldSet(FieldSet& parent, std::string prefix, std::map<std::string, std::string> renamed)
      : grid_(parent.grid_),
        fields_(parent.fields_),
        prefix_(parent.storedName(std::move(prefix))),
        renamed_(std::move(renamed)) {}
  Field& add(const std::string& name, Location where);
  Field& get(const std::string& name);  // throws std::out_of_range naming the field
  const Field& get(const std::string& name) const;
  bool has(const std::string& name) const { return fields_->count(storedName(name)) != 0; }
  // The name `name` of this set has in the set that stores it.
  std::string storedName(const std::string& name) const;
  const Grid& grid() const { return grid_; }

 private:
  const Grid& grid_;
  std::shared_ptr<std::map<std::string, std::unique_ptr<Field>>> fields_;
  std::string prefix_;
  std::map<std::string, std::string> renamed_;
};

// Name of the face-velocity field normal to grid axis `axis`.
std::string velocityFieldName(int axis, int dimension);

// Read access to the ghosted arrays of every velocity component at once (views of unused axes
// are empty). The ghosts must be up to date.
class GhostedVelocity {
 public:
  explicit GhostedVelocity(const FieldSet& fields);
  const std::array<ConstFieldView, 3>& views() const { return views_; }
  const ConstFieldView& operator[](int axis) const {
    return views_[static_cast<std::size_t>(axis)];
  }

 private:
  std::vector<Field::Access<const double>> access_;
  std::array<ConstFieldView, 3> views_{};
};

// Collective: max over cells of sum_a max(|u_a| on the two faces) / h_a, in 1/s. The split-VOF
// bound (Weymouth & Yue) and the advective CFL are Δt <= CFL / rate. Ghosts up to date.
double courantRate(const FieldSet& fields);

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

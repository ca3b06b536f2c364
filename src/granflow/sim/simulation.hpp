#pragma once
// The simulation driver: a case, a grid, a solver and the run folder, advanced step by step.
//
// A user's program (see examples/) drives it directly:
//   Simulation sim(PETSC_COMM_WORLD, loadCase("cases/x.yaml"), options);
//   sim.initialise();                       // run folder, initial state, first outputs
//   while (!sim.finished()) { sim.step(); /* read or change sim.fields() */ }
//   sim.finish();                           // final frame, checkpoint, manifest
// and `granflow run` calls run(), which adds checkpoints on stop signals and divergence checks.
//
// A restart is validated whole before the run folder is touched: the checkpoint must be intact
// (checksums, finite values), of this grid, solver and fields, of the same physics settings
// (unless accept_changed_settings; changed time, output and solver options are allowed and
// recorded in the manifest), before the case's end time, and it may continue only its own run
// folder (or a copy of it: the same run_id in the manifest) or go to a new one. The run holds
// an advisory lock on its folder from start to end.
//
// Output schedule: frames at k·field_interval (and the end), monitors every step or every
// monitor_interval, profiles at profile_times, checkpoints at k·checkpoint_interval and the end.
// Δt is shortened to land exactly on frame, profile, checkpoint and end times.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "granflow/case/case_config.hpp"
#include "granflow/grid/grid.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/sim/driver_timers.hpp"
#include "granflow/solvers/solver.hpp"
#include "granflow/solvers/solver_factory.hpp"
#include "granflow/util/divergence_error.hpp"

namespace granflow {

class RunFolderLock;

struct RunOptions {
  std::filesystem::path output_folder;  // empty: runs/<case name>, or a restart's own folder
  bool force = false;                   // empty an existing run folder
  std::optional<std::filesystem::path> restart_from;  // checkpoint to continue from
  bool accept_changed_settings = false;  // restart with other physics than the checkpoint's
  std::filesystem::path case_file;       // copied into the run folder as case.yaml, if set
  // The case's text as it was parsed, when it is not the file's (overrides applied, or a case
  // from Python): written as case.yaml instead of case_file's text.
  std::optional<std::string> case_text;
  std::vector<std::string> overrides;  // "KEY=VALUE" as given (--set), recorded in the manifest
  bool echo_log = true;                // log lines also on standard output (rank 0)
  bool progress = true;                // progress line when standard output is a terminal
  double progress_log_interval = 10;   // else a progress record in run.log this often (s)
  std::string command_line;            // recorded in the manifest
};

enum class RunStatus { Completed, Interrupted, Diverged };

class Simulation {
 public:
  Simulation(MPI_Comm comm, CaseConfig config, RunOptions options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void initialise();
  bool finished() const;
  // Advances one step and writes the outputs that fall due. Throws DivergenceError if a state
  // field becomes NaN/Inf (the state is then rolled back to the step before).
  void step();
  // Steps to the end time; handles stop signals and divergence (writing checkpoints).
  RunStatus run();
  // Steps until `until` (at most the end time), Δt shortened to land on it exactly, calling
  // `after_step` (if set) after each step. Throws DivergenceError as step() does, and whatever
  // after_step throws; writes no final outputs.
  void advanceTo(double until, const std::function<void()>& after_step = {});
  void finish();

  double time() const { return time_; }
  long long stepCount() const { return step_; }
  double lastDt() const { return last_dt_; }
  const CaseConfig& config() const { return config_; }
  const Grid& grid() const { return *grid_; }
  FieldSet& fields() { return *fields_; }
  Solver& solver() { return *solver_; }
  const std::filesystem::path& folder() const { return folder_; }
  const std::filesystem::path& lastCheckpoint() const { return last_checkpoint_; }

  // Writes a checkpoint of the current state into checkpoints/ and returns its path.
  std::filesystem::path writeCheckpointNow();
  // Writes a VTK frame of the current state (frame number from the schedule).
  void writeFrameNow();

 private:
  double chooseDt() const;
  void writeDueOutputs();
  void recordMonitors();
  void writeProfile(double at_time);
  void writeHeightProfileOnRankZero(double at_time, const std::vector<double>& h) const;
  void setInitialState();
  // What a validated restart brings into initialise(): the checkpoint's header and the
  // settings that differ from those it was written with (sim/simulation_restart.cpp).
  struct Restart {
    std::filesystem::path checkpoint;
    CheckpointHeader header;
    std::vector<std::string> changed_sections;
    bool own_folder = false;  // continues the folder (or a copy of it) the checkpoint belongs to
  };
  Restart validateRestart(const std::filesystem::path& checkpoint);
  void resumeOutputs(const Restart& restart);
  std::map<std::string, std::string> checkpointLabels() const;
  void recordFailure(const std::string& status, const std::string& message);
  double eps() const;
  std::vector<std::string> monitorColumns() const;
  void pruneCheckpoints();
  void saveRollbackState();
  void rollback();
  std::string findNonFiniteField() const;
  int frameIndex(double at_time) const;
  bool isEventTime(double at_time, double interval) const;
  double nextEventAfter(double at_time, double interval) const;

  CaseConfig config_;
  RunOptions options_;
  MPI_Comm comm_;
  std::filesystem::path folder_;
  std::unique_ptr<Grid> grid_;
  std::unique_ptr<FieldSet> fields_;
  std::unique_ptr<Solver> solver_;
  StagePipeline pipeline_;
  struct Outputs;
  std::unique_ptr<Outputs> outputs_;
  std::vector<std::unique_ptr<Field>> rollback_;  // the state before the current step
  double time_ = 0.0;
  double last_dt_ = 0.0;
  long long step_ = 0;
  double next_monitor_time_ = 0.0;
  std::size_t next_profile_ = 0;
  double wall_start_ = 0.0;
  bool initialised_ = false;
  std::string run_id_;
  std::string case_text_;  // the case file's text ("" when the case did not come from a file)
  std::unique_ptr<RunFolderLock> lock_;
  long long inject_nan_step_ = -1;  // fault injection for tests: -granflow_inject_nan_step N
  std::filesystem::path last_checkpoint_;
  long long last_checkpoint_step_ = -1;
  std::optional<double> pause_time_;   // advanceTo's target: a step lands on it
  DriverTimers driver_times_;          // the wall time outside the stages, by name
  double construction_seconds_ = 0.0;  // the grid, fields and solver, before initialise()
};

}  // namespace granflow

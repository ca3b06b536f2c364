#include "granflow/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "granflow/case/case_digest.hpp"
#include "granflow/case/case_parser.hpp"
#include "granflow/core/diagnostics.hpp"
#include "granflow/core/regions.hpp"
#include "granflow/io/atomic_file.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/io/collective_write.hpp"
#include "granflow/io/porous_surfaces.hpp"
#include "granflow/io/profile_writer.hpp"
#include "granflow/io/run_folder.hpp"
#include "granflow/io/vtk_writer.hpp"
#include "granflow/sim/case_check.hpp"
#include "granflow/sim/progress_line.hpp"
#include "granflow/sim/time_schedule.hpp"
#include "granflow/util/petsc_error.hpp"
#include "granflow/util/petsc_options.hpp"
#include "granflow/util/stop_signals.hpp"
#include "granflow/util/text.hpp"
#include "granflow/version.hpp"

namespace granflow {
namespace fs = std::filesystem;

struct Simulation::Outputs {
  Outputs(const Grid& grid, const fs::path& folder, const std::vector<std::string>& columns,
          const RunOptions& options, double start, double end)
      : log(grid.comm(), folder / "run.log", options.echo_log),
        frames(grid, folder),
        monitors(grid.comm(), folder / "monitors.csv", columns),
        manifest(grid.comm(), folder / "manifest.yaml"),
        progress_line(
            options.progress && grid.rank() == 0, start, end,
            [this](const std::string& line) { log.record(line); }, options.progress_log_interval) {}
  RunLog log;
  VtkSeriesWriter frames;
  MonitorTable monitors;
  Manifest manifest;
  ProgressLine progress_line;
};

namespace {

// The options of the run itself (listed by -help): fault injection for the tests.
PetscErrorCode readRunOptions(MPI_Comm comm, PetscInt& inject, PetscBool& set) {
  PetscOptionsBegin(comm, nullptr, "granflow run (sim/simulation.hpp)", nullptr);
  PetscCall(PetscOptionsInt("-granflow_inject_nan_step",
                            "Test only: make the state NaN in step N (-1: never)", nullptr, inject,
                            &inject, &set));
  PetscOptionsEnd();
  return 0;
}

GridSpec gridSpecOf(const CaseConfig& config) {
  GridSpec spec;
  spec.dimension = config.grid.dimension;
  spec.origin = config.grid.origin;
  spec.extent = config.grid.extent;
  spec.cells = config.grid.cells;
  for (int a = 0; a < spec.dimension; ++a)
    spec.periodic[a] =
        config.boundaries[sideOf(a, false, spec.dimension)].kind == BoundaryKind::Periodic;
  return spec;
}

std::string petscVersionString() {
  char buffer[128];
  PetscGetVersion(buffer, sizeof buffer);
  return buffer;
}

std::string allPetscOptions() {
  char* text = nullptr;
  if (PetscOptionsGetAll(nullptr, &text) != 0 || !text) return "";
  std::string result(text);
  PetscFree(text);
  return result;
}

// Cell-centred output arrays.
CellArray cellValues(const Field& field, const std::string& name) {
  CellArray array{name, 1, {}};
  array.values.reserve(field.owned().count());
  auto values = field.readOwned();
  forEach(field.owned(), [&](int i, int j, int k) { array.values.push_back(values(i, j, k)); });
  return array;
}

CellArray cellCentredVelocity(FieldSet& fields) {
  const Grid& grid = fields.grid();
  const int dim = grid.dimension();
  for (int a = 0; a < dim; ++a) fields.get(velocityFieldName(a, dim)).updateGhosts();
  const GhostedVelocity faces(fields);
  CellArray array{"velocity", 3, {}};
  array.values.reserve(3 * grid.ownedCells().count());
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    for (int a = 0; a < 3; ++a) {
      if (a >= dim) {
        array.values.push_back(0.0);
        continue;
      }
      std::array<int, 3> up{i, j, k};
      up[a] += 1;
      array.values.push_back(0.5 * (faces[a](i, j, k) + faces[a](up[0], up[1], up[2])));
    }
  });
  return array;
}

// A cell-centred vector kept as one cell field per component (e.g. darcy_flux_x, darcy_flux_z).
CellArray cellVector(const FieldSet& fields, const std::string& name) {
  const Grid& grid = fields.grid();
  const int dim = grid.dimension();
  std::vector<Field::Access<const double>> components;
  for (int a = 0; a < dim; ++a)
    components.push_back(
        fields.get(name + (a == dim - 1 ? "_z" : (a == 0 ? "_x" : "_y"))).readOwned());
  CellArray array{name, 3, {}};
  array.values.reserve(3 * grid.ownedCells().count());
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    for (int a = 0; a < 3; ++a)
      array.values.push_back(a < dim ? components[static_cast<std::size_t>(a)](i, j, k) : 0.0);
  });
  return array;
}

// A fresh run's identity: 64 random bits from rank 0, the same on every rank.
std::string newRunId(MPI_Comm comm) {
  unsigned long long id = 0;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) {
    std::random_device device;
    id = (static_cast<unsigned long long>(device()) << 32) ^ device() ^
         static_cast<unsigned long long>(
             std::chrono::system_clock::now().time_since_epoch().count());
  }
  MPI_Bcast(&id, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  return hexDigits(id);
}

}  // namespace

Simulation::Simulation(MPI_Comm comm, CaseConfig config, RunOptions options)
    : config_(std::move(config)), options_(std::move(options)), comm_(comm) {
  const double start = MPI_Wtime();
  folder_ =
      options_.output_folder.empty() ? fs::path("runs") / config_.name : options_.output_folder;
  const CaseEstimate estimate = checkCase(comm_, config_);  // before anything is allocated
  try {
    grid_ = std::make_unique<Grid>(comm_, gridSpecOf(config_));
  } catch (const std::invalid_argument& error) {  // too many ranks for the cells
    throw CaseError(config_.source_path, config_.lineOf("grid.cells"), "grid.cells", error.what());
  } catch (const PetscFailure& failure) {  // PETSc's own words, with the key and the likely cause
    throw CaseError(
        config_.source_path, config_.lineOf("grid.cells"), "grid.cells",
        std::string(failure.code() == PETSC_ERR_MEM
                        ? "out of memory (the run needs about " + formatBytes(estimate.bytes) + ")"
                        : "PETSc cannot lay out this grid") +
            ": " + std::string(failure.what()).substr(0, 100));
  }
  fields_ = std::make_unique<FieldSet>(*grid_);
  solver_ = makeSolver(config_, *fields_);
  solver_->attach(pipeline_);
  PetscInt inject = -1;
  PetscBool set = PETSC_FALSE;
  GF_PETSC(readRunOptions(grid_->comm(), inject, set));
  if (set) inject_nan_step_ = inject;
  construction_seconds_ = MPI_Wtime() - start;
}

Simulation::~Simulation() = default;

double Simulation::eps() const {
  return timeTolerance(config_.time.end, config_.time.max_dt);
}

std::vector<std::string> Simulation::monitorColumns() const {
  return config_.output.monitors;
}

void Simulation::initialise() {
  if (initialised_) throw std::logic_error("Simulation::initialise called twice");
  wall_start_ = MPI_Wtime();
  const fs::path case_file =
      !options_.case_file.empty() ? options_.case_file : fs::path(config_.source_path);
  std::error_code ec;
  if (options_.case_text)
    case_text_ = *options_.case_text;
  else if (fs::is_regular_file(case_file, ec))
    case_text_ = readFile(case_file);
  for (const std::string& name : solver_->stateFields())
    rollback_.push_back(std::make_unique<Field>(*grid_, fields_->get(name).location(), name));

  // Everything that can refuse the run is checked before the folder is touched.
  std::optional<Restart> restart;
  if (options_.restart_from) restart = validateRestart(*options_.restart_from);
  checkRunFolder(comm_, folder_, options_.force, restart.has_value());
  lock_ = std::make_unique<RunFolderLock>(comm_, folder_);
  prepareRunFolder(comm_, folder_, options_.force && !restart);  // a restart never empties it

  collectively(comm_, [&] {
    if (grid_->rank() == 0 && options_.case_text)
      writeFileAtomically(folder_ / "case.yaml", *options_.case_text);
    else if (grid_->rank() == 0 && !options_.case_file.empty())
      writeFileAtomically(folder_ / "case.yaml", readFile(options_.case_file));
  });
  outputs_ =
      std::make_unique<Outputs>(*grid_, folder_, monitorColumns(), options_, 0.0, config_.time.end);
  run_id_ = restart && restart->own_folder ? restart->header.labels.at("run_id") : newRunId(comm_);
  Manifest& manifest = outputs_->manifest;
  manifest.set("granflow_version", std::string(kVersion));
  manifest.set("git_commit", std::string(kGitCommit));
  manifest.set("petsc_version", petscVersionString());
  manifest.set("case_name", config_.name);
  manifest.set("case_file", options_.case_file.empty() ? config_.source_path
                                                       : fs::absolute(options_.case_file).string());
  manifest.set("command_line", options_.command_line);
  if (!options_.overrides.empty()) manifest.set("overrides", options_.overrides);
  manifest.set("ranks", static_cast<long long>(grid_->ranks()));
  manifest.set("solver", toString(config_.solver.type));
  manifest.set("run_id", run_id_);
  manifest.set("petsc_options", allPetscOptions());
  manifest.set("started", isoTimestampNow());
  manifest.set("status", std::string("running"));
  manifest.write();

  std::ostringstream header;
  header << "granflow " << kVersion << " (" << kGitCommit << "), case '" << config_.name << "', "
         << grid_->totalCells() << " cells, " << grid_->ranks() << " rank(s), solver "
         << toString(config_.solver.type) << ", output " << folder_.string();
  outputs_->log.info(header.str());
  if (!lock_->staleHolder().empty())
    outputs_->log.warn("found the lock of a run that did not end cleanly (" + lock_->staleHolder() +
                       "): its last outputs may be incomplete");
  for (const std::string& line : pipeline_.describe()) outputs_->log.info("  stage " + line);

  if (restart) {
    resumeOutputs(*restart);
  } else {
    driver_times_.time("initial_state", [&] { setInitialState(); });
    driver_times_.time("initial_solver_prepare", [&] { solver_->prepare(time_); });
    next_monitor_time_ = 0.0;
    next_profile_ = 0;
    outputs_->monitors.start();
    writeDueOutputs();
  }
  // The run folder, the initial state and its checks (the first outputs are timed as outputs).
  driver_times_.add("initialise", MPI_Wtime() - wall_start_ - driver_times_.total());
  initialised_ = true;
}

void Simulation::setInitialState() {
  if (solver_->setInitialState(time_)) return;
  fillInitialFraction(fields_->get("gamma"), config_.regions, config_.physics.heavy_material);
}

void Simulation::resumeOutputs(const Restart& restart) {
  const CheckpointHeader& header = restart.header;
  time_ = header.time;
  step_ = header.step;
  last_dt_ = header.dt;
  solver_->restoreCheckpointScalars(header.extras);
  solver_->prepare(time_);
  outputs_->frames.resumeSeries(time_);
  outputs_->monitors.resume(time_);
  outputs_->progress_line.restartAt(time_);
  const double interval = config_.output.monitor_interval;
  next_monitor_time_ = interval > 0 ? nextEventAfter(time_, interval) : time_;
  next_profile_ = 0;
  while (next_profile_ < config_.output.profile_times.size() &&
         config_.output.profile_times[next_profile_] <= time_ + eps())
    ++next_profile_;
  Manifest& manifest = outputs_->manifest;
  manifest.set("restarted_from", fs::absolute(restart.checkpoint).string());
  if (!restart.own_folder) manifest.set("continues_run_id", header.labels.at("run_id"));
  if (!restart.changed_sections.empty()) {
    manifest.set("restart_changed_settings", joinedNames(restart.changed_sections));
    outputs_->log.info("settings changed since the checkpoint: " +
                       joinedNames(restart.changed_sections));
  }
  manifest.write();
  outputs_->log.info("restarted from " + restart.checkpoint.string() +
                     " at t = " + formatTime(time_) + " s, step " + std::to_string(step_));
}

bool Simulation::finished() const {
  return time_ >= config_.time.end - eps();
}

bool Simulation::isEventTime(double at_time, double interval) const {
  if (interval <= 0) return false;
  const double k = std::round(at_time / interval);
  return std::abs(at_time - k * interval) <= eps();
}

double Simulation::nextEventAfter(double at_time, double interval) const {
  return (std::floor((at_time + eps()) / interval) + 1.0) * interval;
}

int Simulation::frameIndex(double at_time) const {
  const double interval = config_.output.field_interval;
  if (interval <= 0) return at_time <= 0 ? 0 : 1;
  if (isEventTime(at_time, interval)) return static_cast<int>(std::lround(at_time / interval));
  return static_cast<int>(std::floor(at_time / interval)) + 1;
}

double Simulation::chooseDt() const {
  double dt = std::min(config_.time.max_dt, solver_->stableDt(config_.time.cfl));
  if (step_ == 0 && config_.time.initial_dt) dt = std::min(dt, *config_.time.initial_dt);
  // Land exactly on the next output event or the end.
  std::vector<double> targets{config_.time.end};
  if (config_.output.field_interval > 0)
    targets.push_back(nextEventAfter(time_, config_.output.field_interval));
  if (config_.output.checkpoint_interval > 0)
    targets.push_back(nextEventAfter(time_, config_.output.checkpoint_interval));
  if (next_profile_ < config_.output.profile_times.size())
    targets.push_back(config_.output.profile_times[next_profile_]);
  if (pause_time_ && *pause_time_ > time_ + eps()) targets.push_back(*pause_time_);
  const double target = *std::min_element(targets.begin(), targets.end());
  return stepTowards(time_, target, dt);
}

void Simulation::saveRollbackState() {
  for (auto& saved : rollback_) saved->copyFrom(fields_->get(saved->name()));
}

void Simulation::rollback() {
  for (auto& saved : rollback_) fields_->get(saved->name()).copyFrom(*saved);
  solver_->prepare(time_);
}

std::string Simulation::findNonFiniteField() const {
  for (const std::string& name : solver_->stateFields())
    if (fields_->get(name).hasNonFinite()) return name;
  return "";
}

void Simulation::step() {
  if (!initialised_) throw std::logic_error("Simulation::step before initialise");
  if (finished()) return;
  const double dt = driver_times_.time("time_step_choice", [&] { return chooseDt(); });
  if (!(time_ + dt > time_))
    throw std::runtime_error("the time step " + formatTime(dt) +
                             " s no longer advances t = " + formatTime(time_) +
                             " s in double precision: time.end = " + formatTime(config_.time.end) +
                             " s is too long for steps this short");
  driver_times_.time("rollback_copy", [&] { saveRollbackState(); });
  const StepContext context{time_, dt, step_ + 1};
  try {
    pipeline_.run(context);
  } catch (const DivergenceError&) {
    rollback();
    throw;
  } catch (const StopRequested&) {  // a stop signal seen inside the step: back to its start
    rollback();
    throw;
  }
  if (step_ + 1 == inject_nan_step_ && grid_->rank() == 0) {
    Field& poisoned = fields_->get(solver_->stateFields().front());
    auto values = poisoned.writeOwned();
    values.view().data()[0] = std::numeric_limits<double>::quiet_NaN();
  }
  const std::string bad = driver_times_.time("finite_check", [&] { return findNonFiniteField(); });
  if (!bad.empty()) {
    rollback();
    throw DivergenceError("field '" + bad + "' became NaN or infinite in step " +
                          std::to_string(step_ + 1) + " (t = " + formatTime(time_) + " s to " +
                          formatTime(time_ + dt) + " s)");
  }
  time_ += dt;
  ++step_;
  last_dt_ = dt;
  writeDueOutputs();
  outputs_->progress_line.update(time_, dt, step_);
}

void Simulation::advanceTo(double until, const std::function<void()>& after_step) {
  if (!initialised_) throw std::logic_error("Simulation::advanceTo before initialise");
  pause_time_ = until;
  try {
    while (!finished() && time_ < until - eps()) {
      step();
      if (after_step) after_step();
    }
  } catch (...) {
    pause_time_.reset();
    throw;
  }
  pause_time_.reset();
}

void Simulation::writeDueOutputs() {
  const bool at_end = finished();
  const double monitor_interval = config_.output.monitor_interval;
  if (monitor_interval <= 0 || time_ >= next_monitor_time_ - eps() || at_end) {
    driver_times_.time("monitors", [&] { recordMonitors(); });
    if (monitor_interval > 0) next_monitor_time_ = nextEventAfter(time_, monitor_interval);
  }
  while (next_profile_ < config_.output.profile_times.size() &&
         config_.output.profile_times[next_profile_] <= time_ + eps()) {
    driver_times_.time("profiles",
                       [&] { writeProfile(config_.output.profile_times[next_profile_]); });
    ++next_profile_;
  }
  if (step_ == 0 || isEventTime(time_, config_.output.field_interval) || at_end)
    driver_times_.time("frames", [&] { writeFrameNow(); });
  if (isEventTime(time_, config_.output.checkpoint_interval) && step_ > 0 && !at_end)
    driver_times_.time("checkpoints", [&] { writeCheckpointNow(); });
}

void Simulation::recordMonitors() {
  // The gamma monitors exist only for solvers with a gamma field (the parser checks).
  Field& gamma = fields_->get(fields_->has("gamma") ? "gamma" : solver_->stateFields().front());
  std::vector<double> values;
  bool ghosts_fresh = false;
  for (const std::string& name : config_.output.monitors) {
    if (name == "volume") {
      values.push_back(fields_->has("porous_mask") ? poreVolume(*fields_) : heavyVolume(gamma));
    } else if (name == "light_volume") {
      values.push_back(fields_->has("porous_mask")
                           ? poreVolume(*fields_, true)
                           : grid_->cellVolume() * static_cast<double>(grid_->totalCells()) -
                                 heavyVolume(gamma));
    } else if (name == "gamma_min") {
      values.push_back(fieldMin(gamma));
    } else if (name == "gamma_max") {
      values.push_back(fieldMax(gamma));
    } else if (name == "kinetic_energy") {
      for (int a = 0; a < grid_->dimension(); ++a)
        fields_->get(velocityFieldName(a, grid_->dimension())).updateGhosts();
      values.push_back(kineticEnergy(*fields_));
    } else if (name == "front") {
      if (!ghosts_fresh) gamma.updateGhosts();
      ghosts_fresh = true;
      values.push_back(frontPosition(gamma));
    } else if (name == "residual_height") {
      values.push_back(residualHeight(gamma));
    } else {
      values.push_back(solver_->monitor(name).value_or(0.0));
    }
  }
  outputs_->monitors.add(time_, last_dt_, step_, values);
}

void Simulation::writeProfile(double at_time) {
  if (solver_->writeProfile(at_time, folder_)) return;
  if (fields_->has("porous_mask")) writeSurfaceProfiles(*fields_, config_, folder_, at_time, time_);
  const std::vector<double> h = interfaceHeightProfile(fields_->get("gamma"));
  collectively(comm_, [&] { writeHeightProfileOnRankZero(at_time, h); });
}

void Simulation::writeHeightProfileOnRankZero(double at_time, const std::vector<double>& h) const {
  if (grid_->rank() != 0) return;
  ProfileColumn x{"x", {}};
  for (int i = 0; i < grid_->cells(0); ++i) x.values.push_back(grid_->cellCentre(0, i));
  writeProfileCsv(profilePath(folder_, "profile", at_time),
                  "interface height h(x) = z0 + sum(gamma dz) at t = " + formatTime(time_) + " s",
                  {x, {"h", h}});
}

void Simulation::writeFrameNow() {
  solver_->prepareOutput();
  std::vector<CellArray> arrays;
  for (const std::string& name : config_.output.fields) {
    if (name == "velocity")
      arrays.push_back(cellCentredVelocity(*fields_));
    else if (!fields_->has(name))  // a vector stored as cell fields name_x, (name_y,) name_z
      arrays.push_back(cellVector(*fields_, name));
    else
      arrays.push_back(cellValues(fields_->get(name), name));  // case names = field names
  }
  outputs_->frames.writeFrame(frameIndex(time_), time_, arrays);
}

fs::path Simulation::writeCheckpointNow() {
  char name[48];
  std::snprintf(name, sizeof name, "step_%08lld.h5", step_);
  const fs::path path = folder_ / "checkpoints" / name;
  std::vector<const Field*> state;
  for (const std::string& field : solver_->stateFields()) state.push_back(&fields_->get(field));
  writeCheckpoint(
      path,
      CheckpointHeader{time_, step_, last_dt_, solver_->checkpointScalars(), checkpointLabels()},
      state);
  last_checkpoint_ = path;
  last_checkpoint_step_ = step_;
  outputs_->log.info("checkpoint " + path.string() + " (t = " + formatTime(time_) + " s)");
  outputs_->manifest.set("last_checkpoint", path.string());
  outputs_->manifest.write();
  pruneCheckpoints();
  return path;
}

void Simulation::pruneCheckpoints() {
  collectively(comm_, [&] {
    if (grid_->rank() != 0) return;
    std::vector<fs::path> existing;
    for (const auto& entry : fs::directory_iterator(folder_ / "checkpoints"))
      if (entry.path().extension() == ".h5" &&
          entry.path().filename().string().rfind("step_", 0) == 0)
        existing.push_back(entry.path());
    std::sort(existing.begin(), existing.end());
    const std::size_t keep = static_cast<std::size_t>(config_.output.checkpoint_keep);
    for (std::size_t i = 0; i + keep < existing.size(); ++i) fs::remove(existing[i]);
  });
}

void Simulation::recordFailure(const std::string& status, const std::string& message) {
  outputs_->manifest.set("status", status);
  outputs_->manifest.set("error", message);
  outputs_->manifest.set("steps", step_);
  outputs_->manifest.set("simulated_time_s", time_);
  outputs_->manifest.set("wall_time_s", MPI_Wtime() - wall_start_);
  outputs_->manifest.set("finished", isoTimestampNow());
  try {
    outputs_->manifest.writeOnRankZero();  // the other ranks may not be here (a local failure)
  } catch (const std::exception& error) {  // a full disk: the log line may still get through
    outputs_->log.error(std::string("cannot record the failure in the manifest: ") + error.what());
  }
}

RunStatus Simulation::run() {
  installStopSignalHandlers();
  try {
    if (!initialised_) initialise();
    try {
      while (!finished()) {
        if (stopRequested(comm_)) throw StopRequested();
        step();
      }
    } catch (const StopRequested&) {
      // A stop inside a step (sub-steps, nonlinear loops) has rolled the state back already.
      const int signal_number = agreedStopSignal();
      outputs_->progress_line.finish();
      outputs_->log.warn("stopped by signal " + std::to_string(signal_number) + " (" +
                         signalName(signal_number) + ") at t = " + formatTime(time_) + " s, step " +
                         std::to_string(step_));
      if (last_checkpoint_step_ != step_) writeCheckpointNow();  // else it is on disk already
      outputs_->manifest.set("status", std::string("interrupted"));
      outputs_->manifest.set("stop_signal", static_cast<long long>(signal_number));
      outputs_->manifest.set("steps", step_);
      outputs_->manifest.set("simulated_time_s", time_);
      outputs_->manifest.set("wall_time_s", MPI_Wtime() - wall_start_);
      outputs_->manifest.write();
      return RunStatus::Interrupted;
    } catch (const DivergenceError& error) {
      outputs_->progress_line.finish();
      outputs_->log.warn(std::string("run diverged: ") + error.what());
      const fs::path good = writeCheckpointNow();
      outputs_->log.warn("last good state (t = " + formatTime(time_) + " s, step " +
                         std::to_string(step_) + ") kept in " + good.string());
      recordFailure("diverged", error.what());
      return RunStatus::Diverged;
    }
    finish();
  } catch (const std::exception& error) {
    // Any other failure (a full disk, a solver error): said in the log and the manifest, and
    // the last good checkpoint, if any, is named there. Before the outputs exist (a refused
    // case or restart) nothing has been written and nothing is recorded.
    if (!outputs_) throw;
    outputs_->progress_line.finish();
    outputs_->log.error(error.what());
    if (!last_checkpoint_.empty())
      outputs_->log.error("the last good checkpoint is " + last_checkpoint_.string());
    recordFailure("failed", error.what());
    throw;
  }
  return RunStatus::Completed;
}

void Simulation::finish() {
  if (!initialised_) throw std::logic_error("Simulation::finish before initialise");
  outputs_->progress_line.finish();
  driver_times_.time("checkpoints", [&] { writeCheckpointNow(); });
  const double wall = MPI_Wtime() - wall_start_;
  Manifest& manifest = outputs_->manifest;
  manifest.set("status", std::string(finished() ? "completed" : "stopped"));
  manifest.set("steps", step_);
  manifest.set("simulated_time_s", time_);
  manifest.set("wall_time_s", wall);
  manifest.set("finished", isoTimestampNow());
  for (const auto& [key, count] : solver_->runCounters()) {
    manifest.set(key, count);
    if (count > 0) outputs_->log.info(key + ": " + std::to_string(count));
  }
  manifest.write();
  char summary[160];
  std::snprintf(
      summary, sizeof summary, "finished: t = %.6g s in %lld steps, %.3f s wall, %.3g cell-steps/s",
      time_, step_, wall,
      wall > 0 ? static_cast<double>(grid_->totalCells()) * static_cast<double>(step_) / wall
               : 0.0);
  outputs_->log.info(summary);
  for (const std::string& line : pipeline_.timings()) outputs_->log.info("  time in " + line);
  for (const std::string& line : driver_times_.lines(wall)) outputs_->log.info("  time in " + line);
  const double stages = pipeline_.totalSeconds(), driver = driver_times_.total();
  char split[240];
  std::snprintf(split, sizeof split,
                "  time in the stages %.3f s, the driver %.3f s, neither %.3f s (of %.3f s wall; "
                "the grid and solver set-up before it took %.3f s)",
                stages, driver, wall - stages - driver, wall, construction_seconds_);
  outputs_->log.info(split);
}

}  // namespace granflow

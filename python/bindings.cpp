// The compiled part of the Python package: the module `_granflow`, a thin layer over libgranflow
// (the Python API and its documentation are in python/granflow/ and docs/python.md).
//
// - check_case / apply_override: the case parser and --set's text edit, so that Python's Case
//   refuses what the command line refuses, with the same message.
// - Simulation: granflow::Simulation in this process. Its fields come back as NumPy copies of this
//   rank's block, indexed [i, j] (2-D) or [i, j, k] (3-D) = (x, y, z), in the layout of the
//   field's location (cells, or the faces normal to one axis); gather=True assembles the whole
//   field on rank 0.
//
// PETSc is initialised when the module is imported (unless the program, e.g. petsc4py, has done
// it) and finalised at exit. Under `mpirun -np N python3 script.py` every rank runs the script and
// the simulation is distributed as with the command line.

#include <petscsys.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "granflow/case/case_overrides.hpp"
#include "granflow/case/case_parser.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/input_error.hpp"
#include "granflow/util/petsc_error.hpp"
#include "granflow/util/stop_signals.hpp"
#include "granflow/version.hpp"

namespace py = pybind11;

namespace {

bool petsc_started_here = false;

class PySimulation;
// The simulations alive in this process: at exit they are closed before PETSc is finalised, as
// their vectors must be destroyed first.
std::set<PySimulation*>& liveSimulations() {
  static std::set<PySimulation*> live;
  return live;
}
void closeLiveSimulations();

void startPetsc() {
  PetscBool initialised = PETSC_FALSE;
  PetscInitialized(&initialised);
  if (initialised) return;
  if (PetscInitializeNoArguments() != 0) throw std::runtime_error("PETSc failed to initialise");
  petsc_started_here = true;
  granflow::usePetscExceptions();
}

void stopPetsc() {
  closeLiveSimulations();
  PetscBool finalised = PETSC_FALSE;
  PetscFinalized(&finalised);
  if (petsc_started_here && !finalised) PetscFinalize();
}

// The case error's parts, or None: Python's Case raises its own CaseError from them.
py::object caseErrorParts(const granflow::CaseError& error) {
  return py::make_tuple(std::string(error.what()), error.file(), error.line(), error.key(),
                        error.problem());
}

py::object checkCase(const std::string& text, const std::string& source) {
  try {
    granflow::parseCase(text, source);
  } catch (const granflow::CaseError& error) {
    return caseErrorParts(error);
  }
  return py::none();
}

// Returns (edited text, None) or (None, error parts).
py::tuple applyOverride(const std::string& text, const std::string& key, const std::string& value,
                        const std::string& source) {
  try {
    return py::make_tuple(granflow::applyOverride(text, {key, value}, source), py::none());
  } catch (const granflow::CaseError& error) {
    return py::make_tuple(py::none(), caseErrorParts(error));
  }
}

std::string locationName(granflow::Location where) {
  if (!where.face) return "cell";
  return std::string("face_") + "xyz"[where.axis];
}

// Saves the handlers of the stop signals and puts them back: Simulation::run installs its own,
// and Python's (Ctrl-C as KeyboardInterrupt) must come back after it.
class SavedSignalHandlers {
 public:
  SavedSignalHandlers() {
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], nullptr, &saved_[i]);
  }
  ~SavedSignalHandlers() {
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &saved_[i], nullptr);
  }
  SavedSignalHandlers(const SavedSignalHandlers&) = delete;
  SavedSignalHandlers& operator=(const SavedSignalHandlers&) = delete;

 private:
  static constexpr std::array<int, 5> kSignals{SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGUSR2};
  std::array<struct sigaction, 5> saved_{};
};

class PySimulation {
 public:
  PySimulation(const std::string& text, const std::string& source, const std::string& output,
               bool force, bool echo_log, const std::vector<std::string>& overrides) {
    startPetsc();
    granflow::RunOptions options;
    options.output_folder = output;
    options.force = force;
    options.echo_log = echo_log;
    options.progress = false;
    options.case_text = text;
    options.overrides = overrides;
    options.command_line = "python: granflow.Simulation(" + source + ")";
    sim_ = std::make_unique<granflow::Simulation>(PETSC_COMM_WORLD,
                                                  granflow::parseCase(text, source), options);
    sim_->initialise();
    liveSimulations().insert(this);
  }
  ~PySimulation() { liveSimulations().erase(this); }
  PySimulation(const PySimulation&) = delete;
  PySimulation& operator=(const PySimulation&) = delete;

  // Frees the simulation (its PETSc objects, its folder's lock) without final outputs.
  void release() {
    sim_.reset();
    finished_ = true;
  }

  void step() {
    checkOpen();
    live().step();
  }

  // To `until` (a step lands on it), or to the end with the command line's handling of stop
  // signals and divergence, and the final outputs. Returns "completed", "paused", "interrupted"
  // or "diverged".
  std::string run(std::optional<double> until) {
    checkOpen();
    if (until && *until < live().config().time.end) {
      live().advanceTo(*until, [] {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      });
      return "paused";
    }
    granflow::RunStatus status;
    {
      SavedSignalHandlers python_handlers;
      status = live().run();
    }
    finished_ = true;
    switch (status) {
      case granflow::RunStatus::Completed:
        return "completed";
      case granflow::RunStatus::Interrupted:
        granflow::clearStopSignal();
        return "interrupted";
      case granflow::RunStatus::Diverged:
        return "diverged";
    }
    return "failed";
  }

  void finish() {
    if (finished_) return;
    live().finish();
    finished_ = true;
  }

  py::array_t<double> field(const std::string& name, bool gather) const {
    const granflow::Field& field = live().fields().get(name);
    const granflow::Grid& grid = live().grid();
    const int dim = grid.dimension();
    const granflow::IndexBox& box = field.owned();
    std::vector<double> block(box.count());
    {
      auto values = field.readOwned();
      std::size_t n = 0;
      granflow::forEach(box, [&](int i, int j, int k) { block[n++] = values(i, j, k); });
    }
    if (!gather) return toArray(block, box.size, dim);
    // Every rank sends its box and values to rank 0, which places them.
    const int ranks = grid.ranks();
    std::array<int, 6> mine{box.lo[0], box.lo[1], box.lo[2], box.size[0], box.size[1], box.size[2]};
    std::vector<int> boxes(static_cast<std::size_t>(6 * ranks));
    MPI_Gather(mine.data(), 6, MPI_INT, boxes.data(), 6, MPI_INT, 0, grid.comm());
    std::vector<int> counts(static_cast<std::size_t>(ranks)), offsets(counts.size());
    int total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      counts[r] = boxes[6 * r + 3] * boxes[6 * r + 4] * boxes[6 * r + 5];
      offsets[r] = total;
      total += counts[r];
    }
    std::vector<double> all(grid.rank() == 0 ? static_cast<std::size_t>(total) : 0);
    MPI_Gatherv(block.data(), static_cast<int>(block.size()), MPI_DOUBLE, all.data(), counts.data(),
                offsets.data(), MPI_DOUBLE, 0, grid.comm());
    if (grid.rank() != 0) return py::array_t<double>();
    const std::array<int, 3> global{grid.points(field.location(), 0),
                                    grid.points(field.location(), 1),
                                    grid.points(field.location(), 2)};
    std::vector<double> whole(static_cast<std::size_t>(global[0]) * global[1] * global[2]);
    for (std::size_t r = 0; r < counts.size(); ++r) {
      const int* b = &boxes[6 * r];
      std::size_t n = static_cast<std::size_t>(offsets[r]);
      for (int k = b[2]; k < b[2] + b[5]; ++k)
        for (int j = b[1]; j < b[1] + b[4]; ++j)
          for (int i = b[0]; i < b[0] + b[3]; ++i)
            whole[(static_cast<std::size_t>(k) * global[1] + j) * global[0] + i] = all[n++];
    }
    return toArray(whole, global, dim);
  }

  // Writes this rank's block from an array of its block's shape, or of the whole field's (then
  // each rank takes its part). Ghost copies are refreshed, so the next step sees the values.
  void setField(const std::string& name, py::array_t<double, py::array::forcecast> values) {
    checkOpen();
    granflow::Field& field = live().fields().get(name);
    const granflow::Grid& grid = live().grid();
    const int dim = grid.dimension();
    const granflow::IndexBox& box = field.owned();
    if (values.ndim() != dim)
      throw py::value_error("set_field('" + name + "'): a " + std::to_string(dim) +
                            "-D array is needed, got " + std::to_string(values.ndim()) + "-D");
    const std::array<int, 3> global{grid.points(field.location(), 0),
                                    grid.points(field.location(), 1),
                                    grid.points(field.location(), 2)};
    bool is_block = true, is_whole = true;
    for (int a = 0; a < dim; ++a) {
      is_block = is_block && values.shape(a) == box.size[static_cast<std::size_t>(a)];
      is_whole = is_whole && values.shape(a) == global[static_cast<std::size_t>(a)];
    }
    if (!is_block && !is_whole)
      throw py::value_error("set_field('" + name + "'): the array's shape " + shapeText(values) +
                            " is neither this rank's block " + boxText(box.size, dim) +
                            " nor the whole field " + boxText(global, dim));
    const auto in = values.unchecked();
    const std::array<int, 3> origin = is_block ? box.lo : std::array<int, 3>{0, 0, 0};
    auto out = field.writeOwned();
    granflow::forEach(box, [&](int i, int j, int k) {
      const py::ssize_t a = i - origin[0], b = j - origin[1], c = k - origin[2];
      const double* p =
          static_cast<const double*>(in.data(0, 0)) +
          (a * values.strides(0) + b * values.strides(1) + (dim == 3 ? c * values.strides(2) : 0)) /
              static_cast<py::ssize_t>(sizeof(double));
      out(i, j, k) = *p;
    });
    field.updateGhosts();
  }

  py::dict fieldLayouts() const {
    py::dict layouts;
    for (const std::string& name : live().fields().storedNames())
      layouts[py::str(name)] = locationName(live().fields().get(name).location());
    return layouts;
  }

  py::dict grid() const {
    const granflow::Grid& grid = live().grid();
    py::dict info;
    const int dim = grid.dimension();
    std::vector<int> cells;
    std::vector<double> origin, spacing, extent;
    for (int a = 0; a < dim; ++a) {
      cells.push_back(grid.cells(a));
      origin.push_back(grid.origin(a));
      spacing.push_back(grid.spacing(a));
      extent.push_back(live().config().grid.extent[static_cast<std::size_t>(a)]);
    }
    info["dimension"] = dim;
    info["cells"] = cells;
    info["origin"] = origin;
    info["spacing"] = spacing;
    info["extent"] = extent;
    info["rank"] = grid.rank();
    info["ranks"] = grid.ranks();
    const granflow::IndexBox& box = grid.ownedCells();
    info["owned_cells_lo"] = std::vector<int>(box.lo.begin(), box.lo.begin() + dim);
    info["owned_cells_size"] = std::vector<int>(box.size.begin(), box.size.begin() + dim);
    return info;
  }

  double time() const { return live().time(); }
  long long steps() const { return live().stepCount(); }
  double lastDt() const { return live().lastDt(); }
  double endTime() const { return live().config().time.end; }
  bool finished() const { return live().finished(); }
  bool closed() const { return finished_; }
  std::string folder() const { return live().folder().string(); }
  std::string writeCheckpoint() { return live().writeCheckpointNow().string(); }
  void writeFrame() { live().writeFrameNow(); }

 private:
  granflow::Simulation& live() const {
    if (!sim_) throw std::logic_error("the simulation was closed (at exit)");
    return *sim_;
  }
  void checkOpen() const {
    live();
    if (finished_) throw std::logic_error("the simulation has finished (its outputs are final)");
  }
  static std::string boxText(const std::array<int, 3>& size, int dim) {
    std::string text = "(";
    for (int a = 0; a < dim; ++a) text += (a ? ", " : "") + std::to_string(size[a]);
    return text + ")";
  }
  static std::string shapeText(const py::array& a) {
    std::string text = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
    return text + ")";
  }
  // An array indexed [i, j(, k)] from values stored with i fastest.
  static py::array_t<double> toArray(const std::vector<double>& values,
                                     const std::array<int, 3>& size, int dim) {
    std::vector<py::ssize_t> shape, strides;
    const auto d = static_cast<py::ssize_t>(sizeof(double));
    shape.push_back(size[0]);
    shape.push_back(size[1]);
    strides.push_back(d);
    strides.push_back(d * size[0]);
    if (dim == 3) {
      shape.push_back(size[2]);
      strides.push_back(d * size[0] * size[1]);
    }
    py::array_t<double> strided(shape, strides, values.data());
    return py::array_t<double, py::array::c_style>(strided);  // a C-ordered copy
  }

  std::unique_ptr<granflow::Simulation> sim_;
  bool finished_ = false;
};

void closeLiveSimulations() {
  const std::set<PySimulation*> live = liveSimulations();
  for (PySimulation* sim : live) sim->release();
}

}  // namespace

PYBIND11_MODULE(_granflow, m) {
  m.doc() = "granflow's compiled core; use the granflow package";
  startPetsc();
  py::module_::import("atexit").attr("register")(py::cpp_function([] { stopPetsc(); }));
  m.attr("version") = std::string(granflow::kVersion);
  m.attr("git_commit") = std::string(granflow::kGitCommit);
  m.attr("cli_executable") = std::string(GRANFLOW_CLI_EXECUTABLE);
  m.def("check_case", &checkCase, py::arg("text"), py::arg("source"));
  m.def("apply_override", &applyOverride, py::arg("text"), py::arg("key"), py::arg("value"),
        py::arg("source"));
  m.def("insert_petsc_options", [](const std::string& options) {
    GF_PETSC(PetscOptionsInsertString(nullptr, options.c_str()));
  });

  static py::exception<granflow::DivergenceError> diverged(m, "DivergenceError",
                                                           PyExc_RuntimeError);
  static py::exception<granflow::InputError> input(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const granflow::CaseError& e) {
      PyErr_SetObject(PyExc_ValueError, caseErrorParts(e).ptr());
    } catch (const granflow::DivergenceError& e) {
      diverged(e.what());
    } catch (const granflow::InputError& e) {
      input(e.what());
    }
  });

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<const std::string&, const std::string&, const std::string&, bool, bool,
                    const std::vector<std::string>&>(),
           py::arg("text"), py::arg("source"), py::arg("output"), py::arg("force"),
           py::arg("echo_log"), py::arg("overrides"))
      .def("step", &PySimulation::step)
      .def("run", &PySimulation::run, py::arg("until") = py::none())
      .def("finish", &PySimulation::finish)
      .def("field", &PySimulation::field, py::arg("name"), py::arg("gather") = false)
      .def("set_field", &PySimulation::setField, py::arg("name"), py::arg("values"))
      .def("field_layouts", &PySimulation::fieldLayouts)
      .def("grid", &PySimulation::grid)
      .def("write_checkpoint", &PySimulation::writeCheckpoint)
      .def("write_frame", &PySimulation::writeFrame)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("steps", &PySimulation::steps)
      .def_property_readonly("last_dt", &PySimulation::lastDt)
      .def_property_readonly("end_time", &PySimulation::endTime)
      .def_property_readonly("finished", &PySimulation::finished)
      .def_property_readonly("closed", &PySimulation::closed)
      .def_property_readonly("folder", &PySimulation::folder);
}

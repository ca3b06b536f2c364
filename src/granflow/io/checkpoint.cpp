#include "granflow/io/checkpoint.hpp"

#include <petscviewerhdf5.h>

#include <stdexcept>

#include "granflow/io/atomic_file.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

constexpr const char* kHeaderGroup = "/granflow";

// A viewer closed on scope exit, also when an exception unwinds.
class ViewerGuard {
 public:
  ViewerGuard(MPI_Comm comm, const std::string& path, PetscFileMode mode) {
    GF_PETSC(PetscViewerHDF5Open(comm, path.c_str(), mode, &viewer_));
  }
  ~ViewerGuard() {
    if (viewer_) PetscViewerDestroy(&viewer_);
  }
  ViewerGuard(const ViewerGuard&) = delete;
  ViewerGuard& operator=(const ViewerGuard&) = delete;
  PetscViewer get() const { return viewer_; }

 private:
  PetscViewer viewer_ = nullptr;
};

}  // namespace

void writeCheckpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                     const std::vector<const Field*>& fields) {
  if (fields.empty()) throw std::logic_error("a checkpoint needs at least one field");
  const Grid& grid = fields.front()->grid();
  const auto temporary = temporaryPathFor(path);
  if (grid.rank() == 0 && path.has_parent_path())
    std::filesystem::create_directories(path.parent_path());
  MPI_Barrier(grid.comm());
  {
    ViewerGuard viewer(grid.comm(), temporary.string(), FILE_MODE_WRITE);
    for (const Field* field : fields) GF_PETSC(VecView(field->global(), viewer.get()));
    GF_PETSC(PetscViewerHDF5PushGroup(viewer.get(), kHeaderGroup));
    const double time = header.time, dt = header.dt;
    const PetscInt step = static_cast<PetscInt>(header.step);
    const PetscInt ranks = grid.ranks();
    GF_PETSC(
        PetscViewerHDF5WriteAttribute(viewer.get(), kHeaderGroup, "time", PETSC_DOUBLE, &time));
    GF_PETSC(PetscViewerHDF5WriteAttribute(viewer.get(), kHeaderGroup, "dt", PETSC_DOUBLE, &dt));
    GF_PETSC(PetscViewerHDF5WriteAttribute(viewer.get(), kHeaderGroup, "step", PETSC_INT, &step));
    GF_PETSC(PetscViewerHDF5WriteAttribute(viewer.get(), kHeaderGroup, "ranks", PETSC_INT, &ranks));
    for (const auto& [name, value] : header.extras)
      GF_PETSC(PetscViewerHDF5WriteAttribute(viewer.get(), kHeaderGroup, ("extra_" + name).c_str(),
                                             PETSC_DOUBLE, &value));
    GF_PETSC(PetscViewerHDF5PopGroup(viewer.get()));
  }
  MPI_Barrier(grid.comm());
  if (grid.rank() == 0) commitTemporaryFile(temporary, path);
  MPI_Barrier(grid.comm());
}

CheckpointHeader readCheckpoint(const std::filesystem::path& path,
                                const std::vector<Field*>& fields,
                                const std::vector<std::string>& extra_names) {
  if (fields.empty()) throw std::logic_error("a checkpoint needs at least one field");
  const Grid& grid = fields.front()->grid();
  int exists = std::filesystem::is_regular_file(path) ? 1 : 0;
  MPI_Bcast(&exists, 1, MPI_INT, 0, grid.comm());
  if (!exists) throw std::runtime_error(path.string() + ": checkpoint file not found");
  CheckpointHeader header;
  try {
    ViewerGuard viewer(grid.comm(), path.string(), FILE_MODE_READ);
    for (Field* field : fields) {
      PetscBool has = PETSC_FALSE;
      GF_PETSC(PetscViewerHDF5HasObject(viewer.get(),
                                        reinterpret_cast<PetscObject>(field->global()), &has));
      if (!has)
        throw std::runtime_error(path.string() + ": checkpoint has no field '" + field->name() +
                                 "'");
      GF_PETSC(VecLoad(field->global(), viewer.get()));
    }
    PetscInt step = 0;
    GF_PETSC(PetscViewerHDF5ReadAttribute(viewer.get(), kHeaderGroup, "time", PETSC_DOUBLE, nullptr,
                                          &header.time));
    GF_PETSC(PetscViewerHDF5ReadAttribute(viewer.get(), kHeaderGroup, "dt", PETSC_DOUBLE, nullptr,
                                          &header.dt));
    GF_PETSC(PetscViewerHDF5ReadAttribute(viewer.get(), kHeaderGroup, "step", PETSC_INT, nullptr,
                                          &step));
    header.step = step;
    for (const std::string& name : extra_names) {
      double value = 0.0;
      GF_PETSC(PetscViewerHDF5ReadAttribute(viewer.get(), kHeaderGroup, ("extra_" + name).c_str(),
                                            PETSC_DOUBLE, nullptr, &value));
      header.extras[name] = value;
    }
  } catch (const PetscFailure& failure) {
    throw std::runtime_error(path.string() + ": cannot read checkpoint (" + failure.what() + ")");
  }
  return header;
}

}  // namespace granflow

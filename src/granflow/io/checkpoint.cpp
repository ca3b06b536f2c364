#include "granflow/io/checkpoint.hpp"

#include <petscviewerhdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "granflow/io/atomic_file.hpp"
#include "granflow/util/petsc_error.hpp"
#include "granflow/util/text.hpp"

namespace granflow {
namespace {

constexpr const char* kHeaderGroup = "/granflow";

// A viewer closed on scope exit, also when an exception unwinds.
class ViewerGuard {
 public:
  ViewerGuard(MPI_Comm comm, const std::string& path, PetscFileMode mode) {
    // HDF5 prints its whole error stack (tens of lines) by default; our exceptions say it in one.
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    GF_PETSC(PetscViewerHDF5Open(comm, path.c_str(), mode, &viewer_));
  }
  ~ViewerGuard() { close(); }
  void close() {
    if (viewer_) PetscViewerDestroy(&viewer_);
    viewer_ = nullptr;
  }
  ViewerGuard(const ViewerGuard&) = delete;
  ViewerGuard& operator=(const ViewerGuard&) = delete;
  PetscViewer get() const { return viewer_; }

 private:
  PetscViewer viewer_ = nullptr;
};

// splitmix64's finaliser: a well-mixed 64-bit hash of one word.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void writeString(PetscViewer viewer, const std::string& name, const std::string& value) {
  GF_PETSC(PetscViewerHDF5WriteAttribute(viewer, kHeaderGroup, name.c_str(), PETSC_STRING,
                                         value.c_str()));
}

// A string attribute, or "" when the file has none of that name (older checkpoints).
std::string readString(PetscViewer viewer, const std::string& name) {
  PetscBool has = PETSC_FALSE;
  GF_PETSC(PetscViewerHDF5HasAttribute(viewer, kHeaderGroup, name.c_str(), &has));
  if (!has) return "";
  char* text = nullptr;
  GF_PETSC(PetscViewerHDF5ReadAttribute(viewer, kHeaderGroup, name.c_str(), PETSC_STRING, nullptr,
                                        &text));
  std::string value = text ? text : "";
  PetscFree(text);
  return value;
}

}  // namespace

std::uint64_t fieldChecksum(const Field& field, bool& all_finite) {
  const Grid& grid = field.grid();
  const auto n0 = static_cast<std::uint64_t>(grid.points(field.location(), 0));
  const auto n1 = static_cast<std::uint64_t>(grid.points(field.location(), 1));
  std::uint64_t sum = 0;
  int finite = 1;
  auto values = field.readOwned();
  forEach(field.owned(), [&](int i, int j, int k) {
    const double v = values(i, j, k);
    if (!std::isfinite(v)) finite = 0;
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    const std::uint64_t natural =
        static_cast<std::uint64_t>(i) +
        n0 * (static_cast<std::uint64_t>(j) + n1 * static_cast<std::uint64_t>(k));
    sum += mix(mix(natural) ^ bits);  // a sum mod 2^64: independent of the order of the cells
  });
  std::uint64_t total = 0;
  MPI_Allreduce(&sum, &total, 1, MPI_UINT64_T, MPI_SUM, grid.comm());
  int every = 0;
  MPI_Allreduce(&finite, &every, 1, MPI_INT, MPI_MIN, grid.comm());
  all_finite = every == 1;
  return total;
}

void writeCheckpoint(const std::filesystem::path& path, const CheckpointHeader& header,
                     const std::vector<const Field*>& fields) {
  if (fields.empty()) throw std::logic_error("a checkpoint needs at least one field");
  const Grid& grid = fields.front()->grid();
  const auto temporary = temporaryPathFor(path);
  if (grid.rank() == 0 && path.has_parent_path())
    std::filesystem::create_directories(path.parent_path());
  MPI_Barrier(grid.comm());
  std::vector<std::string> names;
  std::vector<std::string> checksums;
  for (const Field* field : fields) {
    bool finite = true;
    names.push_back(field->name());
    checksums.push_back(hexDigits(fieldChecksum(*field, finite)));
  }
  std::string failure;
  try {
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
    writeString(viewer.get(), "fields", joinedNames(names, ","));
    for (std::size_t f = 0; f < names.size(); ++f)
      writeString(viewer.get(), "checksum_" + names[f], checksums[f]);
    for (const auto& [name, value] : header.labels) {
      if (std::find(std::begin(kCheckpointLabels), std::end(kCheckpointLabels), name) ==
          std::end(kCheckpointLabels))
        throw std::logic_error("checkpoint label '" + name + "' is not in kCheckpointLabels");
      writeString(viewer.get(), "label_" + name, value);
    }
    for (const auto& [name, value] : header.extras)
      GF_PETSC(PetscViewerHDF5WriteAttribute(viewer.get(), kHeaderGroup, ("extra_" + name).c_str(),
                                             PETSC_DOUBLE, &value));
    GF_PETSC(PetscViewerHDF5PopGroup(viewer.get()));
    viewer.close();  // flushes: a full disk shows here
  } catch (const PetscFailure& error) {
    failure = error.what();
  }
  if (!failure.empty()) {
    // HDF5 leaves a stale errno: judge by the device (while the partial file still fills it).
    const std::string cause = describeWriteFailure(temporary, 0);
    MPI_Barrier(grid.comm());
    if (grid.rank() == 0) {
      // Emptied first: HDF5 may keep the file open after a failed close, and an open file
      // that is only unlinked keeps its blocks, so the disk would stay full.
      std::error_code ignored;
      std::filesystem::resize_file(temporary, 0, ignored);
      std::filesystem::remove(temporary, ignored);
    }
    throw std::runtime_error("cannot write checkpoint " + path.string() + ": " +
                             (cause.empty() ? failure : cause));
  }
  MPI_Barrier(grid.comm());
  if (grid.rank() == 0) commitTemporaryFile(temporary, path);
  MPI_Barrier(grid.comm());
}

CheckpointHeader readCheckpointHeader(const std::filesystem::path& path, MPI_Comm comm,
                                      const std::vector<std::string>& extra_names) {
  int exists = std::filesystem::is_regular_file(path) ? 1 : 0;
  MPI_Bcast(&exists, 1, MPI_INT, 0, comm);
  if (!exists) throw CheckpointError(path.string() + ": checkpoint file not found");
  CheckpointHeader header;
  try {
    ViewerGuard viewer(comm, path.string(), FILE_MODE_READ);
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
    for (const char* label : kCheckpointLabels) {
      const std::string value = readString(viewer.get(), std::string("label_") + label);
      if (!value.empty()) header.labels[label] = value;
    }
    header.labels["fields"] = readString(viewer.get(), "fields");
  } catch (const PetscFailure& failure) {
    throw CheckpointError(path.string() + ": not a readable granflow checkpoint (" +
                          failure.what() + ")");
  }
  return header;
}

void readCheckpointFields(const std::filesystem::path& path, const std::vector<Field*>& fields) {
  if (fields.empty()) throw std::logic_error("a checkpoint needs at least one field");
  const Grid& grid = fields.front()->grid();
  std::vector<std::string> names;
  for (const Field* field : fields) names.push_back(field->name());
  try {
    ViewerGuard viewer(grid.comm(), path.string(), FILE_MODE_READ);
    const std::string stored = readString(viewer.get(), "fields");
    if (!stored.empty() && stored != joinedNames(names, ","))
      throw CheckpointError(path.string() + ": the checkpoint holds the fields " + stored +
                            ", this run needs " + joinedNames(names, ","));
    for (Field* field : fields) {
      PetscBool has = PETSC_FALSE;
      GF_PETSC(PetscViewerHDF5HasObject(viewer.get(),
                                        reinterpret_cast<PetscObject>(field->global()), &has));
      if (!has)
        throw CheckpointError(path.string() + ": checkpoint has no field '" + field->name() + "'");
      GF_PETSC(VecLoad(field->global(), viewer.get()));
      bool finite = true;
      const std::string sum = hexDigits(fieldChecksum(*field, finite));
      if (!finite)  // said first: the likelier cause, and what the user must know
        throw CheckpointError(path.string() + ": field '" + field->name() +
                              "' holds non-finite values (NaN or infinity): the checkpoint is "
                              "damaged");
      const std::string expected = readString(viewer.get(), "checksum_" + field->name());
      if (!expected.empty() && expected != sum)
        throw CheckpointError(path.string() + ": field '" + field->name() +
                              "' fails its checksum (stored " + expected + ", read " + sum +
                              "): the file is damaged");
    }
  } catch (const PetscFailure& failure) {
    throw CheckpointError(path.string() + ": cannot read checkpoint (" + failure.what() + ")");
  }
}

CheckpointHeader readCheckpoint(const std::filesystem::path& path,
                                const std::vector<Field*>& fields,
                                const std::vector<std::string>& extra_names) {
  if (fields.empty()) throw std::logic_error("a checkpoint needs at least one field");
  CheckpointHeader header = readCheckpointHeader(path, fields.front()->grid().comm(), extra_names);
  readCheckpointFields(path, fields);
  return header;
}

}  // namespace granflow

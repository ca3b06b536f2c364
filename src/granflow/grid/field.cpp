#include "granflow/grid/field.hpp"

#include <cmath>

#include "granflow/util/petsc_error.hpp"

namespace granflow {

Field::Field(const Grid& grid, Location where, std::string name)
    : grid_(&grid), where_(where), name_(std::move(name)) {
  DM dm = grid.dm(where);
  GF_PETSC(DMCreateGlobalVector(dm, &global_));
  GF_PETSC(DMCreateLocalVector(dm, &local_));
  GF_PETSC(PetscObjectSetName(reinterpret_cast<PetscObject>(global_), name_.c_str()));
  GF_PETSC(VecSet(global_, 0.0));
  GF_PETSC(VecSet(local_, 0.0));
}

Field::~Field() {
  if (global_) VecDestroy(&global_);
  if (local_) VecDestroy(&local_);
}

void Field::updateGhosts() {
  DM dm = grid_->dm(where_);
  GF_PETSC(DMGlobalToLocalBegin(dm, global_, INSERT_VALUES, local_));
  GF_PETSC(DMGlobalToLocalEnd(dm, global_, INSERT_VALUES, local_));
}

void Field::copyFrom(const Field& other) {
  GF_PETSC(VecCopy(other.global_, global_));
}

void Field::fill(double value) {
  GF_PETSC(VecSet(global_, value));
}

bool Field::hasNonFinite() const {
  auto values = readOwned();
  int bad = 0;
  const double* data = values.view().data();
  const std::size_t n = owned().count();
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(data[i])) {
      bad = 1;
      break;
    }
  int any = 0;
  MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, grid_->comm());
  return any != 0;
}

template <typename T>
Field::Access<T>::Access(Vec v, const IndexBox& box, bool read_only)
    : vec_(v), read_only_(read_only) {
  if (read_only_) {
    const PetscScalar* data = nullptr;
    GF_PETSC(VecGetArrayRead(vec_, &data));
    view_ = BasicFieldView<T>(const_cast<T*>(data), box);
  } else {
    PetscScalar* data = nullptr;
    GF_PETSC(VecGetArray(vec_, &data));
    view_ = BasicFieldView<T>(data, box);
  }
}

template <typename T>
Field::Access<T>::~Access() {
  // Restoring cannot fail for arrays obtained above; errors here would only leak a lock.
  if (!vec_) return;  // moved from
  if (read_only_) {
    const PetscScalar* data = view_.data();
    VecRestoreArrayRead(vec_, &data);
  } else {
    PetscScalar* data = const_cast<PetscScalar*>(view_.data());
    VecRestoreArray(vec_, &data);
  }
}

template class Field::Access<double>;
template class Field::Access<const double>;

}  // namespace granflow

#pragma once
// A named scalar field at one MAC location, distributed over the ranks of a Grid.
//
// Storage is a PETSc global vector (owned values: the state that checkpoints save) and a ghosted
// local vector (a cache of owned + neighbour values, refreshed by updateGhosts()). Kernels read
// the ghosted view and write the owned view, so a sweep may update a field in place:
//   field.updateGhosts();
//   { auto in = field.readGhosted(); auto out = field.writeOwned(); kernel(in.view(), out.view());
//   }

#include <petscvec.h>

#include <string>

#include "granflow/grid/grid.hpp"

namespace granflow {

class Field {
 public:
  Field(const Grid& grid, Location where, std::string name);
  ~Field();
  Field(const Field&) = delete;
  Field& operator=(const Field&) = delete;

  const std::string& name() const { return name_; }
  Location location() const { return where_; }
  const Grid& grid() const { return *grid_; }
  Vec global() const { return global_; }
  Vec local() const { return local_; }
  const IndexBox& owned() const { return grid_->owned(where_); }
  const IndexBox& ghosted() const { return grid_->ghosted(where_); }

  // Refreshes the ghosted copy from the owned values of every rank (MPI neighbour exchange and
  // periodic wrap). Ghosts outside a non-periodic boundary keep what boundary code last wrote.
  void updateGhosts();
  void copyFrom(const Field& other);  // owned values; same grid and location
  void fill(double value);            // owned values

  // RAII access to the vectors' arrays; the view is valid while the object lives.
  template <typename T>
  class Access {
   public:
    Access(Vec v, const IndexBox& box, bool read_only);
    ~Access();
    Access(Access&& other) noexcept
        : vec_(other.vec_), read_only_(other.read_only_), view_(other.view_) {
      other.vec_ = nullptr;
    }
    Access(const Access&) = delete;
    Access& operator=(const Access&) = delete;
    Access& operator=(Access&&) = delete;
    const BasicFieldView<T>& view() const { return view_; }
    T& operator()(int i, int j, int k = 0) const { return view_(i, j, k); }

   private:
    Vec vec_;
    bool read_only_;
    BasicFieldView<T> view_;
  };
  Access<const double> readOwned() const { return {global_, owned(), true}; }
  Access<double> writeOwned() { return {global_, owned(), false}; }
  Access<const double> readGhosted() const { return {local_, ghosted(), true}; }
  // Writable ghosted storage, for boundary code that fills ghosts outside the domain.
  Access<double> writeGhosted() { return {local_, ghosted(), false}; }

  // Collective: whether any owned value is NaN or infinite.
  bool hasNonFinite() const;

 private:
  const Grid* grid_;
  Location where_;
  std::string name_;
  Vec global_ = nullptr;
  Vec local_ = nullptr;
};

}  // namespace granflow

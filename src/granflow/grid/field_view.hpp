#pragma once
// Index boxes and array views over a rank's part of a structured field.
//
// Numerics kernels work on FieldView objects only, so they know nothing about PETSc or MPI:
// a view wraps contiguous storage laid out x fastest, then the second axis, then the third,
// addressed by *global* grid indices (i, j, k). In 2-D, k is always 0 and j is the vertical axis.
// A view over a ghosted (local) array covers the owned box plus `ghost` layers on every side.

#include <array>
#include <cstddef>
#include <type_traits>

namespace granflow {

// A box of global indices [lo, lo + size) per axis. Unused axes have lo = 0, size = 1.
struct IndexBox {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> size{1, 1, 1};

  int hi(int axis) const { return lo[axis] + size[axis]; }  // one past the last index
  std::size_t count() const {
    return static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) *
           static_cast<std::size_t>(size[2]);
  }
  bool contains(int i, int j, int k) const {
    return i >= lo[0] && i < hi(0) && j >= lo[1] && j < hi(1) && k >= lo[2] && k < hi(2);
  }
};

template <typename T>
class BasicFieldView {
 public:
  BasicFieldView() = default;
  BasicFieldView(T* data, IndexBox storage) : data_(data), box_(storage) {}
  // A writable view converts to a read-only one.
  template <typename U>
  requires std::is_convertible_v<U*, T*> BasicFieldView(
      const BasicFieldView<U>& other)  // NOLINT(google-explicit-constructor)
      : data_(other.data()), box_(other.storage()) {}

  T& operator()(int i, int j, int k = 0) const { return data_[offset(i, j, k)]; }
  const IndexBox& storage() const { return box_; }
  T* data() const { return data_; }

  std::size_t offset(int i, int j, int k) const {
    return (static_cast<std::size_t>(k - box_.lo[2]) * static_cast<std::size_t>(box_.size[1]) +
            static_cast<std::size_t>(j - box_.lo[1])) *
               static_cast<std::size_t>(box_.size[0]) +
           static_cast<std::size_t>(i - box_.lo[0]);
  }
  // Elements between neighbours along `axis`: 1 along x, a row along the second axis, a plane
  // along the third. Hot stencils take offset() once per point and reach its neighbours by
  // adding strides, instead of recomputing the offset for every read.
  std::ptrdiff_t stride(int axis) const {
    if (axis == 0) return 1;
    const auto row = static_cast<std::ptrdiff_t>(box_.size[0]);
    return axis == 1 ? row : row * static_cast<std::ptrdiff_t>(box_.size[1]);
  }
  // The element at (i, j, k), as a pointer to step from along the strides.
  T* pointer(int i, int j, int k = 0) const { return data_ + offset(i, j, k); }

 private:
  T* data_ = nullptr;
  IndexBox box_;
};

using FieldView = BasicFieldView<double>;
using ConstFieldView = BasicFieldView<const double>;

// A grid index (i, j, k) as a value, for stencils written per axis.
using GridIndex = std::array<int, 3>;
// `p` moved by `by` along `axis`.
inline GridIndex shifted(GridIndex p, int axis, int by) {
  p[static_cast<std::size_t>(axis)] += by;
  return p;
}
template <typename T>
inline T& at(const BasicFieldView<T>& view, const GridIndex& p) {
  return view(p[0], p[1], p[2]);
}

// Calls f(i, j, k) for every index of the box, x fastest.
template <typename F>
inline void forEach(const IndexBox& box, F&& f) {
  for (int k = box.lo[2]; k < box.hi(2); ++k)
    for (int j = box.lo[1]; j < box.hi(1); ++j)
      for (int i = box.lo[0]; i < box.hi(0); ++i) f(i, j, k);
}

// Calls f(j, k) for every x row of the box: a kernel sets its pointers at (box.lo[0], j, k) once
// per row and walks the row with a counter.
template <typename F>
inline void forEachRow(const IndexBox& box, F&& f) {
  for (int k = box.lo[2]; k < box.hi(2); ++k)
    for (int j = box.lo[1]; j < box.hi(1); ++j) f(j, k);
}

// Calls f.template operator()<Dim, Axis>() with the run-time dimension (2 or 3) and axis as
// compile-time constants, so that a stencil's loops over the axes unroll and its `b == Axis`
// branches fold away. Write f as a template lambda: []<int Dim, int Axis>() { ... }.
template <typename F>
inline void withDimensionAndAxis(int dimension, int axis, F&& f) {
  if (dimension == 2) {
    if (axis == 0)
      f.template operator()<2, 0>();
    else
      f.template operator()<2, 1>();
  } else if (axis == 0) {
    f.template operator()<3, 0>();
  } else if (axis == 1) {
    f.template operator()<3, 1>();
  } else {
    f.template operator()<3, 2>();
  }
}

}  // namespace granflow

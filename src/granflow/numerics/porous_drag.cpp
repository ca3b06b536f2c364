#include "granflow/numerics/porous_drag.hpp"

#include <cmath>

namespace granflow {

namespace {

// Pointers set once per x row and stepped by each view's strides; the arithmetic is the
// per-index form's, in its order (the same bits).
template <int Dim, int Axis>
void faceSpeedRows(const IndexBox& faces, const std::array<ConstFieldView, 3>& u, FieldView speed) {
  std::array<std::ptrdiff_t, 3> along_b{}, along_a{};  // of u_b
  for (int b = 0; b < Dim; ++b) {
    along_b[b] = u[b].stride(b);
    along_a[b] = u[b].stride(Axis);
  }
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* own_row = u[Axis].pointer(i0, j, k);
    std::array<const double*, 3> ub_row{};
    for (int b = 0; b < Dim; ++b) ub_row[b] = u[b].pointer(i0, j, k);
    double* speed_row = speed.pointer(i0, j, k);
    for (int n = 0; n < count; ++n) {
      const double own = own_row[n];
      double sum = own * own;
      for (int b = 0; b < Dim; ++b) {
        if (b == Axis) continue;
        const double* face = ub_row[b] + n;  // u_b at the face's index; face[-left] one cell back
        const std::ptrdiff_t left = along_a[b], up = along_b[b];
        const double mean = 0.25 * (face[-left] + face[up - left] + face[0] + face[up]);
        sum += mean * mean;
      }
      speed_row[n] = std::sqrt(sum);
    }
  });
}

template <int Axis>
void cellToFaceMeanRows(int cells, bool periodic, const IndexBox& faces, ConstFieldView cell,
                        FieldView face) {
  const std::ptrdiff_t back = cell.stride(Axis);  // the left cell from the right one
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* right = cell.pointer(i0, j, k);
    double* out = face.pointer(i0, j, k);
    for (int n = 0; n < count; ++n) {
      const int index = Axis == 0 ? i0 + n : (Axis == 1 ? j : k);
      if (!periodic && index == 0)
        out[n] = right[n];
      else if (!periodic && index == cells)
        out[n] = right[n - back];
      else
        out[n] = 0.5 * (right[n - back] + right[n]);
    }
  });
}

}  // namespace

void faceSpeed(int dimension, int axis, const IndexBox& faces,
               const std::array<ConstFieldView, 3>& u, FieldView speed) {
  withDimensionAndAxis(dimension, axis,
                       [&]<int Dim, int Axis>() { faceSpeedRows<Dim, Axis>(faces, u, speed); });
}

void cellToFaceMean(int axis, int cells, bool periodic, const IndexBox& faces, ConstFieldView cell,
                    FieldView face) {
  if (axis == 0)
    cellToFaceMeanRows<0>(cells, periodic, faces, cell, face);
  else if (axis == 1)
    cellToFaceMeanRows<1>(cells, periodic, faces, cell, face);
  else
    cellToFaceMeanRows<2>(cells, periodic, faces, cell, face);
}

void scaleByImplicitSink(const IndexBox& faces, double dt, ConstFieldView rate, FieldView u,
                         FieldView beta) {
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* a_row = rate.pointer(i0, j, k);
    double* u_row = u.pointer(i0, j, k);
    double* beta_row = beta.pointer(i0, j, k);
    for (int n = 0; n < count; ++n) {
      const double a = a_row[n];
      // No medium: untouched, bit for bit. β = 0: a blocked face (a gate) keeps its velocity.
      if (a == 0.0 || beta_row[n] == 0.0) continue;
      const double factor = 1.0 / (1.0 + dt * a);
      u_row[n] *= factor;
      beta_row[n] *= factor;
    }
  });
}

}  // namespace granflow

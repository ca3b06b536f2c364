#include "granflow/numerics/porous_drag.hpp"

#include <cmath>

namespace granflow {

void faceSpeed(int dimension, int axis, const IndexBox& faces,
               const std::array<ConstFieldView, 3>& u, FieldView speed) {
  forEach(faces, [&](int i, int j, int k) {
    const GridIndex face{i, j, k};
    const double own = at(u[static_cast<std::size_t>(axis)], face);
    double sum = own * own;
    const GridIndex left = shifted(face, axis, -1);
    for (int b = 0; b < dimension; ++b) {
      if (b == axis) continue;
      const ConstFieldView& ub = u[static_cast<std::size_t>(b)];
      const double mean = 0.25 * (at(ub, left) + at(ub, shifted(left, b, 1)) + at(ub, face) +
                                  at(ub, shifted(face, b, 1)));
      sum += mean * mean;
    }
    at(speed, face) = std::sqrt(sum);
  });
}

void cellToFaceMean(int axis, int cells, bool periodic, const IndexBox& faces, ConstFieldView cell,
                    FieldView face) {
  forEach(faces, [&](int i, int j, int k) {
    const GridIndex right{i, j, k};
    const GridIndex left = shifted(right, axis, -1);
    const int index = right[static_cast<std::size_t>(axis)];
    double value = 0.0;
    if (!periodic && index == 0)
      value = at(cell, right);
    else if (!periodic && index == cells)
      value = at(cell, left);
    else
      value = 0.5 * (at(cell, left) + at(cell, right));
    face(i, j, k) = value;
  });
}

void scaleByImplicitSink(const IndexBox& faces, double dt, ConstFieldView rate, FieldView u,
                         FieldView beta) {
  forEach(faces, [&](int i, int j, int k) {
    const double a = rate(i, j, k);
    // No medium: untouched, bit for bit. β = 0: a blocked face (a gate) keeps its velocity.
    if (a == 0.0 || beta(i, j, k) == 0.0) return;
    const double factor = 1.0 / (1.0 + dt * a);
    u(i, j, k) *= factor;
    beta(i, j, k) *= factor;
  });
}

}  // namespace granflow

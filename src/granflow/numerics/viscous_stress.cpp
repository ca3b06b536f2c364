#include "granflow/numerics/viscous_stress.hpp"

#include <algorithm>

namespace granflow {
namespace {
using Index = GridIndex;
}  // namespace

void viscousForce(int dimension, int axis, const std::array<double, 3>& spacing,
                  const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                  ConstFieldView eta, FieldView force) {
  const auto a = static_cast<std::size_t>(axis);
  const ConstFieldView& ua = velocity[a];
  const double ha = spacing[a];
  forEach(faces, [&](int i, int j, int k) {
    const Index face{i, j, k};
    const Index right = face, left = shifted(face, axis, -1);  // the two cells of the face
    // Normal stress at the two cell centres.
    const double tau_right =
        2.0 * at(eta, right) * (at(ua, shifted(face, axis, 1)) - at(ua, face)) / ha;
    const double tau_left =
        2.0 * at(eta, left) * (at(ua, face) - at(ua, shifted(face, axis, -1))) / ha;
    double sum = (tau_right - tau_left) / ha;
    for (int b = 0; b < dimension; ++b) {
      if (b == axis) continue;
      const ConstFieldView& ub = velocity[static_cast<std::size_t>(b)];
      const double hb = spacing[static_cast<std::size_t>(b)];
      // Edge above (+e_b/2) and below (-e_b/2) the face.
      const Index up = shifted(face, b, 1), down = shifted(face, b, -1);
      const double eta_up =
          harmonicMean4(at(eta, left), at(eta, right), at(eta, shifted(left, b, 1)),
                        at(eta, shifted(right, b, 1)));
      const double eta_down =
          harmonicMean4(at(eta, left), at(eta, right), at(eta, shifted(left, b, -1)),
                        at(eta, shifted(right, b, -1)));
      const double tau_up =
          eta_up * ((at(ua, up) - at(ua, face)) / hb +
                    (at(ub, shifted(right, b, 1)) - at(ub, shifted(left, b, 1))) / ha);
      const double tau_down =
          eta_down * ((at(ua, face) - at(ua, down)) / hb + (at(ub, right) - at(ub, left)) / ha);
      sum += (tau_up - tau_down) / hb;
    }
    force(i, j, k) = sum;
  });
}

double viscousDiffusionNumber(int dimension, int axis, const std::array<double, 3>& spacing,
                              const IndexBox& faces, ConstFieldView eta, ConstFieldView rho_face,
                              double dt) {
  double inverse_h2 = 0.0;
  for (int b = 0; b < dimension; ++b)
    inverse_h2 +=
        4.0 / (spacing[static_cast<std::size_t>(b)] * spacing[static_cast<std::size_t>(b)]);
  double worst = 0.0;
  forEach(faces, [&](int i, int j, int k) {
    const Index face{i, j, k};
    const double eta_max = std::max(at(eta, face), at(eta, shifted(face, axis, -1)));
    worst = std::max(worst, eta_max / rho_face(i, j, k));
  });
  return worst * dt * inverse_h2;
}

}  // namespace granflow

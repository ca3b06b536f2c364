#include "granflow/numerics/momentum_advection.hpp"

namespace granflow {
namespace {

double limitedSlopeHalf(double d_up, double d_down) {
  const double product = d_up * d_down;
  return product > 0.0 ? product / (d_up + d_down) : 0.0;
}

}  // namespace

double vanLeerInterfaceValue(double m2, double m1, double p1, double p2, double transport) {
  if (transport >= 0.0) return m1 + limitedSlopeHalf(m1 - m2, p1 - m1);
  return p1 + limitedSlopeHalf(p1 - p2, m1 - p1);
}

void momentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                       const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                       FieldView advection) {
  const ConstFieldView& q = velocity[static_cast<std::size_t>(axis)];
  auto at = [](const ConstFieldView& v, std::array<int, 3> p) { return v(p[0], p[1], p[2]); };
  auto shift = [](std::array<int, 3> p, int b, int by) {
    p[static_cast<std::size_t>(b)] += by;
    return p;
  };
  forEach(faces, [&](int i, int j, int k) {
    const std::array<int, 3> f{i, j, k};
    double sum = 0.0;
    for (int b = 0; b < dimension; ++b) {
      const ConstFieldView& ub = velocity[static_cast<std::size_t>(b)];
      double u_plus, u_minus;
      if (b == axis) {
        u_plus = 0.5 * (at(q, f) + at(q, shift(f, b, 1)));
        u_minus = 0.5 * (at(q, shift(f, b, -1)) + at(q, f));
      } else {
        const auto back = shift(f, axis, -1);
        u_plus = 0.5 * (at(ub, shift(back, b, 1)) + at(ub, shift(f, b, 1)));
        u_minus = 0.5 * (at(ub, back) + at(ub, f));
      }
      const double q_m2 = at(q, shift(f, b, -2)), q_m1 = at(q, shift(f, b, -1)), q_0 = at(q, f),
                   q_p1 = at(q, shift(f, b, 1)), q_p2 = at(q, shift(f, b, 2));
      const double flux_plus = u_plus * vanLeerInterfaceValue(q_m1, q_0, q_p1, q_p2, u_plus);
      const double flux_minus = u_minus * vanLeerInterfaceValue(q_m2, q_m1, q_0, q_p1, u_minus);
      sum += (flux_plus - flux_minus) / spacing[static_cast<std::size_t>(b)];
    }
    advection(i, j, k) = sum;
  });
}

}  // namespace granflow

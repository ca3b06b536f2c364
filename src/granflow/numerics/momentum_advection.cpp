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

namespace {

// The fluxes through the faces of component a's control volume at face f, along every axis b:
// calls flux(b, transport velocity, reconstruction of q and optionally of rho) for the + and -
// sides and sums (F+ - F-)/h_b for each of the two outputs.
template <bool kWithDensity>
void advectiveFluxDivergence(int dimension, int axis, const std::array<double, 3>& spacing,
                             const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                             ConstFieldView rho, FieldView mass, FieldView momentum,
                             FieldView dilatation = FieldView()) {
  const ConstFieldView& q = velocity[static_cast<std::size_t>(axis)];
  auto at = [](const ConstFieldView& v, std::array<int, 3> p) { return v(p[0], p[1], p[2]); };
  auto shift = [](std::array<int, 3> p, int b, int by) {
    p[static_cast<std::size_t>(b)] += by;
    return p;
  };
  forEach(faces, [&](int i, int j, int k) {
    const std::array<int, 3> f{i, j, k};
    double mass_sum = 0.0, momentum_sum = 0.0, dilatation_sum = 0.0;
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
      const auto m2 = shift(f, b, -2), m1 = shift(f, b, -1), p1 = shift(f, b, 1),
                 p2 = shift(f, b, 2);
      const double q_plus =
          vanLeerInterfaceValue(at(q, m1), at(q, f), at(q, p1), at(q, p2), u_plus);
      const double q_minus =
          vanLeerInterfaceValue(at(q, m2), at(q, m1), at(q, f), at(q, p1), u_minus);
      const double h = spacing[static_cast<std::size_t>(b)];
      dilatation_sum += (u_plus - u_minus) / h;
      if constexpr (kWithDensity) {
        const double r_plus = u_plus >= 0.0 ? at(rho, f) : at(rho, p1);
        const double r_minus = u_minus >= 0.0 ? at(rho, m1) : at(rho, f);
        mass_sum += (u_plus * r_plus - u_minus * r_minus) / h;
        momentum_sum += (u_plus * r_plus * q_plus - u_minus * r_minus * q_minus) / h;
      } else {
        momentum_sum += (u_plus * q_plus - u_minus * q_minus) / h;
      }
    }
    if constexpr (kWithDensity) mass(i, j, k) = mass_sum;
    if (dilatation.data()) dilatation(i, j, k) = dilatation_sum;
    momentum(i, j, k) = momentum_sum;
  });
}

}  // namespace

void momentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                       const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                       FieldView advection) {
  advectiveFluxDivergence<false>(dimension, axis, spacing, faces, velocity, ConstFieldView(),
                                 FieldView(), advection);
}

void massConsistentMomentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                                     const IndexBox& faces,
                                     const std::array<ConstFieldView, 3>& velocity,
                                     ConstFieldView face_density, FieldView mass_divergence,
                                     FieldView momentum_divergence,
                                     FieldView transport_divergence) {
  advectiveFluxDivergence<true>(dimension, axis, spacing, faces, velocity, face_density,
                                mass_divergence, momentum_divergence, transport_divergence);
}

}  // namespace granflow

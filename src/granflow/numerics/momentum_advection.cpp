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

// Through one side of a control volume: the transport velocity U and the fluxes U ρ̃ and
// U ρ̃ ũ (U ũ without density).
struct SideFlux {
  double transport = 0.0, mass = 0.0, momentum = 0.0;
};

// The fluxes through the faces of component a's control volume at face f, along every axis b,
// for the + and - sides, summed as (F+ - F-)/h_b into each output. Each view is read through a
// pointer set once per x row and its strides. Along x, a face's - side is the previous face's +
// side, computed from the same values in the same order: it is carried over, not recomputed.
// The arithmetic is that of the per-index form, in the same order (the same bits).
template <int Dim, int Axis, bool kWithDensity>
void advectiveFluxDivergence(const std::array<double, 3>& spacing, const IndexBox& faces,
                             const std::array<ConstFieldView, 3>& velocity, ConstFieldView rho,
                             FieldView mass, FieldView momentum, FieldView dilatation) {
  const ConstFieldView& q = velocity[Axis];
  // Strides along b: of q (and of rho, which may have its own storage); of u_b along b and
  // along a (the face "back" of f, f - e_a, in u_b's storage).
  std::array<std::ptrdiff_t, 3> q_step{}, rho_step{}, ub_step{}, ub_back{};
  for (int b = 0; b < Dim; ++b) {
    q_step[b] = q.stride(b);
    if constexpr (kWithDensity) rho_step[b] = rho.stride(b);
    ub_step[b] = velocity[b].stride(b);
    ub_back[b] = velocity[b].stride(Axis);
  }
  const bool with_dilatation = dilatation.data() != nullptr;
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* q_row = q.pointer(i0, j, k);
    const double* rho_row = kWithDensity ? rho.pointer(i0, j, k) : nullptr;
    std::array<const double*, 3> ub_row{};
    for (int b = 0; b < Dim; ++b) ub_row[b] = velocity[b].pointer(i0, j, k);
    double* momentum_row = momentum.pointer(i0, j, k);
    double* mass_row = kWithDensity ? mass.pointer(i0, j, k) : nullptr;
    double* dilatation_row = with_dilatation ? dilatation.pointer(i0, j, k) : nullptr;
    // The side of face n's control volume along b: + (plus) or -.
    auto side = [&](int n, int b, bool plus) {
      const double* qf = q_row + n;  // q at f; qf[s * m] is q at f + m e_b
      const std::ptrdiff_t s = q_step[b];
      SideFlux flux;
      if (b == Axis) {
        flux.transport = plus ? 0.5 * (qf[0] + qf[s]) : 0.5 * (qf[-s] + qf[0]);
      } else {
        const double* ub = ub_row[b] + n;  // u_b at f
        const std::ptrdiff_t up = ub_step[b], back = ub_back[b];
        flux.transport = plus ? 0.5 * (ub[up - back] + ub[up]) : 0.5 * (ub[-back] + ub[0]);
      }
      const double u = flux.transport;
      const double q_side = plus ? vanLeerInterfaceValue(qf[-s], qf[0], qf[s], qf[2 * s], u)
                                 : vanLeerInterfaceValue(qf[-2 * s], qf[-s], qf[0], qf[s], u);
      if constexpr (kWithDensity) {
        const double* rf = rho_row + n;
        const std::ptrdiff_t r = rho_step[b];
        const double rho_side = plus ? (u >= 0.0 ? rf[0] : rf[r]) : (u >= 0.0 ? rf[-r] : rf[0]);
        flux.mass = u * rho_side;
        flux.momentum = flux.mass * q_side;
      } else {
        flux.momentum = u * q_side;
      }
      return flux;
    };
    SideFlux carried;  // the + side along x of face n - 1
    for (int n = 0; n < count; ++n) {
      double mass_sum = 0.0, momentum_sum = 0.0, dilatation_sum = 0.0;
      for (int b = 0; b < Dim; ++b) {
        const SideFlux plus = side(n, b, true);
        const SideFlux minus = b == 0 && n > 0 ? carried : side(n, b, false);
        if (b == 0) carried = plus;
        const double h = spacing[b];
        dilatation_sum += (plus.transport - minus.transport) / h;
        if constexpr (kWithDensity) mass_sum += (plus.mass - minus.mass) / h;
        momentum_sum += (plus.momentum - minus.momentum) / h;
      }
      if constexpr (kWithDensity) mass_row[n] = mass_sum;
      if (with_dilatation) dilatation_row[n] = dilatation_sum;
      momentum_row[n] = momentum_sum;
    }
  });
}

}  // namespace

void momentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                       const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                       FieldView advection) {
  withDimensionAndAxis(dimension, axis, [&]<int Dim, int Axis>() {
    advectiveFluxDivergence<Dim, Axis, false>(spacing, faces, velocity, ConstFieldView(),
                                              FieldView(), advection, FieldView());
  });
}

void massConsistentMomentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                                     const IndexBox& faces,
                                     const std::array<ConstFieldView, 3>& velocity,
                                     ConstFieldView face_density, FieldView mass_divergence,
                                     FieldView momentum_divergence,
                                     FieldView transport_divergence) {
  withDimensionAndAxis(dimension, axis, [&]<int Dim, int Axis>() {
    advectiveFluxDivergence<Dim, Axis, true>(spacing, faces, velocity, face_density,
                                             mass_divergence, momentum_divergence,
                                             transport_divergence);
  });
}

}  // namespace granflow

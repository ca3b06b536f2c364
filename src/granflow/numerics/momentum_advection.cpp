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
// sides and sums (F+ - F-)/h_b for each of the two outputs. Each view is read through a pointer
// set once per x row and its strides; the arithmetic is that of the per-index form, in the same
// order, so the results are the same bits.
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
    for (int n = 0; n < count; ++n) {
      const double* qf = q_row + n;  // q at f; qf[s * m] is q at f + m e_b
      double mass_sum = 0.0, momentum_sum = 0.0, dilatation_sum = 0.0;
      for (int b = 0; b < Dim; ++b) {
        const std::ptrdiff_t s = q_step[b];
        double u_plus, u_minus;
        if (b == Axis) {
          u_plus = 0.5 * (qf[0] + qf[s]);
          u_minus = 0.5 * (qf[-s] + qf[0]);
        } else {
          const double* ub = ub_row[b] + n;  // u_b at f
          const std::ptrdiff_t up = ub_step[b], back = ub_back[b];
          u_plus = 0.5 * (ub[up - back] + ub[up]);
          u_minus = 0.5 * (ub[-back] + ub[0]);
        }
        const double q_plus = vanLeerInterfaceValue(qf[-s], qf[0], qf[s], qf[2 * s], u_plus);
        const double q_minus = vanLeerInterfaceValue(qf[-2 * s], qf[-s], qf[0], qf[s], u_minus);
        const double h = spacing[b];
        dilatation_sum += (u_plus - u_minus) / h;
        if constexpr (kWithDensity) {
          const double* rf = rho_row + n;
          const std::ptrdiff_t r = rho_step[b];
          const double r_plus = u_plus >= 0.0 ? rf[0] : rf[r];
          const double r_minus = u_minus >= 0.0 ? rf[-r] : rf[0];
          mass_sum += (u_plus * r_plus - u_minus * r_minus) / h;
          momentum_sum += (u_plus * r_plus * q_plus - u_minus * r_minus * q_minus) / h;
        } else {
          momentum_sum += (u_plus * q_plus - u_minus * q_minus) / h;
        }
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

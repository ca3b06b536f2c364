#include "granflow/numerics/momentum_advection.hpp"

#include <algorithm>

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
  double upwind_momentum = 0.0;  // FaceMassFlux: the mass flux times the upwind u (first order)
};

// What the fluxes carry: the velocity alone; the upwind face density; or the mass fluxes of
// the VOF step, averaged onto the control volume's sides.
enum class Carried { Velocity, UpwindDensity, FaceMassFlux };

// The fluxes through the faces of component a's control volume at face f, along every axis b,
// for the + and - sides, summed as (F+ - F-)/h_b into each output. Each view is read through a
// pointer set once per x row and its strides. Along x, a face's - side is the previous face's +
// side, computed from the same values in the same order: it is carried over, not recomputed.
// The arithmetic is that of the per-index form, in the same order (the same bits).
template <int Dim, int Axis, Carried kCarried>
void advectiveFluxDivergence(const std::array<double, 3>& spacing, const IndexBox& faces,
                             const std::array<ConstFieldView, 3>& velocity, ConstFieldView rho,
                             const std::array<ConstFieldView, 3>& face_mass_flux, FieldView mass,
                             FieldView momentum, FieldView dilatation,
                             FieldView upwind_momentum = FieldView()) {
  constexpr bool kWithDensity = kCarried == Carried::UpwindDensity;
  constexpr bool kWithMass = kCarried != Carried::Velocity;
  const ConstFieldView& q = velocity[Axis];
  // Strides along b: of q (and of rho, which may have its own storage); of u_b along b and
  // along a (the face "back" of f, f - e_a, in u_b's storage).
  // The face mass fluxes m_b have strides of their own (mf_step along b, mf_back along a).
  std::array<std::ptrdiff_t, 3> q_step{}, rho_step{}, ub_step{}, ub_back{}, mf_step{}, mf_back{};
  for (int b = 0; b < Dim; ++b) {
    q_step[b] = q.stride(b);
    if constexpr (kWithDensity) rho_step[b] = rho.stride(b);
    ub_step[b] = velocity[b].stride(b);
    ub_back[b] = velocity[b].stride(Axis);
    if constexpr (kCarried == Carried::FaceMassFlux) {
      mf_step[b] = face_mass_flux[b].stride(b);
      mf_back[b] = face_mass_flux[b].stride(Axis);
    }
  }
  const bool with_dilatation = dilatation.data() != nullptr;
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* q_row = q.pointer(i0, j, k);
    const double* rho_row = kWithDensity ? rho.pointer(i0, j, k) : nullptr;
    std::array<const double*, 3> ub_row{};
    for (int b = 0; b < Dim; ++b) ub_row[b] = velocity[b].pointer(i0, j, k);
    double* momentum_row = momentum.pointer(i0, j, k);
    std::array<const double*, 3> mf_row{};
    if constexpr (kCarried == Carried::FaceMassFlux)
      for (int b = 0; b < Dim; ++b) mf_row[b] = face_mass_flux[b].pointer(i0, j, k);
    double* mass_row = kWithMass ? mass.pointer(i0, j, k) : nullptr;
    double* upwind_row =
        kCarried == Carried::FaceMassFlux ? upwind_momentum.pointer(i0, j, k) : nullptr;
    double* dilatation_row = with_dilatation ? dilatation.pointer(i0, j, k) : nullptr;
    // The side of face n's control volume along b: + (plus) or -.
    auto side = [&](int n, int b, bool plus) {
      const double* qf = q_row + n;  // q at f; qf[s * m] is q at f + m e_b
      const std::ptrdiff_t s = q_step[b];
      SideFlux flux;
      if constexpr (kCarried == Carried::FaceMassFlux) {
        // The side's mass flux: the mean of the two face fluxes that bound it, on the stencil of
        // the transport velocity; ũ is taken upwind of the mass that crosses (no U needed).
        const double* mf = mf_row[b] + n;
        const std::ptrdiff_t up = mf_step[b], back = b == Axis ? 0 : mf_back[b];
        flux.mass = b == Axis ? (plus ? 0.5 * (mf[0] + mf[up]) : 0.5 * (mf[-up] + mf[0]))
                              : (plus ? 0.5 * (mf[up - back] + mf[up]) : 0.5 * (mf[-back] + mf[0]));
        const double m = flux.mass;
        const double q_side = plus ? vanLeerInterfaceValue(qf[-s], qf[0], qf[s], qf[2 * s], m)
                                   : vanLeerInterfaceValue(qf[-2 * s], qf[-s], qf[0], qf[s], m);
        flux.momentum = m * q_side;
        flux.upwind_momentum =
            m * (plus ? (m >= 0.0 ? qf[0] : qf[s]) : (m >= 0.0 ? qf[-s] : qf[0]));
        return flux;
      }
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
      double mass_sum = 0.0, momentum_sum = 0.0, dilatation_sum = 0.0, upwind_sum = 0.0;
      for (int b = 0; b < Dim; ++b) {
        const SideFlux plus = side(n, b, true);
        const SideFlux minus = b == 0 && n > 0 ? carried : side(n, b, false);
        if (b == 0) carried = plus;
        const double h = spacing[b];
        dilatation_sum += (plus.transport - minus.transport) / h;
        if constexpr (kWithMass) mass_sum += (plus.mass - minus.mass) / h;
        momentum_sum += (plus.momentum - minus.momentum) / h;
        if constexpr (kCarried == Carried::FaceMassFlux)
          upwind_sum += (plus.upwind_momentum - minus.upwind_momentum) / h;
      }
      if constexpr (kCarried == Carried::FaceMassFlux) upwind_row[n] = upwind_sum;
      if constexpr (kWithMass) mass_row[n] = mass_sum;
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
    advectiveFluxDivergence<Dim, Axis, Carried::Velocity>(
        spacing, faces, velocity, ConstFieldView(), {}, FieldView(), advection, FieldView());
  });
}

void massConsistentMomentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                                     const IndexBox& faces,
                                     const std::array<ConstFieldView, 3>& velocity,
                                     ConstFieldView face_density, FieldView mass_divergence,
                                     FieldView momentum_divergence,
                                     FieldView transport_divergence) {
  withDimensionAndAxis(dimension, axis, [&]<int Dim, int Axis>() {
    advectiveFluxDivergence<Dim, Axis, Carried::UpwindDensity>(
        spacing, faces, velocity, face_density, {}, mass_divergence, momentum_divergence,
        transport_divergence);
  });
}

void fluxConsistentMomentumAdvection(int dimension, int axis, const std::array<double, 3>& spacing,
                                     const IndexBox& faces,
                                     const std::array<ConstFieldView, 3>& velocity,
                                     const std::array<ConstFieldView, 3>& face_mass_flux,
                                     FieldView mass_divergence, FieldView momentum_divergence,
                                     FieldView upwind_momentum_divergence) {
  withDimensionAndAxis(dimension, axis, [&]<int Dim, int Axis>() {
    advectiveFluxDivergence<Dim, Axis, Carried::FaceMassFlux>(
        spacing, faces, velocity, ConstFieldView(), face_mass_flux, mass_divergence,
        momentum_divergence, FieldView(), upwind_momentum_divergence);
  });
}

AdvectedVelocity advectedVelocityWithinBounds(double rho_old, double rho_new, double u, double dt,
                                              double momentum_divergence,
                                              double upwind_momentum_divergence, double lower,
                                              double upper) {
  const double second_order = (rho_old * u - dt * momentum_divergence) / rho_new;
  if (second_order >= lower && second_order <= upper) return {second_order, false};
  const double first_order = (rho_old * u - dt * upwind_momentum_divergence) / rho_new;
  return {std::clamp(first_order, lower, upper), true};
}

}  // namespace granflow

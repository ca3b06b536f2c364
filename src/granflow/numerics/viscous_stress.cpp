#include "granflow/numerics/viscous_stress.hpp"

#include <algorithm>
#include <vector>

namespace granflow {
namespace {

using Index = GridIndex;

// Per face: the cells right (index f) and left (f - e_a) of the face in eta's storage; the stress
// differences read u_a and u_b around f. Pointers are set once per x row and stepped by the
// views' strides; the arithmetic is the per-index form's, in its order (the same bits).
template <int Dim, int Axis>
void viscousForceRows(const std::array<double, 3>& spacing, const IndexBox& faces,
                      const std::array<ConstFieldView, 3>& velocity, ConstFieldView eta,
                      ConstFieldView inverse_eta, FieldView force) {
  const ConstFieldView& ua = velocity[Axis];
  const double ha = spacing[Axis];
  const std::ptrdiff_t ua_a = ua.stride(Axis), eta_a = eta.stride(Axis);
  // Along each b: strides of u_a, of η (and 1/η, same storage) and of u_b; u_b's along a.
  std::array<std::ptrdiff_t, 3> ua_b{}, eta_b{}, ub_b{}, ub_a{};
  for (int b = 0; b < Dim; ++b) {
    ua_b[b] = ua.stride(b);
    eta_b[b] = eta.stride(b);
    ub_b[b] = velocity[b].stride(b);
    ub_a[b] = velocity[b].stride(Axis);
  }
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* ua_row = ua.pointer(i0, j, k);
    const double* eta_row = eta.pointer(i0, j, k);
    const double* inverse_row = inverse_eta.pointer(i0, j, k);
    std::array<const double*, 3> ub_row{};
    for (int b = 0; b < Dim; ++b) ub_row[b] = velocity[b].pointer(i0, j, k);
    double* force_row = force.pointer(i0, j, k);
    for (int n = 0; n < count; ++n) {
      const double* u = ua_row + n;       // u_a at the face
      const double* right = eta_row + n;  // η of the cell on the + side; right[-eta_a] the - side
      const double* r = inverse_row + n;  // 1/η of the same cells
      // Normal stress at the two cell centres.
      const double tau_right = 2.0 * right[0] * (u[ua_a] - u[0]) / ha;
      const double tau_left = 2.0 * right[-eta_a] * (u[0] - u[-ua_a]) / ha;
      double sum = (tau_right - tau_left) / ha;
      for (int b = 0; b < Dim; ++b) {
        if (b == Axis) continue;
        const double* ub = ub_row[b] + n;  // u_b at (a: cell right, b: face f)
        const double hb = spacing[b];
        const std::ptrdiff_t e = eta_b[b], l = eta_a, su = ua_b[b], sb = ub_b[b], sa = ub_a[b];
        // Edge above (+e_b/2) and below (-e_b/2) the face: harmonic means of left, right and
        // their neighbours along b.
        const double eta_up = harmonicMean4FromInverses(r[-l], r[0], r[e - l], r[e]);
        const double eta_down = harmonicMean4FromInverses(r[-l], r[0], r[-e - l], r[-e]);
        const double tau_up = eta_up * ((u[su] - u[0]) / hb + (ub[sb] - ub[sb - sa]) / ha);
        const double tau_down = eta_down * ((u[0] - u[-su]) / hb + (ub[0] - ub[-sa]) / ha);
        sum += (tau_up - tau_down) / hb;
      }
      force_row[n] = sum;
    }
  });
}

}  // namespace

void inverseViscosity(ConstFieldView eta, FieldView inverse) {
  const double* in = eta.data();
  double* out = inverse.data();
  const std::size_t n = eta.storage().count();
  for (std::size_t p = 0; p < n; ++p) out[p] = inverseForHarmonicMean(in[p]);
}

void viscousForce(int dimension, int axis, const std::array<double, 3>& spacing,
                  const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                  ConstFieldView eta, ConstFieldView inverse_eta, FieldView force) {
  withDimensionAndAxis(dimension, axis, [&]<int Dim, int Axis>() {
    viscousForceRows<Dim, Axis>(spacing, faces, velocity, eta, inverse_eta, force);
  });
}

void viscousForce(int dimension, int axis, const std::array<double, 3>& spacing,
                  const IndexBox& faces, const std::array<ConstFieldView, 3>& velocity,
                  ConstFieldView eta, FieldView force) {
  std::vector<double> inverse(eta.storage().count());
  const FieldView inverse_view(inverse.data(), eta.storage());
  inverseViscosity(eta, inverse_view);
  viscousForce(dimension, axis, spacing, faces, velocity, eta, inverse_view, force);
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

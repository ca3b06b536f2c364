#pragma once
// A conductivity tensor rotated in the x-z plane of a 2-D Richards case (soil keys anisotropy
// and anisotropy_angle). The soil's principal factors a1 (along its first principal axis, at
// angle φ from +x towards +z) and a2 (across it) give, in the grid's axes,
//
//   A = R(φ) diag(a1, a2) R(φ)ᵀ:   A_xx = a1 cos²φ + a2 sin²φ,   A_zz = a1 sin²φ + a2 cos²φ,
//                                   A_xz = (a1 − a2) sin φ cos φ,
//
// and the Darcy flux q = −K(h) A ∇(h + z): through a face normal to x, q_x = −K (A_xx ∂H/∂x +
// A_xz ∂H/∂z), the second term the cross flux an axis-aligned tensor (φ = 0) does not have.
// The trace a1 + a2 and the determinant a1 a2 do not depend on φ.

namespace granflow {

struct AnisotropyTensor2d {
  double xx = 1.0, zz = 1.0, xz = 0.0;
};

// A for principal factors `along` (a1) and `across` (a2) at `angle_degrees` (φ).
AnisotropyTensor2d rotatedAnisotropy(double along, double across, double angle_degrees);

}  // namespace granflow

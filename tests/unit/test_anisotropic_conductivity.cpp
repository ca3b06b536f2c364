// The rotated conductivity tensor of a 2-D soil (physics/anisotropic_conductivity.hpp).

#include <gtest/gtest.h>

#include <cmath>

#include "granflow/physics/anisotropic_conductivity.hpp"

namespace granflow {
namespace {

// At 0° the principal axes are the grid's: A = diag(a1, a2) exactly; at 90° they swap.
TEST(AnisotropicConductivity, AlignedAndTurned) {
  const AnisotropyTensor2d aligned = rotatedAnisotropy(1.0, 0.1, 0.0);
  EXPECT_EQ(aligned.xx, 1.0);
  EXPECT_EQ(aligned.zz, 0.1);
  EXPECT_EQ(aligned.xz, 0.0);
  const AnisotropyTensor2d turned = rotatedAnisotropy(1.0, 0.1, 90.0);
  EXPECT_NEAR(turned.xx, 0.1, 1e-15);
  EXPECT_NEAR(turned.zz, 1.0, 1e-15);
  EXPECT_NEAR(turned.xz, 0.0, 1e-15);
}

// At 30°: A_xx = cos² + 0.1 sin² = 0.775, A_zz = 0.325, A_xz = 0.9 sin cos = 0.9 √3 / 4; trace
// and determinant are those of diag(1, 0.1) at every angle; −φ flips the cross term only.
TEST(AnisotropicConductivity, RotatedBy30Degrees) {
  const AnisotropyTensor2d a = rotatedAnisotropy(1.0, 0.1, 30.0);
  EXPECT_NEAR(a.xx, 0.775, 1e-15);
  EXPECT_NEAR(a.zz, 0.325, 1e-15);
  EXPECT_NEAR(a.xz, 0.9 * std::sqrt(3.0) / 4.0, 1e-15);
  for (double angle : {-75.0, 10.0, 45.0, 120.0, 180.0}) {
    const AnisotropyTensor2d r = rotatedAnisotropy(1.0, 0.1, angle);
    EXPECT_NEAR(r.xx + r.zz, 1.1, 1e-15) << angle;
    EXPECT_NEAR(r.xx * r.zz - r.xz * r.xz, 0.1, 1e-15) << angle;
  }
  const AnisotropyTensor2d mirrored = rotatedAnisotropy(1.0, 0.1, -30.0);
  EXPECT_DOUBLE_EQ(mirrored.xx, a.xx);
  EXPECT_DOUBLE_EQ(mirrored.xz, -a.xz);
}

}  // namespace
}  // namespace granflow

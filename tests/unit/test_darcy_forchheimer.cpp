// physics/darcy_forchheimer: eqs 5.5-5.6 of the dissertation, k from K, Ergun's permeability.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/physics/darcy_forchheimer.hpp"

using namespace granflow;

TEST(DarcyForchheimer, UreaCoefficientsFromTable51) {
  // Table 5.1: n = 0.422, K = 8.51 mm/s; water 1000 kg/m³, 1e-3 Pa s, g = 9.81.
  const double k = permeabilityFromConductivity(8.51e-3, 1000.0, 1.0e-3, 9.81);
  EXPECT_NEAR(k, 8.6748e-10, 1e-14);  // the design brief's 8.7e-10 m²
  EXPECT_NEAR(conductivityFromPermeability(k, 1000.0, 1.0e-3, 9.81), 8.51e-3, 1e-15);
  const DragCoefficients c = dragCoefficients(0.422, k);
  EXPECT_NEAR(c.d, 0.422 / k, 1e-6 * c.d);
  EXPECT_NEAR(c.d, 4.8647e8, 1e4);  // "d ≈ 5e8 1/m²"
  EXPECT_NEAR(forchheimerFunction(0.422), 1.75 / std::sqrt(150.0 * std::pow(0.422, 3)), 1e-15);
  EXPECT_NEAR(forchheimerFunction(0.422), 0.52122, 1e-5);
  EXPECT_NEAR(c.f, 2.0 * 0.422 * 0.422 * 0.52122 / std::sqrt(k), 1e-4 * c.f);
}

TEST(DarcyForchheimer, LowSpeedIsDarcysLawForTheDarcyVelocity) {
  // Unit head gradient (G = ρ g): q = n u must be K.
  const double K = 8.51e-3, n = 0.422;
  const double k = permeabilityFromConductivity(K, 1000.0, 1.0e-3, 9.81);
  DragCoefficients linear = dragCoefficients(n, k);
  linear.f = 0.0;
  EXPECT_NEAR(n * steadySpeed(linear, 1000.0, 1.0e-3, 1000.0 * 9.81), K, 1e-15);
}

TEST(DarcyForchheimer, SteadySpeedBalancesTheDrive) {
  const DragCoefficients c = dragCoefficients(0.49, ergunPermeability(0.0159, 0.49));
  for (double drive : {1e-6, 1.0, 9810.0, 1e6}) {
    const double u = steadySpeed(c, 1000.0, 1.0e-3, drive);
    EXPECT_GT(u, 0.0);
    EXPECT_NEAR(-dragForce(c, 1000.0, 1.0e-3, u, u), drive, 1e-12 * drive);
  }
  EXPECT_EQ(steadySpeed(c, 1000.0, 1.0e-3, 0.0), 0.0);
}

TEST(DarcyForchheimer, ErgunPermeabilityOfLinsCrushedRock) {
  // D50 = 15.9 mm, n = 0.49: k = D² n³ / (150 (1 − n)²) = 7.623e-7 m², K ≈ 7.48 m/s.
  const double k = ergunPermeability(0.0159, 0.49);
  EXPECT_NEAR(k, 0.0159 * 0.0159 * std::pow(0.49, 3) / (150.0 * 0.51 * 0.51), 1e-20);
  EXPECT_NEAR(k, 7.6234e-7, 1e-10);
  EXPECT_NEAR(conductivityFromPermeability(k, 1000.0, 1.0e-3, 9.81), 7.4786, 1e-3);
}

TEST(DarcyForchheimer, ErgunInertialTermMatchesFn) {
  // With Ergun's k, ρ Fn/√k |q| q is Ergun's 1.75 ρ (1 − n)/(n³ D) |q| q (Fn's derivation).
  const double D = 0.002237, n = 0.422;
  const double k = ergunPermeability(D, n);
  EXPECT_NEAR(forchheimerFunction(n) / std::sqrt(k), 1.75 * (1.0 - n) / (n * n * n * D),
              1e-9 * forchheimerFunction(n) / std::sqrt(k));
}

TEST(DarcyForchheimer, RateAndForceOfTheRelativeVelocity) {
  const DragCoefficients c{2.0e8, 3.0e4};
  // a = (μ d + ½ ρ |w| f)/ρ, S = −ρ a w; w = u − Vp.
  const double a = dragRate(c, 1000.0, 1.0e-3, 0.01);
  EXPECT_DOUBLE_EQ(a, (1.0e-3 * 2.0e8 + 0.5 * 1000.0 * 0.01 * 3.0e4) / 1000.0);
  EXPECT_DOUBLE_EQ(dragForce(c, 1000.0, 1.0e-3, 0.01, -0.006), 1000.0 * a * 0.006);
  EXPECT_EQ(dragRate(DragCoefficients{}, 1000.0, 1.0e-3, 5.0), 0.0);  // no medium: no drag
}

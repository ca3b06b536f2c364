// The dilatancy law (physics/dilatancy.hpp): signs and limits, Carman-Kozeny, the exact
// relaxation, and a sheared layer at fixed confinement (issue 23).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "granflow/physics/dilatancy.hpp"
#include "granflow/physics/rheology.hpp"

namespace granflow {
namespace {

const double kInf = std::numeric_limits<double>::infinity();

// Rondon et al. (2011), shared/reference/dilatancy/README.md: glass beads in a water-Ucon mix.
constexpr double kBeadDiameter = 225e-6;      // m
constexpr double kBeadDensity = 2500.0;       // kg/m³
constexpr double kFluidViscosity = 1.212e-2;  // Pa s (ν_f 1.2e-5 m²/s × 1010 kg/m³)

TEST(DilatancyLaw, DefaultsAreTheLiteratureValues) {
  const DilatancyLaw law;
  EXPECT_EQ(law.dilatancy_coefficient, 4.09);     // Pailha & Pouliquen (2009)
  EXPECT_EQ(law.critical_solid_fraction, 0.585);  // Boyer et al. (2011)
  EXPECT_EQ(law.shear_number_coefficient, 1.0);
  EXPECT_EQ(law.regime, DilatancyRegime::Viscous);
}

TEST(DilatancyLaw, NoDilationAtTheEquilibriumPacking) {
  const DilatancyLaw law;
  const double phi_eq = equilibriumSolidFraction(law, 0.01);
  const double tan_psi = dilatancyAngleTangent(law, phi_eq, phi_eq);
  EXPECT_EQ(tan_psi, 0.0);
  EXPECT_EQ(solidFractionRate(phi_eq, 5.0, tan_psi), 0.0);
  EXPECT_EQ(grainVolumeSource(phi_eq, 0.0), 0.0);
  EXPECT_EQ(frictionWithDilatancy(0.4, tan_psi), 0.4);
}

TEST(DilatancyLaw, DenseDilatesAndLooseContractsUnderShear) {
  const DilatancyLaw law;
  const double shear_rate = 2.0;                              // 1/s
  const double phi_eq = equilibriumSolidFraction(law, 0.01);  // 0.585 / 1.01
  EXPECT_NEAR(phi_eq, 0.585 / 1.01, 1e-15);
  // Dense, φ = 0.60 > φ_eq: tan ψ > 0, Dφ/Dt < 0, the skeleton gains volume, friction rises.
  const double dense = dilatancyAngleTangent(law, 0.60, phi_eq);
  EXPECT_NEAR(dense, 4.09 * (0.60 - 0.585 / 1.01), 1e-15);
  EXPECT_GT(dense, 0.0);
  const double dense_rate = solidFractionRate(0.60, shear_rate, dense);
  EXPECT_NEAR(dense_rate, -0.60 * 2.0 * 4.09 * (0.60 - 0.585 / 1.01), 1e-14);
  EXPECT_LT(dense_rate, 0.0);
  EXPECT_NEAR(grainVolumeSource(0.60, dense_rate), shear_rate * dense, 1e-14);
  EXPECT_GT(frictionWithDilatancy(0.4, dense), 0.4);
  // Loose, φ = 0.55 < φ_eq: the opposite signs.
  const double loose = dilatancyAngleTangent(law, 0.55, phi_eq);
  EXPECT_LT(loose, 0.0);
  EXPECT_GT(solidFractionRate(0.55, shear_rate, loose), 0.0);
  EXPECT_LT(grainVolumeSource(0.55, solidFractionRate(0.55, shear_rate, loose)), 0.0);
  EXPECT_LT(frictionWithDilatancy(0.4, loose), 0.4);
  // Without shear nothing changes, dense or loose.
  EXPECT_EQ(solidFractionRate(0.60, 0.0, dense), 0.0);
  EXPECT_EQ(solidFractionRate(0.55, 0.0, loose), 0.0);
}

TEST(DilatancyFriction, AddsTanPsiAndNeverGoesNegative) {
  EXPECT_NEAR(frictionWithDilatancy(0.7, 0.2), 0.9, 1e-15);
  EXPECT_NEAR(frictionWithDilatancy(0.7, -0.3), 0.4, 1e-15);
  EXPECT_EQ(frictionWithDilatancy(0.7, -0.7), 0.0);
  EXPECT_EQ(frictionWithDilatancy(0.7, -1.5), 0.0);  // liquefied: no friction, not a negative one
  EXPECT_EQ(frictionWithDilatancy(0.0, -0.1), 0.0);
}

// The mixture's rheology (eq 6.7) with μ → max(μ + tan ψ, 0): η = (c + μ p_eff)/s + k s^(n−1).
TEST(DilatancyFriction, SaturatedMixtureViscosityTakesTanPsi) {
  const double mu = frictionCoefficientFromAngleDegrees(35.0), c = 0.5, k = 0.3, n = 0.33;
  const Regularisation regularisation;                // δ 1e-6 1/s, η in [1e-3, 1e5] Pa s
  const RheologyState state{2.0, 600.0, 450.0, 1.0};  // ‖D‖ 2/s, p_eff 150 Pa
  const double s = 2.0 + regularisation.strain_rate_floor;
  const auto expected = [&](double friction) {
    return (c + friction * 150.0) / s + k * std::pow(s, n - 1.0);
  };
  const RheologyModel constant = SaturatedMixture{ConstantFriction{mu}, c, k, n};
  // tan ψ = 0 is the model without dilatancy, bit for bit (η and its derivative).
  const RheologyResult plain = effectiveViscosity(constant, state, regularisation);
  const RheologyResult zero = effectiveViscosity(constant, state, regularisation, 0.0);
  EXPECT_EQ(zero.eta, plain.eta);
  EXPECT_EQ(zero.d_eta_d_strain_rate, plain.d_eta_d_strain_rate);
  EXPECT_NEAR(plain.eta, expected(mu), 1e-12 * plain.eta);
  for (double tan_psi : {0.3, -0.2, -mu - 0.4}) {
    const double eta = effectiveViscosity(constant, state, regularisation, tan_psi).eta;
    EXPECT_NEAR(eta, expected(std::max(mu + tan_psi, 0.0)), 1e-12 * eta) << "tan psi " << tan_psi;
  }
  // Dense stiffer, loose softer; past −μ only the cohesion and the power law are left.
  EXPECT_GT(effectiveViscosity(constant, state, regularisation, 0.3).eta, plain.eta);
  EXPECT_LT(effectiveViscosity(constant, state, regularisation, -0.2).eta, plain.eta);
  EXPECT_EQ(effectiveViscosity(constant, state, regularisation, -mu - 0.4).eta,
            effectiveViscosity(constant, state, regularisation, -mu - 1.0).eta);

  // μ(I) (4.19) + tan ψ, its derivative ∂η/∂‖D‖ against a central difference (h = 1e-6 /s).
  const MuOfI grains{0.38, 0.64, 0.28, 2.867e-3, 1422.0};
  const RheologyModel mu_of_i = SaturatedMixture{grains, c, k, n};
  const double inertial = inertialNumber(s, 150.0, grains.grain_diameter, grains.grain_density);
  const double mu_i = muOfI(inertial, grains.mu_s, grains.mu_2, grains.i0);
  EXPECT_EQ(effectiveViscosity(mu_of_i, state, regularisation, 0.0).eta,
            effectiveViscosity(mu_of_i, state, regularisation).eta);
  for (double tan_psi : {0.25, -0.1, -1.0}) {
    const RheologyResult r = effectiveViscosity(mu_of_i, state, regularisation, tan_psi);
    EXPECT_NEAR(r.eta, expected(std::max(mu_i + tan_psi, 0.0)), 1e-12 * r.eta);
    const double h = 1e-6;
    RheologyState up = state, down = state;
    up.strain_rate_norm += h;
    down.strain_rate_norm -= h;
    const double derivative = (effectiveViscosity(mu_of_i, up, regularisation, tan_psi).eta -
                               effectiveViscosity(mu_of_i, down, regularisation, tan_psi).eta) /
                              (2.0 * h);
    EXPECT_NEAR(r.d_eta_d_strain_rate, derivative, 1e-6 * std::abs(derivative))
        << "tan psi " << tan_psi;
  }
}

TEST(DilatancyLaw, EquilibriumPackingLimits) {
  const DilatancyLaw law{4.09, 0.585, 1.0, DilatancyRegime::Viscous};
  EXPECT_EQ(equilibriumSolidFraction(law, 0.0), 0.585);  // quasi-static: φ_c
  EXPECT_NEAR(equilibriumSolidFraction(law, 1e-12), 0.585, 1e-12);
  EXPECT_EQ(equilibriumSolidFraction(law, kInf), 0.0);  // unconfined
  EXPECT_NEAR(equilibriumSolidFraction(law, 1e6), 0.585e-6, 1e-12);
  EXPECT_NEAR(equilibriumSolidFraction({4.09, 0.585, 2.0, DilatancyRegime::Viscous}, 0.5),
              0.585 / 2.0, 1e-15);
  double previous = 1.0;
  for (double x : {0.0, 1e-4, 1e-2, 0.1, 1.0, 10.0}) {  // falls as the shear number grows
    const double phi_eq = equilibriumSolidFraction(law, x);
    EXPECT_LT(phi_eq, previous) << "X = " << x;
    previous = phi_eq;
  }
}

TEST(DilatancyLaw, ViscousNumber) {
  EXPECT_NEAR(viscousNumber(1.2e-2, 3.0, 90.0), 1.2e-2 * 3.0 / 90.0, 1e-18);
  EXPECT_EQ(viscousNumber(1.2e-2, 0.0, 90.0), 0.0);
  EXPECT_EQ(viscousNumber(1.2e-2, 0.0, 0.0), 0.0);   // at rest, confined or not
  EXPECT_EQ(viscousNumber(1.2e-2, 3.0, 0.0), kInf);  // sheared and unconfined
  EXPECT_EQ(viscousNumber(1.2e-2, 3.0, -5.0), kInf);
}

TEST(DilatancyLaw, CombinedShearNumberLimits) {
  EXPECT_EQ(combinedShearNumber(0.3, 0.0), 0.3);                        // inertial limit: I
  EXPECT_NEAR(combinedShearNumber(0.0, 0.02), std::sqrt(0.04), 1e-16);  // viscous: sqrt(2 I_v)
  EXPECT_NEAR(combinedShearNumber(0.3, 0.02), std::sqrt(0.09 + 0.04), 1e-16);
  EXPECT_EQ(combinedShearNumber(0.0, 0.0), 0.0);
  DilatancyLaw law;
  law.regime = DilatancyRegime::Viscous;
  EXPECT_EQ(shearNumber(law, 0.3, 0.02), 0.02);
  law.regime = DilatancyRegime::Inertial;
  EXPECT_EQ(shearNumber(law, 0.3, 0.02), 0.3);
  law.regime = DilatancyRegime::Combined;
  EXPECT_NEAR(shearNumber(law, 0.3, 0.02), std::sqrt(0.13), 1e-16);
}

TEST(DilatancyLaw, CarmanKozenyValues) {
  // d = 225 µm: d² = 5.0625e-8 m²; φ = 0.6: 0.4³ = 0.064, 180 × 0.36 = 64.8 → 5.0e-11 m².
  EXPECT_NEAR(carmanKozenyPermeability(225e-6, 0.60), 5.0e-11, 1e-24);
  // φ = 0.55: 5.0625e-8 × 0.091125 / (180 × 0.3025) = 4.613203125e-9 / 54.45.
  EXPECT_NEAR(carmanKozenyPermeability(225e-6, 0.55), 4.613203125e-9 / 54.45, 1e-24);
  // PET pellets of the saturated case, d = 2.867 mm, φ = 0.66: 8.219689e-6 × 0.039304 / 78.408.
  EXPECT_NEAR(carmanKozenyPermeability(2.867e-3, 0.66), 8.219689e-6 * 0.039304 / 78.408, 1e-20);
  // k ∝ d², and the denser packing is the less permeable one.
  EXPECT_NEAR(carmanKozenyPermeability(450e-6, 0.60), 4.0 * 5.0e-11, 1e-23);
  EXPECT_LT(carmanKozenyPermeability(225e-6, 0.60), carmanKozenyPermeability(225e-6, 0.55));
  EXPECT_EQ(carmanKozenyPermeability(225e-6, 1.0), 0.0);
}

TEST(DilatancyLaw, RelaxedSolidFractionSolvesTheRateLaw) {
  const DilatancyLaw law;
  const double shear_rate = 3.0, phi_eq = 0.57;
  const double a = law.dilatancy_coefficient * shear_rate;
  const auto rate = [&](double phi) {
    return solidFractionRate(phi, shear_rate, dilatancyAngleTangent(law, phi, phi_eq));
  };
  for (double phi0 : {0.62, 0.52}) {
    EXPECT_EQ(relaxedSolidFraction(phi0, phi_eq, a, 0.0), phi0);  // bit for bit
    EXPECT_EQ(relaxedSolidFraction(phi0, phi_eq, 0.0, 10.0), phi0);
    for (double t : {0.01, 0.1, 0.5}) {
      // The derivative (central difference, h = 1e-5 s) is the law's rate at φ(t).
      const double h = 1e-5;
      const double derivative = (relaxedSolidFraction(phi0, phi_eq, a, t + h) -
                                 relaxedSolidFraction(phi0, phi_eq, a, t - h)) /
                                (2.0 * h);
      EXPECT_NEAR(derivative, rate(relaxedSolidFraction(phi0, phi_eq, a, t)), 1e-8)
          << "phi0 " << phi0 << " t " << t;
      // Two steps make one: the exact flow has the semigroup property.
      EXPECT_NEAR(relaxedSolidFraction(relaxedSolidFraction(phi0, phi_eq, a, t), phi_eq, a, t),
                  relaxedSolidFraction(phi0, phi_eq, a, 2.0 * t), 1e-15);
    }
    // Monotone towards φ_eq, never across it, even over a step of 14 relaxation times.
    const double later = relaxedSolidFraction(phi0, phi_eq, a, 2.0);
    EXPECT_EQ(later > phi_eq, phi0 > phi_eq);
    EXPECT_LT(std::abs(later - phi_eq), 1e-6);
    EXPECT_NEAR(relaxedSolidFraction(phi0, phi_eq, a, 1e6), phi_eq, 1e-15);
  }
  // φ_eq = 0 (unconfined): dφ/dt = −a φ², φ = φ0 / (1 + φ0 a t).
  EXPECT_NEAR(relaxedSolidFraction(0.6, 0.0, a, 0.2), 0.6 / (1.0 + 0.6 * a * 0.2), 1e-15);
  // The small-x branch joins the general one continuously.
  EXPECT_NEAR(relaxedSolidFraction(0.6, 1e-14, a, 0.2), 0.6 / (1.0 + 0.6 * a * 0.2), 1e-12);
}

// ---- A sheared layer at fixed confining pressure (the unit test) -------------------
//
// Set-up: a layer of Rondon's glass beads (d 225 µm, ρs 2500 kg/m³) in their fluid
// (η_f = 12.12 mPa s), H0 = 1 cm thick on an impermeable bed, under a drained fluid reservoir
// at its top, sheared uniformly at γ̇ = 1/s under a fixed effective confining pressure
// p_eff = 50 Pa (the suction is computed from the dilation but not fed back into p_eff: one-way,
// which is what "fixed confining pressure" means). Every quantity is uniform in the layer, so
// this is a 0-D problem for φ(t) and a 1-D one for the pore pressure.
//
// (a) φ(t): dφ/dt = −φ γ̇ K (φ − φ_eq), φ_eq = φ_c / (1 + b X) with X = I_v or I fixed. RK4 on
//     the module's rate function must converge at 4th order to relaxedSolidFraction and end at
//     φ_eq(I).
// (b) Volume: the grains keep their volume per bed area, so H(t) = H0 φ0 / φ(t); integrating
//     dH/dt = ∫ ∇·u_s dz = H ∇·u_s (grainVolumeSource) must give it, and the fluid drawn in
//     through the top is H(t) − H0.
// (c) Suction: the mixture's volume flux is 0 (impermeable bed, incompressible constituents), so
//     the Darcy flux q = (1 − φ)(u_f − u_s) = −u_s = −ε̇ z with ε̇ = ∇·u_s; Darcy's law
//     q = −(k/η_f) dp_e/dz with p_e(H) = 0 gives p_e(z) = −η_f ε̇ (H² − z²)/(2k), basal suction
//     −η_f ε̇ H²/(2k) with Carman-Kozeny k(φ). A finite-volume Darcy solve of the layer (cell
//     pressures, face fluxes from the cells' sources) must converge to it at 2nd order.

struct ShearedLayer {
  DilatancyLaw law;
  double shear_rate = 1.0;           // 1/s
  double confining_pressure = 50.0;  // p_eff, Pa
  double height = 0.01;              // H0, m
  double phi_eq() const {
    const double viscous = viscousNumber(kFluidViscosity, shear_rate, confining_pressure);
    const double inertial =
        shear_rate * kBeadDiameter / std::sqrt(confining_pressure / kBeadDensity);
    return equilibriumSolidFraction(law, shearNumber(law, inertial, viscous));
  }
  double rate(double phi) const {
    return solidFractionRate(phi, shear_rate, dilatancyAngleTangent(law, phi, phi_eq()));
  }
};

// RK4 of dy/dt = f(y) from y0 over [0, t_end] in n steps, with the values after each step.
std::vector<double> rungeKutta(const std::function<double(double, double)>& f, double y0,
                               double t_end, int n) {
  std::vector<double> ys;
  const double dt = t_end / n;
  double y = y0;
  for (int s = 0; s < n; ++s) {
    const double t = s * dt;
    const double k1 = f(t, y), k2 = f(t + dt / 2, y + dt / 2 * k1),
                 k3 = f(t + dt / 2, y + dt / 2 * k2), k4 = f(t + dt, y + dt * k3);
    y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    ys.push_back(y);
  }
  return ys;
}

double maxRelaxationError(const ShearedLayer& layer, double phi0, double t_end, int n) {
  const double a = layer.law.dilatancy_coefficient * layer.shear_rate;
  const std::vector<double> phis =
      rungeKutta([&](double, double phi) { return layer.rate(phi); }, phi0, t_end, n);
  double worst = 0.0;
  for (int s = 0; s < n; ++s)
    worst = std::max(worst,
                     std::abs(phis[static_cast<std::size_t>(s)] -
                              relaxedSolidFraction(phi0, layer.phi_eq(), a, (s + 1) * t_end / n)));
  return worst;
}

TEST(DilatancyShearedLayer, RelaxesToTheSteadyStateOfEachRegime) {
  for (DilatancyRegime regime :
       {DilatancyRegime::Viscous, DilatancyRegime::Inertial, DilatancyRegime::Combined}) {
    ShearedLayer layer;
    layer.law.regime = regime;
    // The analytic steady state of each regime, from the set-up's numbers.
    const double iv = kFluidViscosity * 1.0 / 50.0;                   // 2.424e-4
    const double i = 1.0 * kBeadDiameter / std::sqrt(50.0 / 2500.0);  // 1.591e-3
    const double x = regime == DilatancyRegime::Viscous    ? iv
                     : regime == DilatancyRegime::Inertial ? i
                                                           : std::sqrt(i * i + 2.0 * iv);
    EXPECT_NEAR(layer.phi_eq(), 0.585 / (1.0 + x), 1e-15);
    for (double phi0 : {0.60, 0.55}) {  // dense and loose
      // 10 s at a φ_eq ≈ 2.4/s: e^(-24) of the initial gap is left.
      const std::vector<double> phis =
          rungeKutta([&](double, double phi) { return layer.rate(phi); }, phi0, 10.0, 1000);
      EXPECT_NEAR(phis.back(), layer.phi_eq(), 1e-10 * layer.phi_eq());
      for (std::size_t s = 1; s < phis.size(); ++s)  // monotone towards φ_eq
        ASSERT_LE(std::abs(phis[s] - layer.phi_eq()), std::abs(phis[s - 1] - layer.phi_eq()));
      const double coarse = maxRelaxationError(layer, phi0, 2.0, 20);
      const double fine = maxRelaxationError(layer, phi0, 2.0, 40);
      EXPECT_LT(fine, 1e-6);
      EXPECT_GT(coarse / fine, 12.0) << "RK4 should converge at 4th order to the exact φ(t)";
    }
  }
}

TEST(DilatancyShearedLayer, KeepsItsGrainVolume) {
  const ShearedLayer layer;
  const double a = layer.law.dilatancy_coefficient * layer.shear_rate;
  for (double phi0 : {0.60, 0.55}) {
    const auto phi = [&](double t) { return relaxedSolidFraction(phi0, layer.phi_eq(), a, t); };
    // dH/dt = H ∇·u_s at the exact φ(t).
    const std::vector<double> heights = rungeKutta(
        [&](double t, double h) {
          const double p = phi(t);
          return h * grainVolumeSource(p, layer.rate(p));
        },
        layer.height, 3.0, 600);
    const double expected = layer.height * phi0 / phi(3.0);
    EXPECT_NEAR(heights.back(), expected, 1e-12 * expected);
    // Dense: the layer swells and draws fluid in; loose: it settles and expels it.
    EXPECT_EQ(heights.back() > layer.height, phi0 > layer.phi_eq());
  }
}

// Basal excess pore pressure of the layer by finite volumes on n cells: Darcy fluxes at the faces
// from the cells' volume sources (q(0) = 0), p_e = 0 at the top, cell pressures by integrating
// dp/dz = −(η/k) q between centres (half a cell at the top); the basal cell's pressure.
double discreteBasalPressure(double height, double volume_source, double permeability, int n) {
  const double h = height / n;
  double q = -volume_source * height;  // at the top face
  // Going down by Δz changes p by −(dp/dz) Δz = (η/k) q Δz.
  double p = (kFluidViscosity / permeability) * q * h / 2;  // the top cell's centre
  for (int c = n - 1; c > 0; --c) {
    q += volume_source * h;  // the face below the cell above
    p += (kFluidViscosity / permeability) * q * h;
  }
  return p;
}

TEST(DilatancyShearedLayer, SuctionWhileDilatingIsDarcys) {
  const ShearedLayer layer;
  for (double phi0 : {0.60, 0.55}) {
    const double source = grainVolumeSource(phi0, layer.rate(phi0));  // ∇·u_s at t = 0
    EXPECT_NEAR(source, layer.shear_rate * 4.09 * (phi0 - layer.phi_eq()), 1e-14);
    const double k = carmanKozenyPermeability(kBeadDiameter, phi0);
    const double height = layer.height;
    // The analytic basal pressure at the basal cell's centre z = h/2 of the n-cell solve.
    const auto analytic = [&](int n) {
      const double z = height / n / 2;
      return -kFluidViscosity * source * (height * height - z * z) / (2.0 * k);
    };
    const double coarse = std::abs(discreteBasalPressure(height, source, k, 20) - analytic(20));
    const double fine = std::abs(discreteBasalPressure(height, source, k, 40) - analytic(40));
    EXPECT_LT(fine, 1e-3 * std::abs(analytic(40)));
    EXPECT_NEAR(coarse / fine, 4.0, 0.05);
    const double basal = -kFluidViscosity * source * height * height / (2.0 * k);
    EXPECT_EQ(basal<0.0, phi0> layer.phi_eq()) << "dense: suction; loose: excess pressure";
    // The numbers (φ0 0.60: k 5.0e-11 m², ∇·u_s 0.0619/s, −751 Pa; 0.55: 8.5e-11 m², −0.143/s,
    // +1020 Pa).
    EXPECT_NEAR(basal,
                -kFluidViscosity * 4.09 * (phi0 - 0.585 / (1.0 + kFluidViscosity / 50.0)) * 1e-4 /
                    (2.0 * k),
                1e-12 * std::abs(basal));
  }
}

}  // namespace
}  // namespace granflow

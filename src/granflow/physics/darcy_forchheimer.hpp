#pragma once
// Equations of Pophet (2019) here (docs/equations.md), one a line, and what implements them:
//   eq 5.3   F_n = 1.75 / √(150 n³) and the resistance terms of F         forchheimerFunction
//   eq 5.4b  the sink S of the porous momentum equation                   dragForce, dragRate
//   eq 5.5   S = −(μ d + ½ ρ |u − Vp| f)(u − Vp)                          dragForce, dragRate
//   eq 5.6   d = n / k,  f = 2 n² Fn / √k                                  dragCoefficients
//   eq 6.12  the drag −(μ n / k)(u_w − u_s) of the pore water (Vp = u_s)   dragRate
// (the solver that applies them: solvers/porous_medium.hpp, PorousMedium::applyImplicitDrag).
// Darcy-Forchheimer drag of a porous medium on the pore fluid, pure functions (dissertation §5.1,
// after Wang et al. 2015, "Macroscopic equations for incompressible flow in a moving porous
// medium"; design brief §3). u is the INTRINSIC (pore) velocity, Vp the medium's velocity:
//   S = −(μ d + ½ ρ |u − Vp| f)(u − Vp)                              (eq 5.5)
//   d = n / k,   f = 2 n² Fn / √k                                    (eq 5.6)
//   Fn = 1.75 / √(150 n³)                                            (below eq 5.3)
// k is the intrinsic permeability (m²), n the porosity. Eqs 5.3/5.5 give, for steady uniform flow
// with the Darcy (superficial) velocity q = n u:
//   −∇p + ρ g = (μ/k) q + ρ (Fn/√k) |q| q                            (Forchheimer, eq 2.18)
// With the hydraulic conductivity K (m/s) of a test with water:  k = K μ / (ρ g).
// Packed grains (Kozeny-Carman with Ergun's constant 150; Ergun 1952, Chem. Eng. Prog. 48, 89):
//   k = D² n³ / (150 (1 − n)²),
// the relation from which Fn above follows (Ergun's inertial coefficient 1.75 (1 − n)/(n³ D)
// written with this k), so a grain-size case uses one consistent Ergun law.

namespace granflow {

// Fn = 1.75 / √(150 n³) (dimensionless), n in (0, 1].
double forchheimerFunction(double porosity);

struct DragCoefficients {
  double d = 0.0;  // linear (Darcy) coefficient n / k, 1/m²
  double f = 0.0;  // quadratic (Forchheimer) coefficient 2 n² Fn / √k, 1/m
};

// d and f of eq 5.6 from the porosity and the intrinsic permeability k (m², > 0).
DragCoefficients dragCoefficients(double porosity, double permeability);

// k = K μ / (ρ g): intrinsic permeability (m²) from a hydraulic conductivity K (m/s) measured
// with a fluid of density ρ and viscosity μ under gravity g (m/s²).
double permeabilityFromConductivity(double conductivity, double density, double viscosity,
                                    double gravity);
// K = k ρ g / μ, the inverse.
double conductivityFromPermeability(double permeability, double density, double viscosity,
                                    double gravity);

// Kozeny-Carman-Ergun permeability k = D² n³ / (150 (1 − n)²), m², from the grain diameter D (m;
// D50 of the cases) and the porosity n in (0, 1).
double ergunPermeability(double grain_diameter, double porosity);

// The drag as a rate: S = −ρ a (u − Vp) with a = (μ d + ½ ρ |u − Vp| f) / ρ, in 1/s. The solver
// treats a as the linearised (Picard) coefficient of an implicit update.
double dragRate(const DragCoefficients& c, double density, double viscosity, double relative_speed);

// One component of S (eq 5.5), N/m³, for the relative speed |u − Vp| and the component u − Vp.
double dragForce(const DragCoefficients& c, double density, double viscosity, double relative_speed,
                 double relative_component);

// The intrinsic speed u ≥ 0 of steady uniform flow driven by the force per volume G ≥ 0 (N/m³,
// the driving −∂p/∂s + ρ g_s): the positive root of μ d u + ½ ρ f u² = G.
double steadySpeed(const DragCoefficients& c, double density, double viscosity, double drive);

}  // namespace granflow

#pragma once
// Equations of Pophet (2019) here (docs/equations.md), one a line, and what implements them:
//   eq 5.10  C(h) = ∂θ/∂h                        evaluateSoil (capacity), moistureCapacity
//   eq 5.11  θ(h), van Genuchten                 evaluateSoil (theta), waterContent
//   eq 5.12  k_r = K/Ks, Mualem                  evaluateSoil (conductivity), conductivity
//   eqs 5.7, 5.9  S_w = θ/θs of the storage term  saturation (the equations: solvers/richards.hpp)
//   eq 5.8 (the saturation-based form, with D(θ)) is not implemented.
// Soil-water retention and unsaturated conductivity, pure functions of the pressure head h (m,
// negative when unsaturated). Dissertation §2.6 and §5.2.2; every model is θ = θs and K = Ks for
// h >= 0, and S_w = θ / θs (θs taken as the porosity).
//
//   van Genuchten-Mualem (van Genuchten 1980; eqs 5.11-5.12), m = 1 − 1/n:
//     Se = [1 + (α|h|)^n]^(−m),   θ = θr + (θs − θr) Se                                  (5.11)
//     K  = Ks Se^(1/2) [1 − (1 − Se^(1/m))^m]^2                                          (5.12)
//   Brooks-Corey (1964) with Burdine's conductivity, air-entry head h_b > 0:
//     Se = (h_b / |h|)^λ for |h| > h_b (else 1),   K = Ks Se^(3 + 2/λ)
//   Haverkamp et al. (1977), as in Celia et al. (1990) problem 1, with s = |h| / head_scale
//   (head_scale = 0.01 m when α, A are the usual values for h in cm):
//     θ = θr + α (θs − θr) / (α + s^β),   K = Ks A / (A + s^γ)
//
// C(h) = dθ/dh (eq 5.10) and dK/dh are analytic; tests check them against finite differences.
// The specific storage Ss (1/m) is carried here but enters the equations in the solver
// (Ss S_w ∂h/∂t, eqs 5.7 and 5.9).

#include <array>
#include <string>

namespace granflow {

enum class RetentionModel { VanGenuchten, BrooksCorey, Haverkamp };

struct SoilHydraulics {
  RetentionModel model = RetentionModel::VanGenuchten;
  double theta_r = 0.0;                 // residual water content (-)
  double theta_s = 0.0;                 // saturated water content (-), > theta_r
  double saturated_conductivity = 0.0;  // Ks, m/s (> 0)
  double specific_storage = 0.0;        // Ss, 1/m (>= 0)
  // van Genuchten: alpha (1/m), n (> 1). Haverkamp: alpha (head_scale^β), beta.
  double alpha = 0.0, n = 0.0;
  double air_entry = 0.0, lambda = 0.0;     // Brooks-Corey: h_b (m, > 0), λ (> 0)
  double beta = 0.0, a = 0.0, gamma = 0.0;  // Haverkamp exponents and A
  double head_scale = 1.0;                  // Haverkamp: metres per unit of s
  // Conductivity along each grid axis over K(h): a tensor aligned with the axes (layered fills,
  // K_h != K_v), K_a = anisotropy[a] K(h); all 1 for an isotropic soil. Used by the solver's
  // face fluxes, not by the functions here.
  std::array<double, 3> anisotropy{1.0, 1.0, 1.0};
  // 2-D only: the angle (degrees, from +x towards +z) of the principal axis that anisotropy[0]
  // applies along; anisotropy[1] applies across it (physics/anisotropic_conductivity.hpp). 0:
  // the axis-aligned tensor.
  double anisotropy_angle = 0.0;
};

// Everything the Richards residual and its Jacobian need at one head.
struct SoilPoint {
  double theta = 0.0;          // θ(h)
  double capacity = 0.0;       // C(h) = dθ/dh, 1/m
  double conductivity = 0.0;   // K(h), m/s
  double dconductivity = 0.0;  // dK/dh, 1/s
};

SoilPoint evaluateSoil(const SoilHydraulics& soil, double h);
inline double waterContent(const SoilHydraulics& s, double h) {
  return evaluateSoil(s, h).theta;
}
inline double moistureCapacity(const SoilHydraulics& s, double h) {
  return evaluateSoil(s, h).capacity;
}
inline double conductivity(const SoilHydraulics& s, double h) {
  return evaluateSoil(s, h).conductivity;
}
inline double saturation(const SoilHydraulics& s, double h) {
  return evaluateSoil(s, h).theta / s.theta_s;
}

// Empty if the parameters are valid for the model, else a message naming the parameter.
std::string validationError(const SoilHydraulics& soil);

}  // namespace granflow

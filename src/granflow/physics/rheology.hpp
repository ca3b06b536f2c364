#pragma once
// Equations of Pophet (2019) here (docs/equations.md), one a line, and what implements them:
//   eq 4.16  σ = −p I + τ                        (none here: −∇p and ∇·τ are the solver's)
//   eq 4.17  τ = 2 η_eff D, ‖τ‖ = η ‖D‖           stressNorm, strainRateNorm (‖D‖)
//   eq 4.18  η_eff = μ p / ‖D‖                    effectiveViscosity (ConstantFriction)
//   eq 4.19  μ(I)                                 muOfI (effectiveViscosity: MuOfI)
//   eq 4.20  I = ‖D‖ d / sqrt(p/ρp)               inertialNumber
//   eq 4.22  F(‖τ‖, p) = ‖τ‖ − μ p                yieldFunction, rheologyDiagnostics
//   eq 6.6   η_eff = μ p / ‖D‖ (as 4.18)          effectiveViscosity (ConstantFriction)
//   eq 6.7   η_eff = c + μ p_eff/‖D‖ + k ‖D‖^(n−1) effectiveViscosity (SaturatedMixture)
//   eq 6.9   τ = (σ − σ_s) tan φ, the yield stress c + μ p_eff
//                                                 effectiveViscosity (SaturatedMixture)
// Effective viscosity of the heavy phase (grains, mixture or a viscous fluid), pure functions.
// Everything lives at cell centres of the MAC cell, as η, p and γ do (design brief §3).
//
// Dissertation (Pophet 2019) §4.4 and §6.1.2:
//   σ = −p I + τ                                                  (4.16)  Pa
//   τ = 2 η_eff(‖D‖, p) D                                          (4.17)  Pa
//   η_eff = μ p / ‖D‖                                              (4.18)  Pa s
//   μ(I) = μs + (μ2 − μs) / (I0/I + 1)                             (4.19)  −
//   I = ‖D‖ d / sqrt(p/ρp)                                         (4.20)  −
//   F(‖τ‖, p) = ‖τ‖ − μ p      (at rest iff F ≤ 0)                 (4.22)  Pa
//   η_eff = c + μ p_eff/‖D‖ + k ‖D‖^(n−1),   p_eff = p − p_w       (6.7)   Pa s
// with D = (∇u + ∇uᵀ)/2 (1/s) and, exactly as §4.4 defines it, ‖D‖ = sqrt(2 D_ij D_ij) (1/s), so
// that ‖D‖ is the shear rate du/dz in simple shear. The stress norm consistent with (4.17) and this
// ‖D‖ is ‖τ‖ = sqrt(τ_ij τ_ij / 2) = η ‖D‖: on (4.18) the yield surface ‖τ‖ = μ p is recovered.
//
// Known slip in (6.7): the text adds the cohesion c (Pa) to a viscosity (Pa s). This module uses
// the dimensionally consistent η_eff = (c + μ p_eff)/‖D‖ + k ‖D‖^(n−1), i.e. a Herschel-Bulkley
// fluid whose yield stress c + μ p_eff is cohesive plus frictional (Terzaghi effective pressure).
//
// Confining pressure of the frictional models: Terzaghi's effective pressure p − p_w with p_w the
// pressure of the fluid in the pores, for dry grains too. Dry grains are surrounded by air, whose
// hydrostatic pressure confines them no more than the atmosphere does: the solver passes the air
// at rest as p_w (TwoPhaseSolver), so that grains at the free surface are unconfined, p − p_w = 0,
// whatever the height of air above them. (With p alone a column of ρ_air g H_air would press on
// the surface grains: in the Lagrée column, 0.007 ρ g L0 against ρ g h ≈ 0.1–0.3 in the thin
// front, which slowed the late front by 0.5 points.)
//
// Regularisation (design brief §3), the same for every model, with s = ‖D‖ + δ:
//   η = min(max(η_model(s, p⁺), η_min), η_max),    p⁺ = max(p − p_w, 0)
// η_model is the formula above with ‖D‖ replaced by s everywhere (also in I and in k s^(n−1)), so
// ∂η/∂‖D‖ = dη_model/ds where neither bound is active and exactly 0 where one is.
//
// Models return the viscosity of the heavy phase only; the mixing with the light phase by the
// volume fraction γ (eq 4.10) is phase_properties.hpp's job. γ is carried in the state so that a
// future model can use it, none does today.

#include <array>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <variant>

namespace granflow {

// A quantity the caller did not set. ‖D‖ is checked for every model, p and p_w by the models that
// use them: a NaN there is an error (RheologyResult::invalid_input), never a silent zero (design
// brief §3).
inline constexpr double kRheologyInputMissing = std::numeric_limits<double>::quiet_NaN();

// Local state of one cell.
struct RheologyState {
  double strain_rate_norm = kRheologyInputMissing;  // ‖D‖ = sqrt(2 D:D), 1/s, must be ≥ 0
  double pressure = kRheologyInputMissing;          // total pressure p, Pa (frictional models)
  double pore_pressure = kRheologyInputMissing;     // p_w, Pa (frictional models): water, or air
  double gamma = kRheologyInputMissing;             // heavy-phase volume fraction, − (unused)
};

// Default regularisation, SI, for lab-scale collapses (H ≈ 0.1–0.4 m, ρ ≈ 1000–2000 kg/m³,
// base pressure ρ g H ≈ 1e3–8e3 Pa, flow strain rates sqrt(g/H) ≈ 5–10 1/s).
//
// η_max: the cap is what really regularises a frictional law: cells with ‖D‖ + δ < μ p / η_max are
// capped and creep as a very viscous fluid at about u_creep ≈ ρ g H² / η_max (creepVelocityScale).
// With η_max = 1e5 Pa s and ρ g H² ≈ 1500 × 9.81 × 0.3² ≈ 1.3e3 Pa m this is ≈ 1.3e-2 m/s, under 1
// % of the collapse velocity sqrt(g H) ≈ 1.7 m/s, and about 10× stiffer than the Gerris μ(I)
// example (cap 10 in units of ρ sqrt(g H³) ≈ 770 Pa s, i.e. ≈ 7.7e3 Pa s; Lagrée et al. 2011 also
// cap η). The viscous term is implicit, so the cap costs conditioning, not time step.
//
// δ: only keeps μ p / (‖D‖ + δ) finite at ‖D‖ = 0 (the cap takes over long before: μ p / η_max ≈
// 1e-2 1/s ≫ δ). 1e-6 1/s perturbs η in the flowing region (‖D‖ ≳ 1e-1 1/s) by < 1e-5 relative.
//
// η_min: a viscosity floor for cells where p⁺ → 0 (free surface, clipped negative pressure). The
// viscosity of water, 1e-3 Pa s, is well below any flowing-grain viscosity (μ p/‖D‖ ≈ 0.5 × 100 Pa
// / 10 1/s = 5 Pa s one centimetre under the surface) and keeps the heavy phase from becoming an
// inviscid skin; the stress it carries, η_min ‖D‖ ≈ 1e-2 Pa, is negligible against μ p.
inline constexpr double kDefaultStrainRateFloor = 1e-6;  // δ, 1/s
inline constexpr double kDefaultViscosityMin = 1e-3;     // η_min, Pa s
inline constexpr double kDefaultViscosityMax = 1e5;      // η_max, Pa s

struct Regularisation {
  double strain_rate_floor = kDefaultStrainRateFloor;  // δ, 1/s, > 0
  double viscosity_min = kDefaultViscosityMin;         // η_min, Pa s, ≥ 0
  double viscosity_max = kDefaultViscosityMax;         // η_max, Pa s, ≥ η_min, finite
};

// Human-readable description of a regularisation: values, units and the creep-velocity estimate
// for the given column (for logs and the run report).
std::string describeRegularisation(const Regularisation& regularisation, double density = 1500.0,
                                   double gravity = 9.81, double column_height = 0.3);

// u_creep ≈ ρ g H² / η_max (m/s): speed at which capped (unyielded) material creeps.
inline double creepVelocityScale(double density, double gravity, double height,
                                 double viscosity_max) {
  return density * gravity * height * height / viscosity_max;
}

// Empty if valid, else a message naming the offending field.
std::string validationError(const Regularisation& regularisation);

// ---- models --------------------------------------------------------------------------------

struct Newtonian {
  double viscosity;  // η, Pa s
};

// τ = τ_y + K ‖D‖^n on the yield surface, η = τ_y/‖D‖ + K ‖D‖^(n−1). Bingham: n = 1, K = η_p.
struct HerschelBulkley {
  double yield_stress;  // τ_y, Pa
  double consistency;   // K, Pa s^n
  double flow_index;    // n, −, > 0
  static HerschelBulkley bingham(double yield_stress, double plastic_viscosity) {
    return {yield_stress, plastic_viscosity, 1.0};
  }
};

// η = μ p⁺ / ‖D‖, μ = tan φ (§4.4, constant friction model).
struct ConstantFriction {
  double friction_coefficient;  // μ, −
  static ConstantFriction fromFrictionAngleDegrees(double friction_angle_deg);
};

// η = μ(I) p⁺ / ‖D‖ with (4.19), (4.20).
struct MuOfI {
  double mu_s;            // μs, −
  double mu_2;            // μ2, − (≥ μs)
  double i0;              // I0, −, > 0
  double grain_diameter;  // d, m
  double grain_density;   // ρp, kg/m³
};

// η = (c + μ p_eff⁺)/‖D‖ + k ‖D‖^(n−1), p_eff = p − p_w (6.7, made dimensionally consistent, see
// the top of this file). The frictional part is constant μ or μ(I) evaluated on p_eff⁺.
struct SaturatedMixture {
  std::variant<ConstantFriction, MuOfI> friction;
  double cohesion;     // c, Pa
  double consistency;  // k, Pa s^n
  double flow_index;   // n, − (0.33 in §6.1.2), > 0
};

using RheologyModel =
    std::variant<Newtonian, HerschelBulkley, ConstantFriction, MuOfI, SaturatedMixture>;

std::string_view rheologyModelName(const RheologyModel& model);
// Empty if the parameters are in range, else a message naming the parameter.
std::string validationError(const RheologyModel& model);

struct RheologyResult {
  double eta = 0.0;                  // η, Pa s, always finite
  double d_eta_d_strain_rate = 0.0;  // ∂η/∂‖D‖, Pa s², 0 where a bound is active or invalid
  bool pressure_clipped = false;     // (effective) pressure < 0 was clipped to 0 before use
  bool capped = false;               // η_max active
  bool floored = false;              // η_min active (e.g. p⁺ = 0 in a frictional model)
  bool invalid_input = false;  // a used input was NaN/inf, or ‖D‖ < 0: η = η_max returned
};

// The one dispatch point. Invalid input (NaN or infinite ‖D‖ for any model, p and p_w for the
// frictional models and the saturated mixture, or a negative ‖D‖) gives η = η_max (the cell behaves
// as nearly rigid, the safe side for a granular solver), derivative 0 and invalid_input = true, so
// a solver can count such cells and stop. A frictional model at p⁺ = 0 gives η_model = 0, hence η =
// η_min with floored = true (and pressure_clipped = true if p was negative). Parameters are assumed
// to pass validationError.
RheologyResult effectiveViscosity(const RheologyModel& model, const RheologyState& state,
                                  const Regularisation& regularisation = {});
// The same with the frictional models' μ (constant or μ(I)) raised by the dilatancy's tan ψ of the
// cell (physics/dilatancy.hpp), the total friction max(μ + tan ψ, 0); the other models ignore it.
// tan ψ = 0 is the call above exactly, bit for bit.
RheologyResult effectiveViscosity(const RheologyModel& model, const RheologyState& state,
                                  const Regularisation& regularisation, double dilatancy_tangent);

// Output diagnostics of a heavy phase of viscosity η in the local state (ghost-free, pure):
// the inertial number I (4.20; 0 for models without grains), the friction coefficient μ in use
// (tan φ, μ(I), or 0 for models without friction) and the yield function F = ‖τ‖ − (c + μ p⁺)
// (4.22, with the cohesion or yield stress c of the model and p → p − p_w for the frictional
// models), ‖τ‖ = η ‖D‖. NaN inputs give NaN outputs (they are diagnostics, not state).
struct RheologyDiagnostics {
  double inertial_number = 0.0;       // −
  double friction_coefficient = 0.0;  // −
  double yield_function = 0.0;        // Pa
};
RheologyDiagnostics rheologyDiagnostics(const RheologyModel& model, const RheologyState& state,
                                        double eta);

// ---- building blocks -----------------------------------------------------------------------

// Largest inertial number returned, −: the stand-in for I = ∞ at p⁺ = 0 (μ(I) = μ2 to relative
// 1e-12 · I0 there) so that no inf reaches a field or an output file.
inline constexpr double kInertialNumberMax = 1e12;

// I = ‖D‖ d / sqrt(p⁺/ρp) (4.20), p clipped to ≥ 0, result in [0, kInertialNumberMax];
// p⁺ = 0 gives kInertialNumberMax for ‖D‖ > 0 and 0 for ‖D‖ = 0 (no shear, no inertia).
double inertialNumber(double strain_rate_norm, double pressure, double grain_diameter,
                      double grain_density);

// μ(I) = μs + (μ2 − μs) I/(I0 + I), the form of (4.19) that is finite at I = 0; I = +inf gives μ2.
double muOfI(double inertial_number, double mu_s, double mu_2, double i0);

// F = ‖τ‖ − μ p⁺ (4.22), Pa; the material is at rest iff F ≤ 0. p is clipped to ≥ 0 as in the
// rheology, so that a cell with negative pressure counts as yielded.
double yieldFunction(double stress_norm, double mu, double pressure);

// ‖τ‖ = sqrt(τ_ij τ_ij / 2) = η ‖D‖ for τ = 2 η D (4.17), Pa.
inline double stressNorm(double eta, double strain_rate_norm) {
  return eta * strain_rate_norm;
}

// ‖D‖ = sqrt(2 D_ij D_ij) of a symmetric strain-rate tensor from its six components (1/s);
// 2-D (x, z) callers pass d_yy = d_xy = d_yz = 0.
double strainRateNorm(double d_xx, double d_yy, double d_zz, double d_xy, double d_xz, double d_yz);

double frictionCoefficientFromAngleDegrees(double friction_angle_deg);  // μ = tan φ

// ---- parser-facing table ------------------------------------------------------------------
// One entry per model name a case file may use; a model's parameters are all required and are
// listed in the order makeRheologyModel takes them. The case parser can add a model with one
// line: read each listed key, then call makeRheologyModel.

struct RheologyParameterInfo {
  std::string_view name;
  std::string_view unit;
};

// Which model a table entry builds (bingham is a Herschel-Bulkley fluid with n = 1).
enum class RheologyModelKind {
  Newtonian,
  HerschelBulkley,
  Bingham,
  ConstantFriction,
  MuOfI,
  SaturatedMixture,
  SaturatedMixtureMuOfI
};

struct RheologyModelInfo {
  std::string_view name;
  RheologyModelKind kind;
  std::span<const RheologyParameterInfo> parameters;
};

inline constexpr std::array<RheologyParameterInfo, 1> kNewtonianParameters{{
    {"viscosity", "Pa s"},
}};
inline constexpr std::array<RheologyParameterInfo, 3> kHerschelBulkleyParameters{{
    {"yield_stress", "Pa"},
    {"consistency", "Pa s^n"},
    {"flow_index", "-"},
}};
inline constexpr std::array<RheologyParameterInfo, 2> kBinghamParameters{{
    {"yield_stress", "Pa"},
    {"plastic_viscosity", "Pa s"},
}};
inline constexpr std::array<RheologyParameterInfo, 1> kConstantFrictionParameters{{
    {"friction_angle_deg", "deg"},
}};
inline constexpr std::array<RheologyParameterInfo, 5> kMuOfIParameters{{
    {"mu_s", "-"},
    {"mu_2", "-"},
    {"I0", "-"},
    {"grain_diameter", "m"},
    {"grain_density", "kg/m^3"},
}};
inline constexpr std::array<RheologyParameterInfo, 4> kSaturatedMixtureParameters{{
    {"friction_angle_deg", "deg"},
    {"cohesion", "Pa"},
    {"consistency", "Pa s^n"},
    {"flow_index", "-"},
}};
inline constexpr std::array<RheologyParameterInfo, 8> kSaturatedMixtureMuOfIParameters{{
    {"mu_s", "-"},
    {"mu_2", "-"},
    {"I0", "-"},
    {"grain_diameter", "m"},
    {"grain_density", "kg/m^3"},
    {"cohesion", "Pa"},
    {"consistency", "Pa s^n"},
    {"flow_index", "-"},
}};

inline constexpr std::array<RheologyModelInfo, 7> kRheologyModels{{
    {"newtonian", RheologyModelKind::Newtonian, kNewtonianParameters},
    {"herschel_bulkley", RheologyModelKind::HerschelBulkley, kHerschelBulkleyParameters},
    {"bingham", RheologyModelKind::Bingham, kBinghamParameters},
    {"constant_friction", RheologyModelKind::ConstantFriction, kConstantFrictionParameters},
    {"mu_of_i", RheologyModelKind::MuOfI, kMuOfIParameters},
    {"saturated_mixture", RheologyModelKind::SaturatedMixture, kSaturatedMixtureParameters},
    {"saturated_mixture_mu_of_i", RheologyModelKind::SaturatedMixtureMuOfI,
     kSaturatedMixtureMuOfIParameters},
}};

// The table entry for a model name, or nullptr.
const RheologyModelInfo* findRheologyModel(std::string_view name);

// Builds a model from its name and the values of its parameters in table order. Throws
// std::invalid_argument for an unknown name, a wrong number of values, or a value out of range
// (the message names the model and the parameter).
RheologyModel makeRheologyModel(std::string_view name, std::span<const double> values);

}  // namespace granflow

// Effective viscosity models (§4.4, §6.1.2); equations and conventions in rheology.hpp.
#include "granflow/physics/rheology.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "granflow/physics/dilatancy.hpp"

namespace granflow {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

// Unregularised model viscosity η_model(s) and dη_model/ds at s = ‖D‖ + δ.
struct ModelViscosity {
  double eta;
  double d_eta_ds;
};

bool nonNegativeFinite(double x) {
  return std::isfinite(x) && x >= 0.0;
}

// Clips a pressure to p⁺ = max(p, 0) and records whether it clipped.
double clipPressure(double pressure, RheologyResult& result) {
  if (pressure < 0.0) {
    result.pressure_clipped = true;
    return 0.0;
  }
  return pressure;
}

// Power-law term k s^(n−1) and its s-derivative k (n−1) s^(n−2).
ModelViscosity powerLaw(double consistency, double flow_index, double s) {
  const double term = consistency * std::pow(s, flow_index - 1.0);
  return {term, (flow_index - 1.0) * term / s};
}

// Yield-stress term τ_y / s.
ModelViscosity yieldStress(double yield_stress, double s) {
  return {yield_stress / s, -yield_stress / (s * s)};
}

// The frictional part with μ → max(μ + tan ψ, 0) (physics/dilatancy.hpp). tan ψ = 0 skips the
// addition, so that the model without dilatancy is evaluated exactly as before, bit for bit.
ModelViscosity frictional(const ConstantFriction& model, double s, double p_plus,
                          double dilatancy_tangent) {
  double mu = model.friction_coefficient;
  if (dilatancy_tangent != 0.0) mu = frictionWithDilatancy(mu, dilatancy_tangent);
  return yieldStress(mu * p_plus, s);
}

ModelViscosity frictional(const MuOfI& model, double s, double p_plus, double dilatancy_tangent) {
  if (p_plus == 0.0) return {0.0, 0.0};
  // I = s · d / sqrt(p⁺/ρp); capped at kInertialNumberMax, where dI/ds = 0.
  const double inertial_per_strain_rate =
      model.grain_diameter / std::sqrt(p_plus / model.grain_density);
  double inertial = s * inertial_per_strain_rate;
  double d_inertial_ds = inertial_per_strain_rate;
  if (!(inertial < kInertialNumberMax)) {
    inertial = kInertialNumberMax;
    d_inertial_ds = 0.0;
  }
  double mu = muOfI(inertial, model.mu_s, model.mu_2, model.i0);
  const double denominator = model.i0 + inertial;
  double d_mu_d_inertial = (model.mu_2 - model.mu_s) * model.i0 / (denominator * denominator);
  if (dilatancy_tangent != 0.0) {
    if (mu + dilatancy_tangent <= 0.0) d_mu_d_inertial = 0.0;  // capped at 0 whatever I
    mu = frictionWithDilatancy(mu, dilatancy_tangent);
  }
  // η = μ(I(s)) p⁺ / s  →  dη/ds = p⁺ (μ' dI/ds · s − μ) / s²
  return {mu * p_plus / s, p_plus * (d_mu_d_inertial * d_inertial_ds * s - mu) / (s * s)};
}

// Applies η = min(max(η_model, η_min), η_max); a NaN η_model (only from out-of-range parameters)
// is reported as invalid input rather than passed on.
RheologyResult bound(ModelViscosity raw, const Regularisation& regularisation,
                     RheologyResult result) {
  if (std::isnan(raw.eta) || std::isnan(raw.d_eta_ds)) {
    result.invalid_input = true;
    result.eta = regularisation.viscosity_max;
    result.d_eta_d_strain_rate = 0.0;
  } else if (raw.eta > regularisation.viscosity_max) {
    result.capped = true;
    result.eta = regularisation.viscosity_max;
    result.d_eta_d_strain_rate = 0.0;
  } else if (raw.eta < regularisation.viscosity_min) {
    result.floored = true;
    result.eta = regularisation.viscosity_min;
    result.d_eta_d_strain_rate = 0.0;
  } else {
    result.eta = raw.eta;
    result.d_eta_d_strain_rate = raw.d_eta_ds;
  }
  return result;
}

RheologyResult invalid(const Regularisation& regularisation, RheologyResult result) {
  result.invalid_input = true;
  result.eta = regularisation.viscosity_max;
  result.d_eta_d_strain_rate = 0.0;
  return result;
}

// A dry frictional model on the effective pressure (p − p_w)⁺, p_w the air in the pores.
template <class Friction>
RheologyResult dry(const Friction& model, const RheologyState& state, double s,
                   const Regularisation& regularisation, double dilatancy_tangent,
                   RheologyResult result) {
  if (!std::isfinite(state.pressure) || !std::isfinite(state.pore_pressure))
    return invalid(regularisation, result);
  const double p_plus = clipPressure(state.pressure - state.pore_pressure, result);
  return bound(frictional(model, s, p_plus, dilatancy_tangent), regularisation, result);
}

std::string frictionValidationError(const ConstantFriction& model) {
  if (!nonNegativeFinite(model.friction_coefficient))
    return "friction coefficient mu = tan(friction_angle_deg) must be finite and >= 0";
  return {};
}

std::string frictionValidationError(const MuOfI& model) {
  if (!nonNegativeFinite(model.mu_s)) return "mu_s must be finite and >= 0";
  if (!std::isfinite(model.mu_2) || model.mu_2 < model.mu_s)
    return "mu_2 must be finite and >= mu_s";
  if (!std::isfinite(model.i0) || model.i0 <= 0.0) return "I0 must be finite and > 0";
  if (!std::isfinite(model.grain_diameter) || model.grain_diameter <= 0.0)
    return "grain_diameter must be finite and > 0";
  if (!std::isfinite(model.grain_density) || model.grain_density <= 0.0)
    return "grain_density must be finite and > 0";
  return {};
}

std::string powerLawValidationError(double consistency, double flow_index) {
  if (!nonNegativeFinite(consistency)) return "consistency must be finite and >= 0";
  if (!std::isfinite(flow_index) || flow_index <= 0.0) return "flow_index must be finite and > 0";
  return {};
}

}  // namespace

std::string describeRegularisation(const Regularisation& regularisation, double density,
                                   double gravity, double column_height) {
  std::ostringstream out;
  out << "rheology regularisation: eta = min(max(eta_model(|D| + delta, p+), eta_min), eta_max)\n"
      << "  delta (strain_rate_floor) = " << regularisation.strain_rate_floor
      << " 1/s: keeps mu p / (|D| + delta) finite at |D| = 0\n"
      << "  eta_min (viscosity_min)   = " << regularisation.viscosity_min
      << " Pa s: floor where p+ -> 0 (free surface, clipped pressure)\n"
      << "  eta_max (viscosity_max)   = " << regularisation.viscosity_max
      << " Pa s: cap; unyielded material creeps at about rho g H^2 / eta_max = "
      << creepVelocityScale(density, gravity, column_height, regularisation.viscosity_max)
      << " m/s (rho = " << density << " kg/m^3, g = " << gravity << " m/s^2, H = " << column_height
      << " m)\n";
  return out.str();
}

std::string validationError(const Regularisation& regularisation) {
  if (!std::isfinite(regularisation.strain_rate_floor) || regularisation.strain_rate_floor <= 0.0)
    return "strain_rate_floor must be finite and > 0";
  if (!nonNegativeFinite(regularisation.viscosity_min))
    return "viscosity_min must be finite and >= 0";
  if (!std::isfinite(regularisation.viscosity_max) ||
      regularisation.viscosity_max < regularisation.viscosity_min)
    return "viscosity_max must be finite and >= viscosity_min";
  return {};
}

ConstantFriction ConstantFriction::fromFrictionAngleDegrees(double friction_angle_deg) {
  return {frictionCoefficientFromAngleDegrees(friction_angle_deg)};
}

double frictionCoefficientFromAngleDegrees(double friction_angle_deg) {
  return std::tan(friction_angle_deg * std::numbers::pi / 180.0);
}

std::string_view rheologyModelName(const RheologyModel& model) {
  return std::visit(
      Overloaded{
          [](const Newtonian&) { return std::string_view{"newtonian"}; },
          [](const HerschelBulkley&) { return std::string_view{"herschel_bulkley"}; },
          [](const ConstantFriction&) { return std::string_view{"constant_friction"}; },
          [](const MuOfI&) { return std::string_view{"mu_of_i"}; },
          [](const SaturatedMixture& m) {
            return std::holds_alternative<MuOfI>(m.friction)
                       ? std::string_view{"saturated_mixture_mu_of_i"}
                       : std::string_view{"saturated_mixture"};
          },
      },
      model);
}

std::string validationError(const RheologyModel& model) {
  return std::visit(Overloaded{
                        [](const Newtonian& m) -> std::string {
                          if (!nonNegativeFinite(m.viscosity))
                            return "viscosity must be finite and >= 0";
                          return {};
                        },
                        [](const HerschelBulkley& m) -> std::string {
                          if (!nonNegativeFinite(m.yield_stress))
                            return "yield_stress must be finite and >= 0";
                          return powerLawValidationError(m.consistency, m.flow_index);
                        },
                        [](const ConstantFriction& m) { return frictionValidationError(m); },
                        [](const MuOfI& m) { return frictionValidationError(m); },
                        [](const SaturatedMixture& m) -> std::string {
                          std::string error = std::visit(
                              [](const auto& f) { return frictionValidationError(f); }, m.friction);
                          if (!error.empty()) return error;
                          if (!nonNegativeFinite(m.cohesion))
                            return "cohesion must be finite and >= 0";
                          return powerLawValidationError(m.consistency, m.flow_index);
                        },
                    },
                    model);
}

RheologyResult effectiveViscosity(const RheologyModel& model, const RheologyState& state,
                                  const Regularisation& regularisation) {
  return effectiveViscosity(model, state, regularisation, 0.0);
}

RheologyResult effectiveViscosity(const RheologyModel& model, const RheologyState& state,
                                  const Regularisation& regularisation, double dilatancy_tangent) {
  RheologyResult result;
  if (!nonNegativeFinite(state.strain_rate_norm)) return invalid(regularisation, result);
  const double s = state.strain_rate_norm + regularisation.strain_rate_floor;

  return std::visit(Overloaded{
                        [&](const Newtonian& m) {
                          return bound({m.viscosity, 0.0}, regularisation, result);
                        },
                        [&](const HerschelBulkley& m) {
                          const ModelViscosity yield = yieldStress(m.yield_stress, s);
                          const ModelViscosity power = powerLaw(m.consistency, m.flow_index, s);
                          return bound({yield.eta + power.eta, yield.d_eta_ds + power.d_eta_ds},
                                       regularisation, result);
                        },
                        [&](const ConstantFriction& m) {
                          return dry(m, state, s, regularisation, dilatancy_tangent, result);
                        },
                        [&](const MuOfI& m) {
                          return dry(m, state, s, regularisation, dilatancy_tangent, result);
                        },
                        [&](const SaturatedMixture& m) {
                          if (!std::isfinite(state.pressure) || !std::isfinite(state.pore_pressure))
                            return invalid(regularisation, result);
                          const double effective_pressure =
                              clipPressure(state.pressure - state.pore_pressure, result);
                          const ModelViscosity friction = std::visit(
                              [&](const auto& f) {
                                return frictional(f, s, effective_pressure, dilatancy_tangent);
                              },
                              m.friction);
                          const ModelViscosity cohesion = yieldStress(m.cohesion, s);
                          const ModelViscosity power = powerLaw(m.consistency, m.flow_index, s);
                          return bound({friction.eta + cohesion.eta + power.eta,
                                        friction.d_eta_ds + cohesion.d_eta_ds + power.d_eta_ds},
                                       regularisation, result);
                        },
                    },
                    model);
}

RheologyDiagnostics rheologyDiagnostics(const RheologyModel& model, const RheologyState& state,
                                        double eta) {
  const double stress = stressNorm(eta, state.strain_rate_norm);
  RheologyDiagnostics out;
  auto friction = [&](const auto& f, double pressure) {
    using F = std::decay_t<decltype(f)>;
    if constexpr (std::is_same_v<F, MuOfI>) {
      out.inertial_number =
          inertialNumber(state.strain_rate_norm, pressure, f.grain_diameter, f.grain_density);
      out.friction_coefficient = muOfI(out.inertial_number, f.mu_s, f.mu_2, f.i0);
    } else {
      out.friction_coefficient = f.friction_coefficient;
    }
  };
  // The frictional models' confining pressure, p − p_w (NaN where p_w is missing: diagnostics).
  const double effective = state.pressure - state.pore_pressure;
  std::visit(Overloaded{
                 [&](const Newtonian&) { out.yield_function = stress; },
                 [&](const HerschelBulkley& m) { out.yield_function = stress - m.yield_stress; },
                 [&](const ConstantFriction& m) {
                   friction(m, effective);
                   out.yield_function = yieldFunction(stress, out.friction_coefficient, effective);
                 },
                 [&](const MuOfI& m) {
                   friction(m, effective);
                   out.yield_function = yieldFunction(stress, out.friction_coefficient, effective);
                 },
                 [&](const SaturatedMixture& m) {
                   std::visit([&](const auto& f) { friction(f, effective); }, m.friction);
                   out.yield_function =
                       yieldFunction(stress, out.friction_coefficient, effective) - m.cohesion;
                 },
             },
             model);
  return out;
}

double inertialNumber(double strain_rate_norm, double pressure, double grain_diameter,
                      double grain_density) {
  if (strain_rate_norm == 0.0) return 0.0;
  const double p_plus = pressure > 0.0 ? pressure : 0.0;
  const double inertial = strain_rate_norm * grain_diameter / std::sqrt(p_plus / grain_density);
  return inertial < kInertialNumberMax ? inertial : kInertialNumberMax;
}

double muOfI(double inertial_number, double mu_s, double mu_2, double i0) {
  if (std::isinf(inertial_number)) return mu_2;
  return mu_s + (mu_2 - mu_s) * inertial_number / (i0 + inertial_number);
}

double yieldFunction(double stress_norm, double mu, double pressure) {
  return stress_norm - mu * (pressure > 0.0 ? pressure : 0.0);
}

double strainRateNorm(double d_xx, double d_yy, double d_zz, double d_xy, double d_xz,
                      double d_yz) {
  const double contraction =
      d_xx * d_xx + d_yy * d_yy + d_zz * d_zz + 2.0 * (d_xy * d_xy + d_xz * d_xz + d_yz * d_yz);
  return std::sqrt(2.0 * contraction);
}

const RheologyModelInfo* findRheologyModel(std::string_view name) {
  for (const RheologyModelInfo& info : kRheologyModels)
    if (info.name == name) return &info;
  return nullptr;
}

RheologyModel makeRheologyModel(std::string_view name, std::span<const double> values) {
  const RheologyModelInfo* info = findRheologyModel(name);
  const std::string prefix = "rheology model '" + std::string(name) + "': ";
  if (info == nullptr) {
    std::string known;
    for (const RheologyModelInfo& entry : kRheologyModels)
      known += (known.empty() ? "" : ", ") + std::string(entry.name);
    throw std::invalid_argument(prefix + "unknown model (known: " + known + ")");
  }
  if (values.size() != info->parameters.size())
    throw std::invalid_argument(prefix + "expected " + std::to_string(info->parameters.size()) +
                                " parameters, got " + std::to_string(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(prefix + std::string(info->parameters[i].name) +
                                  " must be finite");
  auto friction_angle = [&](double degrees) {
    if (degrees < 0.0 || degrees >= 90.0)
      throw std::invalid_argument(prefix + "friction_angle_deg must be in [0, 90)");
    return ConstantFriction::fromFrictionAngleDegrees(degrees);
  };
  auto mu_of_i = [&] { return MuOfI{values[0], values[1], values[2], values[3], values[4]}; };

  RheologyModel model = Newtonian{0.0};
  switch (info->kind) {
    case RheologyModelKind::Newtonian:
      model = Newtonian{values[0]};
      break;
    case RheologyModelKind::HerschelBulkley:
      model = HerschelBulkley{values[0], values[1], values[2]};
      break;
    case RheologyModelKind::Bingham:
      model = HerschelBulkley::bingham(values[0], values[1]);
      break;
    case RheologyModelKind::ConstantFriction:
      model = friction_angle(values[0]);
      break;
    case RheologyModelKind::MuOfI:
      model = mu_of_i();
      break;
    case RheologyModelKind::SaturatedMixture:
      model = SaturatedMixture{friction_angle(values[0]), values[1], values[2], values[3]};
      break;
    case RheologyModelKind::SaturatedMixtureMuOfI:
      model = SaturatedMixture{mu_of_i(), values[5], values[6], values[7]};
      break;
  }
  if (const std::string error = validationError(model); !error.empty())
    throw std::invalid_argument(prefix + error);
  return model;
}

}  // namespace granflow

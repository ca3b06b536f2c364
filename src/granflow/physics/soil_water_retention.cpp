#include "granflow/physics/soil_water_retention.hpp"

#include <cmath>

namespace granflow {

namespace {

SoilPoint saturatedPoint(const SoilHydraulics& soil) {
  return {soil.theta_s, 0.0, soil.saturated_conductivity, 0.0};
}

// Eqs 5.11-5.12. With y = (α|h|)^n: Se = (1 + y)^−m and 1 − Se^(1/m) = y / (1 + y) exactly,
// which keeps the conductivity accurate close to saturation.
SoilPoint vanGenuchten(const SoilHydraulics& soil, double h) {
  const double n = soil.n, m = 1.0 - 1.0 / n;
  const double ah = soil.alpha * std::fabs(h);
  const double y = std::pow(ah, n);
  const double se = std::pow(1.0 + y, -m);
  // (α|h|)^(n−1) = y / (α|h|) and (1 + y)^(−m−1) = Se / (1 + y): three pow calls in all (this
  // runs for every cell at every residual evaluation).
  const double dse_dh = soil.alpha * m * n * (y / ah) * (se / (1.0 + y));
  const double w = y / (1.0 + y);  // 1 − Se^(1/m)
  const double wm = std::pow(w, m);
  const double f = 1.0 - wm;
  const double ks = soil.saturated_conductivity;
  const double root = std::sqrt(se);
  SoilPoint p;
  p.theta = soil.theta_r + (soil.theta_s - soil.theta_r) * se;
  p.capacity = (soil.theta_s - soil.theta_r) * dse_dh;
  p.conductivity = ks * root * f * f;
  // dK/dSe = Ks [½ Se^−½ f² + 2 Se^½ f df/dSe],  df/dSe = w^(m−1) Se^(1/m − 1), where
  // Se^(1/m) = 1 / (1 + y).
  if (se > 0.0 && w > 0.0) {
    const double df_dse = (wm / w) / ((1.0 + y) * se);
    const double dk_dse = ks * (0.5 * f * f / root + 2.0 * root * f * df_dse);
    p.dconductivity = dk_dse * dse_dh;
  }
  return p;
}

SoilPoint brooksCorey(const SoilHydraulics& soil, double h) {
  const double magnitude = std::fabs(h);
  if (magnitude <= soil.air_entry) return saturatedPoint(soil);
  const double se = std::pow(soil.air_entry / magnitude, soil.lambda);
  const double dse_dh = soil.lambda * se / magnitude;  // d|h|/dh = −1
  const double eta = 3.0 + 2.0 / soil.lambda;
  SoilPoint p;
  p.theta = soil.theta_r + (soil.theta_s - soil.theta_r) * se;
  p.capacity = (soil.theta_s - soil.theta_r) * dse_dh;
  p.conductivity = soil.saturated_conductivity * std::pow(se, eta);
  p.dconductivity = soil.saturated_conductivity * eta * std::pow(se, eta - 1.0) * dse_dh;
  return p;
}

SoilPoint haverkamp(const SoilHydraulics& soil, double h) {
  const double s = std::fabs(h) / soil.head_scale;
  const double sb = std::pow(s, soil.beta), sg = std::pow(s, soil.gamma);
  const double dtheta = soil.theta_s - soil.theta_r;
  const double t_den = soil.alpha + sb, k_den = soil.a + sg;
  SoilPoint p;
  p.theta = soil.theta_r + soil.alpha * dtheta / t_den;
  p.conductivity = soil.saturated_conductivity * soil.a / k_den;
  // ds/dh = −1/head_scale, so both derivatives are positive.
  p.capacity = soil.alpha * dtheta * soil.beta * std::pow(s, soil.beta - 1.0) / (t_den * t_den) /
               soil.head_scale;
  p.dconductivity = soil.saturated_conductivity * soil.a * soil.gamma *
                    std::pow(s, soil.gamma - 1.0) / (k_den * k_den) / soil.head_scale;
  return p;
}

}  // namespace

SoilPoint evaluateSoil(const SoilHydraulics& soil, double h) {
  if (h >= 0.0) return saturatedPoint(soil);
  switch (soil.model) {
    case RetentionModel::VanGenuchten:
      return vanGenuchten(soil, h);
    case RetentionModel::BrooksCorey:
      return brooksCorey(soil, h);
    case RetentionModel::Haverkamp:
      return haverkamp(soil, h);
  }
  return saturatedPoint(soil);
}

std::string validationError(const SoilHydraulics& soil) {
  if (!(soil.theta_r >= 0.0)) return "theta_r must be >= 0";
  if (!(soil.theta_s > soil.theta_r && soil.theta_s <= 1.0))
    return "theta_s must be greater than theta_r and at most 1";
  if (!(soil.saturated_conductivity > 0.0)) return "saturated_conductivity must be > 0";
  if (!(soil.specific_storage >= 0.0)) return "specific_storage must be >= 0";
  switch (soil.model) {
    case RetentionModel::VanGenuchten:
      if (!(soil.alpha > 0.0)) return "alpha must be > 0";
      if (!(soil.n > 1.0)) return "n must be > 1";
      break;
    case RetentionModel::BrooksCorey:
      if (!(soil.air_entry > 0.0)) return "air_entry must be > 0";
      if (!(soil.lambda > 0.0)) return "lambda must be > 0";
      break;
    case RetentionModel::Haverkamp:
      if (!(soil.alpha > 0.0)) return "alpha must be > 0";
      if (!(soil.beta > 0.0)) return "beta must be > 0";
      if (!(soil.a > 0.0)) return "A must be > 0";
      if (!(soil.gamma > 0.0)) return "gamma must be > 0";
      if (!(soil.head_scale > 0.0)) return "head_scale must be > 0";
      break;
  }
  return "";
}

}  // namespace granflow

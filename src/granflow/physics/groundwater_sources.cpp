// Sources and sinks of the Richards solver and Thiem's drawdown (groundwater_sources.hpp).

#include "granflow/physics/groundwater_sources.hpp"

#include <cmath>
#include <numbers>

namespace granflow {

double thiemDrawdown(double rate, double transmissivity, double influence_radius, double r) {
  return rate / (2.0 * std::numbers::pi * transmissivity) * std::log(influence_radius / r);
}

double squareConformalRadius(double half_width) {
  const double gamma_quarter = std::tgamma(0.25);
  return 8.0 * std::sqrt(std::numbers::pi) * half_width / (gamma_quarter * gamma_quarter);
}

}  // namespace granflow

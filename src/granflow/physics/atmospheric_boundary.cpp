// Green-Ampt ponding time of the atmospheric condition (atmospheric_boundary.hpp).

#include "granflow/physics/atmospheric_boundary.hpp"

#include <limits>

namespace granflow {

double capillaryDrive(const SoilHydraulics& soil, double initial_head, int intervals) {
  const double dh = -initial_head / intervals;
  double sum = 0.0;
  for (int i = 0; i < intervals; ++i) sum += conductivity(soil, initial_head + (i + 0.5) * dh);
  return sum * dh / soil.saturated_conductivity;
}

double greenAmptPondingTime(const SoilHydraulics& soil, double initial_head, double rain) {
  const double ks = soil.saturated_conductivity;
  if (rain <= ks) return std::numeric_limits<double>::infinity();
  const double deficit = soil.theta_s - waterContent(soil, initial_head);
  const double depth = capillaryDrive(soil, initial_head) * deficit / (rain / ks - 1.0);
  return depth / rain;
}

}  // namespace granflow

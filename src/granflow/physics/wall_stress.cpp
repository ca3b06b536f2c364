#include "granflow/physics/wall_stress.hpp"

#include <algorithm>

namespace granflow {

double wallViscosity(const RheologyModel& heavy, const Regularisation& regularisation,
                     const WallContact& contact, double eta_light) {
  const double coverage = std::clamp(contact.coverage, 0.0, 1.0);
  if (!(coverage > 0.0)) return eta_light;
  // The covered part carries the whole normal stress of the face: σ_g = σ_n / c.
  const double covered_stress = (contact.pressure - contact.pore_pressure) / coverage;
  const RheologyState state{contact.shear_rate, contact.pore_pressure + covered_stress,
                            contact.pore_pressure, 1.0};
  const double eta_heavy = effectiveViscosity(heavy, state, regularisation).eta;
  return coverage * eta_heavy + (1.0 - coverage) * eta_light;
}

}  // namespace granflow

// The rotated conductivity tensor of a 2-D soil (anisotropic_conductivity.hpp).

#include "granflow/physics/anisotropic_conductivity.hpp"

#include <cmath>
#include <numbers>

namespace granflow {

AnisotropyTensor2d rotatedAnisotropy(double along, double across, double angle_degrees) {
  const double phi = angle_degrees * std::numbers::pi / 180.0;
  const double c = std::cos(phi), s = std::sin(phi);
  return {along * c * c + across * s * s, along * s * s + across * c * c, (along - across) * s * c};
}

}  // namespace granflow

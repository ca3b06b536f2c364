#include "granflow/physics/darcy_forchheimer.hpp"

#include <cmath>

namespace granflow {

double forchheimerFunction(double porosity) {
  return 1.75 / std::sqrt(150.0 * porosity * porosity * porosity);
}

DragCoefficients dragCoefficients(double porosity, double permeability) {
  return {porosity / permeability,
          2.0 * porosity * porosity * forchheimerFunction(porosity) / std::sqrt(permeability)};
}

double permeabilityFromConductivity(double conductivity, double density, double viscosity,
                                    double gravity) {
  return conductivity * viscosity / (density * gravity);
}

double conductivityFromPermeability(double permeability, double density, double viscosity,
                                    double gravity) {
  return permeability * density * gravity / viscosity;
}

double ergunPermeability(double grain_diameter, double porosity) {
  const double solid = 1.0 - porosity;
  return grain_diameter * grain_diameter * porosity * porosity * porosity / (150.0 * solid * solid);
}

double dragRate(const DragCoefficients& c, double density, double viscosity,
                double relative_speed) {
  return (viscosity * c.d + 0.5 * density * relative_speed * c.f) / density;
}

double dragForce(const DragCoefficients& c, double density, double viscosity, double relative_speed,
                 double relative_component) {
  return -density * dragRate(c, density, viscosity, relative_speed) * relative_component;
}

double steadySpeed(const DragCoefficients& c, double density, double viscosity, double drive) {
  const double linear = viscosity * c.d, quadratic = 0.5 * density * c.f;
  if (quadratic == 0.0) return drive / linear;
  // 2G / (b + √(b² + 4 a G)): the positive root without cancellation at small G.
  return 2.0 * drive / (linear + std::sqrt(linear * linear + 4.0 * quadratic * drive));
}

}  // namespace granflow

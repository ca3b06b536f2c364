// The solver section and the solver registry (solver_registry.hpp; docs/case-format.md,
// "solver").

#include "granflow/case/solver_registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "granflow/case/section_parsers.hpp"

namespace granflow {

namespace {

using namespace case_detail;

using VelocityReader = void (*)(const Map&, int dimension, PrescribedVelocityConfig&);
struct VelocityType {
  std::string_view name;
  PrescribedVelocityConfig::Kind kind;
  Names keys;
  VelocityReader read;
};

void readUniformVelocity(const Map& map, int dimension, PrescribedVelocityConfig& velocity) {
  copyInto(velocity.velocity,
           toNumbers(map.require("velocity"), static_cast<std::size_t>(dimension)));
}
void readRotation(const Map& map, int dimension, PrescribedVelocityConfig& velocity) {
  copyInto(velocity.centre, toNumbers(map.require("centre"), static_cast<std::size_t>(dimension)));
  velocity.angular_velocity = toNumber(map.require("angular_velocity"));
}
void readSingleVortex(const Map& map, int, PrescribedVelocityConfig& velocity) {
  velocity.period = toNumber(map.require("period"), kPositive);
}

constexpr std::string_view kUniformKeys[] = {"type", "velocity"};
constexpr std::string_view kRotationKeys[] = {"type", "centre", "angular_velocity"};
constexpr std::string_view kSingleVortexKeys[] = {"type", "period"};
constexpr VelocityType kVelocityTypes[] = {
    {"uniform", PrescribedVelocityConfig::Kind::Uniform, kUniformKeys, readUniformVelocity},
    {"rotation", PrescribedVelocityConfig::Kind::Rotation, kRotationKeys, readRotation},
    {"single_vortex", PrescribedVelocityConfig::Kind::SingleVortex, kSingleVortexKeys,
     readSingleVortex},
};

PrescribedVelocityConfig parseVelocity(const Value& v, int dimension) {
  const Map map(v);
  const VelocityType& type = toEntry(map.require("type"), kVelocityTypes);
  map.allowOnly(type.keys);
  PrescribedVelocityConfig velocity;
  velocity.kind = type.kind;
  type.read(map, dimension, velocity);
  return velocity;
}

void readAdvectionSolver(const Map& map, int dimension, SolverConfig& solver) {
  if (auto scheme = map.find("advection_scheme"))
    solver.advection_scheme = toEntry(*scheme, kAdvectionSchemeNames).value;
  solver.velocity = parseVelocity(map.require("velocity"), dimension);
}

constexpr Range kPressureToleranceRange{1e-15, 1e-6, false, false};  // [1e-15, 1e-6]

void readTwoPhaseSolver(const Map& map, int, SolverConfig& solver) {
  if (auto scheme = map.find("momentum_advection"))
    solver.momentum_advection = toEntry(*scheme, kMomentumAdvectionNames).value;
  if (auto wall = map.find("granular_wall_stress"))
    solver.granular_wall_stress = toEntry(*wall, kGranularWallStressNames).value;
  if (auto splitting = map.find("pressure_splitting"))
    solver.pressure_splitting = toEntry(*splitting, kPressureSplittingNames).value;
  if (auto tolerance = map.find("pressure_tolerance"))
    solver.pressure_tolerance = toNumber(*tolerance, kPressureToleranceRange);
}

constexpr std::string_view kAdvectionKeys[] = {"type", "advection_scheme", "velocity"};
constexpr std::string_view kTwoPhaseKeys[] = {"type", "momentum_advection", "granular_wall_stress",
                                              "pressure_splitting", "pressure_tolerance"};
constexpr std::string_view kRichardsSolverKeys[] = {"type"};  // the rest: richards section
void readRichardsSolver(const Map&, int, SolverConfig&) {}
constexpr std::string_view kTwoPhaseSections[] = {"gate", "porous"};
constexpr std::string_view kCoupledSections[] = {"gate", "mixture"};
constexpr std::string_view kRichardsSections[] = {"richards"};
// One line per solver type; its reader handles the keys beyond "type".
constexpr SolverRegistration kSolverRegistry[] = {
    {"advection", SolverType::Advection, kAdvectionKeys, {}, false, readAdvectionSolver},
    {"two_phase", SolverType::TwoPhase, kTwoPhaseKeys, kTwoPhaseSections, true, readTwoPhaseSolver},
    // the rest: mixture section
    {"coupled_mixture", SolverType::CoupledMixture, kTwoPhaseKeys, kCoupledSections, true,
     readTwoPhaseSolver},
    {"richards", SolverType::Richards, kRichardsSolverKeys, kRichardsSections, false,
     readRichardsSolver},
};

std::string joinedWithOr(bool (*accepts)(const SolverRegistration&, std::string_view),
                         std::string_view section) {
  std::string names;
  for (const SolverRegistration& entry : kSolverRegistry)
    if (accepts(entry, section)) names += (names.empty() ? "" : " or ") + std::string(entry.name);
  return names;
}

bool hasSection(const SolverRegistration& entry, std::string_view section) {
  return std::find(entry.sections.begin(), entry.sections.end(), section) != entry.sections.end();
}

}  // namespace

std::span<const SolverRegistration> solverRegistry() {
  return kSolverRegistry;
}

const SolverRegistration& registrationOf(SolverType type) {
  for (const SolverRegistration& entry : kSolverRegistry)
    if (entry.type == type) return entry;
  throw std::logic_error("solver type " + std::to_string(static_cast<int>(type)) +
                         " is not registered");
}

std::string toString(SolverType type) {
  return std::string(registrationOf(type).name);
}

bool acceptsSection(SolverType type, std::string_view section) {
  return hasSection(registrationOf(type), section);
}

std::string solversAccepting(std::string_view section) {
  return joinedWithOr(hasSection, section);
}

std::string twoPhaseSolverNames() {
  return joinedWithOr(
      [](const SolverRegistration& entry, std::string_view) { return entry.two_phases; }, {});
}

namespace case_detail {

// The saturated-mixture models need the pore pressure of the coupled solver (issue 7).
void checkSolverMaterials(const Value& solver, const CaseConfig& config) {
  const SolverType type = config.solver.type;
  if (!registrationOf(type).two_phases) return;
  for (const auto& [name, material] : config.materials) {
    if (material.saturatedMixture() && type != SolverType::CoupledMixture)
      solver.fail("solver '" + toString(type) + "' has no pore pressure for '" + name + "' (" +
                  material.model_name + "): that needs the coupled mixture solver");
    if (name == config.physics.light_material && !material.newtonian())
      solver.fail("the light phase '" + name + "' must be newtonian, not " + material.model_name);
  }
  if (config.physics.heavy_material.empty())
    solver.fail("solver '" + toString(type) +
                "' needs a heavy phase: set physics.heavy_material or an initial region");
  if (config.physics.light_material.empty())
    solver.fail("solver '" + toString(type) +
                "' needs a light phase: set physics.light_material or define a material 'air'");
}

SolverConfig parseSolver(const Value& v, int dimension) {
  const Map map(v);
  SolverConfig solver;
  const SolverRegistration* type = &kSolverRegistry[0];
  if (auto type_value = map.find("type")) type = &toEntry(*type_value, kSolverRegistry);
  map.allowOnly(type->keys);
  solver.type = type->type;
  type->read(map, dimension, solver);
  return solver;
}

}  // namespace case_detail

}  // namespace granflow

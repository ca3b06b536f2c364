#pragma once
// The enumerated settings of a case (docs/case-format.md, "solver"). Each enum has one table of
// (name, value) pairs: the parser reads the setting with it (its order is the order of the
// "allowed:" list of an error message), and toString writes the setting with it (the manifest,
// the log, checkpoint labels, messages). Code below the parser compares the enums, never names.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace granflow {

template <typename Enum>
struct NamedSetting {
  std::string_view name;
  Enum value;
};

// The name of `value` in `table` (every value of the enum is listed).
template <typename Enum, std::size_t N>
constexpr std::string_view nameIn(const NamedSetting<Enum> (&table)[N], Enum value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return "unknown";
}

// The value named `name` in `table`; throws std::invalid_argument for a name not in it (for code
// that builds a configuration from text outside the parser, e.g. a test's command line).
template <typename Enum, std::size_t N>
Enum valueNamed(const NamedSetting<Enum> (&table)[N], std::string_view name) {
  for (const auto& entry : table)
    if (entry.name == name) return entry.value;
  throw std::invalid_argument("unknown setting '" + std::string(name) + "'");
}

// solver.type
// The names, keys and readers of the solver types are the solver registry (solver_registry.hpp),
// which also defines toString(SolverType).
enum class SolverType { Advection, TwoPhase, CoupledMixture, Richards };
std::string toString(SolverType value);

// solver.advection_scheme (type advection)
enum class AdvectionScheme { Upwind, Plic };
inline constexpr NamedSetting<AdvectionScheme> kAdvectionSchemeNames[] = {
    {"upwind", AdvectionScheme::Upwind},
    {"plic", AdvectionScheme::Plic},
};
inline std::string toString(AdvectionScheme value) {
  return std::string(nameIn(kAdvectionSchemeNames, value));
}

// solver.momentum_advection (types two_phase, coupled_mixture)
enum class MomentumAdvection { Velocity, Consistent, VofFlux };
inline constexpr NamedSetting<MomentumAdvection> kMomentumAdvectionNames[] = {
    {"consistent", MomentumAdvection::Consistent},
    {"vof_flux", MomentumAdvection::VofFlux},
    {"velocity", MomentumAdvection::Velocity},
};
inline std::string toString(MomentumAdvection value) {
  return std::string(nameIn(kMomentumAdvectionNames, value));
}

// solver.granular_wall_stress (types two_phase, coupled_mixture)
enum class GranularWallStress { Wall, Cells };
inline constexpr NamedSetting<GranularWallStress> kGranularWallStressNames[] = {
    {"wall", GranularWallStress::Wall},
    {"cells", GranularWallStress::Cells},
};
inline std::string toString(GranularWallStress value) {
  return std::string(nameIn(kGranularWallStressNames, value));
}

// solver.pressure_splitting (types two_phase, coupled_mixture)
enum class PressureSplitting { Standard, Incremental, Projected };
inline constexpr NamedSetting<PressureSplitting> kPressureSplittingNames[] = {
    {"standard", PressureSplitting::Standard},
    {"incremental", PressureSplitting::Incremental},
    {"projected", PressureSplitting::Projected},
};
inline std::string toString(PressureSplitting value) {
  return std::string(nameIn(kPressureSplittingNames, value));
}

// richards.numerics.form: mixed (5.9) | pressure_head (5.7) | switching (Hao)
enum class RichardsForm { Mixed, PressureHead, Switching };
inline constexpr NamedSetting<RichardsForm> kRichardsFormNames[] = {
    {"mixed", RichardsForm::Mixed},
    {"pressure_head", RichardsForm::PressureHead},
    {"switching", RichardsForm::Switching},
};
inline std::string toString(RichardsForm value) {
  return std::string(nameIn(kRichardsFormNames, value));
}

// richards.numerics.iteration: newton | picard (Celia et al. 1990)
enum class RichardsIteration { Newton, Picard };
inline constexpr NamedSetting<RichardsIteration> kRichardsIterationNames[] = {
    {"newton", RichardsIteration::Newton},
    {"picard", RichardsIteration::Picard},
};
inline std::string toString(RichardsIteration value) {
  return std::string(nameIn(kRichardsIterationNames, value));
}

// richards.numerics.face_conductivity: the mean of the two cells' K on a face
enum class FaceConductivity { Arithmetic, Harmonic, Upstream };
inline constexpr NamedSetting<FaceConductivity> kFaceConductivityNames[] = {
    {"arithmetic", FaceConductivity::Arithmetic},
    {"harmonic", FaceConductivity::Harmonic},
    {"upstream", FaceConductivity::Upstream},
};
inline std::string toString(FaceConductivity value) {
  return std::string(nameIn(kFaceConductivityNames, value));
}

}  // namespace granflow

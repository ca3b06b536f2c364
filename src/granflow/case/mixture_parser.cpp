#include "granflow/case/mixture_parser.hpp"

#include <cmath>
#include <string>
#include <string_view>

#include "granflow/case/porous_parser.hpp"
#include "granflow/case/solver_registry.hpp"
#include "granflow/physics/mixture_coupling.hpp"

namespace granflow::case_detail {

namespace {

constexpr std::string_view kMixtureKeys[] = {"solid_fraction",   "grain_density", "water_material",
                                             "water_regions",    "rest",          "moving",
                                             "water_boundaries", "hold_grains",   "dilatancy"};
constexpr std::string_view kRestKeys[] = {"porosity", "permeability"};
constexpr std::string_view kMovingKeys[] = {"porosity", "permeability", "speed_threshold"};
constexpr std::string_view kDilatancyKeys[] = {"K",      "phi_c",        "b",
                                               "regime", "permeability", "grain_diameter"};
constexpr std::string_view kSideKeys[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
constexpr Range kOpenUnit{0.0, 1.0, true, true};  // (0, 1)

// The mixture density of the heavy material must be that of the saturated mixture (6.4): the
// case states both, so a mismatch is a typo to report, not a value to pick silently.
void checkMixtureDensity(const Value& where, const CaseConfig& config, const MixtureConfig& m) {
  const MaterialConfig& heavy = config.materials.at(config.physics.heavy_material);
  const double water = config.materials.at(m.water_material).density;
  const double expected = saturatedMixtureDensity({m.solid_fraction, m.grain_density, water});
  if (std::abs(heavy.density - expected) > 1e-6 * expected)
    where.fail("the mixture '" + heavy.name + "' has density " + formatNumber(heavy.density) +
               " but solid_fraction x grain_density + (1 - solid_fraction) x water density = " +
               formatNumber(expected) + " kg/m^3 (eq 6.4): make them agree");
}

// mixture.dilatancy (physics/dilatancy.hpp): each key has the default of DilatancyConfig.
DilatancyConfig parseDilatancy(const Value& where) {
  const Map map(where);
  map.allowOnly(kDilatancyKeys);
  DilatancyConfig dilatancy;
  DilatancyLaw& law = dilatancy.law;
  if (auto k = map.find("K")) law.dilatancy_coefficient = toNumber(*k, kNonNegative);
  if (auto phi_c = map.find("phi_c")) law.critical_solid_fraction = toNumber(*phi_c, kOpenUnit);
  if (auto b = map.find("b")) law.shear_number_coefficient = toNumber(*b, kNonNegative);
  if (auto regime = map.find("regime")) {
    constexpr std::string_view kRegimes[] = {"viscous", "inertial", "combined"};
    const std::string chosen = toChoice(*regime, kRegimes);
    law.regime = chosen == "inertial"   ? DilatancyRegime::Inertial
                 : chosen == "combined" ? DilatancyRegime::Combined
                                        : DilatancyRegime::Viscous;
  }
  if (auto permeability = map.find("permeability")) {
    constexpr std::string_view kPermeabilities[] = {"carman_kozeny", "fixed"};
    if (toChoice(*permeability, kPermeabilities) == "fixed")
      dilatancy.permeability = DilatancyConfig::Permeability::Fixed;
  }
  const bool carman_kozeny = dilatancy.permeability == DilatancyConfig::Permeability::CarmanKozeny;
  const bool inertial = law.regime != DilatancyRegime::Viscous;
  if (auto diameter = map.find("grain_diameter"))
    dilatancy.grain_diameter = toNumber(*diameter, kPositive);
  else if (carman_kozeny || inertial)
    where.fail(std::string("needs grain_diameter (m) for ") +
               (carman_kozeny
                    ? "the Carman-Kozeny permeability (permeability: carman_kozeny, "
                      "the default; 'fixed' keeps rest/moving)"
                    : "the inertial number of regime '" + toString(map.require("regime")) + "'"));
  return dilatancy;
}

}  // namespace

void parseMixtureSection(const Map& top, CaseConfig& config) {
  const bool coupled = acceptsSection(config.solver.type, "mixture");
  const auto section = top.find("mixture");
  if (!coupled) {
    if (section)
      section->fail("the mixture section needs solver type 'coupled_mixture' (solver.type is '" +
                    toString(config.solver.type) + "')");
    return;
  }
  if (!section)
    top.value().fail("solver type 'coupled_mixture' needs a mixture section (docs/case-format.md)");
  const Map map(*section);
  map.allowOnly(kMixtureKeys);
  MixtureConfig mixture;
  mixture.solid_fraction = toNumber(map.require("solid_fraction"), kOpenUnit);
  mixture.grain_density = toNumber(map.require("grain_density"), kPositive);
  const Value water = map.require("water_material");
  mixture.water_material = toString(water);
  const auto found = config.materials.find(mixture.water_material);
  if (found == config.materials.end())
    water.fail("no material named '" + mixture.water_material + "' in materials");
  if (!found->second.newtonian() || found->second.viscosity <= 0.0)
    water.fail("the pore water '" + mixture.water_material +
               "' must be newtonian with viscosity > 0 (the Darcy drag is mu n / k)");
  if (mixture.water_material == config.physics.heavy_material ||
      mixture.water_material == config.physics.light_material)
    water.fail("the pore water must be a material of its own, not the heavy or light phase");
  const MaterialConfig& heavy = config.materials.at(config.physics.heavy_material);
  if (!heavy.saturatedMixture())
    top.require("solver").fail("solver 'coupled_mixture' needs a saturated_mixture heavy phase, '" +
                               heavy.name + "' is " + heavy.model_name);
  checkMixtureDensity(map.require("solid_fraction"), config, mixture);
  if (auto regions = map.find("water_regions"))
    for (const Value& item : toList(*regions)) {
      RegionConfig region = parseRegionShape(item, config.grid, {});
      region.material = mixture.water_material;
      mixture.water_regions.push_back(region);
    }
  const Map rest(map.require("rest"));
  rest.allowOnly(kRestKeys);
  mixture.porosity_rest = toNumber(rest.require("porosity"), kOpenUnit);
  mixture.permeability_rest = toNumber(rest.require("permeability"), kPositive);
  const Map moving(map.require("moving"));
  moving.allowOnly(kMovingKeys);
  mixture.porosity_moving = toNumber(moving.require("porosity"), kOpenUnit);
  mixture.permeability_moving = toNumber(moving.require("permeability"), kPositive);
  mixture.speed_threshold = toNumber(moving.require("speed_threshold"), kPositive);
  if (auto sides = map.find("water_boundaries")) {
    const auto parsed = parseBoundarySection(*sides, config.grid.dimension);
    const Map given(*sides);
    given.allowOnly(kSideKeys);
    for (std::size_t s = 0; s < 6; ++s)
      if (given.find(kSideKeys[s])) {
        if (parsed[s].friction_coefficient)
          given.require(kSideKeys[s]).fail("coulomb_slip is for the grains, not the pore water");
        if ((parsed[s].kind == BoundaryKind::Periodic) !=
            (config.boundaries[s].kind == BoundaryKind::Periodic))
          given.require(kSideKeys[s])
              .fail("periodic sides must be the same for the mixture and the water");
        mixture.water_boundaries[s] = parsed[s];
      }
  }
  if (auto hold = map.find("hold_grains")) {
    constexpr std::string_view kBooleans[] = {"true", "false"};
    mixture.hold_grains = toChoice(*hold, kBooleans) == "true";
  }
  if (auto dilatancy = map.find("dilatancy")) mixture.dilatancy = parseDilatancy(*dilatancy);
  config.mixture = std::move(mixture);
}

std::vector<std::string_view> mixtureKeys() {
  return {std::begin(kMixtureKeys), std::end(kMixtureKeys)};
}

std::vector<std::string_view> mixtureDilatancyKeys() {
  return {std::begin(kDilatancyKeys), std::end(kDilatancyKeys)};
}

}  // namespace granflow::case_detail

#include "granflow/case/porous_parser.hpp"

#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include "granflow/case/solver_registry.hpp"

namespace granflow::case_detail {

namespace {

constexpr std::string_view kPorousKeys[] = {"regions", "held_level"};
constexpr std::string_view kHeldLevelKeys[] = {"type", "min", "max", "level"};
constexpr std::string_view kMediumKeys[] = {"porosity", "permeability", "hydraulic_conductivity",
                                            "grain_diameter"};
// The three ways to give the permeability, in the order of PorousRegionConfig::Permeability.
constexpr std::array<std::string_view, 3> kPermeabilityKeys = {
    "permeability", "hydraulic_conductivity", "grain_diameter"};
constexpr Range kPorosityRange{0.0, 1.0, true, false};  // (0, 1]

// K and D50 are converted with the heavy phase's μ and ρ (and |g| for K), so they must exist.
void checkConvertible(const Value& key, const std::string& name, const CaseConfig& config) {
  const auto heavy = config.materials.find(config.physics.heavy_material);
  if (heavy == config.materials.end() || !heavy->second.newtonian() ||
      heavy->second.viscosity <= 0.0)
    key.fail(name + " needs a newtonian heavy material with viscosity > 0 (the pore fluid), got '" +
             config.physics.heavy_material + "'");
  if (name == "hydraulic_conductivity") {
    const Vec3& g = config.physics.gravity;
    if (std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) == 0.0)
      key.fail("hydraulic_conductivity needs gravity (k = K mu / (rho g)); give permeability");
  }
}

PorousRegionConfig parseMedium(const Value& v, const CaseConfig& config) {
  PorousRegionConfig medium;
  medium.shape = parseRegionShape(v, config.grid, kMediumKeys);
  const Map map(v);
  medium.porosity = toNumber(map.require("porosity"), kPorosityRange);
  std::optional<Value> chosen;
  for (std::size_t i = 0; i < kPermeabilityKeys.size(); ++i) {
    const auto value = map.find(kPermeabilityKeys[i]);
    if (!value) continue;
    if (chosen)
      value->fail(
          "give either " + std::string(kPermeabilityKeys[static_cast<std::size_t>(medium.given)]) +
          " or " + std::string(kPermeabilityKeys[i]) + ", not both (got '" +
          formatNumber(toNumber(*value)) + "' here and '" + formatNumber(toNumber(*chosen)) +
          "' at line " + std::to_string(chosen->line) + ")");
    chosen = value;
    medium.given = static_cast<PorousRegionConfig::Permeability>(i);
    medium.value = toNumber(*value, kPositive);
  }
  if (!chosen)
    v.fail(
        "a porous region needs one of permeability (m^2), hydraulic_conductivity (m/s) or "
        "grain_diameter (m)");
  const std::string name(kPermeabilityKeys[static_cast<std::size_t>(medium.given)]);
  if (medium.given != PorousRegionConfig::Permeability::Intrinsic)
    checkConvertible(*chosen, name, config);
  if (medium.given == PorousRegionConfig::Permeability::GrainDiameter && medium.porosity >= 1.0)
    map.require("porosity").fail("grain_diameter needs porosity < 1 (Ergun's k diverges at 1)");
  return medium;
}

HeldLevelConfig parseHeldLevel(const Value& v, const GridConfig& grid) {
  const Map map(v);
  const RegionConfig box = parseRegionShape(v, grid, kHeldLevelKeys);
  if (box.kind != RegionConfig::Kind::Box) map.require("type").fail("held_level must be a box");
  HeldLevelConfig held{box.min, box.max, 0.0};
  const int vertical = grid.dimension - 1;
  const Range range{box.min[vertical], box.max[vertical], false, false};
  held.level = toNumber(map.require("level"), range);
  return held;
}

}  // namespace

PorousConfig parsePorous(const Value& v, const CaseConfig& config) {
  const Map map(v);
  map.allowOnly(kPorousKeys);
  PorousConfig porous;
  const auto regions = map.find("regions");
  if (!regions) {
    if (map.has("held_level")) map.require("held_level").fail("held_level needs porous regions");
    return porous;
  }
  if (auto held = map.find("held_level")) porous.held_level = parseHeldLevel(*held, config.grid);
  if (!acceptsSection(config.solver.type, "porous"))
    regions->fail("porous media need solver type " + solversAccepting("porous") +
                  " (solver.type is '" + toString(config.solver.type) + "')");
  // The projected splitting projects twice per step; the implicit drag belongs to one.
  if (config.solver.pressure_splitting == PressureSplitting::Projected)
    regions->fail(
        "porous media need solver.pressure_splitting standard or incremental (it is "
        "'projected')");
  for (const Value& item : toList(*regions)) porous.regions.push_back(parseMedium(item, config));
  return porous;
}

std::vector<std::string_view> porousKeys() {
  std::vector<std::string_view> keys(std::begin(kPorousKeys), std::end(kPorousKeys));
  keys.insert(keys.end(), std::begin(kMediumKeys), std::end(kMediumKeys));
  return keys;
}

}  // namespace granflow::case_detail

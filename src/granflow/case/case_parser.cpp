// Case-file parser: YAML text -> validated CaseConfig (schema: docs/case-format.md).
//
// Each section has its own small parse function. The sets of material models, region types,
// boundary kinds, solvers and prescribed velocities are tables below, so a new entry is one line
// (plus its reader function). All checks throw CaseError through the helpers in case_yaml.hpp.

#include "granflow/case/case_parser.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "granflow/case/case_yaml.hpp"
#include "granflow/case/mixture_parser.hpp"
#include "granflow/case/porous_parser.hpp"
#include "granflow/case/richards_parser.hpp"
#include "granflow/case/section_parsers.hpp"
#include "granflow/case/solver_registry.hpp"
#include "granflow/physics/mixture_coupling.hpp"
#include "granflow/physics/rheology.hpp"

namespace granflow {

namespace {

using namespace case_detail;
using Materials = std::map<std::string, MaterialConfig>;

constexpr double kStandardGravity = 9.81;              // m/s^2
constexpr int kMaxCellsPerAxis = 100000;               // keeps a typo from allocating terabytes
constexpr double kBoundsSlack = 1e-12;                 // relative, for round-off in bounds checks
constexpr Range kCflRange{0.0, 1.0, true, false};      // (0, 1]
constexpr Range kSlopeRange{-90.0, 90.0, true, true};  // degrees, (-90, 90)

// ---------------------------------------------------------------------------------------------
// Small shared checks

// A section that may be absent reads as an empty one, with errors pointing at the parent's line.
Value section(const Map& top, std::string_view key) {
  if (auto value = top.find(key)) return *value;
  return top.value().child(std::string(key), top.value().line);
}

// The last grid axis is vertical, so 2-D cases have axes x and z.
std::string axisName(int axis, int dimension) {
  if (axis == dimension - 1) return "z";
  return axis == 0 ? "x" : "y";
}

bool isNameChar(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '.' || c == '-';
}

// Names become folder and file names, so they are kept portable.
void checkName(const Value& v, const std::string& name) {
  if (name.empty()) v.fail("name must not be empty");
  if (!std::all_of(name.begin(), name.end(), isNameChar))
    v.fail("name '" + name + "' has characters outside [A-Za-z0-9_.-]");
  if (name == "." || name == "..") v.fail("name must not be '.' or '..'");
}

void checkMaterialDefined(const Value& v, const std::string& name, const Materials& materials) {
  if (materials.count(name)) return;
  if (materials.empty())
    v.fail("material '" + name + "' is not defined (no materials are defined)");
  std::vector<std::string_view> defined;
  for (const auto& [defined_name, material] : materials) defined.push_back(defined_name);
  v.fail("material '" + name + "' is not defined" + allowedSuffix(defined));
}

std::string interval(double lo, double hi) {
  return "[" + formatNumber(lo) + ", " + formatNumber(hi) + "]";
}

// Fails unless [lo, hi] lies within the domain along grid axis `axis`, up to round-off.
void checkInside(const Value& v, const GridConfig& grid, int axis, double lo, double hi,
                 const std::string& what) {
  const double a = grid.origin[axis];
  const double b = a + grid.extent[axis];
  const double slack = kBoundsSlack * std::max({grid.extent[axis], std::fabs(a), std::fabs(b)});
  if (lo >= a - slack && hi <= b + slack) return;
  const bool disjoint = hi < a || lo > b;
  const std::string axis_name = axisName(axis, grid.dimension);
  const std::string where =
      lo == hi ? axis_name + " = " + formatNumber(lo) : axis_name + " in " + interval(lo, hi);
  v.fail(what + (disjoint ? " lies outside the domain: " : " is partly outside the domain: ") +
         where + ", domain " + axis_name + " in " + interval(a, b));
}

// A list of (a, b) pairs, as used by polygon vertices and height tables.
std::vector<std::array<double, 2>> toPairs(const Value& v) {
  std::vector<std::array<double, 2>> pairs;
  for (const Value& item : toList(v)) {
    const auto pair = toNumbers(item, 2);
    pairs.push_back({pair[0], pair[1]});
  }
  return pairs;
}

// ---------------------------------------------------------------------------------------------
// grid, time

constexpr std::string_view kGridKeys[] = {"dimension", "origin", "extent", "cells"};
constexpr std::string_view kDimensions[] = {"2", "3"};

int parseDimension(const Map& map) {
  const auto value = map.find("dimension");
  if (!value) return 2;
  const int dimension = toInt(*value, INT_MIN, INT_MAX);
  if (dimension != 2 && dimension != 3)
    value->fail("unsupported dimension " + std::to_string(dimension) + allowedSuffix(kDimensions));
  return dimension;
}

GridConfig parseGrid(const Value& v) {
  const Map map(v);
  map.allowOnly(kGridKeys);
  GridConfig grid;
  grid.dimension = parseDimension(map);
  const auto n = static_cast<std::size_t>(grid.dimension);
  if (auto origin = map.find("origin")) copyInto(grid.origin, toNumbers(*origin, n));
  copyInto(grid.extent, toNumbers(map.require("extent"), n, kPositive));
  const Value cells = map.require("cells");
  copyInto(grid.cells, toInts(cells, n, 1, kMaxCellsPerAxis));
  // Cell indices are PETSc ints (32-bit by default), so the total must fit one.
  long long total = 1;
  for (std::size_t axis = 0; axis < n; ++axis) total *= grid.cells[axis];
  if (total > INT_MAX)
    cells.fail("too many cells in total: " + std::to_string(total) + " (at most " +
               std::to_string(INT_MAX) + ")");
  return grid;
}

constexpr std::string_view kTimeKeys[] = {"end", "cfl", "max_dt", "initial_dt", "gravity_wave_cfl"};
// The explicit interface with the implicit pressure is unstable for the grid's shortest gravity
// wave from C_g ≈ 2.2 (docs/case-format.md, time); 2 keeps a margin.
constexpr Range kGravityWaveCflRange{0.0, 2.0, true, false};  // (0, 2]

TimeConfig parseTime(const Value& v) {
  const Map map(v);
  map.allowOnly(kTimeKeys);
  TimeConfig time;
  time.end = toNumber(map.require("end"), kPositive);
  time.cfl = optionalNumber(map, "cfl", time.cfl, kCflRange);
  time.max_dt = optionalNumber(map, "max_dt", time.end / 10.0, kPositive);
  if (auto initial_dt = map.find("initial_dt")) {
    time.initial_dt = toNumber(*initial_dt, kPositive);
    if (*time.initial_dt > time.max_dt)
      initial_dt->fail("must be <= time.max_dt (" + formatNumber(time.max_dt) + ")");
  }
  if (auto gravity_wave_cfl = map.find("gravity_wave_cfl"))
    time.gravity_wave_cfl = toNumber(*gravity_wave_cfl, kGravityWaveCflRange);
  return time;
}

// ---------------------------------------------------------------------------------------------
// materials

// The material models are the rheologies of physics/rheology.hpp (kRheologyModels): "newtonian"
// takes `viscosity`; every other model requires each of its parameters, and makeRheologyModel
// builds it and checks their ranges (its message names the parameter).
constexpr std::string_view kNewtonianKeys[] = {"model", "density", "viscosity"};
constexpr std::string_view kRegularisationKeys[] = {"strain_rate_floor", "viscosity_min",
                                                    "viscosity_max"};
constexpr std::string_view kSuctionKey = "suction_stress";

MaterialConfig parseMaterial(const std::string& name, const Value& v) {
  const Map map(v);
  MaterialConfig material;
  material.name = name;
  const RheologyModelInfo* model = &kRheologyModels[0];
  if (auto model_value = map.find("model")) model = &toEntry(*model_value, kRheologyModels);
  material.model_name = model->name;
  material.density = toNumber(map.require("density"), kPositive);
  if (model->kind == RheologyModelKind::Newtonian) {
    map.allowOnly(kNewtonianKeys);
    material.viscosity = optionalNumber(map, "viscosity", 0.0, kNonNegative);
    return material;
  }
  std::vector<std::string_view> allowed{"model", "density"};
  allowed.insert(allowed.end(), std::begin(kRegularisationKeys), std::end(kRegularisationKeys));
  for (const auto& parameter : model->parameters) allowed.push_back(parameter.name);
  // A saturated mixture may give its cohesion as a suction stress instead (eq 6.8).
  const bool saturated = model->kind == RheologyModelKind::SaturatedMixture ||
                         model->kind == RheologyModelKind::SaturatedMixtureMuOfI;
  if (saturated) allowed.push_back(kSuctionKey);
  map.allowOnly(allowed);
  std::optional<double> cohesion_from_suction;
  if (const auto suction = map.find("suction_stress")) {
    if (const auto cohesion = map.find("cohesion"))
      cohesion->fail("give either cohesion or suction_stress (c = -sigma_s tan phi), not both");
    const double sigma = toNumber(*suction, {-kMaxMagnitude, 0.0, false, false});
    const double friction =
        model->kind == RheologyModelKind::SaturatedMixture
            ? frictionCoefficientFromAngleDegrees(toNumber(map.require("friction_angle_deg")))
            : toNumber(map.require("mu_s"));
    cohesion_from_suction = cohesionFromSuctionStress(sigma, friction);
  }
  Regularisation& regularisation = material.regularisation;
  if (auto floor = map.find("strain_rate_floor"))
    regularisation.strain_rate_floor = toNumber(*floor, kPositive);
  if (auto low = map.find("viscosity_min"))
    regularisation.viscosity_min = toNumber(*low, kNonNegative);
  const auto high = map.find("viscosity_max");
  if (high) regularisation.viscosity_max = toNumber(*high, kPositive);
  if (const std::string error = validationError(regularisation); !error.empty())
    (high ? *high : v).fail(error);
  std::vector<double> values;
  for (const auto& parameter : model->parameters)
    values.push_back(parameter.name == "cohesion" && cohesion_from_suction
                         ? *cohesion_from_suction
                         : toNumber(map.require(std::string(parameter.name))));
  try {
    material.rheology = makeRheologyModel(model->name, values);
  } catch (const std::invalid_argument& error) {
    v.fail(error.what());
  }
  return material;
}

Materials parseMaterials(const Value& v) {
  Materials materials;
  const Map map(v);
  for (const auto& [name, entry] : map.entries()) {
    checkName(entry, name);
    materials.emplace(name, parseMaterial(name, entry));
  }
  return materials;
}

// ---------------------------------------------------------------------------------------------
// initial regions

void readBox(const Map& map, const GridConfig& grid, RegionConfig& region) {
  const auto n = static_cast<std::size_t>(grid.dimension);
  const Value max_value = map.require("max");
  copyInto(region.min, toNumbers(map.require("min"), n));
  copyInto(region.max, toNumbers(max_value, n));
  for (int axis = 0; axis < grid.dimension; ++axis) {
    if (region.max[axis] <= region.min[axis])
      max_value.fail("max must be greater than min along " + axisName(axis, grid.dimension));
    checkInside(map.value(), grid, axis, region.min[axis], region.max[axis], "box");
  }
}

void readDisk(const Map& map, const GridConfig& grid, RegionConfig& region) {
  copyInto(region.centre,
           toNumbers(map.require("centre"), static_cast<std::size_t>(grid.dimension)));
  region.radius = toNumber(map.require("radius"), kPositive);
  const std::string what = grid.dimension == 2 ? "disk" : "sphere";
  for (int axis = 0; axis < grid.dimension; ++axis)
    checkInside(map.value(), grid, axis, region.centre[axis] - region.radius,
                region.centre[axis] + region.radius, what);
}

void readPolygon(const Map& map, const GridConfig& grid, RegionConfig& region) {
  const Value points = map.require("points");
  region.points = toPairs(points);
  if (region.points.size() < 3)
    points.fail("a polygon needs at least 3 points, got " + std::to_string(region.points.size()));
  double twice_area = 0.0;
  for (std::size_t i = 0; i < region.points.size(); ++i) {
    const auto& [x, z] = region.points[i];
    const auto& [x_next, z_next] = region.points[(i + 1) % region.points.size()];
    twice_area += x * z_next - x_next * z;
    checkInside(points.element(i), grid, 0, x, x, "point");
    checkInside(points.element(i), grid, 1, z, z, "point");
  }
  if (twice_area == 0.0) points.fail("the polygon has zero area");
}

void readHeight(const Map& map, const GridConfig& grid, RegionConfig& region) {
  const Value profile = map.require("profile");
  region.points = toPairs(profile);
  if (region.points.empty()) profile.fail("a height profile needs at least 1 (x, h) point");
  for (std::size_t i = 0; i < region.points.size(); ++i) {
    const auto& [x, h] = region.points[i];
    if (i > 0 && x <= region.points[i - 1][0])
      profile.element(i).fail("x must be strictly ascending: " + formatNumber(x) + " follows " +
                              formatNumber(region.points[i - 1][0]));
    checkInside(profile.element(i), grid, 0, x, x, "point");
    checkInside(profile.element(i), grid, grid.dimension - 1, h, h, "height");
  }
}

using RegionReader = void (*)(const Map&, const GridConfig&, RegionConfig&);
struct RegionType {
  std::string_view name;
  RegionConfig::Kind kind;
  Names keys;
  RegionReader read;
  bool only_2d;
};
constexpr std::string_view kBoxKeys[] = {"type", "material", "min", "max"};
constexpr std::string_view kDiskKeys[] = {"type", "material", "centre", "radius"};
constexpr std::string_view kPolygonKeys[] = {"type", "material", "points"};
constexpr std::string_view kHeightKeys[] = {"type", "material", "profile"};
constexpr RegionType kRegionTypes[] = {
    {"box", RegionConfig::Kind::Box, kBoxKeys, readBox, false},
    {"disk", RegionConfig::Kind::Disk, kDiskKeys, readDisk, false},
    {"polygon", RegionConfig::Kind::Polygon, kPolygonKeys, readPolygon, true},
    {"height", RegionConfig::Kind::Height, kHeightKeys, readHeight, false},
};

// A region's type and geometry; its keys are its type's (less `material` unless with_material)
// plus extra_keys.
RegionConfig readRegionShape(const Value& v, const GridConfig& grid, bool with_material,
                             Names extra_keys) {
  const Map map(v);
  const Value type_value = map.require("type");
  const RegionType& type = toEntry(type_value, kRegionTypes);
  std::vector<std::string_view> keys;
  for (std::string_view key : type.keys)
    if (with_material || key != "material") keys.push_back(key);
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  map.allowOnly(keys);
  if (type.only_2d && grid.dimension != 2)
    type_value.fail(std::string(type.name) +
                    " regions exist only in 2-D cases (grid.dimension is " +
                    std::to_string(grid.dimension) + ")");
  RegionConfig region;
  region.kind = type.kind;
  region.line = v.line;
  if (with_material) {
    const Value material = map.require("material");
    region.material = toString(material);
  }
  type.read(map, grid, region);
  return region;
}

RegionConfig parseRegion(const Value& v, const GridConfig& grid, const Materials& materials) {
  RegionConfig region = readRegionShape(v, grid, true, {});
  checkMaterialDefined(Map(v).require("material"), region.material, materials);
  return region;
}

constexpr std::string_view kInitialKeys[] = {"regions"};

std::vector<RegionConfig> parseInitial(const Value& v, const GridConfig& grid,
                                       const Materials& materials) {
  const Map map(v);
  map.allowOnly(kInitialKeys);
  std::vector<RegionConfig> regions;
  if (auto list = map.find("regions"))
    for (const Value& item : toList(*list)) regions.push_back(parseRegion(item, grid, materials));
  return regions;
}

// ---------------------------------------------------------------------------------------------
// physics

constexpr std::string_view kPhysicsKeys[] = {"gravity", "slope_deg", "gravity_magnitude",
                                             "heavy_material", "light_material"};

Vec3 parseGravity(const Map& map, int dimension) {
  const auto n = static_cast<std::size_t>(dimension);
  const auto gravity = map.find("gravity");
  const auto slope = map.find("slope_deg");
  const auto magnitude = map.find("gravity_magnitude");
  if (gravity && slope) slope->fail("give either physics.gravity or physics.slope_deg, not both");
  if (gravity && magnitude)
    magnitude->fail("goes with slope_deg; physics.gravity already gives the vector, not both");
  Vec3 g{0.0, 0.0, 0.0};
  if (gravity) {
    copyInto(g, toNumbers(*gravity, n));
  } else {
    // A slope tilts gravity in the x-vertical plane; no slope is plain downward gravity. Scaled
    // units (|g| = 1) set the magnitude.
    const double g_abs = magnitude ? toNumber(*magnitude, kPositive) : kStandardGravity;
    const double theta = slope ? toNumber(*slope, kSlopeRange) * std::numbers::pi / 180.0 : 0.0;
    g[0] = g_abs * std::sin(theta);
    g[n - 1] = -g_abs * std::cos(theta);
  }
  return g;
}

PhysicsConfig parsePhysics(const Value& v, const GridConfig& grid, const Materials& materials,
                           const std::vector<RegionConfig>& regions) {
  const Map map(v);
  map.allowOnly(kPhysicsKeys);
  PhysicsConfig physics;
  physics.gravity = parseGravity(map, grid.dimension);

  if (auto heavy = map.find("heavy_material")) {
    physics.heavy_material = toString(*heavy);
    checkMaterialDefined(*heavy, physics.heavy_material, materials);
  } else if (!regions.empty()) {
    physics.heavy_material = regions.front().material;
  }
  if (auto light = map.find("light_material")) {
    physics.light_material = toString(*light);
    checkMaterialDefined(*light, physics.light_material, materials);
    if (physics.light_material == physics.heavy_material)
      light->fail("must differ from the heavy material '" + physics.heavy_material + "'");
  } else if (materials.count("air") && physics.heavy_material != "air") {
    physics.light_material = "air";
  }
  return physics;
}

// ---------------------------------------------------------------------------------------------
// boundaries

struct Side {
  std::string_view name;
  int index;  // into CaseConfig::boundaries
};
constexpr Side kSides[] = {{"x_min", kSideXMin}, {"x_max", kSideXMax}, {"y_min", kSideYMin},
                           {"y_max", kSideYMax}, {"z_min", kSideZMin}, {"z_max", kSideZMax}};
constexpr std::string_view kSideNames2d[] = {"x_min", "x_max", "z_min", "z_max"};
constexpr std::string_view kSideNames3d[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};

struct BoundaryChoice {
  std::string_view name;
  BoundaryKind kind;
};
constexpr BoundaryChoice kBoundaryKinds[] = {{"no_slip", BoundaryKind::NoSlipWall},
                                             {"free_slip", BoundaryKind::FreeSlipWall},
                                             {"open", BoundaryKind::Open},
                                             {"periodic", BoundaryKind::Periodic},
                                             // only in its map form (parseBoundaries)
                                             {"coulomb_slip", BoundaryKind::NoSlipWall}};

// Periodicity couples opposite sides, so both must say so.
void checkPeriodicPairs(const Map& map, const std::array<BoundaryConfig, 6>& boundaries,
                        int dimension) {
  for (int low = 0; low < 6; low += 2) {
    if (dimension == 2 && low == kSideYMin) continue;
    const bool low_periodic = boundaries[low].kind == BoundaryKind::Periodic;
    const bool high_periodic = boundaries[low + 1].kind == BoundaryKind::Periodic;
    if (low_periodic == high_periodic) continue;
    const Side& periodic = kSides[low_periodic ? low : low + 1];
    const Side& other = kSides[low_periodic ? low + 1 : low];
    map.require(periodic.name)
        .fail("periodic on " + std::string(periodic.name) + " requires " + std::string(other.name) +
              " to be periodic too");
  }
}

std::array<BoundaryConfig, 6> parseBoundaries(const Value& v, int dimension) {
  const Map map(v);
  if (dimension == 2)
    for (const auto* y_side : {"y_min", "y_max"})
      if (auto value = map.find(y_side))
        value->fail("y sides exist only in 3-D cases (grid.dimension is 2)");
  map.allowOnly(dimension == 2 ? Names(kSideNames2d) : Names(kSideNames3d));

  std::array<BoundaryConfig, 6> boundaries;
  for (const Side& side : kSides) {
    const auto value = map.find(side.name);
    if (!value) continue;
    if (!value->node.IsMap()) {
      if (value->node.IsScalar() && value->node.Scalar() == "coulomb_slip")
        value->fail(
            "coulomb_slip needs its friction: write {type: coulomb_slip, "
            "friction_coefficient: mu}");
      boundaries[side.index].kind = toEntry(*value, kBoundaryKinds).kind;
      continue;
    }
    // {type: coulomb_slip, friction_coefficient: mu}: a no-slip wall limited by friction.
    const Map wall(*value);
    constexpr std::string_view kCoulombKeys[] = {"type", "friction_coefficient"};
    wall.allowOnly(kCoulombKeys);
    constexpr std::string_view kCoulombType[] = {"coulomb_slip"};
    toChoice(wall.require("type"), kCoulombType);
    boundaries[side.index].kind = BoundaryKind::NoSlipWall;
    boundaries[side.index].friction_coefficient =
        toNumber(wall.require("friction_coefficient"), kNonNegative);
  }
  checkPeriodicPairs(map, boundaries, dimension);
  return boundaries;
}

// ---------------------------------------------------------------------------------------------
// output

constexpr std::string_view kOutputKeys[] = {
    "fields",        "field_interval",      "monitors",       "monitor_interval",
    "profile_times", "checkpoint_interval", "checkpoint_keep"};
constexpr std::string_view kFieldNames[] = {
    "gamma", "velocity", "pressure", "density", "viscosity",
    // a non-Newtonian heavy phase (two_phase): ‖D‖, I (4.20), F (4.22)
    "strain_rate", "inertial_number", "yield_function",
    // porous media (two_phase)
    "porosity", "permeability", "porous_mask",
    // coupled_mixture: the pore water and the grains' effective pressure
    "water_gamma", "pore_pressure", "effective_pressure", "mixture_porosity",
    "mixture_permeability", "water_velocity",
    // solver richards (richards_parser.cpp checks which solver may list which)
    "h", "total_head", "theta", "saturation", "conductivity", "darcy_flux"};
constexpr std::string_view kMonitorNames[] = {
    "volume", "kinetic_energy", "front", "gamma_min", "gamma_max", "residual_height",
    "linear_iterations", "light_volume",
    // coupled_mixture (solvers/coupled_mixture.hpp)
    "pore_water_volume", "grain_volume", "water_boundary_inflow", "water_clipped_volume",
    "water_linear_iterations", "upstream_volume", "downstream_volume", "gate_discharge",
    "water_gate_discharge", "mixture_max_speed",
    // two_phase solver diagnostics, gate, porous media
    "pressure_iterations", "viscous_diffusion_number", "pressure_clipped_cells", "gate_lip",
    "held_volume", "boundary_inflow", "clipped_volume", "face_density_mismatch",
    // solver richards (richards_parser.cpp checks which solver may list which)
    "mass_balance", "mass_balance_step", "mass_balance_error", "water_volume", "net_inflow",
    "seepage_outflow", "exit_point", "nonlinear_iterations", "substeps", "rejected_steps",
    "mixed_form_cells"};

std::vector<std::string> toNameList(const Value& v, Names allowed) {
  std::vector<std::string> names;
  for (const Value& item : toList(v)) {
    std::string name = toChoice(item, allowed);
    if (std::find(names.begin(), names.end(), name) != names.end())
      item.fail("'" + name + "' is listed twice");
    names.push_back(std::move(name));
  }
  return names;
}

std::vector<double> toProfileTimes(const Value& v, double end_time) {
  const Range range{0.0, end_time, false, false};
  std::vector<double> times;
  for (const Value& item : toList(v)) {
    const double t = toNumber(item, range);
    if (!times.empty() && t <= times.back())
      item.fail("profile times must be ascending: " + formatNumber(t) + " follows " +
                formatNumber(times.back()));
    times.push_back(t);
  }
  return times;
}

OutputConfig parseOutput(const Value& v, double end_time) {
  const Map map(v);
  map.allowOnly(kOutputKeys);
  OutputConfig output;
  if (auto fields = map.find("fields")) output.fields = toNameList(*fields, kFieldNames);
  if (auto monitors = map.find("monitors")) output.monitors = toNameList(*monitors, kMonitorNames);
  output.field_interval = optionalNumber(map, "field_interval", 0.0, kNonNegative);
  output.monitor_interval = optionalNumber(map, "monitor_interval", 0.0, kNonNegative);
  output.checkpoint_interval = optionalNumber(map, "checkpoint_interval", 0.0, kNonNegative);
  if (auto times = map.find("profile_times"))
    output.profile_times = toProfileTimes(*times, end_time);
  if (auto keep = map.find("checkpoint_keep")) output.checkpoint_keep = toInt(*keep, 1, INT_MAX);
  return output;
}

// ---------------------------------------------------------------------------------------------
// solver

// ---------------------------------------------------------------------------------------------
// gate

struct GateKind {
  std::string_view name;
  GateMotion::Kind kind;
};
constexpr GateKind kGateKinds[] = {{"two_stage", GateMotion::TwoStage},
                                   {"uniform", GateMotion::UniformSpeed},
                                   {"instantaneous", GateMotion::Instantaneous}};
constexpr std::string_view kGateKeys[] = {"position", "motion", "speed", "acceleration_time",
                                          "start_time"};

GateConfig parseGate(const Value& v, const GridConfig& grid, const SolverConfig& solver) {
  const Map map(v);
  map.allowOnly(kGateKeys);
  if (!acceptsSection(solver.type, "gate"))
    v.fail("a gate needs solver.type " + solversAccepting("gate"));
  GateConfig gate;
  gate.line = v.line;
  const Value position = map.require("position");
  gate.position = toNumber(position);
  const double x_low = grid.origin[0], x_high = grid.origin[0] + grid.extent[0];
  const double h = grid.extent[0] / grid.cells[0];
  if (gate.position < x_low + h || gate.position > x_high - h)
    position.fail("must lie inside the domain, at least one cell from its x sides (" +
                  std::to_string(x_low + h) + " to " + std::to_string(x_high - h) + ")");
  const Value motion = map.require("motion");
  gate.motion.kind = toEntry(motion, kGateKinds).kind;
  gate.motion.start_time = optionalNumber(map, "start_time", 0.0, kNonNegative);
  const bool moving = gate.motion.kind != GateMotion::Instantaneous;
  const bool accelerates = gate.motion.kind == GateMotion::TwoStage;
  if (!moving)
    for (const char* key : {"speed", "acceleration_time"})
      if (auto extra = map.find(key))
        extra->fail("an instantaneous gate has no " + std::string(key));
  if (!accelerates)
    if (auto extra = map.find("acceleration_time"))
      extra->fail("only a two_stage gate has an acceleration_time");
  if (moving) gate.motion.v0 = toNumber(map.require("speed"), kPositive);
  if (accelerates) gate.motion.t0 = toNumber(map.require("acceleration_time"), kPositive);
  return gate;
}

// ---------------------------------------------------------------------------------------------
// solver_options

constexpr std::string_view kOptionPrefixes[] = {"ns",     "vof",      "viscous",      "richards",
                                                "porous", "water_ns", "water_viscous"};

}  // namespace

std::vector<std::string> solverOptionPrefixes() {
  return {std::begin(kOptionPrefixes), std::end(kOptionPrefixes)};
}

namespace {

// Catches a value that lost its dashes, e.g. "ksp_type cg"; PETSc itself checks the rest.
bool startsWithOption(const std::string& text) {
  std::istringstream words(text);
  std::string first;
  if (!(words >> first)) return true;  // empty: no options
  return first.size() >= 2 && first[0] == '-' && std::isalpha(static_cast<unsigned char>(first[1]));
}

std::map<std::string, std::string> parseSolverOptions(const Value& v) {
  const Map map(v);
  map.allowOnly(kOptionPrefixes, "solver_options prefix");
  std::map<std::string, std::string> options;
  for (const auto& [prefix, entry] : map.entries()) {
    std::string text = toString(entry);
    if (!startsWithOption(text))
      entry.fail("expected PETSc options such as \"-ksp_type cg\", got '" + text + "'");
    options.emplace(prefix, std::move(text));
  }
  return options;
}

// ---------------------------------------------------------------------------------------------
// the whole case

constexpr std::string_view kTopKeys[] = {"name",    "description", "grid",           "time",
                                         "physics", "materials",   "initial",        "boundaries",
                                         "output",  "solver",      "solver_options", "gate",
                                         "porous",  "richards",    "mixture"};

int markLine(const YAML::Mark& mark) {
  return mark.line >= 0 ? mark.line + 1 : 0;
}

CaseConfig parseDocument(const YAML::Node& root, const std::string& file) {
  const Map top(Value{root, "", markLine(root.Mark()), &file});
  top.allowOnly(kTopKeys);
  CaseConfig config;
  config.source_path = file;
  const Value name = top.require("name");
  config.name = toString(name);
  checkName(name, config.name);
  if (auto description = top.find("description")) config.description = toString(*description);

  config.grid = parseGrid(top.require("grid"));
  config.time = parseTime(top.require("time"));
  config.materials = parseMaterials(section(top, "materials"));
  config.regions = parseInitial(section(top, "initial"), config.grid, config.materials);
  config.physics =
      parsePhysics(section(top, "physics"), config.grid, config.materials, config.regions);
  config.boundaries = parseBoundaries(section(top, "boundaries"), config.grid.dimension);
  config.output = parseOutput(section(top, "output"), config.time.end);
  // Without a solver section the defaults stand: advection with zero velocity.
  if (auto solver = top.find("solver")) {
    config.solver = parseSolver(*solver, config.grid.dimension);
    checkSolverMaterials(*solver, config);
    // Default splitting: projected for a non-Newtonian heavy phase (a yield stress must meet
    // the weight in the same step, and the result must not depend on Δt), standard otherwise
    // (one pressure solve per step) and with porous media (their drag belongs to one projection).
    const auto heavy = config.materials.find(config.physics.heavy_material);
    if (!Map(*solver).has("pressure_splitting") && heavy != config.materials.end() &&
        !heavy->second.newtonian() && !top.has("porous"))
      config.solver.pressure_splitting = PressureSplitting::Projected;
  }
  config.solver_options = parseSolverOptions(section(top, "solver_options"));
  if (auto gate = top.find("gate")) config.gate = parseGate(*gate, config.grid, config.solver);
  for (const Side& side : kSides)
    if (config.boundaries[side.index].friction_coefficient &&
        !registrationOf(config.solver.type).two_phases)
      Map(section(top, "boundaries"))
          .require(side.name)
          .fail("coulomb_slip needs solver.type " + twoPhaseSolverNames());
  config.porous = parsePorous(section(top, "porous"), config);
  parseRichardsSection(top, config);
  parseMixtureSection(top, config);
  config.key_lines = keyLines(root);
  return config;
}

// Every refusal names a line and a key: where the parser has neither (the file does not parse, or
// the error concerns no node), they are found from the text.
CaseConfig parseText(const std::string& raw_text, const std::string& file) {
  const std::string text = normaliseLineEndings(raw_text);
  try {
    return parseDocument(loadSingleDocument(text, file), file);
  } catch (const CaseError& e) {
    if (e.line() > 0 && !e.key().empty()) throw;
    const int line = std::max(e.line(), 1);
    throw CaseError(file, line, e.key().empty() ? keyPathAtLine(text, line) : e.key(), e.problem());
  } catch (const YAML::ParserException& e) {
    const int line = std::max(markLine(e.mark), 1);
    // An unclosed '[' or '{' belongs to the key where it opened.
    const std::optional<int> opened =
        e.msg.find("flow") != std::string::npos ? unclosedFlowLine(text, line) : std::nullopt;
    const std::string where =
        opened && *opened != line ? " (opened on line " + std::to_string(*opened) + ")" : "";
    throw CaseError(file, line, keyPathAtLine(text, opened.value_or(line)),
                    "YAML syntax error: " + e.msg + where);
  } catch (const YAML::Exception& e) {
    const int line = std::max(markLine(e.mark), 1);
    throw CaseError(file, line, keyPathAtLine(text, line), "invalid YAML: " + e.msg);
  } catch (const std::exception& e) {
    throw CaseError(file, 1, kTopLevel, std::string("cannot read the case: ") + e.what());
  }
}

// Runs `read`, turning every exception into a CaseError: callers rely on catching only that.
template <typename Read>
CaseConfig withCaseErrors(const std::string& file, Read read) {
  try {
    return read();
  } catch (const CaseError&) {
    throw;
  } catch (const std::exception& e) {
    throw CaseError(file, 0, "", std::string("cannot read the case: ") + e.what());
  } catch (...) {
    throw CaseError(file, 0, "", "cannot read the case: unknown error");
  }
}

}  // namespace

std::array<BoundaryConfig, 6> case_detail::parseBoundarySection(const Value& v, int dimension) {
  return parseBoundaries(v, dimension);
}

RegionConfig case_detail::parseRegionShape(const Value& v, const GridConfig& grid,
                                           Names extra_keys) {
  return readRegionShape(v, grid, false, extra_keys);
}

std::vector<SectionKeys> acceptedKeys() {
  const auto list = [](auto&&... parts) {
    std::vector<std::string> keys;
    const auto add = [&](const auto& part) {
      for (std::string_view key : part) keys.emplace_back(key);
    };
    (add(parts), ...);
    return keys;
  };
  const std::string_view suction[] = {kSuctionKey};
  std::vector<std::string_view> solver_keys;
  for (const SolverRegistration& solver : solverRegistry())
    for (std::string_view key : solver.keys)
      if (std::find(solver_keys.begin(), solver_keys.end(), key) == solver_keys.end())
        solver_keys.push_back(key);
  return {{"Top level", list(kTopKeys)},
          {"grid", list(kGridKeys)},
          {"time", list(kTimeKeys)},
          {"physics", list(kPhysicsKeys)},
          {"materials", list(kNewtonianKeys, kRegularisationKeys, suction)},
          {"initial", list(kInitialKeys)},
          {"boundaries", list(kSideNames3d)},
          {"output", list(kOutputKeys)},
          {"solver", list(solver_keys)},
          {"gate", list(kGateKeys)},
          {"porous", list(case_detail::porousKeys())},
          {"richards", list(case_detail::richardsKeys())},
          {"mixture", list(case_detail::mixtureKeys())},
          {"solver_options", list(kOptionPrefixes)}};
}

CaseConfig parseCase(const std::string& yaml_text, const std::string& source_name) {
  return withCaseErrors(source_name, [&] { return parseText(yaml_text, source_name); });
}

CaseConfig loadCase(const std::string& path) {
  return withCaseErrors(path, [&] {
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
      throw CaseError(path, 0, "", "cannot open the case file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw CaseError(path, 0, "", "cannot open the case file (missing or unreadable)");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw CaseError(path, 0, "", "cannot read the case file");
    return parseText(text.str(), path);
  });
}

}  // namespace granflow

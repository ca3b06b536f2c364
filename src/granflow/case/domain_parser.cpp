// The domain sections of a case: grid, time, physics (gravity, phase materials), boundaries and
// the gate (docs/case-format.md).

#include <climits>
#include <cmath>
#include <numbers>
#include <string>

#include "granflow/case/section_parsers.hpp"
#include "granflow/case/solver_registry.hpp"

namespace granflow::case_detail {

namespace {

constexpr double kStandardGravity = 9.81;              // m/s^2
constexpr int kMaxCellsPerAxis = 100000;               // keeps a typo from allocating terabytes
constexpr Range kCflRange{0.0, 1.0, true, false};      // (0, 1]
constexpr Range kSlopeRange{-90.0, 90.0, true, true};  // degrees, (-90, 90)

// ---------------------------------------------------------------------------------------------
// grid, time

constexpr std::string_view kDimensions[] = {"2", "3"};

int parseDimension(const Map& map) {
  const auto value = map.find("dimension");
  if (!value) return 2;
  const int dimension = toInt(*value, INT_MIN, INT_MAX);
  if (dimension != 2 && dimension != 3)
    value->fail("unsupported dimension " + std::to_string(dimension) + allowedSuffix(kDimensions));
  return dimension;
}

// The explicit interface with the implicit pressure is unstable for the grid's shortest gravity
// wave from C_g ≈ 2.2 (docs/case-format.md, time); 2 keeps a margin.
constexpr Range kGravityWaveCflRange{0.0, 2.0, true, false};  // (0, 2]

// ---------------------------------------------------------------------------------------------
// physics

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

// ---------------------------------------------------------------------------------------------
// boundaries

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

// ---------------------------------------------------------------------------------------------
// gate

struct GateKind {
  std::string_view name;
  GateMotion::Kind kind;
};
constexpr GateKind kGateKinds[] = {{"two_stage", GateMotion::TwoStage},
                                   {"uniform", GateMotion::UniformSpeed},
                                   {"instantaneous", GateMotion::Instantaneous}};

}  // namespace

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

std::array<BoundaryConfig, 6> parseBoundarySection(const Value& v, int dimension) {
  return parseBoundaries(v, dimension);
}

}  // namespace granflow::case_detail

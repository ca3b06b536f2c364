#pragma once
// The sections of a case file that case_parser.cpp reads through its neighbours, their key
// tables (also the list of keys that docs/case-format.md must show: acceptedKeys) and the
// helpers they share. Used only by the case parser.

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "granflow/case/case_config.hpp"
#include "granflow/case/case_yaml.hpp"

namespace granflow::case_detail {

using Materials = std::map<std::string, MaterialConfig>;

inline constexpr std::string_view kGridKeys[] = {"dimension", "origin", "extent", "cells"};
inline constexpr std::string_view kTimeKeys[] = {"end", "cfl", "max_dt", "initial_dt",
                                                 "gravity_wave_cfl"};
inline constexpr std::string_view kNewtonianKeys[] = {"model", "density", "viscosity"};
inline constexpr std::string_view kRegularisationKeys[] = {"strain_rate_floor", "viscosity_min",
                                                           "viscosity_max"};
inline constexpr std::string_view kSuctionKey = "suction_stress";
inline constexpr std::string_view kInitialKeys[] = {"regions"};
inline constexpr std::string_view kPhysicsKeys[] = {"gravity", "slope_deg", "gravity_magnitude",
                                                    "heavy_material", "light_material"};
inline constexpr std::string_view kOutputKeys[] = {
    "fields",        "field_interval",      "monitors",       "monitor_interval",
    "profile_times", "checkpoint_interval", "checkpoint_keep"};
inline constexpr std::string_view kGateKeys[] = {"position", "motion", "speed", "acceleration_time",
                                                 "start_time"};

struct Side {
  std::string_view name;
  int index;  // into CaseConfig::boundaries
};
inline constexpr Side kSides[] = {{"x_min", kSideXMin}, {"x_max", kSideXMax}, {"y_min", kSideYMin},
                                  {"y_max", kSideYMax}, {"z_min", kSideZMin}, {"z_max", kSideZMax}};
inline constexpr std::string_view kSideNames2d[] = {"x_min", "x_max", "z_min", "z_max"};
inline constexpr std::string_view kSideNames3d[] = {"x_min", "x_max", "y_min",
                                                    "y_max", "z_min", "z_max"};

template <typename T>
void copyInto(std::array<T, 3>& target, const std::vector<T>& values) {
  std::copy(values.begin(), values.end(), target.begin());
}

inline double optionalNumber(const Map& map, std::string_view key, double fallback,
                             const Range& range) {
  const auto value = map.find(key);
  return value ? toNumber(*value, range) : fallback;
}

// A section that may be absent reads as an empty one, with errors pointing at the parent's line.
Value section(const Map& top, std::string_view key);

// grid, time, physics, boundaries and the gate (domain_parser.cpp)
GridConfig parseGrid(const Value& v);
TimeConfig parseTime(const Value& v);
PhysicsConfig parsePhysics(const Value& v, const GridConfig& grid, const Materials& materials,
                           const std::vector<RegionConfig>& regions);
std::array<BoundaryConfig, 6> parseBoundaries(const Value& v, int dimension);
GateConfig parseGate(const Value& v, const GridConfig& grid, const SolverConfig& solver);

// materials and names (material_parser.cpp)
// Names become folder and file names, so they are kept portable.
void checkName(const Value& v, const std::string& name);
void checkMaterialDefined(const Value& v, const std::string& name, const Materials& materials);
Materials parseMaterials(const Value& v);

// initial regions (region_parser.cpp)
// The last grid axis is vertical, so 2-D cases have axes x and z.
std::string axisName(int axis, int dimension);
std::vector<RegionConfig> parseInitial(const Value& v, const GridConfig& grid,
                                       const Materials& materials);

// output (output_parser.cpp)
OutputConfig parseOutput(const Value& v, double end_time);
// The monitors output.monitors may name with their own names (not a boundary's flow).
Names namedMonitors();
// The monitors output.monitors may name with their own names (not a boundary's flow).
Names namedMonitors();

}  // namespace granflow::case_detail

// Regions of a case: the initial heavy-phase regions (docs/case-format.md, "initial") and the
// region shapes the porous and mixture sections share.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "granflow/case/porous_parser.hpp"
#include "granflow/case/section_parsers.hpp"

namespace granflow::case_detail {

namespace {

constexpr double kBoundsSlack = 1e-12;  // relative, for round-off in bounds checks

// Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "[" + std::string&&.
std::string interval(double lo, double hi) {
  std::string text = "[";
  text += formatNumber(lo);
  text += ", ";
  text += formatNumber(hi);
  text += "]";
  return text;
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

}  // namespace

// The last grid axis is vertical, so 2-D cases have axes x and z.
std::string axisName(int axis, int dimension) {
  if (axis == dimension - 1) return "z";
  return axis == 0 ? "x" : "y";
}

std::vector<RegionConfig> parseInitial(const Value& v, const GridConfig& grid,
                                       const Materials& materials) {
  const Map map(v);
  map.allowOnly(kInitialKeys);
  std::vector<RegionConfig> regions;
  if (auto list = map.find("regions"))
    for (const Value& item : toList(*list)) regions.push_back(parseRegion(item, grid, materials));
  return regions;
}

RegionConfig parseRegionShape(const Value& v, const GridConfig& grid, Names extra_keys) {
  return readRegionShape(v, grid, false, extra_keys);
}

}  // namespace granflow::case_detail

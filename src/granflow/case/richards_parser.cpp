// Parser of the `richards:` section (richards_parser.hpp). Soil models and boundary types are
// tables, as in case_parser.cpp; every check throws CaseError through case_yaml.hpp.

#include "granflow/case/richards_parser.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "granflow/case/porous_parser.hpp"
#include "granflow/case/section_parsers.hpp"
#include "granflow/case/solver_registry.hpp"
#include "granflow/core/regions.hpp"

namespace granflow {

std::optional<BoundaryFlowMonitor> boundaryFlowMonitor(std::string_view name) {
  // The longer suffixes first: "a_inflow_volume" is a volume of "a", never a rate.
  struct Suffix {
    std::string_view text;
    bool outflow, cumulative;
  };
  constexpr Suffix kSuffixes[] = {{"_inflow_volume", false, true},
                                  {"_outflow_volume", true, true},
                                  {"_inflow", false, false},
                                  {"_outflow", true, false}};
  for (const Suffix& suffix : kSuffixes)
    if (name.size() > suffix.text.size() && name.ends_with(suffix.text))
      return BoundaryFlowMonitor{std::string(name.substr(0, name.size() - suffix.text.size())),
                                 suffix.outflow, suffix.cumulative};
  return std::nullopt;
}

bool SourceRegionConfig::contains(const Vec3& p, int dimension) const {
  if (!cylinder) return regionContains(shape, dimension, p);
  const double dx = p[0] - axis[0], dy = p[1] - axis[1];
  return dx * dx + dy * dy <= radius * radius && p[2] >= bottom && p[2] <= top;
}

namespace case_detail {

namespace {

using Kind = RichardsBoundaryConfig::Kind;

// Output names only the Richards solver produces.
constexpr std::string_view kRichardsFields[] = {"h",          "total_head",   "theta",
                                                "saturation", "conductivity", "darcy_flux"};
constexpr std::string_view kRichardsMonitors[] = {
    "mass_balance",      "mass_balance_step", "mass_balance_error",
    "water_volume",      "net_inflow",        "seepage_outflow",
    "exit_point",        "exit_height",       "nonlinear_iterations",
    "linear_iterations", "substeps",          "rejected_steps",
    "mixed_form_cells",  "storage_change",    "source_volume",
    "balance_residual",  "ponded_faces",      "runoff"};
// Flow-solver sections that the richards section replaces, and where their content goes.
constexpr std::pair<std::string_view, std::string_view> kReplacedSections[] = {
    {"materials", "richards.soils"},
    {"initial", "richards.initial"},
    {"boundaries", "richards.boundaries"},
    {"physics", "nothing (gravity is along -z, in head units)"}};

bool contains(Names names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

Value sectionOf(const Map& map, std::string_view key) {
  if (auto value = map.find(key)) return *value;
  return map.value().child(std::string(key), map.value().line);
}

double numberOr(const Map& map, std::string_view key, double fallback,
                const Range& range = kAnyNumber) {
  const auto value = map.find(key);
  return value ? toNumber(*value, range) : fallback;
}

std::string axisLabel(int axis, int dimension) {
  if (axis == dimension - 1) return "z";
  return axis == 0 ? "x" : "y";
}

void checkInDomain(const Value& v, const GridConfig& grid, int axis, double x) {
  const double lo = grid.origin[axis], hi = lo + grid.extent[axis];
  const double slack = 1e-12 * grid.extent[axis];
  if (x < lo - slack || x > hi + slack)
    v.fail(axisLabel(axis, grid.dimension) + " = " + formatNumber(x) +
           " lies outside the domain [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
}

std::array<double, 3> pointIn(const Value& v, const GridConfig& grid, std::size_t count) {
  const std::vector<double> values = toNumbers(v, count);
  std::array<double, 3> point{0, 0, 0};
  for (std::size_t a = 0; a < count; ++a) {
    point[a] = values[a];
    checkInDomain(v, grid, static_cast<int>(a), values[a]);
  }
  return point;
}

// ---- soils -----------------------------------------------------------------------------------

using SoilReader = void (*)(const Map&, SoilHydraulics&);
struct SoilModelType {
  std::string_view name;
  RetentionModel model;
  Names keys;
  SoilReader read;
};

void readVanGenuchten(const Map& map, SoilHydraulics& soil) {
  soil.alpha = toNumber(map.require("alpha"));
  soil.n = toNumber(map.require("n"));
}
void readBrooksCorey(const Map& map, SoilHydraulics& soil) {
  soil.air_entry = toNumber(map.require("air_entry"));
  soil.lambda = toNumber(map.require("lambda"));
}
void readHaverkamp(const Map& map, SoilHydraulics& soil) {
  soil.alpha = toNumber(map.require("alpha"));
  soil.beta = toNumber(map.require("beta"));
  soil.a = toNumber(map.require("A"));
  soil.gamma = toNumber(map.require("gamma"));
  soil.head_scale = numberOr(map, "head_scale", 1.0);
}

// Every model's keys, then each model's own.
constexpr std::string_view kSoilKeys[] = {
    "model",      "theta_r",         "theta_s", "saturated_conductivity", "specific_storage",
    "anisotropy", "anisotropy_angle"};
constexpr std::string_view kVanGenuchtenKeys[] = {"alpha", "n"};
constexpr std::string_view kBrooksCoreyKeys[] = {"air_entry", "lambda"};
constexpr std::string_view kHaverkampKeys[] = {"alpha", "beta", "A", "gamma", "head_scale"};
constexpr SoilModelType kSoilModels[] = {
    {"van_genuchten", RetentionModel::VanGenuchten, kVanGenuchtenKeys, readVanGenuchten},
    {"brooks_corey", RetentionModel::BrooksCorey, kBrooksCoreyKeys, readBrooksCorey},
    {"haverkamp", RetentionModel::Haverkamp, kHaverkampKeys, readHaverkamp},
};

SoilHydraulics parseSoil(const Value& v, int dimension) {
  const Map map(v);
  const SoilModelType& type = toEntry(map.require("model"), kSoilModels);
  std::vector<std::string_view> keys(std::begin(kSoilKeys), std::end(kSoilKeys));
  keys.insert(keys.end(), type.keys.begin(), type.keys.end());
  map.allowOnly(keys);
  SoilHydraulics soil;
  soil.model = type.model;
  soil.theta_r = toNumber(map.require("theta_r"));
  soil.theta_s = toNumber(map.require("theta_s"));
  soil.saturated_conductivity = toNumber(map.require("saturated_conductivity"));
  soil.specific_storage = numberOr(map, "specific_storage", 0.0);
  if (const auto anisotropy = map.find("anisotropy")) {
    const std::vector<double> factors =
        toNumbers(*anisotropy, static_cast<std::size_t>(dimension), kPositive);
    for (std::size_t a = 0; a < factors.size(); ++a) soil.anisotropy[a] = factors[a];
  }
  if (const auto angle = map.find("anisotropy_angle")) {
    if (dimension != 2)
      angle->fail(
          "anisotropy_angle exists only in 2-D cases (a tensor rotated in the x-z "
          "plane); 3-D tensors are aligned with the axes");
    soil.anisotropy_angle = toNumber(*angle, Range{-180.0, 180.0, false, false});
  }
  type.read(map, soil);
  const std::string error = validationError(soil);
  if (!error.empty()) v.fail(error);
  return soil;
}

// ---- time series -----------------------------------------------------------------------------

// A CSV of (time, value) rows; '#' lines and one header line are skipped. The path is relative
// to the case file's folder.
TimeSeriesConfig readSeries(const Value& v, const std::string& case_file) {
  const std::string name = toString(v);
  std::filesystem::path path(name);
  if (path.is_relative() && case_file != "<string>")
    path = std::filesystem::path(case_file).parent_path() / path;
  std::ifstream in(path);
  if (!in) v.fail("cannot open time series '" + path.string() + "'");
  TimeSeriesConfig series;
  series.file = path.string();
  std::string line;
  int number = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    double t = 0, value = 0;
    std::string rest;
    const bool ok = static_cast<bool>(fields >> t >> value) && !(fields >> rest) &&
                    std::isfinite(t) && std::isfinite(value);
    const std::string where = "time series '" + path.string() + "' line " + std::to_string(number);
    if (!ok) {
      if (header_allowed && series.times.empty()) {
        header_allowed = false;
        continue;
      }
      v.fail(where + ": expected two numbers 'time, value'");
    }
    if (!series.times.empty() && t <= series.times.back())
      v.fail(where + ": times must be strictly ascending (" + formatNumber(t) + " follows " +
             formatNumber(series.times.back()) + ")");
    series.times.push_back(t);
    series.values.push_back(value);
  }
  if (series.times.empty()) v.fail("time series '" + path.string() + "' has no data rows");
  return series;
}

void checkFileName(const Value& v, const std::string& name) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  if (!ok) v.fail("name '" + name + "' must be non-empty and use only [A-Za-z0-9_.-]");
}

// ---- boundaries ------------------------------------------------------------------------------

struct BoundaryType {
  std::string_view name;
  Kind kind;
  Names keys;
};
constexpr std::string_view kTypeKeys[] = {"type"};
constexpr std::string_view kValueKeys[] = {"type", "value", "file", "interpolation"};
constexpr std::string_view kSeepageKeys[] = {"type", "level", "level_file", "interpolation"};
constexpr std::string_view kAtmosphericKeys[] = {"type",          "value",        "file",
                                                 "interpolation", "ponding_head", "min_head"};
constexpr BoundaryType kBoundaryTypes[] = {{"no_flow", Kind::NoFlow, kTypeKeys},
                                           {"head", Kind::Head, kValueKeys},
                                           {"total_head", Kind::TotalHead, kValueKeys},
                                           {"flux", Kind::Flux, kValueKeys},
                                           {"seepage", Kind::Seepage, kSeepageKeys},
                                           {"atmospheric", Kind::Atmospheric, kAtmosphericKeys}};
struct InterpolationName {
  std::string_view name;
  SeriesInterpolation value;
};
constexpr InterpolationName kInterpolations[] = {{"linear", SeriesInterpolation::Linear},
                                                 {"step", SeriesInterpolation::Step}};

// The series named by `file` (a key of `map`), with the map's `interpolation`; it must cover the
// whole run, [0, time.end]: values past its rows would be guesses.
TimeSeriesConfig readSeriesOf(const Map& map, const Value& file, const CaseConfig& config) {
  TimeSeriesConfig series = readSeries(file, config.source_path);
  if (const auto interpolation = map.find("interpolation"))
    series.interpolation = toEntry(*interpolation, kInterpolations).value;
  const std::string problem = seriesCoverageProblem(series, 0.0, config.time.end);
  if (!problem.empty())
    file.fail("time series '" + toString(file) + "' " + problem + " (time.end)");
  return series;
}

// A constant `value_key` or a series `file_key` (exactly one unless `optional`); `interpolation`
// only with a series.
void readValueOrSeries(const Map& map, std::string_view value_key, std::string_view file_key,
                       bool optional, const CaseConfig& config, double& value,
                       TimeSeriesConfig& series) {
  const auto constant = map.find(value_key), file = map.find(file_key);
  if (constant && file)
    file->fail("give either " + std::string(value_key) + " or " + std::string(file_key) +
               ", not both");
  if (!constant && !file && !optional)
    map.value().fail("missing required key: " + std::string(value_key) + " (or " +
                     std::string(file_key) + ")");
  if (const auto interpolation = map.find("interpolation"); interpolation && !file)
    interpolation->fail("interpolation applies to a time series (" + std::string(file_key) + ")");
  if (constant) value = toNumber(*constant);
  if (file) series = readSeriesOf(map, *file, config);
}

// `type_keys` and `extra` in one list, for Map::allowOnly.
std::vector<std::string_view> keysWith(Names type_keys, Names extra) {
  std::vector<std::string_view> keys(type_keys.begin(), type_keys.end());
  keys.insert(keys.end(), extra.begin(), extra.end());
  return keys;
}

// The condition of a map with `type` (and the keys of that type) besides the keys `extra`;
// without `type`, no flow where `type_optional` (a side that has patches), else an error.
RichardsBoundaryConfig readCondition(const Map& map, Names extra, const CaseConfig& config,
                                     bool type_optional) {
  RichardsBoundaryConfig boundary;
  if (type_optional && !map.has("type")) {
    map.allowOnly(keysWith(kTypeKeys, extra));
    return boundary;
  }
  const BoundaryType& type = toEntry(map.require("type"), kBoundaryTypes);
  map.allowOnly(keysWith(type.keys, extra));
  boundary.kind = type.kind;
  if (type.kind == Kind::Head || type.kind == Kind::TotalHead || type.kind == Kind::Flux)
    readValueOrSeries(map, "value", "file", false, config, boundary.value, boundary.series);
  else if (type.kind == Kind::Seepage)
    readValueOrSeries(map, "level", "level_file", true, config, boundary.level, boundary.series);
  if (type.kind == Kind::Atmospheric) {
    readValueOrSeries(map, "value", "file", false, config, boundary.value, boundary.series);
    boundary.ponding_head = numberOr(map, "ponding_head", boundary.ponding_head, kNonNegative);
    boundary.min_head =
        numberOr(map, "min_head", boundary.min_head, Range{-kMaxMagnitude, 0.0, false, true});
  }
  return boundary;
}

constexpr std::string_view kSides2d[] = {"x_min", "x_max", "z_min", "z_max"};
constexpr std::string_view kSides3d[] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
constexpr std::string_view kSideExtraKeys[] = {"patches"};
constexpr std::string_view kAxisNames[] = {"x", "y", "z"};
constexpr std::string_view kPatchKeys[] = {"name", "x", "y", "z"};  // for the document

std::string_view axisName(int axis, int dimension) {
  return kAxisNames[axis == dimension - 1 ? 2 : axis];
}

// The faces of side `normal` have centres (i + 1/2) dx along a tangential axis: is one in
// [lo, hi)?
bool coversAFaceCentre(const GridConfig& grid, int axis, double lo, double hi) {
  const double dx = grid.extent[axis] / grid.cells[axis];
  for (int i = 0; i < grid.cells[axis]; ++i) {
    const double centre = grid.origin[axis] + (i + 0.5) * dx;
    if (centre >= lo && centre < hi) return true;
  }
  return false;
}

// A patch's or source's name (`what`): its monitors are "<name>_inflow", ... so it must be
// unique among the sides, patches and sources.
void checkFlowName(const Value& v, const std::string& name, const RichardsConfig& richards,
                   const char* what) {
  checkFileName(v, name);
  const std::string label = std::string(what) + " name '" + name + "'";
  if (contains(kSides3d, name)) v.fail(label + " is the name of a side");
  for (const BoundaryPatchConfig& other : richards.patches)
    if (other.name == name) v.fail(label + " is used twice (a patch has it)");
  for (const RichardsSourceConfig& other : richards.sources)
    if (other.name == name) v.fail(label + " is used twice (a source has it)");
  // Its monitors must not be the solver's own (a patch 'net' and monitor net_inflow).
  for (const char* suffix : {"_inflow", "_outflow", "_inflow_volume", "_outflow_volume"})
    if (contains(namedMonitors(), name + suffix))
      v.fail(label + " would make its monitor '" + name + suffix +
             "' the monitor of that name: choose another");
}

// One patch of side `side` (grid axis `normal`): name, extent along the side's tangential axes
// (each left out: the whole side along it) and its condition.
BoundaryPatchConfig parsePatch(const Value& v, int side, int normal, const CaseConfig& config,
                               const RichardsConfig& richards) {
  const Map map(v);
  const GridConfig& grid = config.grid;
  const int dim = grid.dimension;
  const std::string side_name(kRichardsSideNames[side]);
  std::vector<std::string_view> extra{"name"};
  std::string tangential;
  for (int a = 0; a < dim; ++a)
    if (a != normal) {
      extra.push_back(axisName(a, dim));
      tangential += (tangential.empty() ? "" : " and ") + std::string(axisName(a, dim));
    }
  if (auto along_normal = map.find(axisName(normal, dim)))
    along_normal->fail("a patch of side " + side_name + " lies on it (" +
                       std::string(axisName(normal, dim)) +
                       " is the side's normal): give its extent along " + tangential + " only");
  BoundaryPatchConfig patch;
  patch.side = side;
  patch.condition = readCondition(map, extra, config, false);
  const Value name = map.require("name");
  patch.name = toString(name);
  checkFlowName(name, patch.name, richards, "patch");
  for (int a = 0; a < dim; ++a) {
    if (a == normal) continue;
    const double lo = grid.origin[a], hi = lo + grid.extent[a];
    patch.lo[a] = lo;
    patch.hi[a] = hi;
    const auto interval = map.find(axisName(a, dim));
    if (!interval) continue;
    const std::vector<double> bounds = toNumbers(*interval, 2);
    const std::string label(axisName(a, dim));
    if (bounds[1] <= bounds[0])
      interval->fail("expected [low, high] with high > low, got [" + formatNumber(bounds[0]) +
                     ", " + formatNumber(bounds[1]) + "]");
    const double slack = 1e-12 * grid.extent[a];
    if (bounds[0] < lo - slack || bounds[1] > hi + slack)
      interval->fail("[" + formatNumber(bounds[0]) + ", " + formatNumber(bounds[1]) +
                     "] lies outside side " + side_name + ", which spans " + label + " from " +
                     formatNumber(lo) + " to " + formatNumber(hi));
    if (!coversAFaceCentre(grid, a, bounds[0], bounds[1]))
      interval->fail("[" + formatNumber(bounds[0]) + ", " + formatNumber(bounds[1]) +
                     "] holds no face centre (the faces are " +
                     formatNumber(grid.extent[a] / grid.cells[a]) + " m wide along " + label +
                     "; a face belongs to the patch whose interval holds its centre)");
    patch.lo[a] = bounds[0];
    patch.hi[a] = bounds[1];
  }
  return patch;
}

// Patches of one side may touch but not overlap: the first pair that does is an error at the
// later one, naming both.
void checkOverlaps(const std::vector<Value>& items, const std::vector<BoundaryPatchConfig>& patches,
                   int normal, int dim) {
  for (std::size_t i = 1; i < patches.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      std::string where;
      bool overlap = true;
      for (int a = 0; a < dim && overlap; ++a) {
        if (a == normal) continue;
        const double lo = std::max(patches[i].lo[a], patches[j].lo[a]);
        const double hi = std::min(patches[i].hi[a], patches[j].hi[a]);
        overlap = lo < hi;
        where += std::string(where.empty() ? "" : ", ") + std::string(axisName(a, dim)) + " in [" +
                 formatNumber(lo) + ", " + formatNumber(hi) + "]";
      }
      if (overlap)
        items[i].fail("patch '" + patches[i].name + "' overlaps " + items[j].path + " ('" +
                      patches[j].name + "', line " + std::to_string(items[j].line) + ") over " +
                      where + ": patches of a side must not overlap");
    }
}

RichardsBoundaryConfig parseSide(const Value& v, int side, int normal, const CaseConfig& config,
                                 RichardsConfig& richards) {
  if (v.node.IsScalar()) {  // shorthand: "no_flow", "seepage"
    const BoundaryType& type = toEntry(v, kBoundaryTypes);
    if (type.kind != Kind::NoFlow && type.kind != Kind::Seepage)
      v.fail("boundary type '" + std::string(type.name) + "' needs a map with its value");
    RichardsBoundaryConfig boundary;
    boundary.kind = type.kind;
    return boundary;
  }
  const Map map(v);
  const auto patches = map.find("patches");
  RichardsBoundaryConfig boundary = readCondition(map, kSideExtraKeys, config, patches.has_value());
  if (!patches) return boundary;
  std::vector<Value> items = toList(*patches);
  std::vector<BoundaryPatchConfig> parsed;
  for (const Value& item : items) {
    parsed.push_back(parsePatch(item, side, normal, config, richards));
    richards.patches.push_back(parsed.back());
  }
  checkOverlaps(items, parsed, normal, config.grid.dimension);
  return boundary;
}

void parseBoundaries(const Value& v, const CaseConfig& config, RichardsConfig& richards) {
  const Map map(v);
  const int dim = config.grid.dimension;
  map.allowOnly(dim == 2 ? Names(kSides2d) : Names(kSides3d), "side");
  for (int axis = 0; axis < dim; ++axis)
    for (bool high : {false, true}) {
      const int side = sideOf(axis, high, dim);
      if (auto value = map.find(kRichardsSideNames[side]))
        richards.boundaries[static_cast<std::size_t>(side)] =
            parseSide(*value, side, axis, config, richards);
    }
}

// ---- sources and sinks ---------------------------------------------------------------------

constexpr std::string_view kCylinderKeys[] = {"type", "centre", "radius", "z"};

// A vertical cylinder (3-D only): centre [x, y], radius, z [bottom, top]; inside the domain.
SourceRegionConfig parseCylinder(const Map& map, const GridConfig& grid) {
  map.allowOnly(kCylinderKeys);
  const Value type = map.require("type");
  if (grid.dimension != 3)
    type.fail(
        "cylinder regions exist only in 3-D cases (in 2-D a disk is the section of a "
        "horizontal pipe; a box of the well's width is a vertical well)");
  SourceRegionConfig region;
  region.cylinder = true;
  const Value centre = map.require("centre");
  const std::vector<double> xy = toNumbers(centre, 2);
  region.axis = {xy[0], xy[1]};
  region.radius = toNumber(map.require("radius"), kPositive);
  const Value z = map.require("z");
  const std::vector<double> extent = toNumbers(z, 2);
  if (extent[1] <= extent[0]) z.fail("expected [bottom, top] with top > bottom");
  region.bottom = extent[0];
  region.top = extent[1];
  for (int a = 0; a < 2; ++a) {
    const double lo = grid.origin[a], hi = lo + grid.extent[a];
    const double slack = 1e-12 * grid.extent[a];
    const double c = region.axis[static_cast<std::size_t>(a)];
    if (c - region.radius < lo - slack || c + region.radius > hi + slack)
      map.value().fail("cylinder lies " +
                       std::string(c + region.radius < lo || c - region.radius > hi
                                       ? "outside the domain"
                                       : "partly outside the domain") +
                       ": " + std::string(a == 0 ? "x" : "y") + " in [" +
                       formatNumber(c - region.radius) + ", " + formatNumber(c + region.radius) +
                       "], domain [" + formatNumber(lo) + ", " + formatNumber(hi) + "]");
  }
  for (double value : extent) checkInDomain(z, grid, 2, value);
  return region;
}

// The cells (of the uniform grid) whose centres lie in the region.
long long cellsIn(const SourceRegionConfig& region, const GridConfig& grid) {
  const int dim = grid.dimension;
  std::array<double, 3> dx{1, 1, 1};
  for (int a = 0; a < dim; ++a) dx[a] = grid.extent[a] / grid.cells[a];
  long long count = 0;
  const int nk = dim == 3 ? grid.cells[2] : 1;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < grid.cells[1]; ++j)
      for (int i = 0; i < grid.cells[0]; ++i) {
        const std::array<int, 3> index{i, j, k};
        Vec3 centre{0, 0, 0};
        for (int a = 0; a < dim; ++a) centre[a] = grid.origin[a] + (index[a] + 0.5) * dx[a];
        count += region.contains(centre, dim) ? 1 : 0;
      }
  return count;
}

SourceRegionConfig parseSourceRegion(const Value& v, const GridConfig& grid) {
  const Map map(v);
  SourceRegionConfig region;
  if (toString(map.require("type")) == "cylinder")
    region = parseCylinder(map, grid);
  else
    region.shape = parseRegionShape(v, grid, {});
  if (cellsIn(region, grid) == 0)
    v.fail(
        "the region holds no cell centre (a cell belongs to a source when its centre lies in "
        "the region; the cells are " +
        formatNumber(grid.extent[0] / grid.cells[0]) + " m wide along x): enlarge it");
  return region;
}

using SourceKind = RichardsSourceConfig::Kind;
struct SourceType {
  std::string_view name;
  SourceKind kind;
  Names keys;
};
constexpr std::string_view kWellKeys[] = {"name", "type", "region",
                                          "rate", "file", "interpolation"};
constexpr std::string_view kDrainKeys[] = {"name", "type", "region", "conductance", "head"};
constexpr SourceType kSourceTypes[] = {{"well", SourceKind::Well, kWellKeys},
                                       {"drain", SourceKind::Drain, kDrainKeys}};
constexpr std::string_view kSourceKeys[] = {"name", "type",          "region",      "rate",
                                            "file", "interpolation", "conductance", "head"};

RichardsSourceConfig parseSource(const Value& v, const CaseConfig& config,
                                 const RichardsConfig& richards) {
  const Map map(v);
  const SourceType& type = toEntry(map.require("type"), kSourceTypes);
  map.allowOnly(type.keys);
  RichardsSourceConfig source;
  source.kind = type.kind;
  const Value name = map.require("name");
  source.name = toString(name);
  checkFlowName(name, source.name, richards, "source");
  source.region = parseSourceRegion(map.require("region"), config.grid);
  if (type.kind == SourceKind::Well) {
    readValueOrSeries(map, "rate", "file", false, config, source.rate, source.series);
  } else {
    source.conductance = toNumber(map.require("conductance"), kPositive);
    source.head = numberOr(map, "head", 0.0, kNonNegative);
  }
  return source;
}

// ---- the rest ------------------------------------------------------------------------------

std::string soilName(const Value& v, const RichardsConfig& richards) {
  std::string name = toString(v);
  if (richards.soils.count(name)) return name;
  std::vector<std::string_view> defined;
  for (const auto& [defined_name, soil] : richards.soils) defined.push_back(defined_name);
  v.fail("soil '" + name + "' is not defined" + allowedSuffix(defined));
}

constexpr std::string_view kRegionKeys[] = {"soil", "min", "max"};

SoilRegionConfig parseSoilRegion(const Value& v, const CaseConfig& config,
                                 const RichardsConfig& richards) {
  const Map map(v);
  map.allowOnly(kRegionKeys);
  SoilRegionConfig region;
  region.soil = soilName(map.require("soil"), richards);
  const auto n = static_cast<std::size_t>(config.grid.dimension);
  region.min = pointIn(map.require("min"), config.grid, n);
  const Value max = map.require("max");
  region.max = pointIn(max, config.grid, n);
  for (std::size_t a = 0; a < n; ++a)
    if (region.max[a] <= region.min[a])
      max.fail("max must be greater than min along " +
               axisLabel(static_cast<int>(a), config.grid.dimension));
  return region;
}

constexpr std::string_view kInitialKeys[] = {"head", "total_head"};

void parseInitial(const Value& v, RichardsConfig& richards) {
  const Map map(v);
  map.allowOnly(kInitialKeys);
  const auto head = map.find("head"), total = map.find("total_head");
  if (head && total) total->fail("give either head or total_head, not both");
  if (!head && !total) v.fail("missing required key: head (or total_head)");
  richards.initial_total_head = total.has_value();
  richards.initial_value = toNumber(head ? *head : *total);
}

constexpr std::string_view kFixedPointKeys[] = {"at", "head", "total_head"};

FixedPointConfig parseFixedPoint(const Value& v, const GridConfig& grid) {
  const Map map(v);
  map.allowOnly(kFixedPointKeys);
  FixedPointConfig point;
  point.at = pointIn(map.require("at"), grid, static_cast<std::size_t>(grid.dimension));
  const auto head = map.find("head"), total = map.find("total_head");
  if (head && total) total->fail("give either head or total_head, not both");
  if (!head && !total) v.fail("missing required key: head (or total_head)");
  point.total_head = total.has_value();
  point.value = toNumber(head ? *head : *total);
  return point;
}

constexpr std::string_view kProfileKeys2d[] = {"name", "x"};
constexpr std::string_view kProfileKeys3d[] = {"name", "x", "y"};

ProfileLineConfig parseProfile(const Value& v, const GridConfig& grid) {
  const Map map(v);
  map.allowOnly(grid.dimension == 2 ? Names(kProfileKeys2d) : Names(kProfileKeys3d));
  ProfileLineConfig profile;
  const Value name = map.require("name");
  profile.name = toString(name);
  checkFileName(name, profile.name);
  for (int a = 0; a + 1 < grid.dimension; ++a) {
    const Value coordinate = map.require(a == 0 ? "x" : "y");
    profile.at[static_cast<std::size_t>(a)] = toNumber(coordinate);
    checkInDomain(coordinate, grid, a, profile.at[static_cast<std::size_t>(a)]);
  }
  return profile;
}

bool trueOrFalse(const Value& value) {
  const std::string text = toString(value);
  if (text != "true" && text != "false") value.fail("expected true or false, got '" + text + "'");
  return text == "true";
}

constexpr std::string_view kNumericsKeys[] = {
    "form",           "switch_threshold",   "iteration",      "face_conductivity",
    "head_tolerance", "residual_tolerance", "max_iterations", "min_dt",
    "dt_increase",    "dt_decrease",        "iterations_low", "iterations_high",
    "predictor"};
constexpr Range kAboveOne{1.0, kMaxMagnitude, true, false};
constexpr Range kOpenUnit{0.0, 1.0, true, true};

RichardsNumericsConfig parseNumerics(const Value& v) {
  const Map map(v);
  map.allowOnly(kNumericsKeys);
  RichardsNumericsConfig n;
  if (auto form = map.find("form")) n.form = toEntry(*form, kRichardsFormNames).value;
  if (auto it = map.find("iteration")) n.iteration = toEntry(*it, kRichardsIterationNames).value;
  if (auto fc = map.find("face_conductivity"))
    n.face_conductivity = toEntry(*fc, kFaceConductivityNames).value;
  n.switch_threshold = numberOr(map, "switch_threshold", n.switch_threshold, kPositive);
  n.head_tolerance = numberOr(map, "head_tolerance", n.head_tolerance, kPositive);
  n.residual_tolerance = numberOr(map, "residual_tolerance", n.residual_tolerance, kPositive);
  if (auto max_it = map.find("max_iterations")) n.max_iterations = toInt(*max_it, 1, 1000);
  n.min_dt = numberOr(map, "min_dt", n.min_dt, kPositive);
  n.dt_increase = numberOr(map, "dt_increase", n.dt_increase, kAboveOne);
  n.dt_decrease = numberOr(map, "dt_decrease", n.dt_decrease, kOpenUnit);
  // Left out, a threshold follows the iteration (Newton 5 / 10, Picard 8 / 16).
  const bool picard = n.iteration == RichardsIteration::Picard;
  const auto low = map.find("iterations_low"), high = map.find("iterations_high");
  if (low) n.iterations_low = toInt(*low, 1, 1000);
  if (high) n.iterations_high = toInt(*high, 1, 1000);
  const int low_value = n.iterations_low > 0 ? n.iterations_low : (picard ? 8 : 5);
  const int high_value = n.iterations_high > 0 ? n.iterations_high : (picard ? 16 : 10);
  if (high_value <= low_value) {
    const std::string message = "iterations_high (" + std::to_string(high_value) +
                                ") must be greater than iterations_low (" +
                                std::to_string(low_value) + ")";
    high ? high->fail(message) : low->fail(message);
  }
  if (auto predictor = map.find("predictor")) n.predictor = trueOrFalse(*predictor);
  return n;
}

constexpr std::string_view kRichardsKeys[] = {
    "soils",   "soil",         "soil_regions", "initial",          "boundaries",
    "sources", "fixed_points", "profiles",     "phreatic_surface", "numerics"};

RichardsConfig parseRichards(const Value& v, const CaseConfig& config) {
  const Map map(v);
  map.allowOnly(kRichardsKeys);
  RichardsConfig richards;
  const Value soils = map.require("soils");
  const Map soil_map(soils);
  for (const auto& [name, entry] : soil_map.entries())
    richards.soils.emplace(name, parseSoil(entry, config.grid.dimension));
  if (richards.soils.empty()) soils.fail("at least one soil is required");
  if (auto soil = map.find("soil")) {
    richards.soil = soilName(*soil, richards);
  } else if (richards.soils.size() == 1) {
    richards.soil = richards.soils.begin()->first;
  } else {
    v.fail("missing required key: soil (the background soil; several soils are defined)");
  }
  if (auto regions = map.find("soil_regions"))
    for (const Value& item : toList(*regions))
      richards.soil_regions.push_back(parseSoilRegion(item, config, richards));
  parseInitial(map.require("initial"), richards);
  parseBoundaries(sectionOf(map, "boundaries"), config, richards);
  if (auto sources = map.find("sources"))
    for (const Value& item : toList(*sources))
      richards.sources.push_back(parseSource(item, config, richards));
  if (auto points = map.find("fixed_points"))
    for (const Value& item : toList(*points))
      richards.fixed_points.push_back(parseFixedPoint(item, config.grid));
  if (auto profiles = map.find("profiles"))
    for (const Value& item : toList(*profiles)) {
      richards.profiles.push_back(parseProfile(item, config.grid));
      for (std::size_t i = 0; i + 1 < richards.profiles.size(); ++i)
        if (richards.profiles[i].name == richards.profiles.back().name)
          item.fail("profile name '" + richards.profiles.back().name + "' is used twice");
    }
  if (auto phreatic = map.find("phreatic_surface"))
    richards.phreatic_surface = trueOrFalse(*phreatic);
  richards.numerics = parseNumerics(sectionOf(map, "numerics"));
  return richards;
}

// The boundaries whose flows the monitors may name: this dimension's sides (and the patches).
std::vector<std::string_view> boundaryNames(const CaseConfig& config) {
  const Names sides = config.grid.dimension == 2 ? Names(kSides2d) : Names(kSides3d);
  std::vector<std::string_view> names(sides.begin(), sides.end());
  for (const BoundaryPatchConfig& patch : config.richards.patches) names.push_back(patch.name);
  for (const RichardsSourceConfig& source : config.richards.sources) names.push_back(source.name);
  return names;
}

// output.fields / output.monitors: Richards names only with the Richards solver, and the
// Richards defaults where the case lists none. Called after the richards section is read (the
// monitors may name its patches).
void checkOutputNames(const Map& top, CaseConfig& config, bool richards) {
  std::optional<Map> output;
  if (auto value = top.find("output")) output.emplace(*value);
  const auto fields = output ? output->find("fields") : std::nullopt;
  const auto monitors = output ? output->find("monitors") : std::nullopt;
  if (richards && !fields) config.output.fields = {"h", "theta", "saturation"};
  if (richards && !monitors)
    config.output.monitors = {"mass_balance", "water_volume", "net_inflow", "nonlinear_iterations"};
  // A boundary's flow ("x_min_inflow", "toe_drain_outflow_volume"): Richards only, and the
  // boundary must be one of the case's sides or patches.
  const auto checkFlowMonitor = [&](const Value& item, const std::string& name,
                                    const BoundaryFlowMonitor& flow) {
    if (!richards) item.fail("monitor '" + name + "' needs solver type 'richards'");
    const std::vector<std::string_view> boundaries = boundaryNames(config);
    if (!contains(boundaries, flow.boundary))
      item.fail("monitor '" + name + "': '" + flow.boundary + "' is no boundary of this case" +
                allowedSuffix(boundaries));
  };
  const auto check = [&](const std::optional<Value>& list, const std::vector<std::string>& names,
                         Names richards_names, const char* what, bool monitor_list) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const auto flow = monitor_list && !contains(namedMonitors(), names[i])
                            ? boundaryFlowMonitor(names[i])
                            : std::nullopt;
      if (flow) {
        checkFlowMonitor(list->element(i), names[i], *flow);
        continue;
      }
      const bool richards_name = contains(richards_names, names[i]);
      // linear_iterations is shared with the flow solvers.
      if (richards_name == richards || names[i] == "linear_iterations") continue;
      list->element(i).fail(
          std::string(what) + " '" + names[i] +
          (richards ? "' is not produced by solver 'richards'" : "' needs solver type 'richards'") +
          (richards ? allowedSuffix(richards_names) : std::string()));
    }
  };
  if (fields) check(fields, config.output.fields, kRichardsFields, "field", false);
  if (monitors) check(monitors, config.output.monitors, kRichardsMonitors, "monitor", true);
}

}  // namespace

void parseRichardsSection(const Map& top, CaseConfig& config) {
  const bool richards = acceptsSection(config.solver.type, "richards");
  if (!richards) {
    checkOutputNames(top, config, richards);
    if (auto section = top.find("richards"))
      section->fail("the richards section needs solver type 'richards' (solver.type is '" +
                    toString(config.solver.type) + "')");
    return;
  }
  for (const auto& [key, replacement] : kReplacedSections)
    if (auto section = top.find(key))
      section->fail("not used by solver 'richards': use " + std::string(replacement));
  config.richards = parseRichards(top.require("richards"), config);
  checkOutputNames(top, config, richards);
}

std::vector<std::string_view> richardsKeys() {
  std::vector<std::string_view> keys(std::begin(kRichardsKeys), std::end(kRichardsKeys));
  keys.insert(keys.end(), std::begin(kNumericsKeys), std::end(kNumericsKeys));
  keys.insert(keys.end(), std::begin(kSideExtraKeys), std::end(kSideExtraKeys));
  keys.insert(keys.end(), std::begin(kPatchKeys), std::end(kPatchKeys));
  keys.insert(keys.end(), std::begin(kSourceKeys), std::end(kSourceKeys));
  return keys;
}

}  // namespace case_detail
}  // namespace granflow

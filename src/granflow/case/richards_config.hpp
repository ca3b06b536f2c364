#pragma once
// The `richards:` section of a case (solver type richards; docs/case-format.md, "Richards
// solver"). Validated completely by parseRichardsSection (richards_parser.hpp).

#include <array>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "granflow/case/settings.hpp"
#include "granflow/case/time_series.hpp"
#include "granflow/core/geometry.hpp"
#include "granflow/physics/soil_water_retention.hpp"

namespace granflow {

// One side of the box, or a patch of one. Values are heads in m (total head h + z for TotalHead
// and the seepage level) or, for Flux, a Darcy flux in m/s, positive into the domain; each a
// constant or a time series.
struct RichardsBoundaryConfig {
  enum class Kind { NoFlow, Head, TotalHead, Flux, Seepage, Atmospheric };
  Kind kind = Kind::NoFlow;
  double value = 0.0;
  TimeSeriesConfig series;  // replaces `value` when not empty
  // Seepage: faces below this total head are held at h = level − z (tail water or reservoir);
  // the faces above are the dynamic seepage face. −inf: no water outside.
  double level = -std::numeric_limits<double>::infinity();
  // Atmospheric (physics/atmospheric_boundary.hpp): `value` / `series` is the potential flux
  // (rain > 0, evaporation < 0, m/s); the surface ponds at h = ponding_head and dries to
  // h = min_head at most.
  double ponding_head = 0.0, min_head = -100.0;
  double valueAt(double t) const { return series.empty() ? value : series.at(t); }
  // The mean over [t0, t1] (a flux over a substep: the water it lets in is exact).
  double meanOver(double t0, double t1) const {
    return series.empty() ? value : series.meanOver(t0, t1);
  }
};

// The sides by index (as CaseConfig::boundaries), as the case and the monitors name them.
inline constexpr std::string_view kRichardsSideNames[6] = {"x_min", "x_max", "y_min",
                                                           "y_max", "z_min", "z_max"};

// A monitor of the water through one boundary (a side or a patch), named
// "<boundary>_inflow" / "<boundary>_outflow" (rates, m³/s; m²/s per unit width in 2-D) or
// "<boundary>_inflow_volume" / "<boundary>_outflow_volume" (cumulative, m³; m² in 2-D).
struct BoundaryFlowMonitor {
  std::string boundary;
  bool outflow = false;     // else inflow
  bool cumulative = false;  // volume since the start, else the current rate
};
// The monitor a name asks for; nullopt if it is not of that form (the boundary is not checked).
std::optional<BoundaryFlowMonitor> boundaryFlowMonitor(std::string_view name);

// A part of one side with its own condition (richards.boundaries.<side>.patches): the faces of
// the side whose centres lie in [lo, hi) along each grid axis tangential to it (the normal axis
// is not bounded). Patches of a side do not overlap; the faces outside every patch keep the
// side's condition.
struct BoundaryPatchConfig {
  std::string name;
  int side = 0;  // index as CaseConfig::boundaries
  std::array<double, 3> lo{-std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  std::array<double, 3> hi{std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity()};
  RichardsBoundaryConfig condition;
  // Whether a face centre (grid coordinates) lies on the patch; `normal` is the side's axis.
  bool covers(const std::array<double, 3>& centre, int normal, int dimension) const {
    for (int a = 0; a < dimension; ++a)
      if (a != normal && !(centre[a] >= lo[a] && centre[a] < hi[a])) return false;
    return true;
  }
};

// Where a source lies (richards.sources[].region): a region shape of the case (box, disk; a
// sphere in 3-D; polygon, height) or, in 3-D, a vertical cylinder (a well screen). A cell
// belongs to it when its centre does.
struct SourceRegionConfig {
  bool cylinder = false;
  RegionConfig shape;                // not a cylinder
  std::array<double, 2> axis{0, 0};  // cylinder: (x, y) of its axis
  double radius = 0.0;               // cylinder
  double bottom = 0.0, top = 0.0;    // cylinder: z extent
  // Whether point p (by grid axis) lies in the region (richards_parser.cpp).
  bool contains(const Vec3& p, int dimension) const;
};

// A source or sink inside the domain (physics/groundwater_sources.hpp): a well with a prescribed
// rate over its region (m³/s in 3-D, m²/s per metre of width in 2-D; > 0 injects, < 0 pumps; a
// constant or a series, taken as its mean over each substep), or a drain taking
// conductance (h − head)⁺ from its cells (conductance m²/s in 3-D, m/s in 2-D).
struct RichardsSourceConfig {
  enum class Kind { Well, Drain };
  std::string name;
  Kind kind = Kind::Well;
  SourceRegionConfig region;
  double rate = 0.0;
  TimeSeriesConfig series;  // replaces `rate` when not empty
  double conductance = 0.0, head = 0.0;
  double meanRate(double t0, double t1) const {
    return series.empty() ? rate : series.meanOver(t0, t1);
  }
};

struct SoilRegionConfig {
  std::string soil;
  std::array<double, 3> min{0, 0, 0}, max{0, 0, 0};
};

// The cell containing `at` is held at the head (or total head) `value`.
struct FixedPointConfig {
  std::array<double, 3> at{0, 0, 0};
  double value = 0.0;
  bool total_head = false;
};

// Profile along the vertical line through (x) in 2-D or (x, y) in 3-D.
struct ProfileLineConfig {
  std::string name;
  std::array<double, 2> at{0, 0};
};

struct RichardsNumericsConfig {
  RichardsForm form = RichardsForm::Mixed;  // mixed (5.9) | pressure_head (5.7) | switching (Hao)
  double switch_threshold = 0.03;           // h0 of the switching rule, m
  RichardsIteration iteration = RichardsIteration::Newton;  // newton | picard (Celia et al. 1990)
  FaceConductivity face_conductivity =
      FaceConductivity::Arithmetic;   // arithmetic | harmonic | upstream
  double head_tolerance = 1e-7;       // max |δh| of the last iteration, m
  double residual_tolerance = 1e-10;  // max |residual| Δt / V (water content), -
  int max_iterations = 25;
  double min_dt = 1e-6;  // s; a step that fails below it stops the run
  double dt_increase = 1.25, dt_decrease = 0.7;
  // Grow Δt at or below iterations_low iterations, shrink at or above iterations_high; 0: by
  // iteration (Newton 5 and 10, Picard 8 and 16: Picard converges linearly).
  int iterations_low = 0, iterations_high = 0;
  bool predictor = true;  // start each substep from h extrapolated in time (else from h^n)
};

struct RichardsConfig {
  std::map<std::string, SoilHydraulics> soils;
  std::string soil;                            // the background soil
  std::vector<SoilRegionConfig> soil_regions;  // later regions win
  bool initial_total_head = false;             // initial: head or total_head
  double initial_value = 0.0;
  std::array<RichardsBoundaryConfig, 6> boundaries;  // indexed like CaseConfig::boundaries
  std::vector<BoundaryPatchConfig> patches;          // of every side, in file order
  std::vector<RichardsSourceConfig> sources;         // wells and drains, in file order
  std::vector<FixedPointConfig> fixed_points;
  std::vector<ProfileLineConfig> profiles;
  bool phreatic_surface = true;  // write the h = 0 polyline at output.profile_times
  RichardsNumericsConfig numerics;
};

}  // namespace granflow

// The output section of a case (docs/case-format.md, "output"): fields, monitors, profiles and
// checkpoints.

#include <algorithm>
#include <climits>
#include <string>
#include <vector>

#include "granflow/case/richards_config.hpp"
#include "granflow/case/section_parsers.hpp"

namespace granflow::case_detail {

namespace {

// ---------------------------------------------------------------------------------------------
// output

constexpr std::string_view kFieldNames[] = {
    "gamma", "velocity", "pressure", "density", "viscosity",
    // a non-Newtonian heavy phase (two_phase): ‖D‖, I (4.20), F (4.22)
    "strain_rate", "inertial_number", "yield_function",
    // porous media (two_phase)
    "porosity", "permeability", "porous_mask",
    // coupled_mixture: the pore water and the grains' effective pressure
    "water_gamma", "pore_pressure", "effective_pressure", "mixture_porosity",
    "mixture_permeability", "water_velocity", "excess_pore_pressure",
    // coupled_mixture with mixture.dilatancy: φ and tan ψ (physics/dilatancy.hpp)
    "solid_fraction", "dilatancy_tangent",
    // solver richards (richards_parser.cpp checks which solver may list which)
    "h", "total_head", "theta", "saturation", "conductivity", "darcy_flux"};
constexpr std::string_view kMonitorNames[] = {
    "volume", "kinetic_energy", "front", "gamma_min", "gamma_max", "residual_height",
    "linear_iterations", "light_volume",
    // coupled_mixture (solvers/coupled_mixture.hpp)
    "pore_water_volume", "grain_volume", "water_boundary_inflow", "water_clipped_volume",
    "water_linear_iterations", "upstream_volume", "downstream_volume", "gate_discharge",
    "water_gate_discharge", "mixture_max_speed", "dilatancy_grain_change",
    // two_phase solver diagnostics, gate, porous media
    "pressure_iterations", "viscous_diffusion_number", "pressure_clipped_cells", "gate_lip",
    "held_volume", "boundary_inflow", "clipped_volume", "face_density_mismatch",
    // solver richards (richards_parser.cpp checks which solver may list which)
    "mass_balance", "mass_balance_step", "mass_balance_error", "water_volume", "net_inflow",
    "seepage_outflow", "exit_point", "exit_height", "nonlinear_iterations", "substeps",
    "rejected_steps", "mixed_form_cells", "storage_change", "source_volume", "balance_residual",
    "ponded_faces", "runoff"};

// Names from `allowed`, or any accepted by `pattern` (checked later by the section that knows
// its parts).
std::vector<std::string> toNameList(const Value& v, Names allowed,
                                    bool (*pattern)(std::string_view) = nullptr) {
  std::vector<std::string> names;
  for (const Value& item : toList(v)) {
    std::string name =
        pattern && pattern(toString(item)) ? toString(item) : toChoice(item, allowed);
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

}  // namespace

Names namedMonitors() {
  return kMonitorNames;
}

OutputConfig parseOutput(const Value& v, double end_time) {
  const Map map(v);
  map.allowOnly(kOutputKeys);
  OutputConfig output;
  if (auto fields = map.find("fields")) output.fields = toNameList(*fields, kFieldNames);
  // The Richards solver's flows through each boundary: richards_parser.cpp checks the boundary.
  const auto boundary_flow = [](std::string_view name) {
    return boundaryFlowMonitor(name).has_value();
  };
  if (auto monitors = map.find("monitors"))
    output.monitors = toNameList(*monitors, kMonitorNames, boundary_flow);
  output.field_interval = optionalNumber(map, "field_interval", 0.0, kNonNegative);
  output.monitor_interval = optionalNumber(map, "monitor_interval", 0.0, kNonNegative);
  output.checkpoint_interval = optionalNumber(map, "checkpoint_interval", 0.0, kNonNegative);
  if (auto times = map.find("profile_times"))
    output.profile_times = toProfileTimes(*times, end_time);
  if (auto keep = map.find("checkpoint_keep")) output.checkpoint_keep = toInt(*keep, 1, INT_MAX);
  return output;
}

}  // namespace granflow::case_detail

// Verification of the two-phase solver through the library (run under mpirun on 1 and 2 ranks):
//   - hydrostatic water under air (1000:1), 2-D and 3-D, open top: after 1 s max |u| <= 1e-8 m/s
//     and the bed pressure within 1e-6 relative of ρ_w g h_w + ρ_a g h_a (issue 3);
//   - a closed box of water under air stays at rest too (pure-Neumann pressure, null space);
//   - the same with a 1e5 Pa s heavy phase (the implicit viscous path);
//   - a small 3-D dam break conserves the heavy-phase volume to round-off, 0 <= gamma <= 1;
//   - a granular column (constant friction) collapses without losing volume;
//   - dry grains are confined by p − p_air: the same collapse under a taller air column gives
//     the same front;
//   - a gate of blocked faces holds a water column: no flux through it after 0.2 s;
//   - the case file's gate (issue 4): a closed gate holds a granular column at rest, the lip
//     follows eq 4.21, the upstream face drags the grains upward (no faster than the lip),
//     grains pass once it opens, and the volume is conserved;
//   - a 3-D granular channel behind a rising gate, free-slip side walls, gives the 2-D run to
//     round-off;
//   - Coulomb slip: a frictional layer on a 20° slope slides as a block with the acceleration
//     g (sin θ − μ_bed cos θ) (within 1 %) when μ_bed < tan θ, and stays put when μ_bed > tan θ.
// One check per run (support/check_harness.hpp); the names are in main().

#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "granflow/case/case_parser.hpp"
#include "granflow/core/diagnostics.hpp"
#include "granflow/physics/rheology.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/solvers/two_phase/two_phase_solver.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/scratch_run.hpp"

using namespace granflow;

namespace {

using test_support::expect;
using test_support::runToEnd;
using test_support::scratchRun;

std::string tankCase(int dimension, const std::string& top, double end,
                     double heavy_viscosity = 1.0e-3) {
  const bool three = dimension == 3;
  std::string text = "name: tank\ngrid:\n  dimension: " + std::to_string(dimension) + "\n";
  text += three ? "  extent: [0.2, 0.1, 0.5]\n  cells: [10, 5, 25]\n"
                : "  extent: [0.2, 0.5]\n  cells: [20, 50]\n";
  text += "time: {end: " + std::to_string(end) + ", cfl: 0.5, max_dt: 0.01}\n";
  char materials[160];
  std::snprintf(materials, sizeof materials,
                "materials:\n  water: {density: 1000, viscosity: %.17g}\n"
                "  air: {density: 1.0, viscosity: 1.8e-5}\n",
                heavy_viscosity);
  text += materials;
  text +=
      three ? "initial: {regions: [{type: box, material: water, min: [0, 0, 0], "
              "max: [0.2, 0.1, 0.3]}]}\n"
            : "initial: {regions: [{type: box, material: water, min: [0, 0], max: [0.2, 0.3]}]}\n";
  text += "boundaries: {z_max: " + top + "}\noutput: {fields: [gamma], monitors: [volume]}\n";
  text += "solver: {type: two_phase}\n";
  return text;
}

// The relative change of the heavy-phase volume of gamma since construction.
struct VolumeChange {
  const Field& gamma;
  double initial = heavyVolume(gamma);
  double operator()() const { return std::abs(heavyVolume(gamma) - initial) / initial; }
};

// Pressure extrapolated to the bed from the two lowest cells of column (0, 0).
double bedPressure(Simulation& sim) {
  const Field& p = sim.fields().get("pressure");
  const int vertical = sim.grid().verticalAxis();
  auto v = p.readOwned();
  double local = 0.0;
  forEach(p.owned(), [&](int i, int j, int k) {
    const std::array<int, 3> index{i, j, k};
    bool column = true;
    for (int a = 0; a < sim.grid().dimension(); ++a)
      if (a != vertical && index[a] != 0) column = false;
    if (!column) return;
    if (index[vertical] == 0) local += 1.5 * v(i, j, k);
    if (index[vertical] == 1) local -= 0.5 * v(i, j, k);
  });
  return sim.grid().sum(local);
}

void hydrostatic(int dimension, const std::string& top, double heavy_viscosity = 1.0e-3) {
  const RunOptions options = scratchRun("hydro_" + std::to_string(dimension) + top);
  Simulation sim(PETSC_COMM_WORLD,
                 parseCase(tankCase(dimension, top, 1.0, heavy_viscosity), "tank.yaml"), options);
  runToEnd(sim);
  std::string label = std::to_string(dimension) + "-D hydrostatic, top " + top;
  if (heavy_viscosity > 1.0) {
    // 1e5 Pa s next to air's 1.8e-5: the implicit viscous solve must be the one taken.
    label += ", heavy phase 1e5 Pa s";
    const double diffusion = sim.solver().monitor("viscous_diffusion_number").value_or(0.0);
    char line[160];
    std::snprintf(line, sizeof line, "%s: diffusion number %.3g (> 0.1: implicit)", label.c_str(),
                  diffusion);
    expect(diffusion > 0.1, line);
  }
  const double speed = maxFaceSpeed(sim.fields());
  char text[200];
  std::snprintf(text, sizeof text, "%s: max |u| after %.2f s = %.2e m/s (<= 1e-8)", label.c_str(),
                sim.time(), speed);
  expect(speed <= 1e-8, text);
  if (top == "open") {
    const double expected = 1000.0 * 9.81 * 0.3 + 1.0 * 9.81 * 0.2;
    const double p_bed = bedPressure(sim);
    std::snprintf(text, sizeof text, "%s: bed pressure %.10g Pa vs %.10g (relative %.1e <= 1e-6)",
                  label.c_str(), p_bed, expected, std::abs(p_bed - expected) / expected);
    expect(std::abs(p_bed - expected) <= 1e-6 * expected, text);
  }
}

// Still air in a 2-D tank 0.4 × 0.5 m (1 cm cells) open on top AND at x_max: the atmosphere
// beyond the open side is hydrostatic in the light phase (projection.hpp AtmosphericPressure),
// so nothing may move (with p = 0 on the whole side the air ran through it at ~3 m/s).
void stillAirOpenSide() {
  const RunOptions options = scratchRun("open_side");
  const std::string text =
      "name: open_side\ngrid: {extent: [0.4, 0.5], cells: [40, 50]}\n"
      "time: {end: 1.0, cfl: 0.5, max_dt: 0.01}\n"
      "materials: {water: {density: 1000, viscosity: 1.0e-3}, air: {density: 1.0, viscosity: "
      "1.8e-5}}\n"
      "physics: {heavy_material: water}\n"
      "boundaries: {x_max: open, z_max: open}\n"
      "output: {fields: [gamma], monitors: [volume]}\nsolver: {type: two_phase}\n";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "open_side.yaml"), options);
  runToEnd(sim);
  const double speed = maxFaceSpeed(sim.fields());
  char line[200];
  std::snprintf(line, sizeof line,
                "still air, open top and open side: max |u| after %.2f s = %.2e m/s (<= 1e-8)",
                sim.time(), speed);
  expect(speed <= 1e-8, line);
}

// A water column held by a full-height gate (blocked x-faces at x = 0.1) in a tank open on top.
// A small 3-D dam break: the heavy-phase volume is conserved to round-off and 0 <= gamma <= 1.
void damBreak3d() {
  const RunOptions options = scratchRun("dam3d");
  const std::string text =
      "name: dam3d\ngrid: {dimension: 3, extent: [0.4, 0.1, 0.2], cells: [32, 8, 16]}\n"
      "time: {end: 0.1, cfl: 0.5, max_dt: 0.01}\n"
      "materials: {water: {density: 1000, viscosity: 1.0e-3}, air: {density: 1.0, viscosity: "
      "1.8e-5}}\n"
      "initial: {regions: [{type: box, material: water, min: [0, 0, 0], max: [0.1, 0.1, 0.15]}]}\n"
      "boundaries: {z_max: open, y_min: free_slip, y_max: free_slip}\n"
      "output: {fields: [gamma], monitors: [volume]}\nsolver: {type: two_phase}\n";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "dam3d.yaml"), options);
  sim.initialise();
  const Field& gamma = sim.fields().get("gamma");
  const VolumeChange heavy_change{gamma};
  double low = 0.0, high = 1.0;
  while (!sim.finished()) {
    sim.step();
    auto g = gamma.readOwned();
    forEach(gamma.owned(), [&](int i, int j, int k) {
      low = std::min(low, g(i, j, k));
      high = std::max(high, g(i, j, k));
    });
  }
  sim.finish();
  low = sim.grid().min(low);
  high = sim.grid().max(high);
  const double change = heavy_change();
  char line[200];
  std::snprintf(line, sizeof line,
                "3-D dam break: %lld steps, volume change %.2e (<= 1e-12), gamma in [%.3g, %.17g]",
                sim.stepCount(), change, low, high);
  expect(change <= 1e-12 && low >= 0.0 && high <= 1.0 && sim.stepCount() > 10, line);
}

// The momentum advection's transported face density against the face density of the new γ
// (monitor face_density_mismatch, the largest |ρ_new − ρ_f(γⁿ⁺¹)| / ρ_water over the run) on a
// small water dam break, 2-D to t = 0.25 s and 3-D (a corner of water in a box) to 0.15 s.
// Asserted: with momentum_advection: vof_flux the two agree to round-off (<= 1e-10; measured 1e-13
// on the Martin & Moyce case), the volume is kept to 1e-12; and the default (consistent: upwind
// face density) does leave a mismatch above 1e-3, so that the check can tell the two apart (that
// mismatch is what made air jets grow next to deposits at rest, docs/validation.md).
double damBreakDensityMismatch(int dimension, const std::string& scheme, double& volume_change) {
  const RunOptions options = scratchRun("mismatch_" + std::to_string(dimension) + "d_" + scheme);
  const std::string geometry =
      dimension == 2
          ? "grid: {extent: [0.4, 0.2], cells: [64, 32]}\ntime: {end: 0.25, cfl: 0.5, max_dt: "
            "0.01}\ninitial: {regions: [{type: box, material: water, min: [0, 0], max: [0.1, "
            "0.15]}]}\n"
          : "grid: {dimension: 3, extent: [0.2, 0.2, 0.2], cells: [16, 16, 16]}\ntime: {end: "
            "0.15, cfl: 0.5, max_dt: 0.01}\ninitial: {regions: [{type: box, material: water, "
            "min: [0, 0, 0], max: [0.08, 0.08, 0.15]}]}\n";
  const std::string text =
      "name: mismatch\n" + geometry +
      "materials: {water: {density: 1000, viscosity: 1.0e-3}, air: {density: 1.0, viscosity: "
      "1.8e-5}}\n"
      "boundaries: {z_max: open}\n"
      "output: {fields: [gamma], monitors: [volume]}\n"
      "solver: {type: two_phase, momentum_advection: " +
      scheme + "}\n";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "mismatch.yaml"), options);
  sim.initialise();
  const Field& gamma = sim.fields().get("gamma");
  const VolumeChange heavy_change{gamma};
  double worst = 0.0;
  while (!sim.finished()) {
    sim.step();
    worst = std::max(worst, sim.solver().monitor("face_density_mismatch").value_or(-1.0));
  }
  sim.finish();
  volume_change = heavy_change();
  return worst;
}

void faceDensityMismatch(int dimension) {
  double vof_volume = 0.0, upwind_volume = 0.0;
  const double vof = damBreakDensityMismatch(dimension, "vof_flux", vof_volume);
  const double upwind = damBreakDensityMismatch(dimension, "consistent", upwind_volume);
  char line[240];
  std::snprintf(line, sizeof line,
                "%d-D face density mismatch: vof_flux %.2e (<= 1e-10), volume change %.2e "
                "(<= 1e-12); consistent %.2e (> 1e-3)",
                dimension, vof, vof_volume, upwind);
  expect(vof <= 1e-10 && vof >= 0.0 && vof_volume <= 1e-12 && upwind > 1e-3, line);
}

// The granular dam break of issue 4 in 3-D: a channel with free-slip side walls, 4 cells wide,
// gives the 2-D run (the flow stays uniform across the channel): constant friction behind a gate
// lifted with eq 4.21, no-slip bed, to t = 0.3 s, the pressure and viscous solves converged to
// rtol 1e-14. Asserted: the front is the 2-D one to 1e-12 m (it moved > 0.2 m), the largest
// cross-channel velocity stays below 1e-10 m/s, both runs conserve their volume to 1e-12 and the
// heavy volume per unit width is the 2-D one to 1e-12. Measured on 1 / 2 ranks: front 1.6e-15 /
// 1.7e-15 m apart, |v_y| 8.4e-14 / 2.6e-12 m/s. The VOF sweeps alternate x y z / z y x in 3-D
// (vofSweepOrder), so the 3-D run sweeps x and z exactly as the 2-D one; with the cyclic 3-D order
// used before, the fronts differed by 0.35 % (1/8 cell). At the default rtol 1e-10 the solves'
// residuals are not uniform across y (red-black orderings) and |v_y| reached 1.5e-8 m/s.
void granularChannel3d() {
  auto text = [](int dimension) {
    const bool three = dimension == 3;
    return std::string("name: channel") + (three ? "3d" : "2d") +
           "\ngrid: {dimension: " + std::to_string(dimension) + ", extent: " +
           (three ? "[0.48, 0.04, 0.16], cells: [48, 4, 16]" : "[0.48, 0.16], cells: [48, 16]") +
           "}\ntime: {end: 0.3, cfl: 0.5, max_dt: 0.005}\n"
           "materials: {pet: {model: constant_friction, density: 938, friction_angle_deg: 29.249,"
           " viscosity_min: 0.451}, air: {density: 1.2, viscosity: 1.8e-5}}\n"
           "initial: {regions: [{type: box, material: pet, min: " +
           (three ? "[0, 0, 0], max: [0.16, 0.04, 0.12]" : "[0, 0], max: [0.16, 0.12]") +
           "}]}\nboundaries: {z_max: open" + (three ? ", y_min: free_slip, y_max: free_slip" : "") +
           "}\noutput: {fields: [gamma], monitors: [volume, front]}\nsolver: {type: two_phase}\n"
           "gate: {position: 0.16, motion: two_stage, acceleration_time: 0.013, speed: 3}\n"
           "solver_options: {ns: \"-ksp_rtol 1e-14\", viscous: \"-ksp_rtol 1e-14\"}\n";
  };
  struct Result {
    double front = 0.0, volume = 0.0, change = 0.0, cross_speed = 0.0;
    long long steps = 0;
  };
  auto run = [&](int dimension) {
    const RunOptions options = scratchRun("channel" + std::to_string(dimension) + "d");
    Simulation sim(PETSC_COMM_WORLD, parseCase(text(dimension), "channel.yaml"), options);
    sim.initialise();
    const Field& gamma = sim.fields().get("gamma");
    const VolumeChange heavy_change{gamma};
    Result r;
    while (!sim.finished()) {
      sim.step();
      if (dimension == 3) {
        const Field& v = sim.fields().get("velocity_y");
        r.cross_speed = std::max(r.cross_speed, std::max(-fieldMin(v), fieldMax(v)));
      }
    }
    sim.finish();
    r.front = frontPosition(gamma);
    r.volume = heavyVolume(gamma) / (dimension == 3 ? 0.04 : 1.0);
    r.change = heavy_change();
    r.steps = sim.stepCount();
    return r;
  };
  const Result two = run(2), three = run(3);
  char line[320];
  std::snprintf(line, sizeof line,
                "3-D granular channel vs 2-D: front %.9f vs %.9f m (|diff| %.1e <= 1e-12 m), "
                "steps %lld vs %lld, volume per width %.3e relative off (<= 1e-12), max |v_y| "
                "%.1e (<= 1e-10), volume change %.1e / %.1e (<= 1e-12)",
                three.front, two.front, std::abs(three.front - two.front), three.steps, two.steps,
                std::abs(three.volume - two.volume) / two.volume, three.cross_speed, three.change,
                two.change);
  expect(std::abs(three.front - two.front) <= 1e-12 && two.front > 0.2 &&
             std::abs(three.volume - two.volume) <= 1e-12 * two.volume &&
             three.cross_speed <= 1e-10 && three.change <= 1e-12 && two.change <= 1e-12,
         line);
}

// A column of grains (constant friction, φ = 30°, first wiring of the rheology) collapses for
// 0.2 s: the solid volume is kept to round-off, no NaN appears (the run would stop), and the
// front moves but stays inside the tank. Not a validation (issue 4).
void granularColumn() {
  const RunOptions options = scratchRun("grains");
  const std::string text =
      "name: grains\ngrid: {extent: [0.4, 0.2], cells: [40, 20]}\n"
      "time: {end: 0.2, cfl: 0.5, max_dt: 0.005}\n"
      "materials: {sand: {model: constant_friction, density: 1500, friction_angle_deg: 30},"
      " air: {density: 1.0, viscosity: 1.8e-5}}\n"
      "initial: {regions: [{type: box, material: sand, min: [0, 0], max: [0.1, 0.15]}]}\n"
      "boundaries: {z_max: open}\noutput: {fields: [gamma], monitors: [volume]}\n"
      "solver: {type: two_phase}\n";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "grains.yaml"), options);
  sim.initialise();
  const Field& gamma = sim.fields().get("gamma");
  const VolumeChange heavy_change{gamma};
  while (!sim.finished()) sim.step();
  sim.finish();
  const double change = heavy_change();
  const double front = frontPosition(gamma);
  char line[200];
  std::snprintf(line, sizeof line,
                "granular collapse: %lld steps, volume change %.2e (<= 1e-12), front %.3f m "
                "(moved beyond 0.1 m, stayed below 0.4 m)",
                sim.stepCount(), change, front);
  expect(change <= 1e-12 && front > 0.1 && front < 0.4, line);
}

// Dry grains are confined by the pressure in excess of the air in their pores (rheology.hpp):
// the granularColumn collapse under 0.8 m more air gives the same front, and the solver's air pore
// pressure is the light phase at rest, ρ_a |g| (z_top − z). Printed for comparison, not asserted:
// the same two runs with p_w = 0 (friction on the total pressure, which counts the air above).
void granularUnderTallAir() {
  auto text = [](double height, double air_density) {
    char buffer[640];
    std::snprintf(buffer, sizeof buffer,
                  "name: tall\ngrid: {extent: [0.4, %.17g], cells: [40, %d]}\n"
                  "time: {end: 0.2, cfl: 0.5, max_dt: 0.005}\n"
                  "materials: {sand: {model: constant_friction, density: 1500, "
                  "friction_angle_deg: 30}, air: {density: %.17g, viscosity: 1.8e-5}}\n"
                  "initial: {regions: [{type: box, material: sand, min: [0, 0], max: [0.1, "
                  "0.15]}]}\nboundaries: {z_max: open}\noutput: {fields: [gamma], monitors: "
                  "[volume]}\nsolver: {type: two_phase}\n",
                  height, static_cast<int>(std::lround(height / 0.01)), air_density);
    return std::string(buffer);
  };
  auto run = [&](double height, bool air_in_pores, double* air_error) {
    const RunOptions options =
        scratchRun("tall" + std::to_string(std::lround(height * 10)) + (air_in_pores ? "a" : "z"));
    const double air_density = 12.0;  // ten times air's, so that the air column matters
    Simulation sim(PETSC_COMM_WORLD, parseCase(text(height, air_density), "tall.yaml"), options);
    auto& solver = dynamic_cast<TwoPhaseSolver&>(sim.solver());
    Field zero(sim.grid(), Location::cell(), "zero_pore_pressure");
    if (!air_in_pores) solver.setPorePressure(&zero);
    if (air_error) {
      double worst = 0.0;
      auto air = solver.airPorePressure()->readOwned();
      forEach(sim.grid().ownedCells(), [&](int i, int j, int k) {
        const double expected = air_density * 9.81 * (height - sim.grid().cellCentre(1, j));
        worst = std::max(worst, std::abs(air(i, j, k) - expected) / (air_density * 9.81 * height));
      });
      *air_error = sim.grid().max(worst);
    }
    runToEnd(sim);
    return frontPosition(sim.fields().get("gamma"));
  };
  double air_error = 0.0;
  const double low = run(0.2, true, &air_error), tall = run(1.0, true, nullptr);
  const double low_total = run(0.2, false, nullptr), tall_total = run(1.0, false, nullptr);
  char line[400];
  std::snprintf(line, sizeof line,
                "granular collapse under 0.2 and 1.0 m of air (12 kg/m3): fronts %.6f and %.6f m "
                "(relative difference %.1e <= 1e-3); air pore pressure off hydrostatic by %.1e "
                "(<= 1e-12); not asserted, friction on p: %.6f and %.6f m (%.1e)",
                low, tall, std::abs(tall - low) / low, air_error, low_total, tall_total,
                std::abs(tall_total - low_total) / low_total);
  expect(std::abs(tall - low) <= 1e-3 * low && low > 0.1 && air_error <= 1e-12, line);
}

void gateHoldsWater() {
  const RunOptions options = scratchRun("gate");
  std::string text = tankCase(2, "open", 0.2);
  const std::string from = "max: [0.2, 0.3]";
  text.replace(text.find(from), from.size(), "max: [0.1, 0.3]");
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "gate.yaml"), options);
  auto& solver = dynamic_cast<TwoPhaseSolver&>(sim.solver());
  {
    Field& blocked = solver.blockedFaces(0);
    auto b = blocked.writeOwned();
    forEach(blocked.owned(), [&](int i, int j, int k) { b(i, j, k) = i == 10 ? 1.0 : 0.0; });
  }
  runToEnd(sim);
  double local = 0.0, through = 0.0;
  {
    const Field& gamma = sim.fields().get("gamma");
    auto g = gamma.readOwned();
    forEach(gamma.owned(), [&](int i, int j, int k) {
      if (i >= 10) local += g(i, j, k);
    });
    const Field& u = sim.fields().get("velocity_x");
    auto v = u.readOwned();
    forEach(u.owned(), [&](int i, int j, int k) {
      if (i == 10) through = std::max(through, std::abs(v(i, j, k)));
    });
  }
  const double downstream = sim.grid().sum(local) * sim.grid().cellVolume();
  through = sim.grid().max(through);
  char line[160];
  std::snprintf(line, sizeof line, "gate: water beyond it %.2e m^2, max |u| through it %.1e m/s",
                downstream, through);
  expect(downstream < 1e-12 && through == 0.0, line);
}

// Grains (constant friction) behind a gate at x = 0.1 m that starts to rise at t = 0.1 s
// (uniform speed 1 m/s), run to t = 0.25 s.
void granularGate() {
  const RunOptions options = scratchRun("grain_gate");
  const std::string text =
      "name: grain_gate\ngrid: {extent: [0.4, 0.2], cells: [40, 20]}\n"
      "time: {end: 0.25, cfl: 0.5, max_dt: 0.005}\n"
      "materials: {sand: {model: constant_friction, density: 1500, friction_angle_deg: 30},"
      " air: {density: 1.0, viscosity: 1.8e-5}}\n"
      "initial: {regions: [{type: box, material: sand, min: [0, 0], max: [0.1, 0.15]}]}\n"
      "boundaries: {z_max: open}\noutput: {fields: [gamma], monitors: [volume, gate_lip]}\n"
      "solver: {type: two_phase}\n"
      "gate: {position: 0.1, motion: uniform, speed: 1.0, start_time: 0.1}\n";
  const CaseConfig config = parseCase(text, "grain_gate.yaml");
  Simulation sim(PETSC_COMM_WORLD, config, options);
  sim.initialise();
  const Field& gamma = sim.fields().get("gamma");
  const VolumeChange heavy_change{gamma};
  auto beyondGate = [&] {
    double local = 0.0;
    auto g = gamma.readOwned();
    forEach(gamma.owned(), [&](int i, int j, int k) {
      if (i >= 10) local += g(i, j, k);
    });
    return sim.grid().sum(local) * sim.grid().cellVolume();
  };
  auto maxSpeed = [&](const std::string& name, int column) {
    const Field& u = sim.fields().get(name);
    auto v = u.readOwned();
    double local = 0.0;
    forEach(u.owned(), [&](int i, int j, int k) {
      if (column < 0 || i == column) local = std::max(local, std::abs(v(i, j, k)));
    });
    return sim.grid().max(local);
  };
  while (sim.time() < 0.09) sim.step();  // the gate is still closed
  const double held_speed = maxFaceSpeed(sim.fields());
  const double held_beyond = beyondGate();
  double max_drag = 0.0;  // upward speed of the grains touching the gate while it rises
  while (sim.time() < 0.2 - 1e-12) {
    sim.step();
    max_drag = std::max(max_drag, maxSpeed("velocity_z", 9));
  }
  while (!sim.finished()) sim.step();
  const double lip = sim.solver().monitor("gate_lip").value_or(-1.0);
  const double expected_lip =
      std::min(gateLipHeight(config.gate->motion, sim.time()), 0.2);  // capped at the top
  sim.finish();
  const double change = heavy_change();
  const double passed = beyondGate();
  char line[400];
  std::snprintf(line, sizeof line,
                "case gate: closed max |u| %.1e (<= 1e-8), grains beyond %.1e (0); lip %.6f vs "
                "eq 4.21 %.6f; drag speed %.3f (in (0, 1]); passed %.2e m^2 (> 1e-4); volume "
                "change %.1e (<= 1e-12)",
                held_speed, held_beyond, lip, expected_lip, max_drag, passed, change);
  expect(held_speed <= 1e-8 && held_beyond == 0.0 && std::abs(lip - expected_lip) <= 1e-12 &&
             max_drag > 0.0 && max_drag <= 1.0 + 1e-12 && passed > 1e-4 && change <= 1e-12,
         line);
}

// Runs the case `text` to its end; returns the mean x velocity of the heavy phase, Σ γ u / Σ γ,
// and its max |u|, over the cells with γ ≥ 0.5 (the cells' low x-faces; periodic: all alike).
std::pair<double, double> heavyPhaseSpeeds(const std::string& text, const std::string& name) {
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, name + ".yaml"), scratchRun(name));
  runToEnd(sim);
  double momentum = 0.0, mass = 0.0, fastest = 0.0;
  {
    const Field& gamma = sim.fields().get("gamma");
    const Field& u = sim.fields().get("velocity_x");
    auto g = gamma.readOwned();
    auto v = u.readOwned();
    forEach(gamma.owned(), [&](int i, int j, int k) {
      if (g(i, j, k) < 0.5) return;
      momentum += g(i, j, k) * v(i, j, k);
      mass += g(i, j, k);
      fastest = std::max(fastest, std::abs(v(i, j, k)));
    });
  }
  return {sim.grid().sum(momentum) / sim.grid().sum(mass), sim.grid().max(fastest)};
}

// Mean x velocity of the heavy phase, Σ γ u / Σ γ, after sliding for `end` s on a slope of
// 20° with bed friction `bed_friction`; also its max |u| anywhere in the heavy phase.
std::pair<double, double> slidingLayer(double bed_friction, double end,
                                       const std::string& splitting = "standard") {
  const double theta = 20.0 * M_PI / 180.0;
  char text[900];
  std::snprintf(text, sizeof text,
                "name: slide\ngrid: {extent: [0.1, 0.1], cells: [10, 20]}\n"
                "time: {end: %.17g, cfl: 0.5, max_dt: 5.0e-4}\n"
                "physics: {gravity: [%.17g, %.17g]}\n"
                "materials: {sand: {model: constant_friction, density: 1500, friction_angle_deg: "
                "35}, air: {density: 1.0, viscosity: 1.8e-5}}\n"
                "initial: {regions: [{type: box, material: sand, min: [0, 0], max: [0.1, 0.05]}]}\n"
                "boundaries: {x_min: periodic, x_max: periodic, z_max: open, z_min: {type: "
                "coulomb_slip, friction_coefficient: %.17g}}\n"
                "output: {fields: [gamma], monitors: [volume]}\n"
                "solver: {type: two_phase, pressure_splitting: %s}\n",
                end, 9.81 * std::sin(theta), -9.81 * std::cos(theta), bed_friction,
                splitting.c_str());
  return heavyPhaseSpeeds(text, "slide");
}

void coulombSlip() {
  const double theta = 20.0 * M_PI / 180.0, end = 0.2;
  const double expected = 9.81 * (std::sin(theta) - 0.2 * std::cos(theta)) * end;
  const auto [sliding, sliding_max] = slidingLayer(0.2, end);
  const auto [stuck_mean, stuck] = slidingLayer(0.5, end);
  // Held, the layer ends each step with the velocity of that step's gravity kick g sin θ Δt
  // (gravity is added after the viscous step) plus the creep of the capped grains,
  // ρ g sin θ H² / η_max (physics/rheology.hpp), and no more: it does not accelerate.
  const double kick =
      9.81 * std::sin(theta) * 5.0e-4 +
      creepVelocityScale(1500.0, 9.81 * std::sin(theta), 0.05, kDefaultViscosityMax);
  char line[300];
  std::snprintf(line, sizeof line,
                "Coulomb slip: mu_bed 0.2 block speed %.5f m/s vs g (sin - mu cos) t = %.5f "
                "(error %.2f %%, <= 1 %%); mu_bed 0.5 max |u| %.3e m/s (<= kick + creep %.3e)",
                sliding, expected, 100.0 * std::abs(sliding - expected) / expected, stuck, kick);
  expect(std::abs(sliding - expected) <= 0.01 * expected && stuck <= kick, line);
  (void)sliding_max;
  (void)stuck_mean;
  // Incremental splitting: no kick, the held layer only creeps.
  const double creep =
      creepVelocityScale(1500.0, 9.81 * std::sin(theta), 0.05, kDefaultViscosityMax);
  const double sliding_incremental = slidingLayer(0.2, end, "incremental").first;
  const double stuck_incremental = slidingLayer(0.5, end, "incremental").second;
  std::snprintf(
      line, sizeof line,
      "Coulomb slip, incremental splitting: block speed %.5f m/s (error %.2f %%, <= 1 %%); "
      "held max |u| %.2e m/s (<= creep %.2e)",
      sliding_incremental, 100.0 * std::abs(sliding_incremental - expected) / expected,
      stuck_incremental, creep);
  expect(std::abs(sliding_incremental - expected) <= 0.01 * expected && stuck_incremental <= creep,
         line);
}

// A sheet of grains 0.9 of a cell thick on a no-slip bed sloping at 22° (constant μ = 0.48 >
// tan 22° = 0.40, 1 cm cells, periodic along the slope), for 0.3 s: the largest speed of its
// grains. With the wall stress of physics/wall_stress.hpp (granular_wall_stress: wall) the bed
// holds it with μ σ_n; with the cells' viscosity (cells) it rubs with γ μ p_centre ≈ 0.22 σ_n
// and slides (docs/validation.md, the Mangeney 22° sheet).
double sheetOnSlope(const std::string& wall_stress) {
  const double theta = 22.0 * M_PI / 180.0;
  char text[900];
  std::snprintf(text, sizeof text,
                "name: sheet\ngrid: {extent: [0.08, 0.08], cells: [8, 8]}\n"
                "time: {end: 0.3, cfl: 0.5, max_dt: 1.0e-3}\n"
                "physics: {gravity: [%.17g, %.17g]}\n"
                "materials: {beads: {model: constant_friction, density: 1550, friction_angle_deg: "
                "25.641}, air: {density: 1.2, viscosity: 1.8e-5}}\n"
                "initial: {regions: [{type: box, material: beads, min: [0, 0], max: [0.08, "
                "0.009]}]}\n"
                "boundaries: {x_min: periodic, x_max: periodic, z_max: open}\n"
                "output: {fields: [gamma], monitors: [volume]}\n"
                "solver: {type: two_phase, granular_wall_stress: %s}\n",
                9.81 * std::sin(theta), -9.81 * std::cos(theta), wall_stress.c_str());
  return heavyPhaseSpeeds(text, "sheet").second;
}

void sheetOnSlope() {
  const double held = sheetOnSlope("wall"), sliding = sheetOnSlope("cells");
  // Held: no faster than the creep of capped grains under the sheet's weight,
  // ρ g sin θ H² / η_max (physics/rheology.hpp); sliding: faster than 0.14 m/s after 0.3 s, an
  // acceleration that only a friction below 0.35 (μ = 0.48) allows, g (sin θ − 0.35 cos θ).
  const double creep =
      creepVelocityScale(1550.0, 9.81 * std::sin(22.0 * M_PI / 180.0), 0.009, kDefaultViscosityMax);
  char line[300];
  std::snprintf(line, sizeof line,
                "sheet a cell thick on a 22 deg no-slip bed (mu 0.48): wall stress at the wall "
                "max |u| %.2e m/s (<= creep %.2e); cells' viscosity %.3f m/s (> 0.14)",
                held, creep, sliding);
  expect(held <= creep && sliding > 0.14, line);
}

// time.gravity_wave_cfl: with still water the first Δt is the gravity-wave bound C_g sqrt(h/|g|)
// (C_g = cfl when unset), and still water stays still at C_g = 1.25 (Δt 40 ms at 1 cm).
void gravityWaveStep() {
  const double h = 0.01, bound = std::sqrt(h / 9.81);
  for (const double c_g : {0.0, 1.25}) {
    std::string text = tankCase(2, "open", 2.0);
    text = text.replace(text.find("max_dt: 0.01"), 12, "max_dt: 1.0");
    if (c_g > 0.0)
      text = text.replace(text.find("cfl: 0.5"), 8, "cfl: 0.5, gravity_wave_cfl: 1.25");
    Simulation sim(PETSC_COMM_WORLD, parseCase(text, "tank.yaml"),
                   scratchRun(c_g > 0.0 ? "gravity_wave_125" : "gravity_wave_default"));
    sim.initialise();
    sim.step();
    const double expected = (c_g > 0.0 ? c_g : 0.5) * bound;
    char line[220];
    std::snprintf(line, sizeof line,
                  "gravity-wave step, C_g %s: first dt %.12g s vs %.12g (relative %.1e <= 1e-12)",
                  c_g > 0.0 ? "1.25" : "unset (= cfl 0.5)", sim.time(), expected,
                  std::abs(sim.time() - expected) / expected);
    expect(std::abs(sim.time() - expected) <= 1e-12 * expected, line);
    while (!sim.finished()) sim.step();
    sim.finish();
    const double speed = maxFaceSpeed(sim.fields());
    std::snprintf(line, sizeof line,
                  "gravity-wave step, C_g %s: still water after %.1f s (%lld steps), max |u| "
                  "%.2e m/s (<= 1e-8)",
                  c_g > 0.0 ? "1.25" : "unset", sim.time(), sim.stepCount(), speed);
    expect(speed <= 1e-8, line);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return test_support::runChecks(argc, argv, "two_phase_checks",
                                 {{"hydrostatic_2d", [] { hydrostatic(2, "open"); }},
                                  {"hydrostatic_3d", [] { hydrostatic(3, "open"); }},
                                  {"closed_box", [] { hydrostatic(2, "no_slip"); }},
                                  {"viscous_heavy_phase", [] { hydrostatic(2, "open", 1.0e5); }},
                                  {"still_air_open_side", stillAirOpenSide},
                                  {"dam_break_3d", damBreak3d},
                                  {"face_density_2d", [] { faceDensityMismatch(2); }},
                                  {"face_density_3d", [] { faceDensityMismatch(3); }},
                                  {"granular_column", granularColumn},
                                  {"granular_under_tall_air", granularUnderTallAir},
                                  {"gate_holds_water", gateHoldsWater},
                                  {"granular_gate", granularGate},
                                  {"granular_channel_3d", granularChannel3d},
                                  {"coulomb_slip", coulombSlip},
                                  {"sheet_on_slope", [] { sheetOnSlope(); }},
                                  {"gravity_wave_step", gravityWaveStep}});
}

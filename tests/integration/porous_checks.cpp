// Verification of the porous-medium sink in the two-phase solver (issue 5;
// solvers/porous_medium.hpp), through the library, under mpirun on 1 and 2 ranks:
//   - Darcy column: water driven by gravity through a porous layer between two open ends (head
//     difference L over the layer b): the Darcy discharge n ū within 0.5 % of Darcy's law
//     q = K L / b at low speed and of the Darcy-Forchheimer root (physics/darcy_forchheimer.hpp)
//     at high speed;
//   - a still, saturated block of urea under a free surface stays still: max |u| <= 1e-8 m/s;
//   - a small dam break into a crushed-rock block conserves the water volume Σ n γ V to 1e-10
//     relative (closed tank);
//   - a block draining through an open side: the change of Σ n γ V equals the boundary flux
//     (plus clipping) to 1e-10 of the initial volume.
// Prints every number; one check per run (support/check_harness.hpp).

#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "granflow/case/case_parser.hpp"
#include "granflow/core/diagnostics.hpp"
#include "granflow/physics/darcy_forchheimer.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/scratch_run.hpp"

using namespace granflow;

namespace {

using test_support::expect;

RunOptions porousRun(const std::string& name) {
  return test_support::scratchRun("porous_" + name);
}

const char* kMaterials =
    "materials:\n  water: {density: 1000, viscosity: 1.0e-3}\n"
    "  air: {density: 1.0, viscosity: 1.8e-5}\n";

// Mean vertical velocity over the z-faces at height index `face`.
double meanVerticalVelocity(Simulation& sim, int face) {
  const Field& w = sim.fields().get(velocityFieldName(1, 2));
  auto v = w.readOwned();
  double sum = 0.0;
  forEach(w.owned(), [&](int i, int j, int k) {
    if (j == face) sum += v(i, j, k);
  });
  return sim.grid().sum(sum) / sim.grid().cells(0);
}

void runToEnd(Simulation& sim) {
  sim.initialise();
  while (!sim.finished()) sim.step();
  sim.finish();
}

// Column 0.1 × 1 m (5 × 50 cells), all water, open top and bottom, free-slip sides; the layer
// 0.3 ≤ z ≤ 0.7 (b = 0.4) of porosity n and permeability k. The open ends see the atmosphere at
// rest (hydrostatic air, ρ_air = 1 kg/m³, projection.hpp), so the drive over the layer is
// (ρ − ρ_air) g L/b.
void darcyColumn(const char* label, double n, double k, double end, bool forchheimer_exact) {
  char text[1200];
  std::snprintf(text, sizeof text,
                "name: darcy_column\ngrid: {extent: [0.1, 1.0], cells: [5, 50]}\n"
                "time: {end: %g, cfl: 0.5, max_dt: 0.01}\n%s"
                "initial: {regions: [{type: box, material: water, min: [0, 0], max: [0.1, 1]}]}\n"
                "boundaries: {x_min: free_slip, x_max: free_slip, z_min: open, z_max: open}\n"
                "porous: {regions: [{type: box, min: [0, 0.3], max: [0.1, 0.7], porosity: %.17g, "
                "permeability: %.17g}]}\n"
                "output: {fields: [gamma], monitors: [volume]}\nsolver: {type: two_phase}\n",
                end, kMaterials, n, k);
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "darcy_column.yaml"), porousRun("darcy"));
  runToEnd(sim);
  const double q = -n * meanVerticalVelocity(sim, 25);  // Darcy flux, downward positive
  const double drive = (1000.0 - 1.0) * 9.81 * 1.0 / 0.4;
  const DragCoefficients c = dragCoefficients(n, k);
  const double darcy = k / 1.0e-3 * drive;  // q = (k/μ) (ρ − ρ_air) g L/b
  const double forchheimer = n * steadySpeed(c, 1000.0, 1.0e-3, drive);  // eq 5.3 steady
  const double expected = forchheimer_exact ? forchheimer : darcy;
  const double error = std::abs(q - expected) / expected;
  std::snprintf(text, sizeof text,
                "Darcy column, %s: n u = %.6e m/s vs %s %.6e (Darcy %.6e, Darcy-Forchheimer "
                "%.6e), relative error %.3e (<= 5e-3)",
                label, q, forchheimer_exact ? "Darcy-Forchheimer" : "Darcy", expected, darcy,
                forchheimer, error);
  expect(error <= 5e-3, text);
}

// Tank 0.4 × 0.3 m, 1 cm cells, water to 0.2 m under air, open top; a urea block (Table 5.1)
// 0.1 ≤ x ≤ 0.3, z ≤ 0.15 under the free surface: hydrostatic, so nothing may move.
void stillBlock() {
  char text[1200];
  std::snprintf(text, sizeof text,
                "name: still_block\ngrid: {extent: [0.4, 0.3], cells: [40, 30]}\n"
                "time: {end: 1.0, cfl: 0.5, max_dt: 0.01}\n%s"
                "initial: {regions: [{type: box, material: water, min: [0, 0], max: [0.4, 0.2]}]}\n"
                "boundaries: {z_max: open}\n"
                "porous: {regions: [{type: box, min: [0.1, 0], max: [0.3, 0.15], porosity: 0.422, "
                "hydraulic_conductivity: 8.51e-3}]}\n"
                "output: {fields: [gamma], monitors: [volume]}\nsolver: {type: two_phase}\n",
                kMaterials);
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "still_block.yaml"), porousRun("still"));
  runToEnd(sim);
  const double speed = maxFaceSpeed(sim.fields());
  std::snprintf(text, sizeof text,
                "still urea block under water: max |u| after %.2f s = %.2e m/s "
                "(<= 1e-8)",
                sim.time(), speed);
  expect(speed <= 1e-8, text);
}

// Lin (1998) geometry at 1 cm (89 × 58 cells), 0.3 s: the reservoir drains into the crushed
// rock (Ergun permeability from D50 = 15.9 mm, n = 0.49); closed tank, open top.
void damBreakVolume() {
  char text[1400];
  std::snprintf(text, sizeof text,
                "name: porous_dam_break\ngrid: {extent: [0.89, 0.58], cells: [89, 58]}\n"
                "time: {end: 0.3, cfl: 0.5, max_dt: 0.01}\n%s"
                "initial: {regions: [{type: box, material: water, min: [0, 0], max: [0.29, 0.35]},"
                " {type: box, material: water, min: [0.29, 0], max: [0.89, 0.025]}]}\n"
                "boundaries: {z_max: open}\n"
                "porous: {regions: [{type: box, min: [0.3, 0], max: [0.59, 0.58], porosity: 0.49, "
                "grain_diameter: 0.0159}]}\n"
                "output: {fields: [gamma], monitors: [volume]}\nsolver: {type: two_phase}\n",
                kMaterials);
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "porous_dam_break.yaml"), porousRun("volume"));
  sim.initialise();
  const double v0 = poreVolume(sim.fields());
  while (!sim.finished()) sim.step();
  sim.finish();
  const double v1 = poreVolume(sim.fields());
  const double error = std::abs(v1 - v0) / v0;
  std::snprintf(
      text, sizeof text,
      "porous dam break (Lin geometry, 1 cm, %.2f s, %lld steps): water volume sum(n gamma V) "
      "%.12e -> "
      "%.12e, relative change %.2e (<= 1e-10)",
      sim.time(), sim.stepCount(), v0, v1, error);
  expect(error <= 1e-10, text);
}

// Volume balance with an open side: a saturated crushed-rock block (0.1 <= x <= 0.4 m, water to
// 0.25 m, reservoir upstream at the same level) drains through its free face into an empty zone
// whose end x = 0.6 m is open, 1 cm cells, 1.5 s. The stored water Σ n γ V must change by exactly
// the volume through the open sides (the VOF fluxes of the boundary faces, monitor
// boundary_inflow) plus what the clipping of γ added (clipped_volume): |ΔV − inflow − clipped| /
// V0 <= 1e-10; and the run must really lose water (outflow > 1 % of V0) for the check to mean
// anything.
void openVolumeBalance() {
  char text[1600];
  std::snprintf(
      text, sizeof text,
      "name: porous_outflow\ngrid: {extent: [0.6, 0.3], cells: [60, 30]}\n"
      "time: {end: 1.5, cfl: 0.5, max_dt: 0.01}\n%s"
      "initial: {regions: [{type: box, material: water, min: [0, 0], max: [0.4, 0.25]}]}\n"
      "boundaries: {x_max: open, z_max: open}\n"
      "porous: {regions: [{type: box, min: [0.1, 0], max: [0.4, 0.3], porosity: 0.49, "
      "grain_diameter: 0.0159}]}\n"
      "output: {fields: [gamma], monitors: [volume, boundary_inflow, clipped_volume]}\n"
      "solver: {type: two_phase}\n",
      kMaterials);
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "porous_outflow.yaml"), porousRun("outflow"));
  sim.initialise();
  const double v0 = poreVolume(sim.fields());
  while (!sim.finished()) sim.step();
  sim.finish();
  const double v1 = poreVolume(sim.fields());
  const double inflow = sim.solver().monitor("boundary_inflow").value_or(NAN);
  const double clipped = sim.solver().monitor("clipped_volume").value_or(NAN);
  const double imbalance = std::abs((v1 - v0) - inflow - clipped) / v0;
  std::snprintf(text, sizeof text,
                "porous drainage through an open side (%.2f s, %lld steps): stored water %.12e -> "
                "%.12e, boundary inflow %.6e (outflow %.2f %% of V0), clipped %.2e, "
                "|dV - inflow - clipped| / V0 = %.2e (<= 1e-10)",
                sim.time(), sim.stepCount(), v0, v1, inflow, -100.0 * inflow / v0, clipped,
                imbalance);
  expect(imbalance <= 1e-10, text);
  std::snprintf(text, sizeof text,
                "porous drainage through an open side: outflow %.3e = %.2f %% of V0 (>= 1 %%, "
                "else the balance above tests nothing)",
                -inflow, -100.0 * inflow / v0);
  expect(-inflow >= 0.01 * v0, text);
}

}  // namespace

int main(int argc, char** argv) {
  return test_support::runChecks(
      argc, argv, "porous_checks",
      {{"darcy_low_speed",
        [] { darcyColumn("low speed (k = 1e-12 m^2)", 0.4, 1e-12, 0.2, false); }},
       {"darcy_high_speed",
        [] {
          darcyColumn("high speed (crushed rock, k = 7.6e-7 m^2)", 0.49,
                      ergunPermeability(0.0159, 0.49), 1.0, true);
        }},
       {"still_block", stillBlock},
       {"dam_break_volume", damBreakVolume},
       {"open_volume_balance", openVolumeBalance}});
}

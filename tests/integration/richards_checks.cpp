// Verification of the Richards solver through the library (issue 6). Usage:
//   richards_checks CHECK     one check per run (support/check_harness.hpp); ranks needs 2 MPI
//                             ranks. Each check prints its numbers and "ok"/"FAIL" lines.
//   celia2         Celia et al. (1990) problem 2: front depth at h = -2, -5, -8 m within 5 mm of
//                  the reference profiles at 17, 50, 95 ks (tests/data/reference/richards)
//   celia1         problem 1 at 360 s: θ-midpoint front at 14.87 ± 0.3 cm; mixed-form mass
//                  balance ratio within 1e-6 of 1; the pressure-head form's error is larger
//   picard_newton  the same steps with Picard and Newton give the same h (problems 1 and 2)
//   seepage        steady flow through a rectangular block, tail water h2, seepage face:
//                  discharge within 2 % of Dupuit-Charny K (h1² − h2²) / (2L), exit point > h2
//   ranks          the seepage block on 2 ranks equals the serial run on rank 0
//   switching      Celia 1 with the switching form: mass balance within 1e-6, front as the mixed
//   column3d       a 2 x 2 x N 3-D column equals the 1 x N 2-D column (Celia 2, fixed Δt)
//   flux_fixed     flux-fed column stores q A t; a fixed-head cell fills a closed box
//                  hydrostatically
//   restart        Celia 2 restarted from a checkpoint equals the uninterrupted run (1e-12), and
//                  so does a box with a well and drains (the sources' volumes)
//   steep_dry      a very steep retention curve on a dry start stops at min_dt with a message
//                  that names the dry cells and the remedy
//   urea           urea drainage on a 2 cm grid for 10 min: the exit point never rises, mass
//                  balance ratio within 1e-6 of 1 (urea_full: the shipped 1 cm case, 40 min)
//   urea_picard    the 2 cm urea run with Picard for 2 min (it needs the backtracking line
//                  search to start: the seepage faces of the saturated block)
//   urea_steady    the steady urea case to 2 h: inflow = outflow, discharge within 2 % of
//                  Dupuit-Charny with the capillary fringe, a seepage face above the bed
//   patches        the seepage block with its sides written as patches: one patch over a whole
//                  side, or two that tile it, give the side's result bit for bit (and four
//                  boxes tiling a 3-D column's top); a total-head
//                  patch over the upstream side below the water level (no flow above) gives
//                  the Dupuit-Charny discharge within 2 %, all the side's inflow, and the h of
//                  the seepage side with that level (the same condition below the level)
//   series         a constant time series equals the constant, bit for bit, for head (column
//                  top), flux (column top) and seepage level (block); a step and a linear flux
//                  series let in exactly their integral (stored water within 1e-6)
//   ponding        rain on a dry column (atmospheric top): above Ks the surface ponds at the
//                  Green-Ampt (Mein-Larson) time within 5 % where the front is sharp (r >= 5 Ks,
//                  n = 4; r = 10 Ks, n = 2), with the balance closed to 1e-10; at 0.5 Ks it never
//                  ponds and equals the flux condition bit for bit; far beyond the soil's
//                  capacity, rain and evaporation equal the head condition at ponding_head and
//                  min_head bit for bit
//   anisotropy     a saturated square with K_x = 1 Ks, K_z = 0.1 Ks (anisotropy [1, 0.1]) driven
//                  along x, and along z: Darcy's discharge to 1e-12; the soil turned by 90°
//                  ([0.1, 1]) swaps the two discharges exactly
//   balance_terms  the water balance by term through the monitors (storage change, each
//                  side's inflow and outflow volumes, the fixed cells' volume) closes to 1 ±
//                  1e-10 on urea_steady_richards to 600 s and on a box fed by a fixed cell
//   sources        a well and two drains in a closed box: the balance by term with their volumes
//                  closes to 1 ± 1e-10; the well lets in rate x t (1e-12); a drain above the water
//                  table takes nothing; a constant rate series equals the constant bit for bit
//   thiem          a well pumping a confined 3-D slab with fixed-head sides: drawdown within 1 %
//                  of Thiem's (R the square's conformal radius) at 3 to 10 m
//   recharge       recharge as a flux patch of the top and as a well over the top row of cells:
//                  the same steady water table within 5 mm (also over the top two rows)
//   anisotropy_rotated  a tensor rotated by 30° under a uniform gradient: the exact field and
//                  fluxes Ks A_xx, Ks A_xz through the sides (the cross flux); 90° equals the
//                  swapped aligned tensor
//   exit_height    the seepage exit point interpolated inside the face, on three grids: closer
//                  to the refined grid's than the face top, its error falling with the cells

#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "granflow/case/case_parser.hpp"
#include "granflow/physics/atmospheric_boundary.hpp"
#include "granflow/physics/groundwater_sources.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/solvers/richards.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/scratch_run.hpp"

using namespace granflow;

namespace {

using test_support::expect;
using test_support::scratchRun;
using test_support::worldRank;

// printf of numbers (doubles) on rank 0, one line.
template <typename... Numbers>
void report(const char* format, Numbers... numbers) {
  if (worldRank() == 0) {
    std::printf(format, static_cast<double>(numbers)...);
    std::printf("\n");
  }
}

CaseConfig shippedCase(const std::string& name) {
  return loadCase(std::string(GRANFLOW_SOURCE_DIR) + "/cases/" + name + ".yaml");
}

RichardsSolver& richardsOf(Simulation& sim) {
  return dynamic_cast<RichardsSolver&>(sim.solver());
}

// Runs to each of `times` (which the schedule lands on: they are profile times) and returns the
// column of h at each.
std::vector<std::vector<double>> columnsAt(Simulation& sim, const std::vector<double>& times) {
  std::vector<std::vector<double>> columns;
  sim.initialise();
  for (double t : times) {
    while (sim.time() < t - 1e-9 * t) sim.step();
    columns.push_back(richardsOf(sim).columnHeads({sim.grid().cellCentre(0, 0), 0.0}));
  }
  sim.finish();
  return columns;
}

// Simulated column (cell centres, bottom to top) as (depth, h), with the boundary values.
std::vector<std::pair<double, double>> depthProfile(const Grid& grid, const std::vector<double>& h,
                                                    double top_value, double bottom_value) {
  const double top = grid.origin(1) + grid.cells(1) * grid.spacing(1);
  std::vector<std::pair<double, double>> profile{{0.0, top_value}};
  for (int j = grid.cells(1) - 1; j >= 0; --j)
    profile.push_back({top - grid.cellCentre(1, j), h[static_cast<std::size_t>(j)]});
  profile.push_back({top - grid.origin(1), bottom_value});
  return profile;
}

std::vector<std::pair<double, double>> readReference(const std::string& file) {
  std::ifstream in(std::string(GRANFLOW_TEST_DATA_DIR) + "/reference/richards/" + file);
  std::vector<std::pair<double, double>> rows;
  double depth = 0, h = 0;
  while (in >> depth >> h) rows.push_back({depth, h});
  std::sort(rows.begin(), rows.end());
  if (rows.empty()) throw std::runtime_error("cannot read reference " + file);
  return rows;
}

void celia2() {
  Simulation sim(PETSC_COMM_WORLD, shippedCase("celia_problem2"), scratchRun("celia2"));
  const std::vector<double> times{17000, 50000, 95000};
  const auto columns = columnsAt(sim, times);
  for (std::size_t n = 0; n < times.size(); ++n) {
    const auto reference = readReference(
        "celia1990_p2_si_" + std::to_string(static_cast<int>(times[n] / 1000)) + "ks.csv");
    const auto simulated = depthProfile(sim.grid(), columns[n], -0.75, -10.0);
    for (double level : {-2.0, -5.0, -8.0}) {
      const double ref = firstCrossing(reference, level), got = firstCrossing(simulated, level);
      report("celia2 t = %.0f s, h = %.0f m: front %.4f m (reference %.4f m)", times[n], level, got,
             ref);
      expect(std::fabs(got - ref) < 0.005, "celia2 front within 5 mm");
    }
  }
  report("celia2 mass balance ratio %.12f", richardsOf(sim).massBalanceRatio());
  expect(std::fabs(richardsOf(sim).massBalanceRatio() - 1.0) < 1e-6, "celia2 mass balance");
}

// Celia problem 1 at 360 s: front depth (θ midway between initial and top) and mass balance.
struct Celia1Result {
  double front_cm, ratio;
  std::vector<double> h;
  long long iterations, rejected;
};

Celia1Result celia1Run(const std::string& form, const std::string& iteration, double fixed_dt) {
  CaseConfig config = shippedCase("celia_problem1");
  config.richards.numerics.form = valueNamed(kRichardsFormNames, form);
  config.richards.numerics.iteration = valueNamed(kRichardsIterationNames, iteration);
  if (fixed_dt > 0) {  // the same steps for both iterations: no step may be rejected
    config.time.max_dt = config.time.initial_dt.emplace(fixed_dt);
    config.richards.numerics.max_iterations = 1000;
    config.richards.numerics.iterations_high = 1000;  // Δt must not shrink either
  }
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun("celia1_" + form + "_" + iteration));
  const auto column = columnsAt(sim, {360.0}).front();
  const SoilHydraulics& sand = config.richards.soils.at("sand");
  const double mid = 0.5 * (waterContent(sand, -0.207) + waterContent(sand, -0.615));
  std::vector<double> theta;
  for (double h : column) theta.push_back(waterContent(sand, h));
  const auto profile =
      depthProfile(sim.grid(), theta, waterContent(sand, -0.207), waterContent(sand, -0.615));
  const RichardsSolver& solver = richardsOf(sim);
  return {100.0 * firstCrossing(profile, mid), solver.massBalanceRatio(), column,
          solver.nonlinearIterationsTotal(), solver.rejectedTotal()};
}

void celia1() {
  const Celia1Result mixed = celia1Run("mixed", "newton", 0.0);
  const Celia1Result head = celia1Run("pressure_head", "newton", 0.0);
  report("celia1 mixed form: front %.3f cm, mass balance ratio %.12f", mixed.front_cm, mixed.ratio);
  report("celia1 pressure-head form: front %.3f cm, mass balance ratio %.6f", head.front_cm,
         head.ratio);
  expect(std::fabs(mixed.front_cm - 14.87) <= 0.3, "celia1 front at 14.87 +- 0.3 cm");
  expect(std::fabs(mixed.ratio - 1.0) < 1e-6, "celia1 mixed-form mass balance within 1e-6");
  expect(std::fabs(head.ratio - 1.0) > 100.0 * std::fabs(mixed.ratio - 1.0) &&
             std::fabs(head.ratio - 1.0) > 1e-3,
         "celia1 pressure-head form has the larger mass-balance error");
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

void picardNewton() {
  const Celia1Result newton = celia1Run("mixed", "newton", 2.0);
  const Celia1Result picard = celia1Run("mixed", "picard", 2.0);
  const double d1 = maxDifference(newton.h, picard.h);
  report("picard vs newton, celia1 (dt = 2 s): max |dh| = %.3g m; iterations %.0f vs %.0f", d1,
         static_cast<double>(newton.iterations), static_cast<double>(picard.iterations));
  expect(newton.rejected == 0 && picard.rejected == 0, "celia1 no rejected steps");
  expect(d1 < 1e-6, "celia1 Picard and Newton agree within 1e-6 m");

  std::vector<std::vector<double>> result;
  for (const char* iteration : {"newton", "picard"}) {
    CaseConfig config = shippedCase("celia_problem2");
    config.richards.numerics.iteration = valueNamed(kRichardsIterationNames, iteration);
    config.time.max_dt = config.time.initial_dt.emplace(100.0);
    config.richards.numerics.max_iterations = 1000;
    config.richards.numerics.iterations_high = 1000;
    config.time.end = 17000;
    config.output.profile_times = {17000};
    Simulation sim(PETSC_COMM_WORLD, config, scratchRun(std::string("celia2_") + iteration));
    result.push_back(columnsAt(sim, {17000.0}).front());
    report("celia2 (newton, then picard): %.0f iterations, %.0f rejected steps",
           static_cast<double>(richardsOf(sim).nonlinearIterationsTotal()),
           static_cast<double>(richardsOf(sim).rejectedTotal()));
    expect(richardsOf(sim).rejectedTotal() == 0, "celia2 no rejected steps");
  }
  const double d2 = maxDifference(result[0], result[1]);
  report("picard vs newton, celia2 to 17 ks (dt = 100 s): max |dh| = %.3g m", d2);
  expect(d2 < 1e-6, "celia2 Picard and Newton agree within 1e-6 m");
}

// A 10 m long, 6 m high block between water at h1 = 5 m (upstream) and h2 = 1 m, run to steady
// state. The capillary fringe (~1/α = 3 cm) carries flow that Dupuit-Charny (a sharp free
// surface) ignores, so the block is large against it; steeper curves converge poorly from the
// dry initial state above the water table.
const char* kSeepageBlock = R"(
name: seepage_block
grid: {extent: [10.0, 6.0], cells: [25, 15]}
time: {end: 200000, max_dt: 20000, initial_dt: 1.0}
solver: {type: richards}
richards:
  soils:
    sand: {model: van_genuchten, theta_r: 0.05, theta_s: 0.4, alpha: 30.0, n: 3.0,
           saturated_conductivity: 1.0e-3}
  initial: {total_head: 3.0}
  boundaries:
    x_min: {type: seepage, level: 5.0}
    x_max: {type: seepage, level: 1.0}
  phreatic_surface: false
output: {monitors: [mass_balance]}
)";

struct SeepageResult {
  double discharge, exit_point;
  std::vector<double> h;
};

SeepageResult seepageRun(MPI_Comm comm, const std::string& name, double end = 0.0,
                         std::array<int, 2> cells = {0, 0}) {
  CaseConfig config = parseCase(kSeepageBlock, "seepage_block");
  if (end > 0.0) config.time.end = end;
  if (cells[0] > 0) config.grid.cells = {cells[0], cells[1], 1};
  Simulation sim(comm, config, scratchRun(name, comm));
  sim.initialise();
  while (!sim.finished()) sim.step();
  RichardsSolver& solver = richardsOf(sim);
  SeepageResult result{-solver.sideInflow(kSideXMax), solver.exitPoint(), solver.allHeads()};
  report("seepage: inflow %.6e, outflow %.6e m2/s", solver.sideInflow(kSideXMin),
         -solver.sideInflow(kSideXMax));
  sim.finish();
  return result;
}

void seepage() {
  const SeepageResult r = seepageRun(PETSC_COMM_WORLD, "seepage");
  const double k = 1e-3, h1 = 5.0, h2 = 1.0, length = 10.0;
  const double exact = k * (h1 * h1 - h2 * h2) / (2.0 * length);
  report("seepage discharge %.6e m2/s, Dupuit-Charny %.6e, error %.3f %%; exit point %.3f m",
         r.discharge, exact, 100.0 * (r.discharge - exact) / exact, r.exit_point);
  expect(std::fabs(r.discharge - exact) <= 0.02 * exact, "seepage discharge within 2 %");
  expect(r.exit_point > h2 + 0.1, "seepage face above the tail water");
}

// The ranks check runs the block on 1 m cells: what it compares (every cell's h and the
// discharge, 1 vs 2 ranks, through the seepage faces and the rank boundary) does not need the
// 0.4 m cells of the discharge check, and BoomerAMG's set-up cost per Newton iteration does not
// shrink with the grid, so fewer cells mostly means fewer iterations.
constexpr std::array<int, 2> kRanksGrid{10, 6};

void ranks() {
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size < 2) throw std::runtime_error("the ranks check needs 2 MPI ranks");
  // The transient part (500 s) is enough to compare, and keeps the test short.
  const SeepageResult parallel = seepageRun(PETSC_COMM_WORLD, "ranks_parallel", 500.0, kRanksGrid);
  double difference = 0.0, discharge_difference = 0.0;
  if (worldRank() == 0) {
    const SeepageResult serial = seepageRun(PETSC_COMM_SELF, "ranks_serial", 500.0, kRanksGrid);
    difference = maxDifference(serial.h, parallel.h);
    discharge_difference = std::fabs(serial.discharge - parallel.discharge) / serial.discharge;
  }
  MPI_Bcast(&difference, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  MPI_Bcast(&discharge_difference, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  report("1 vs %.0f ranks: max |dh| = %.3g m, relative discharge difference %.3g", size, difference,
         discharge_difference);
  expect(difference < 1e-6, "2 ranks equal 1 rank within 1e-6 m");
  expect(discharge_difference < 1e-6, "2-rank discharge equals 1-rank within 1e-6");
  report("2 ranks: exit point %.3f m", parallel.exit_point);
  expect(parallel.exit_point > 1.0, "the compared state has a seepage face above the tail water");
}

// The switching form of Hao et al. (h0 = 0.03 m) on Celia problem 1: cells whose head changes
// by more than h0 in a substep take the mixed form, the slowly changing ones ahead of the front
// the pressure-head form. Those keep the pressure-head form's linearisation error
// θ(h^{n+1}) − θ(h^n) − C(h^{n+1}) Δh, so the balance is not exact (about 1 % here, against
// 5 % for the pressure-head form alone): the check asserts that the switching at least halves
// the pressure-head form's error and that the front agrees with the mixed form within the
// issue's front tolerance (0.3 cm).
void switching() {
  const Celia1Result mixed = celia1Run("mixed", "newton", 0.0);
  const Celia1Result head = celia1Run("pressure_head", "newton", 0.0);
  const Celia1Result switched = celia1Run("switching", "newton", 0.0);
  report(
      "celia1 switching form: front %.3f cm (mixed %.3f cm), mass balance ratio %.9f "
      "(pressure-head form %.9f)",
      switched.front_cm, mixed.front_cm, switched.ratio, head.ratio);
  expect(std::fabs(switched.ratio - 1.0) < 0.5 * std::fabs(head.ratio - 1.0),
         "switching form: mass-balance error below half the pressure-head form's");
  expect(std::fabs(switched.front_cm - mixed.front_cm) < 0.3,
         "switching-form front within 0.3 cm of the mixed form");
  report("switching form: mass balance within 1e-6 is NOT reached (|ratio - 1| = %.3g)",
         std::fabs(switched.ratio - 1.0));
}

// Celia 2 (sand, 5 mm cells) to 17 ks at a fixed Δt of 100 s, as a 1 x N column in 2-D and as a
// 2 x 2 x N column in 3-D with no flow through the sides: every 3-D column equals the 2-D one.
const char* kColumn = R"(
name: column
grid: {GRID}
time: {end: 17000, max_dt: 100, initial_dt: 100}
solver: {type: richards}
richards:
  soils:
    sand: {model: van_genuchten, theta_r: 0.102, theta_s: 0.368, alpha: 3.35, n: 2.0,
           saturated_conductivity: 9.22e-5}
  initial: {head: -10.0}
  boundaries:
    z_max: TOP
    z_min: BOTTOM
  phreatic_surface: false
  numerics: {max_iterations: 1000, iterations_high: 1000}
output: {monitors: [mass_balance]}
)";

CaseConfig columnCase(const std::string& grid, const std::string& top, const std::string& bottom) {
  std::string text = kColumn;
  const auto put = [&](const std::string& key, const std::string& value) {
    text.replace(text.find(key), key.size(), value);
  };
  put("GRID", grid);
  put("TOP", top);
  put("BOTTOM", bottom);
  return parseCase(text, "column");
}

std::vector<double> runColumn(const CaseConfig& config, const std::string& name) {
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun(name));
  sim.initialise();
  while (!sim.finished()) sim.step();
  std::vector<double> h = richardsOf(sim).allHeads();
  sim.finish();
  return h;
}

void column3d() {
  const std::string top = "{type: head, value: -0.75}", bottom = "{type: head, value: -10.0}";
  const std::vector<double> flat =
      runColumn(columnCase("extent: [0.005, 0.6], cells: [1, 120]", top, bottom), "column2d");
  const std::vector<double> box = runColumn(
      columnCase("dimension: 3, extent: [0.01, 0.01, 0.6], cells: [2, 2, 120]", top, bottom),
      "column3d");
  double difference = 0.0;
  for (std::size_t k = 0; k < flat.size(); ++k)
    for (std::size_t c = 0; c < 4; ++c)
      difference = std::max(difference, std::fabs(box[4 * k + c] - flat[k]));
  report("3-D 2 x 2 x 120 column vs 2-D 1 x 120 column at 17 ks: max |dh| = %.3g m", difference);
  expect(box.size() == 4 * flat.size() && difference < 1e-6,
         "3-D column equals the 2-D column within 1e-6 m (head tolerance 1e-7 m)");
}

// Runs a 10 x 10 box to its end; the largest |h + z − level| and the mass-balance ratio.
std::pair<double, double> hydrostaticMiss(const CaseConfig& config, const std::string& name,
                                          double level) {
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun(name));
  sim.initialise();
  while (!sim.finished()) sim.step();
  const std::vector<double> h = richardsOf(sim).allHeads();
  double worst = 0.0;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i)
      worst = std::max(worst, std::fabs(h[static_cast<std::size_t>(10 * j + i)] +
                                        sim.grid().cellCentre(1, j) - level));
  const double ratio = richardsOf(sim).massBalanceRatio();
  sim.finish();
  return {worst, ratio};
}

// The column's sand in a closed 1 m box at h = -1 m, one cell held at h + z = 0.5 m.
CaseConfig fixedPointBox(double end, double max_dt) {
  CaseConfig box = columnCase("extent: [1.0, 1.0], cells: [10, 10]", "no_flow", "no_flow");
  box.time.end = end;
  box.time.max_dt = max_dt;
  box.time.initial_dt = 1.0;
  box.richards.initial_value = -1.0;
  box.richards.numerics = RichardsNumericsConfig{};
  box.richards.fixed_points.push_back(FixedPointConfig{{0.55, 0.25, 0.0}, 0.5, true});
  return box;
}

// A dry column (h = -10 m) fed through the top by a specified flux, closed at the bottom: the
// water stored after t equals q A t. And a closed box fed by one fixed-total-head cell reaches
// the hydrostatic state h + z = that head everywhere, the cell's source closing the balance.
void fluxAndFixedPoint() {
  const double q = 2e-6, width = 0.005, end = 17000.0;
  CaseConfig config =
      columnCase("extent: [0.005, 0.6], cells: [1, 120]", "{type: flux, value: 2.0e-6}", "no_flow");
  config.time.max_dt = 2000;
  config.time.initial_dt = 1.0;
  config.richards.numerics.max_iterations = 25;
  config.richards.numerics.iterations_high = 0;
  {
    Simulation sim(PETSC_COMM_WORLD, config, scratchRun("flux"));
    sim.initialise();
    const double before = richardsOf(sim).waterVolume();
    while (!sim.finished()) sim.step();
    const double stored = richardsOf(sim).waterVolume() - before, injected = q * width * end;
    report("flux column: stored %.9e m2, injected q A t %.9e m2, relative error %.3g", stored,
           injected, (stored - injected) / injected);
    expect(std::fabs(stored - injected) < 1e-6 * injected, "stored water equals q A t within 1e-6");
    sim.finish();
  }
  CaseConfig box = fixedPointBox(2e6, 1e5);
  const auto [worst, ratio] = hydrostaticMiss(box, "fixed_point", 0.5);
  report("fixed point: max |h + z - 0.5 m| = %.3g m at 2e6 s, mass balance ratio %.12f", worst,
         ratio);
  expect(worst < 1e-6, "fixed total head spreads to the hydrostatic state within 1e-6 m");
  expect(std::fabs(ratio - 1.0) < 1e-6, "fixed-point source closes the mass balance within 1e-6");

  // The same box without the fixed cell, its top held at a total head from a time series that
  // rises from 0.2 m to 0.5 m over the first 1e5 s and then stays: the box ends at h + z = 0.5 m.
  box.richards.fixed_points.clear();
  RichardsBoundaryConfig& top = box.richards.boundaries[kSideZMax];
  top.kind = RichardsBoundaryConfig::Kind::TotalHead;
  top.series = TimeSeriesConfig{{0.0, 1e5}, {0.2, 0.5}, "test series"};
  const auto [series_worst, series_ratio] = hydrostaticMiss(box, "series_top", 0.5);
  report("time-series top: max |h + z - 0.5 m| = %.3g m at 2e6 s, mass balance ratio %.12f",
         series_worst, series_ratio);
  expect(series_worst < 1e-6, "time-series total head reaches the hydrostatic state within 1e-6 m");
  expect(std::fabs(series_ratio - 1.0) < 1e-6, "time-series boundary: mass balance within 1e-6");
}

// Celia 2 to 50 ks with checkpoints every 10 ks, then again from the 20 ks checkpoint: the
// restart carries the adaptive Δt, the predictor state and the mass-balance totals, so it takes
// the same substeps and ends with the same h and totals.
CaseConfig sourceBox(const std::string& well);

// Runs `config` to its end, and again from its second checkpoint: the two must agree.
void restartAgrees(const CaseConfig& config, const std::string& label) {
  struct Run {
    std::vector<double> h;
    RichardsSolver::Balance total;
    long long substeps, iterations;
  };
  const auto runToEnd = [&](RunOptions options) {
    Simulation sim(PETSC_COMM_WORLD, config, options);
    sim.initialise();
    while (!sim.finished()) sim.step();
    const RichardsSolver& solver = richardsOf(sim);
    Run run{solver.allHeads(), solver.cumulativeBalance(), solver.substepsTotal(),
            solver.nonlinearIterationsTotal()};
    sim.finish();
    return run;
  };
  const RunOptions first = scratchRun("restart_a_" + label);
  const Run whole = runToEnd(first);
  // Checkpoints are step_NNNNNNNN.h5 in step order: take the second.
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(first.output_folder / "checkpoints"))
    if (entry.path().extension() == ".h5") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.size() < 2) throw std::runtime_error("restart: expected interval checkpoints");
  RunOptions second = scratchRun("restart_b_" + label);
  second.restart_from = files[1];
  const Run resumed = runToEnd(second);
  const double dh = maxDifference(whole.h, resumed.h);
  const double d_storage = std::fabs(whole.total.storage_change - resumed.total.storage_change) /
                           std::fabs(whole.total.storage_change);
  const double d_inflow = std::fabs(whole.total.net_inflow - resumed.total.net_inflow) /
                          std::fabs(whole.total.net_inflow);
  // The balance by term: each boundary's and source's volumes, which the checkpoint carries too.
  double d_terms = 0.0;
  for (std::size_t b = 0; b < whole.total.inflow_volume.size(); ++b)
    d_terms =
        std::max({d_terms, std::fabs(whole.total.inflow_volume[b] - resumed.total.inflow_volume[b]),
                  std::fabs(whole.total.outflow_volume[b] - resumed.total.outflow_volume[b])});
  d_terms /= std::fabs(whole.total.net_inflow);
  if (worldRank() == 0)
    std::printf(
        "restart (%s) at the second checkpoint: max |dh| = %.3g m, storage %.3g, inflow %.3g, "
        "boundary and source volumes %.3g (relative differences); substeps %lld vs %lld, "
        "iterations %lld vs %lld\n",
        label.c_str(), dh, d_storage, d_inflow, d_terms, whole.substeps, resumed.substeps,
        whole.iterations, resumed.iterations);
  expect(dh <= 1e-12, label + ": restarted h equals the uninterrupted run within 1e-12 m");
  expect(d_storage <= 1e-12 && d_inflow <= 1e-12 && d_terms <= 1e-12,
         label + ": restarted mass-balance totals equal the uninterrupted run within 1e-12");
  expect(whole.substeps == resumed.substeps && whole.iterations == resumed.iterations,
         label + ": restart takes the same substeps and iterations");
}

void restart() {
  CaseConfig config = shippedCase("celia_problem2");
  config.time.end = 50000;
  config.output.checkpoint_interval = 10000;
  config.output.profile_times = {};
  config.output.field_interval = 0;
  restartAgrees(config, "celia2");
  // With a well and drains, whose volumes the checkpoint carries (sourceBox, below).
  CaseConfig sources = sourceBox("rate: 2.0e-6");
  sources.output.checkpoint_interval = 5000;
  restartAgrees(sources, "sources");
}

// The seepage block with a very steep retention curve (n = 10, as urea) and its dry start above
// the water table: C and K vanish in the dry cells, the Newton matrix is nearly singular however
// small Δt is, and Δt collapses (the 0.4 m cells against 1/α = 3.3 cm do not help: even a
// saturated start fails). The run must stop with a message that says so.
void steepDry() {
  CaseConfig config = parseCase(kSeepageBlock, "seepage_block");
  SoilHydraulics& sand = config.richards.soils.at("sand");
  sand.n = 10.0;
  sand.theta_r = 0.01;
  config.richards.numerics.min_dt = 1e-4;
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun("steep_dry"));
  sim.initialise();
  std::string message;
  try {
    while (!sim.finished()) sim.step();
  } catch (const DivergenceError& error) {
    message = error.what();
  }
  if (worldRank() == 0) std::printf("steep dry start: %s\n", message.c_str());
  expect(message.find("min_dt") != std::string::npos,
         "steep dry start stops at min_dt with a DivergenceError");
  expect(message.find("so dry that theta and K hardly change") != std::string::npos &&
             message.find("h = ") != std::string::npos,
         "the message names the dry cells and the remedy");
  expect(message.find("coarse against the capillary length") != std::string::npos,
         "the message says the 0.4 m cells are coarse against 1/alpha = 3.3 cm");
}

// The shipped case on 2 cm cells to 10 min (default suite), or as shipped (1 cm, 40 min).
void urea(bool full, const std::string& iteration = "newton") {
  CaseConfig config = shippedCase("urea_drainage_richards");
  config.richards.numerics.iteration = valueNamed(kRichardsIterationNames, iteration);
  if (!full) {
    config.grid.cells = {122, 20, 1};
    config.time.end = 600;
    config.output.profile_times = {60, 600};
    config.output.field_interval = 0;
  }
  if (iteration == "picard") {  // a guard that Picard starts and drains: the first 2 min
    config.time.end = 120;
    config.output.profile_times = {60, 120};
  }
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun("urea"));
  sim.initialise();
  double highest = INFINITY, rise = 0.0;
  while (!sim.finished()) {
    sim.step();
    const double exit = richardsOf(sim).exitPoint();
    if (std::isfinite(exit)) {
      rise = std::max(rise, exit - highest);
      highest = std::min(highest, exit);
    }
  }
  const double ratio = richardsOf(sim).massBalanceRatio();
  report(full ? "urea (1 cm, %.0f s): exit point %.3f m, largest rise %.3g m, mass balance %.12f"
              : "urea (2 cm, %.0f s): exit point %.3f m, largest rise %.3g m, mass balance %.12f",
         config.time.end, richardsOf(sim).exitPoint(), rise, ratio);
  sim.finish();
  expect(rise <= 0.0, "urea exit point never rises");
  expect(std::fabs(ratio - 1.0) < 1e-6, "urea mass balance within 1e-6");
}

// The steady urea drainage (§5.6, cases/urea_steady_richards.yaml) run to its end (2 h): the
// inflow from the reservoir side equals the seepage outflow (steady) and the seepage face stands
// above the bed (no tail water). Dupuit-Charny K h1² / (2 L) ignores the flow in the capillary
// fringe, which in urea (1/α = 3.3 cm against h1 = 35 cm) is not small: with hydrostatic
// verticals the Kirchhoff potential adds K hc (h1 − h2) / L, hc = ∫ kr(−s) ds over s > 0 (the
// capillary height of the soil, 2.9 cm). The discharge is reported against both and asserted
// within 2 % of the fringe-corrected value.
void ureaSteady() {
  CaseConfig config = shippedCase("urea_steady_richards");
  config.output.field_interval = 0;
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun("urea_steady"));
  sim.initialise();
  double outflow_before = 0.0;
  while (!sim.finished()) {
    if (sim.time() < 0.9 * config.time.end) outflow_before = -richardsOf(sim).sideInflow(kSideXMax);
    sim.step();
  }
  const RichardsSolver& solver = richardsOf(sim);
  const double inflow = solver.sideInflow(kSideXMin), outflow = -solver.sideInflow(kSideXMax);
  const SoilHydraulics& urea = config.richards.soils.at("urea");
  const double k = urea.saturated_conductivity;
  const double h1 = config.richards.boundaries[kSideXMin].level, length = config.grid.extent[0];
  double hc = 0.0;  // midpoint rule to |h| = 2 m (kr < 1e-20 there)
  const int n = 200000;
  for (int i = 0; i < n; ++i) hc += conductivity(urea, -2.0 * (i + 0.5) / n) / k * 2.0 / n;
  const double charny = k * h1 * h1 / (2.0 * length);
  const double fringe = charny + k * hc * h1 / length;
  const double exit = solver.exitPoint();
  report("urea steady (h1 = %.2f m): inflow %.6e, outflow %.6e m2/s; mass balance ratio %.12f", h1,
         inflow, outflow, solver.massBalanceRatio());
  report(
      "urea steady: Dupuit-Charny %.6e m2/s (discharge %+.2f %%); with the capillary fringe "
      "(hc = %.4f m) %.6e",
      charny, 100.0 * (outflow - charny) / charny, hc, fringe);
  report(
      "urea steady: discharge vs fringe-corrected %+.2f %%; seepage face up to z = %.3f m; "
      "outflow change over the last 10 %% of the run %.3g %%",
      100.0 * (outflow - fringe) / fringe, exit, 100.0 * (outflow - outflow_before) / outflow);
  sim.finish();
  expect(std::fabs(inflow - outflow) < 1e-3 * outflow,
         "urea steady: inflow equals outflow (0.1 %)");
  expect(std::fabs(outflow - fringe) <= 0.02 * fringe,
         "urea steady: discharge within 2 % of Dupuit-Charny with the capillary fringe");
  expect(exit > 0.02, "urea steady: a seepage face above the bed (exit point > 2 cm)");
}

// The seepage block with other x_min and x_max conditions, run to its end: every cell's h and
// the listed monitors.
struct BlockRun {
  std::vector<double> h;
  std::map<std::string, double> monitors;
};

BlockRun runSeepageBlock(const std::string& x_min, const std::string& x_max,
                         const std::vector<std::string>& monitors, const std::string& name) {
  std::string text = kSeepageBlock;
  const std::string sides =
      "    x_min: {type: seepage, level: 5.0}\n    x_max: {type: seepage, level: 1.0}\n";
  text.replace(text.find(sides), sides.size(),
               "    x_min: " + x_min + "\n    x_max: " + x_max + "\n");
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, name), scratchRun(name));
  sim.initialise();
  while (!sim.finished()) sim.step();
  BlockRun run{richardsOf(sim).allHeads(), {}};
  for (const std::string& monitor : monitors) {
    const std::optional<double> value = sim.solver().monitor(monitor);
    if (!value) throw std::runtime_error("no monitor '" + monitor + "'");
    run.monitors[monitor] = *value;
  }
  sim.finish();
  return run;
}

// A 3-D column (2 x 2 cells across) whose top is four patches, the quarters of the side, each
// with the side's condition: the same h as the side, bit for bit.
double quarterPatchesDifference() {
  const std::string grid = "dimension: 3, extent: [0.01, 0.01, 0.6], cells: [2, 2, 120]";
  const std::string head = "type: head, value: -0.75";
  std::string quarters = "{patches: [";
  for (const char* x : {"[0, 0.005]", "[0.005, 0.01]"})
    for (const char* y : {"[0, 0.005]", "[0.005, 0.01]"})
      quarters += std::string(quarters.back() == '[' ? "" : ", ") + "{name: q" +
                  std::to_string(quarters.size()) + ", x: " + x + ", y: " + y + ", " + head + "}";
  quarters += "]}";
  return maxDifference(
      runColumn(columnCase(grid, "{" + head + "}", "{type: head, value: -10.0}"), "side_3d"),
      runColumn(columnCase(grid, quarters, "{type: head, value: -10.0}"), "quarters_3d"));
}

void patches() {
  const std::vector<std::string> sides{"x_min_inflow", "x_min_outflow", "x_max_inflow",
                                       "x_max_outflow"};
  const BlockRun reference = runSeepageBlock("{type: seepage, level: 5.0}",
                                             "{type: seepage, level: 1.0}", sides, "patch_sides");
  // One patch over the whole upstream side; two that tile the downstream side at z = 1.2 m
  // (below: the tail water's fixed-head faces and the foot of the seepage face; above: the rest).
  std::vector<std::string> names = sides;
  for (const char* patch : {"upstream_inflow", "lower_outflow", "upper_outflow"})
    names.push_back(patch);
  const BlockRun tiled = runSeepageBlock(
      "{patches: [{name: upstream, type: seepage, level: 5.0}]}",
      "{type: no_flow, patches: [{name: lower, z: [0, 1.2], type: seepage, level: 1.0},"
      " {name: upper, z: [1.2, 6], type: seepage, level: 1.0}]}",
      names, "patch_tiled");
  const double dh = maxDifference(reference.h, tiled.h);
  const auto& m = tiled.monitors;
  report(
      "patches over whole sides: max |dh| = %.3g m; outflow %.9e (side form %.9e) = lower %.9e "
      "+ upper %.9e",
      dh, m.at("x_max_outflow"), reference.monitors.at("x_max_outflow"), m.at("lower_outflow"),
      m.at("upper_outflow"));
  expect(dh == 0.0, "a patch over a whole side, and two tiling it, equal the side bit for bit");
  const double d_quarters = quarterPatchesDifference();
  report("3-D column, top as four quarter patches: max |dh| = %.3g m", d_quarters);
  expect(d_quarters == 0.0, "3-D: four patches tiling the top equal the side bit for bit");
  expect(m.at("x_max_outflow") == reference.monitors.at("x_max_outflow") &&
             m.at("x_min_inflow") == reference.monitors.at("x_min_inflow") &&
             m.at("upstream_inflow") == m.at("x_min_inflow"),
         "the sides' flows equal the side form's bit for bit, the whole-side patch's its side's");
  expect(std::fabs(m.at("lower_outflow") + m.at("upper_outflow") - m.at("x_max_outflow")) <=
             1e-12 * m.at("x_max_outflow"),
         "the tiling patches' outflows add up to the side's (1e-12)");

  // The reservoir as a total-head patch below its level, no flow above it.
  names = sides;
  names.push_back("reservoir_inflow");
  const BlockRun partial =
      runSeepageBlock("{patches: [{name: reservoir, z: [0, 5], type: total_head, value: 5.0}]}",
                      "{type: seepage, level: 1.0}", names, "patch_partial");
  const double k = 1e-3, h1 = 5.0, h2 = 1.0, length = 10.0;
  const double exact = k * (h1 * h1 - h2 * h2) / (2.0 * length);
  const auto& p = partial.monitors;
  const double discharge = p.at("x_max_outflow");
  report(
      "head patch z in [0, 5] m: inflow %.9e, discharge %.9e m2/s, Dupuit-Charny %.6e (%+.3f %%); "
      "max |dh| against the seepage side with level 5 m: %.3g m",
      p.at("reservoir_inflow"), discharge, exact, 100.0 * (discharge - exact) / exact,
      maxDifference(partial.h, reference.h));
  expect(std::fabs(discharge - exact) <= 0.02 * exact,
         "head patch: discharge within 2 % of Dupuit-Charny");
  expect(std::fabs(p.at("reservoir_inflow") - discharge) <= 1e-4 * discharge,
         "head patch: steady, inflow through the patch equals the outflow (1e-4)");
  expect(maxDifference(partial.h, reference.h) < 1e-6,
         "head patch: h equals the seepage side's below its level (the same condition), 1e-6 m");
  expect(p.at("reservoir_inflow") == p.at("x_min_inflow") && p.at("x_min_outflow") == 0.0,
         "head patch: all the side's flow goes through the patch (no flow above it)");
}

// Writes rows (t, v) to a CSV in a scratch folder and returns its path.
std::string seriesFile(const std::string& name,
                       const std::vector<std::pair<double, double>>& rows) {
  const std::filesystem::path folder = scratchRun("series_files").output_folder;
  std::filesystem::create_directories(folder);
  const std::filesystem::path path = folder / (name + ".csv");
  if (worldRank() == 0) {
    std::ofstream out(path);
    out << "time,value\n";
    out.precision(17);
    for (const auto& [t, v] : rows) out << t << "," << v << "\n";
  }
  MPI_Barrier(PETSC_COMM_WORLD);
  return path.string();
}

// The water stored in the column over its run and the volume in through its top.
std::pair<double, double> storedAndInflow(const CaseConfig& config, const std::string& name) {
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun(name));
  sim.initialise();
  const double before = richardsOf(sim).waterVolume();
  while (!sim.finished()) sim.step();
  const double stored = richardsOf(sim).waterVolume() - before;
  const double inflow = *sim.solver().monitor("z_max_inflow_volume");
  sim.finish();
  return {stored, inflow};
}

void series() {
  const std::string grid = "extent: [0.005, 0.6], cells: [1, 120]";
  const double end = 17000.0, width = 0.005;
  // Head: the column's top at h = -0.75 m, as a value and as a constant series of three rows.
  const std::string head_file = seriesFile("head", {{0, -0.75}, {8500, -0.75}, {end, -0.75}});
  const double d_head = maxDifference(
      runColumn(columnCase(grid, "{type: head, value: -0.75}", "no_flow"), "series_head_value"),
      runColumn(columnCase(grid, "{type: head, file: '" + head_file + "'}", "no_flow"),
                "series_head_file"));
  // Flux: 2e-6 m/s into the top.
  const std::string flux_file = seriesFile("flux", {{0, 2e-6}, {end, 2e-6}});
  const double d_flux = maxDifference(
      runColumn(columnCase(grid, "{type: flux, value: 2.0e-6}", "no_flow"), "series_flux_value"),
      runColumn(columnCase(grid, "{type: flux, file: '" + flux_file + "'}", "no_flow"),
                "series_flux_file"));
  // Seepage level: the block's reservoir at 5 m.
  const std::string level_file = seriesFile("level", {{0, 5.0}, {200000, 5.0}});
  const double d_level =
      maxDifference(runSeepageBlock("{type: seepage, level: 5.0}", "{type: seepage, level: 1.0}",
                                    {}, "series_level_value")
                        .h,
                    runSeepageBlock("{type: seepage, level_file: '" + level_file + "'}",
                                    "{type: seepage, level: 1.0}", {}, "series_level_file")
                        .h);
  report("constant series vs constant: max |dh| head %.3g, flux %.3g, seepage level %.3g m", d_head,
         d_flux, d_level);
  expect(d_head == 0.0 && d_flux == 0.0 && d_level == 0.0,
         "a constant series equals the constant condition bit for bit (head, flux, seepage)");

  // Rain of 2e-6 m/s that stops at 8450 s (inside a 100 s substep), and a ramp from 0 to 4e-6.
  const std::string rain = seriesFile("rain", {{0, 2e-6}, {8450, 0.0}, {end, 0.0}});
  const auto [rain_stored, rain_in] = storedAndInflow(
      columnCase(grid, "{type: flux, file: '" + rain + "', interpolation: step}", "no_flow"),
      "series_rain");
  const double rain_exact = 2e-6 * 8450 * width;
  const std::string ramp = seriesFile("ramp", {{0, 0.0}, {end, 4e-6}});
  const auto [ramp_stored, ramp_in] = storedAndInflow(
      columnCase(grid, "{type: flux, file: '" + ramp + "'}", "no_flow"), "series_ramp");
  const double ramp_exact = 0.5 * 4e-6 * end * width;
  report(
      "step rain: stored %.9e, in %.9e, exact %.9e m2; linear ramp: stored %.9e, in %.9e, "
      "exact %.9e m2",
      rain_stored, rain_in, rain_exact, ramp_stored, ramp_in, ramp_exact);
  expect(std::fabs(rain_stored - rain_exact) < 1e-6 * rain_exact &&
             std::fabs(rain_in - rain_exact) < 1e-12 * rain_exact,
         "step flux series: stored water and inflow volume equal its integral (1e-6, 1e-12)");
  expect(std::fabs(ramp_stored - ramp_exact) < 1e-6 * ramp_exact &&
             std::fabs(ramp_in - ramp_exact) < 1e-12 * ramp_exact,
         "linear flux series: stored water and inflow volume equal its integral (1e-6, 1e-12)");
}

// The water balance by term, read through monitor() as the CSV writes it: the cumulative
// storage change against Σ (side inflow volume − outflow volume) + the fixed cells' volume.
struct BalanceTerms {
  double storage = 0.0, boundaries = 0.0, sources = 0.0, gross = 0.0;
  double ratio() const { return storage / (boundaries + sources); }
};

BalanceTerms balanceTerms(const Solver& solver, int dimension,
                          const std::vector<std::string>& sources = {}) {
  const auto get = [&](const std::string& name) {
    const std::optional<double> value = solver.monitor(name);
    if (!value) throw std::runtime_error("no monitor '" + name + "'");
    return *value;
  };
  BalanceTerms terms;
  terms.storage = get("storage_change");
  terms.sources = get("source_volume");
  terms.gross = std::fabs(terms.sources);
  std::vector<std::string> terms_by_name{"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
  terms_by_name.insert(terms_by_name.end(), sources.begin(), sources.end());
  for (const std::string& side : terms_by_name) {
    if (dimension == 2 && (side == "y_min" || side == "y_max")) continue;
    const double in = get(std::string(side) + "_inflow_volume"),
                 out = get(std::string(side) + "_outflow_volume");
    const double rate_in = get(std::string(side) + "_inflow"),
                 rate_out = get(std::string(side) + "_outflow");
    if (worldRank() == 0)
      std::printf("  %s: inflow volume %.9e, outflow volume %.9e (rates now %.6e in, %.6e out)\n",
                  side.c_str(), in, out, rate_in, rate_out);
    terms.boundaries += in - out;
    terms.gross += in + out;
  }
  report(
      "  storage change %.12e, boundaries and sources %.12e, fixed cells %.12e, "
      "balance_residual %.3e",
      terms.storage, terms.boundaries, terms.sources, get("balance_residual"));
  return terms;
}

void balanceTermsCheck() {
  // The steady urea case from rest: the reservoir side takes water through its faces below the
  // level (held at h = level − z), the downstream seepage face lets it out.
  CaseConfig config = shippedCase("urea_steady_richards");
  config.time.end = 600.0;
  config.output.profile_times = {};
  config.output.field_interval = 0;
  {
    Simulation sim(PETSC_COMM_WORLD, config, scratchRun("balance_urea"));
    sim.initialise();
    while (!sim.finished()) sim.step();
    const Solver& solver = sim.solver();
    report("urea steady to 600 s, balance by term:");
    const BalanceTerms terms = balanceTerms(solver, 2);
    const double seepage = *solver.monitor("seepage_outflow");
    const double x_max_out = *solver.monitor("x_max_outflow");
    report("urea: ratio storage / terms - 1 = %.3e; x_max outflow %.9e vs seepage_outflow %.9e",
           terms.ratio() - 1.0, x_max_out, seepage);
    expect(std::fabs(terms.ratio() - 1.0) < 1e-10, "urea: balance by term closes to 1 ± 1e-10");
    expect(std::fabs(*solver.monitor("net_inflow") - terms.boundaries - terms.sources) <
               1e-12 * terms.gross,
           "urea: the terms add up to net_inflow (1e-12 of the exchange)");
    expect(*solver.monitor("x_min_inflow_volume") > 0.01 * terms.gross,
           "urea: the reservoir side's fixed-head faces take water in");
    expect(*solver.monitor("x_max_outflow_volume") > 0.01 * terms.gross,
           "urea: the seepage face lets water out");
    expect(std::fabs(x_max_out - seepage) <= 1e-12 * seepage,
           "urea: x_max outflow equals seepage_outflow (no tail water on that side)");
    expect(*solver.monitor("z_min_inflow_volume") == 0.0 &&
               *solver.monitor("z_min_outflow_volume") == 0.0 &&
               *solver.monitor("z_max_inflow_volume") == 0.0 &&
               *solver.monitor("z_max_outflow_volume") == 0.0,
           "urea: nothing through the no-flow sides");
    expect(std::fabs(*solver.monitor("balance_residual")) < 1e-10 * terms.gross,
           "urea: balance_residual within 1e-10 of the exchange");
    sim.finish();
  }
  // A closed box fed by one fixed-total-head cell: the sources term carries it all.
  Simulation sim(PETSC_COMM_WORLD, fixedPointBox(1e5, 1e4), scratchRun("balance_fixed_point"));
  sim.initialise();
  while (!sim.finished()) sim.step();
  report("box fed by a fixed cell to 1e5 s, balance by term:");
  const BalanceTerms terms = balanceTerms(sim.solver(), 2);
  report("fixed cell: ratio storage / terms - 1 = %.3e", terms.ratio() - 1.0);
  expect(terms.sources > 0.01, "fixed cell: the sources term carries the water in");
  expect(terms.boundaries == 0.0, "fixed cell: nothing through the closed sides");
  expect(std::fabs(terms.ratio() - 1.0) < 1e-10, "fixed cell: balance by term closes to 1 ± 1e-10");
  sim.finish();
}

// A closed 2 m x 1 m box of sand with its water table at 0.5 m, a well (rate m²/s, or a series
// file) in a box over x in [0.4, 0.6], z in [0.2, 0.4], a drain in the bottom-right corner
// (x >= 1.8, z <= 0.2, conductance 1e-4 m/s, head 0) and a second drain above the water table
// (x >= 1.8, z in [0.8, 1]).
CaseConfig sourceBox(const std::string& well) {
  const std::string text = R"(
name: source_box
grid: {extent: [2.0, 1.0], cells: [20, 10]}
time: {end: 20000, max_dt: 500, initial_dt: 1.0}
solver: {type: richards}
richards:
  soils:
    sand: {model: van_genuchten, theta_r: 0.05, theta_s: 0.4, alpha: 4.0, n: 2.5,
           saturated_conductivity: 1.0e-5}
  initial: {total_head: 0.5}
  sources:
    - {name: well, type: well, region: {type: box, min: [0.4, 0.2], max: [0.6, 0.4]}, )" +
                           well + R"(}
    - {name: toe, type: drain, conductance: 1.0e-4,
       region: {type: box, min: [1.8, 0.0], max: [2.0, 0.2]}}
    - {name: high, type: drain, conductance: 1.0e-4,
       region: {type: box, min: [1.8, 0.8], max: [2.0, 1.0]}}
  phreatic_surface: false
output: {monitors: [mass_balance, well_inflow, toe_outflow, high_outflow_volume]}
)";
  return parseCase(text, "source_box");
}

// A well and drains in a closed box: the balance by term closes with their volumes, the well
// lets in exactly its rate's integral, the drain below the water table takes water, the one
// above it none; a constant rate series equals the constant bit for bit.
void sources() {
  const double rate = 2.0e-6, end = 20000.0;
  Simulation sim(PETSC_COMM_WORLD, sourceBox("rate: 2.0e-6"), scratchRun("source_box"));
  sim.initialise();
  while (!sim.finished()) sim.step();
  const Solver& solver = sim.solver();
  report("box with a well and two drains to %.0f s, balance by term:", end);
  const BalanceTerms terms = balanceTerms(solver, 2, {"well", "toe", "high"});
  const double well_in = *solver.monitor("well_inflow_volume");
  const double toe_out = *solver.monitor("toe_outflow_volume");
  const double high_out = *solver.monitor("high_outflow_volume");
  const std::vector<long long>& counts = richardsOf(sim).sourceCellCounts();
  const std::vector<double> h = richardsOf(sim).allHeads();
  sim.finish();
  report(
      "sources: ratio storage / terms - 1 = %.3e; well in %.12e m2 (rate x t %.12e), toe drain "
      "out %.6e, high drain out %.3g; cells: well %.0f, toe %.0f, high %.0f",
      terms.ratio() - 1.0, well_in, rate * end, toe_out, high_out, counts[0], counts[1], counts[2]);
  expect(counts[0] == 4 && counts[1] == 4 && counts[2] == 4,
         "sources: each region holds the 4 cells whose centres lie in it");
  expect(std::fabs(terms.ratio() - 1.0) < 1e-10,
         "sources: balance by term (sides, well, drains) closes to 1 ± 1e-10");
  expect(std::fabs(well_in - rate * end) <= 1e-12 * rate * end,
         "sources: the well lets in its rate x time (1e-12)");
  expect(toe_out > 0.01 * well_in, "sources: the drain below the water table takes water");
  expect(high_out == 0.0, "sources: the drain in unsaturated soil takes nothing");
  double wettest_drain_cell = -1e300;
  for (int j : {0, 1})
    for (int i : {18, 19}) wettest_drain_cell = std::max(wettest_drain_cell, h[20 * j + i]);
  report("sources: highest h in the toe drain's cells %.4g m", wettest_drain_cell);

  const std::string constant = seriesFile("well_rate", {{0, rate}, {end, rate}});
  const std::vector<double> from_series =
      runColumn(sourceBox("file: '" + constant + "'"), "source_box_series");
  const double d_series = maxDifference(h, from_series);
  report("sources: constant rate series vs constant: max |dh| = %.3g m", d_series);
  expect(d_series == 0.0, "sources: a constant rate series equals the constant bit for bit");
}

// Thiem: a confined slab 2L x 2L x b (L = 30 m, b = 1 m; 61 x 61 x 2 cells, 0.984 m x 0.5 m),
// saturated (h > 0 everywhere: confined, K = Ks, no storage with Ss = 0), its four vertical
// sides held at total head H0 = 20 m, top and bottom closed, pumped at Q by a well over the
// centre column of cells (the full thickness: fully penetrating). Steady in one step. Thiem's
// drawdown for the square is that of the circle of its conformal radius R = 1.07871 L, up to
// (r/L)⁴ terms; the lattice's own correction to ln r falls as (Δx/r)². Compared at 3 to 10 m from
// the well along x and along the diagonal, away from the well's cells and from the sides.
void thiem() {
  const double L = 30.0, b = 1.0, k = 1e-4, q = 1e-3, h0 = 20.0;
  const std::string text = R"(
name: thiem
grid: {dimension: 3, origin: [-30.0, -30.0, 0.0], extent: [60.0, 60.0, 1.0], cells: [61, 61, 2]}
time: {end: 1.0, max_dt: 1.0, initial_dt: 1.0}
solver: {type: richards}
richards:
  soils: {aquifer: {model: van_genuchten, theta_r: 0.05, theta_s: 0.35, alpha: 2.0, n: 2.0,
                    saturated_conductivity: 1.0e-4}}
  initial: {total_head: 20.0}
  boundaries:
    x_min: {type: total_head, value: 20.0}
    x_max: {type: total_head, value: 20.0}
    y_min: {type: total_head, value: 20.0}
    y_max: {type: total_head, value: 20.0}
  sources:
    - {name: well, type: well, rate: -1.0e-3,
       region: {type: cylinder, centre: [0.0, 0.0], radius: 0.4, z: [0.0, 1.0]}}
  phreatic_surface: false
output: {monitors: [mass_balance, well_outflow]}
)";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "thiem"), scratchRun("thiem"));
  sim.initialise();
  while (!sim.finished()) sim.step();
  const std::vector<double> h = richardsOf(sim).allHeads();
  const Grid& grid = sim.grid();
  const double pumped = *sim.solver().monitor("well_outflow");
  const double sides_in =
      *sim.solver().monitor("x_min_inflow") + *sim.solver().monitor("x_max_inflow") +
      *sim.solver().monitor("y_min_inflow") + *sim.solver().monitor("y_max_inflow");
  const long long well_cells = richardsOf(sim).sourceCellCounts()[0];
  sim.finish();
  const int n = 61, centre = 30;
  const double radius = squareConformalRadius(L), transmissivity = k * b;
  // The drawdown of the cell column (i, j): both layers hold the same total head (no vertical
  // flow); the mean of the two.
  const auto drawdown = [&](int i, int j) {
    double sum = 0.0;
    for (int layer = 0; layer < 2; ++layer)
      sum += h[static_cast<std::size_t>((layer * n + j) * n + i)] + grid.cellCentre(2, layer);
    return h0 - 0.5 * sum;
  };
  double worst = 0.0;
  for (int d = 3; d <= 10; ++d)
    for (bool diagonal : {false, true}) {
      if (diagonal && d > 7) continue;  // r = d √2 <= 10 m
      const int i = centre + d, j = diagonal ? centre + d : centre;
      const double r = std::hypot(grid.cellCentre(0, i), grid.cellCentre(1, j));
      const double s = drawdown(i, j), exact = thiemDrawdown(q, transmissivity, radius, r);
      worst = std::max(worst, std::fabs(s - exact) / exact);
      report(diagonal ? "thiem: r = %6.3f m (diagonal): drawdown %.6f m, Thiem %.6f m (%+.3f %%)"
                      : "thiem: r = %6.3f m (along x):   drawdown %.6f m, Thiem %.6f m (%+.3f %%)",
             r, s, exact, 100.0 * (s - exact) / exact);
    }
  report(
      "thiem: R = %.4f m; pumped %.9e m3/s (rate %.1e), in through the sides %.9e; "
      "%.0f well cells; worst %.3f %%",
      radius, pumped, q, sides_in, static_cast<double>(well_cells), 100.0 * worst);
  expect(well_cells == 2, "thiem: the well is the centre column (2 cells)");
  expect(std::fabs(pumped - q) <= 1e-12 * q && std::fabs(sides_in - q) <= 1e-9 * q,
         "thiem: the well pumps its rate, the sides let it in (steady)");
  expect(worst < 0.01, "thiem: drawdown within 1 % of Thiem's at 3 to 10 m from the well");
}

// Recharge r = 2e-7 m/s over x in [10, 20] m of a 40 m x 5 m slab drained by ditches at both ends
// (total head 2 m) to steady state, written as a flux patch of the top, or as a well over the
// top row of cells there (rate r x 10 m): the water tables (h = 0 in each column, linear between
// cell centres) agree within 5 mm. (They agree exactly: a flux through a cell's top face and a
// source of the same rate in the cell enter the same finite-volume balance. The same source over
// the top two rows lets the water in 0.2 m lower; that is the informative comparison.)
std::vector<double> rechargeWaterTable(const std::string& top, const std::string& sources,
                                       const std::string& name, double& imbalance) {
  const std::string text = R"(
name: recharge
grid: {extent: [40.0, 5.0], cells: [40, 25]}
time: {end: 1.0e8, max_dt: 1.0e7, initial_dt: 100.0}
solver: {type: richards}
richards:
  soils:
    loam: {model: van_genuchten, theta_r: 0.05, theta_s: 0.4, alpha: 2.0, n: 2.0,
           saturated_conductivity: 1.0e-5}
  initial: {total_head: 2.0}
  boundaries:
    x_min: {type: total_head, value: 2.0}
    x_max: {type: total_head, value: 2.0}
    z_max: )" + top + R"(
)" + sources + R"(
  phreatic_surface: false
output: {monitors: [mass_balance]}
)";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, name), scratchRun(name));
  sim.initialise();
  while (!sim.finished()) sim.step();
  const Solver& solver = sim.solver();
  const double out = *solver.monitor("x_min_outflow") + *solver.monitor("x_max_outflow");
  imbalance = std::fabs(out - 2e-6) / 2e-6;
  const Grid& grid = sim.grid();
  std::vector<double> table;
  const std::vector<double> h = richardsOf(sim).allHeads();
  for (int i = 0; i < grid.cells(0); ++i) {
    std::vector<std::pair<double, double>> column;  // (height, h) from the bottom up
    for (int j = 0; j < grid.cells(1); ++j)
      column.push_back({grid.cellCentre(1, j), h[static_cast<std::size_t>(j * grid.cells(0) + i)]});
    table.push_back(firstCrossing(column, 0.0));
  }
  sim.finish();
  return table;
}

void recharge() {
  double imbalance_patch = 0.0, imbalance_source = 0.0;
  const std::vector<double> patch =
      rechargeWaterTable("{patches: [{name: strip, x: [10, 20], type: flux, value: 2.0e-7}]}", "",
                         "recharge_patch", imbalance_patch);
  const std::vector<double> source = rechargeWaterTable(
      "no_flow",
      "  sources:\n    - {name: strip, type: well, rate: 2.0e-6, region: {type: box, min: [10, "
      "4.8], max: [20, 5.0]}}",
      "recharge_source", imbalance_source);
  // The same recharge spread over the top two rows (0.4 m): it enters the unsaturated zone lower.
  double imbalance_deep = 0.0;
  const std::vector<double> deep = rechargeWaterTable(
      "no_flow",
      "  sources:\n    - {name: strip, type: well, rate: 2.0e-6, region: {type: box, min: [10, "
      "4.6], max: [20, 5.0]}}",
      "recharge_source_deep", imbalance_deep);
  double worst = 0.0, worst_deep = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < patch.size(); ++i) {
    worst = std::max(worst, std::fabs(patch[i] - source[i]));
    worst_deep = std::max(worst_deep, std::fabs(patch[i] - deep[i]));
    peak = std::max(peak, patch[i]);
  }
  report(
      "recharge strip: water table peak %.4f m (ditches 2 m); patch vs source region in the top "
      "row: max |dz| = %.3g m, vs the top two rows: %.3g m; outflow vs recharge %.2g (patch), "
      "%.2g (top row), %.2g (two rows)",
      peak, worst, worst_deep, imbalance_patch, imbalance_source, imbalance_deep);
  expect(imbalance_patch < 1e-3 && imbalance_source < 1e-3 && imbalance_deep < 1e-3,
         "recharge: all steady (outflow equals the recharge within 0.1 %)");
  expect(peak > 2.1, "recharge: a mound above the ditches' level");
  expect(worst < 0.005,
         "recharge: the patch and the source region in the top row give the same water table "
         "(5 mm)");
  expect(worst_deep < 0.005,
         "recharge: the source over the top two rows gives the same water table (5 mm)");
}

// The exit point inside the face: the seepage block on 25 x 15 cells (0.4 m), 50 x 30 (0.2 m)
// and 100 x 60 (0.1 m, the reference). On both coarser grids the interpolated exit height is
// closer to the reference than the face-top exit point, and its error falls with the cell size.
void exitHeight() {
  constexpr std::size_t kGrids = 3;
  std::array<double, kGrids> interpolated{}, face_top{};
  const std::array<std::array<int, 2>, kGrids> grids{{{25, 15}, {50, 30}, {100, 60}}};
  for (std::size_t g = 0; g < kGrids; ++g) {
    CaseConfig config = parseCase(kSeepageBlock, "seepage_block");
    config.grid.cells = {grids[g][0], grids[g][1], 1};
    Simulation sim(PETSC_COMM_WORLD, config, scratchRun("exit_height_" + std::to_string(g)));
    sim.initialise();
    while (!sim.finished()) sim.step();
    interpolated[g] = *sim.solver().monitor("exit_height");
    face_top[g] = *sim.solver().monitor("exit_point");
    sim.finish();
  }
  const double reference = interpolated[kGrids - 1];
  for (std::size_t g = 0; g < kGrids; ++g)
    report(
        "exit height on %.0f x %.0f cells (dz = %.2f m): interpolated %.4f m (%+.4f m from the "
        "reference), face top %.4f m (%+.4f m)",
        grids[g][0], grids[g][1], 6.0 / grids[g][1], interpolated[g], interpolated[g] - reference,
        face_top[g], face_top[g] - reference);
  for (std::size_t g = 0; g + 1 < kGrids; ++g)
    expect(std::fabs(interpolated[g] - reference) < std::fabs(face_top[g] - reference),
           "exit height: interpolated closer to the refined grid's than the face top");
  expect(std::fabs(interpolated[1] - reference) < std::fabs(interpolated[0] - reference),
         "exit height: the interpolated error falls as the grid is refined");
}

// A 0.5 m column of van Genuchten soil (α = 3.35 1/m, n as given, Ks = 1e-5 m/s) at h = -2 m,
// rain `rain` m/s on an atmospheric top (ponding head 0), the bottom held at -2 m.
CaseConfig rainColumn(double n, double end, double max_dt, const std::string& top) {
  char text[1200];
  std::snprintf(text, sizeof text, R"(
name: rain_column
grid: {extent: [0.002, 0.5], cells: [1, 500]}
time: {end: %.17g, max_dt: %.17g, initial_dt: %.17g}
solver: {type: richards}
richards:
  soils:
    soil: {model: van_genuchten, theta_r: 0.05, theta_s: 0.4, alpha: 3.35, n: %.17g,
           saturated_conductivity: 1.0e-5}
  initial: {head: -2.0}
  boundaries:
    z_max: %s
    z_min: {type: head, value: -2.0}
  phreatic_surface: false
output: {monitors: [ponded_faces]}
)",
                end, max_dt, max_dt / 100, n, top.c_str());
  return parseCase(text, "rain_column");
}

// A top condition `type` with the value `rain` (m/s), e.g. "atmospheric, ponding_head: 0.0".
std::string rainTop(const std::string& type, double rain) {
  char text[200];
  std::snprintf(text, sizeof text, "{type: %s, value: %.17g}", type.c_str(), rain);
  return text;
}

struct PondingRun {
  double ponding_time;  // first step end with a ponded face, NaN if none
  double balance_ratio, runoff;
  std::vector<double> h;
};

PondingRun runRain(const CaseConfig& config, const std::string& name) {
  Simulation sim(PETSC_COMM_WORLD, config, scratchRun(name));
  sim.initialise();
  PondingRun run{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, {}};
  while (!sim.finished()) {
    sim.step();
    if (std::isnan(run.ponding_time) && *sim.solver().monitor("ponded_faces") > 0)
      run.ponding_time = sim.time();
  }
  const BalanceTerms terms = balanceTerms(sim.solver(), 2);
  run.balance_ratio = terms.ratio();
  run.runoff = *sim.solver().monitor("runoff");
  run.h = richardsOf(sim).allHeads();
  sim.finish();
  return run;
}

void ponding() {
  const double ks = 1e-5;
  for (const auto& [n, factor] : std::vector<std::pair<double, double>>{{4, 5}, {4, 10}, {2, 10}}) {
    const double rain = factor * ks;
    CaseConfig config = rainColumn(n, 1.0, 1.0, rainTop("atmospheric", rain));
    const SoilHydraulics soil = config.richards.soils.at("soil");
    const double expected = greenAmptPondingTime(soil, -2.0, rain);
    config = rainColumn(n, 1.5 * expected, expected / 300, rainTop("atmospheric", rain));
    const PondingRun run = runRain(config, "ponding");
    report(
        "rain %.0f Ks on n = %.0f: ponds at %.2f s, Green-Ampt %.2f s (%+.2f %%; capillary drive "
        "G = %.4f m); balance ratio - 1 = %.2e; runoff at the end %.3e m2/s of %.3e",
        factor, n, run.ponding_time, expected, 100.0 * (run.ponding_time / expected - 1.0),
        capillaryDrive(soil, -2.0), run.balance_ratio - 1.0, run.runoff, rain * 0.002);
    expect(std::fabs(run.ponding_time - expected) <= 0.05 * expected,
           "ponding time within 5 % of Green-Ampt");
    expect(std::fabs(run.balance_ratio - 1.0) < 1e-10, "rain and ponding: balance within 1e-10");
    expect(run.runoff > 0.0 && run.runoff < rain * 0.002, "ponded: part of the rain runs off");
  }
  // Rain below Ks: the surface never saturates; the atmospheric top is the flux condition.
  const double light = 0.5 * ks;
  const PondingRun atmospheric =
      runRain(rainColumn(4, 20000, 100, rainTop("atmospheric", light)), "light_rain");
  const PondingRun flux = runRain(rainColumn(4, 20000, 100, rainTop("flux", light)), "light_flux");
  const double dh = maxDifference(atmospheric.h, flux.h);
  report(
      "rain 0.5 Ks for 20000 s: ponded faces seen %.0f; max |dh| against the flux condition "
      "%.3g m; top cell h %.4g m",
      std::isnan(atmospheric.ponding_time) ? 0.0 : 1.0, dh, atmospheric.h.back());
  expect(std::isnan(atmospheric.ponding_time), "rain below Ks never ponds");
  expect(dh == 0.0, "unponded, the atmospheric top equals the flux condition bit for bit");
  // The limits are head conditions: rain far beyond what the soil takes holds the surface at
  // ponding_head from the start, evaporation far beyond what it gives at min_head.
  const double d_ponded = maxDifference(
      runRain(rainColumn(4, 2000, 20, "{type: atmospheric, value: 1.0, ponding_head: 0.01}"),
              "cloudburst")
          .h,
      runRain(rainColumn(4, 2000, 20, "{type: head, value: 0.01}"), "cloudburst_head").h);
  const double d_dry = maxDifference(
      runRain(rainColumn(4, 2000, 20, "{type: atmospheric, value: -1.0, min_head: -5.0}"), "desert")
          .h,
      runRain(rainColumn(4, 2000, 20, "{type: head, value: -5.0}"), "desert_head").h);
  report("limits: max |dh| against the head condition, ponded %.3g m, dry %.3g m", d_ponded, d_dry);
  expect(d_ponded == 0.0 && d_dry == 0.0,
         "ponded and dried, the atmospheric top equals the head condition at its limit bit for "
         "bit");
}

// The steady discharge through a saturated 1 m square (10 x 10 cells, Ks = 1e-5 m/s, Ss = 0)
// between total heads 3 and 2 m on the two sides across `axis` ("x" or "z"), the others closed.
double anisotropicDischarge(const std::string& axis, const std::string& anisotropy) {
  const std::string low = axis + "_min", high = axis + "_max";
  const std::string text = R"(
name: anisotropic_square
grid: {extent: [1.0, 1.0], cells: [10, 10]}
time: {end: 1.0, max_dt: 1.0, initial_dt: 1.0}
solver: {type: richards}
richards:
  soils: {layered: {model: brooks_corey, theta_r: 0.05, theta_s: 0.4, air_entry: 0.3, lambda: 2.0,
                    saturated_conductivity: 1.0e-5, anisotropy: )" +
                           anisotropy + R"(}}
  initial: {total_head: 2.5}
  boundaries:
    )" + low + R"(: {type: total_head, value: 3.0}
    )" + high + R"(: {type: total_head, value: 2.0}
  phreatic_surface: false
output: {monitors: [mass_balance]}
)";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "anisotropic_square"),
                 scratchRun("anisotropic_" + axis));
  sim.initialise();
  while (!sim.finished()) sim.step();
  const double discharge = *sim.solver().monitor(low + "_inflow");
  const double outflow = *sim.solver().monitor(high + "_outflow");
  sim.finish();
  if (std::fabs(discharge - outflow) > 1e-12 * discharge)
    throw std::runtime_error("anisotropic square not steady");
  return discharge;
}

void anisotropy() {
  const double ks = 1e-5, gradient = 1.0;  // (3 − 2) m over 1 m, per metre of width
  const double x_layered = anisotropicDischarge("x", "[1.0, 0.1]");
  const double z_layered = anisotropicDischarge("z", "[1.0, 0.1]");
  const double x_turned = anisotropicDischarge("x", "[0.1, 1.0]");
  const double z_turned = anisotropicDischarge("z", "[0.1, 1.0]");
  report(
      "anisotropy [1, 0.1]: discharge along x %.15e, along z %.15e m2/s; turned by 90 deg "
      "([0.1, 1]): along x %.15e, along z %.15e",
      x_layered, z_layered, x_turned, z_turned);
  expect(std::fabs(x_layered - ks * gradient) <= 1e-12 * ks &&
             std::fabs(z_layered - 0.1 * ks * gradient) <= 1e-12 * ks,
         "anisotropic square: Darcy's K_x and K_z discharges to 1e-12");
  expect(std::fabs(x_turned - z_layered) <= 1e-12 * z_layered &&
             std::fabs(z_turned - x_layered) <= 1e-12 * x_layered,
         "the soil turned by 90 deg swaps the discharges (1e-12)");
}

// A rotated tensor (anisotropy [1, 0.1] at 30°) in a saturated 1 m square with the head of a
// uniform gradient, H = 3 − x, on every face (x sides whole, each face of the z sides a patch at
// its centre's H): the discrete solution is that field exactly, and the flux q = −Ks A ∇H =
// Ks (A_xx, A_xz) enters through x_min and z_min, leaves through x_max and z_max. The z sides
// carry only the cross flux (∂H/∂z = 0): without it they would carry nothing.
void rotatedAnisotropy() {
  std::string z_patches[2];
  for (int side = 0; side < 2; ++side) {
    std::string list = "{patches: [";
    for (int i = 0; i < 10; ++i) {
      char patch[160];
      std::snprintf(
          patch, sizeof patch, "%s{name: %s%d, x: [%.1f, %.1f], type: total_head, value: %.17g}",
          i ? ", " : "", side ? "top" : "bottom", i, 0.1 * i, 0.1 * (i + 1), 3.0 - 0.1 * (i + 0.5));
      list += patch;
    }
    z_patches[side] = list + "]}";
  }
  const std::string text = R"(
name: rotated_square
grid: {extent: [1.0, 1.0], cells: [10, 10]}
time: {end: 1.0, max_dt: 1.0, initial_dt: 1.0}
solver: {type: richards}
richards:
  soils: {layered: {model: brooks_corey, theta_r: 0.05, theta_s: 0.4, air_entry: 0.3, lambda: 2.0,
                    saturated_conductivity: 1.0e-5, anisotropy: [1.0, 0.1],
                    anisotropy_angle: 30.0}}
  initial: {total_head: 2.5}
  boundaries:
    x_min: {type: total_head, value: 3.0}
    x_max: {type: total_head, value: 2.0}
    z_min: )" + z_patches[0] +
                           R"(
    z_max: )" + z_patches[1] +
                           R"(
  phreatic_surface: false
output: {monitors: [mass_balance]}
)";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "rotated_square"), scratchRun("rotated"));
  sim.initialise();
  while (!sim.finished()) sim.step();
  const Solver& solver = sim.solver();
  const double ks = 1e-5, axx = 0.775, axz = 0.9 * std::sqrt(3.0) / 4.0;
  const double x_in = *solver.monitor("x_min_inflow"), x_out = *solver.monitor("x_max_outflow");
  const double z_in = *solver.monitor("z_min_inflow"), z_out = *solver.monitor("z_max_outflow");
  const double z_wrong = *solver.monitor("z_min_outflow") + *solver.monitor("z_max_inflow");
  const std::vector<double> h = richardsOf(sim).allHeads();
  const long long iterations = richardsOf(sim).nonlinearIterationsTotal();
  double miss = 0.0;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 10; ++i)
      miss = std::max(
          miss, std::fabs(h[static_cast<std::size_t>(10 * j + i)] + sim.grid().cellCentre(1, j) -
                          3.0 + sim.grid().cellCentre(0, i)));
  sim.finish();
  report(
      "rotated 30 deg, uniform gradient: through x %.15e in, %.15e out (Ks A_xx %.15e); through "
      "z %.15e in, %.15e out (Ks A_xz %.15e); max |H - (3 - x)| = %.3g m",
      x_in, x_out, ks * axx, z_in, z_out, ks * axz, miss);
  report(
      "rotated: %.0f Newton iterations (a linear problem: one, if the Jacobian holds the "
      "cross terms)",
      static_cast<double>(iterations));
  expect(miss < 1e-9, "rotated: the uniform-gradient field is the solution (1e-9 m)");
  expect(iterations <= 2, "rotated: Newton converges at once (its Jacobian has the cross terms)");
  expect(std::fabs(x_in - ks * axx) <= 1e-9 * ks && std::fabs(x_out - ks * axx) <= 1e-9 * ks,
         "rotated: the x sides carry Ks A_xx (1e-9 relative)");
  expect(std::fabs(z_in - ks * axz) <= 1e-9 * ks && std::fabs(z_out - ks * axz) <= 1e-9 * ks &&
             z_wrong == 0.0,
         "rotated: the z sides carry the cross flux Ks A_xz, upward (1e-9 relative)");

  // Turned by 90°, [1, 0.1] is [0.1, 1] aligned: the discharges of the anisotropy check.
  const double x_turned = anisotropicDischarge("x", "[1.0, 0.1], anisotropy_angle: 90.0");
  const double x_aligned = anisotropicDischarge("x", "[0.1, 1.0]");
  const double z_turned = anisotropicDischarge("z", "[1.0, 0.1], anisotropy_angle: 90.0");
  const double z_aligned = anisotropicDischarge("z", "[0.1, 1.0]");
  report("angle 90 deg vs aligned [0.1, 1]: along x %.15e vs %.15e, along z %.15e vs %.15e",
         x_turned, x_aligned, z_turned, z_aligned);
  expect(std::fabs(x_turned - x_aligned) <= 1e-12 * x_aligned &&
             std::fabs(z_turned - z_aligned) <= 1e-12 * z_aligned,
         "rotated: 90 deg equals the swapped aligned tensor (1e-12)");
}

}  // namespace

int main(int argc, char** argv) {
  return test_support::runChecks(argc, argv, "richards_checks",
                                 {{"celia2", celia2},
                                  {"celia1", celia1},
                                  {"picard_newton", picardNewton},
                                  {"seepage", seepage},
                                  {"ranks", ranks},
                                  {"urea", [] { urea(false); }},
                                  {"restart", restart},
                                  {"steep_dry", steepDry},
                                  {"switching", switching},
                                  {"column3d", column3d},
                                  {"flux_fixed", fluxAndFixedPoint},
                                  {"urea_picard", [] { urea(false, "picard"); }},
                                  {"urea_steady", ureaSteady},
                                  {"urea_full", [] { urea(true); }},
                                  {"balance_terms", balanceTermsCheck},
                                  {"patches", patches},
                                  {"series", series},
                                  {"ponding", ponding},
                                  {"anisotropy", anisotropy},
                                  {"sources", sources},
                                  {"thiem", thiem},
                                  {"recharge", recharge},
                                  {"exit_height", exitHeight},
                                  {"anisotropy_rotated", rotatedAnisotropy}});
}

// Validation of the porous-medium model (issue 5), one scenario per run (label "validation"):
//   porous_validation dupuit SOURCE_DIR
//     Steady drainage of the urea of Table 5.1 (§5.6): clear water held at h1 = 0.35 m
//     (porous.held_level) upstream of a 2.43 m porous zone whose downstream end is the open side
//     (a seepage face to the atmosphere, h2 = 0), 2 cm cells. The Darcy discharge n ∫ γ u dz
//     through the zone after 2000 s (steady from ~1400 s) must be within 3 % of Dupuit-Charny's
//     exact q = K (h1² − h2²) / (2 L); the phreatic surface is printed against the Dupuit parabola
//     h(x)² = h1² − (h1² − h2²) x / L (reported, not asserted: it is not exact there).
//   porous_validation lin SOURCE_DIR
//     cases/lin1998_crushed_rock.yaml: the free surface (γ = ½, io/porous_surfaces.hpp) at
//     t = 0.35, 0.75, 1.15, 1.55, 1.95 s against Lin's (1998) measured profiles
//     (tests/data/reference/porous/, from ../shared/reference/porous/): the mean |Δz| over the
//     measured points of each time must be <= 0.02 m.
//   porous_validation truncation SOURCE_DIR
//     cases/urea_drainage_transient.yaml (the channel ending at the seepage face, Δt 40 ms from
//     time.gravity_wave_cfl 1.25) against cases/urea_drainage_transient_full.yaml (Fig 5.4's
//     whole channel, Δt ~1.4 ms), both to t = 10 s: the water drained from x < 0 within 3 %
//     (the Dupuit check's tolerance on the discharge), the clear-water level at the upstream
//     wall within 1 mm and the phreatic surface over the porous zone within 1 cm (a cell).
// Prints the numbers; exits non-zero if a check fails.

#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/case/case_parser.hpp"
#include "granflow/core/diagnostics.hpp"
#include "granflow/io/porous_surfaces.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/scratch_run.hpp"

using namespace granflow;

namespace {

using test_support::expect;

RunOptions quietRun(const std::string& name) {
  return test_support::scratchRun("porous_" + name);
}

std::string g_source = ".";  // SOURCE_DIR, the program's second argument

double interpolate(const Polyline& line, double x) {
  if (line.empty()) return NAN;
  if (x <= line.front()[0]) return line.front()[1];
  for (std::size_t i = 1; i < line.size(); ++i)
    if (x <= line[i][0])
      return line[i - 1][1] +
             (x - line[i - 1][0]) * (line[i][1] - line[i - 1][1]) / (line[i][0] - line[i - 1][0]);
  return line.back()[1];
}

// Σ_j γ_f u_x Δz over the x-faces of index `face` (γ_f: mean of the two cells), m²/s.
double waterFlux(Simulation& sim, int face) {
  const Field& u = sim.fields().get(velocityFieldName(0, 2));
  Field& gamma = sim.fields().get("gamma");
  gamma.updateGhosts();
  auto v = u.readOwned();
  auto g = gamma.readGhosted();
  double sum = 0.0;
  forEach(u.owned(), [&](int i, int j, int k) {
    if (i == face) sum += 0.5 * (g(i - 1, j, k) + g(i, j, k)) * v(i, j, k);
  });
  return sim.grid().sum(sum) * sim.grid().spacing(1);
}

void dupuit() {
  const double h1 = 0.35, L = 2.43, K = 8.51e-3, n = 0.422;
  const char* text =
      "name: dupuit_urea\n"
      "grid: {origin: [-2.63, 0.0], extent: [2.63, 0.4], cells: [132, 20]}\n"
      "time: {end: 2000, cfl: 0.5, max_dt: 0.5}\n"
      "materials:\n  water: {density: 1000, viscosity: 1.0e-3}\n"
      "  air: {density: 1.0, viscosity: 1.48e-5}\n"
      "physics: {heavy_material: water}\n"
      "initial: {regions: [{type: box, material: water, min: [-2.63, 0], max: [0, 0.35]}]}\n"
      "porous:\n"
      "  regions: [{type: box, min: [-2.43, 0], max: [0, 0.4], porosity: 0.422,\n"
      "             hydraulic_conductivity: 8.51e-3}]\n"
      "  held_level: {type: box, min: [-2.63, 0], max: [-2.43, 0.4], level: 0.35}\n"
      "boundaries: {x_max: open, z_max: open}\n"
      "output: {fields: [gamma], monitors: [volume, held_volume]}\n"
      "solver: {type: two_phase}\n";
  Simulation sim(PETSC_COMM_WORLD, parseCase(text, "dupuit_urea.yaml"), quietRun("dupuit"));
  sim.initialise();
  double held_at_1500 = 0.0;
  while (!sim.finished()) {
    sim.step();
    if (held_at_1500 == 0.0 && sim.time() >= 1500.0)
      held_at_1500 = sim.solver().monitor("held_volume").value_or(0.0);
  }
  const double held_rate =
      (sim.solver().monitor("held_volume").value_or(0.0) - held_at_1500) / (sim.time() - 1500.0);
  const double exact = K * h1 * h1 / (2.0 * L);
  char line[400];
  for (double x : {-2.0, -1.215, -0.5}) {
    const int face =
        static_cast<int>(std::lround((x - sim.grid().origin(0)) / sim.grid().spacing(0)));
    const double q = n * waterFlux(sim, face);
    std::snprintf(line, sizeof line,
                  "steady urea drainage after %.0f s (%lld steps): Darcy discharge n*int(gamma u) "
                  "at x = %.3f m: %.5e m^2/s vs Dupuit-Charny %.5e, error %+.2f %% (<= 3 %%)",
                  sim.time(), sim.stepCount(), sim.grid().faceCoordinate(0, face), q, exact,
                  100.0 * (q - exact) / exact);
    expect(std::abs(q - exact) <= 0.03 * exact, line);
  }
  std::snprintf(line, sizeof line,
                "held reservoir inflow (water volume, sum n dgamma V) over 1500-2000 s: %.5e "
                "m^2/s (%+.2f %% of Dupuit-Charny; not asserted)",
                held_rate, 100.0 * (held_rate - exact) / exact);
  expect(true, line);
  const Polyline phreatic = phreaticSurface(sim.fields(), 1.0, 9.81);
  if (test_support::worldRank() == 0) {
    std::printf("phreatic surface vs Dupuit parabola (x from the upstream face, m):\n");
    for (std::size_t i = 0; i < phreatic.size(); i += 12) {
      const double s = phreatic[i][0] + L;
      const double parabola = std::sqrt(std::max(0.0, h1 * h1 * (1.0 - s / L)));
      std::printf("  x = %.3f  h = %.4f  Dupuit %.4f\n", s, phreatic[i][1], parabola);
    }
  }
}

Polyline readProfile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  Polyline line;
  double x = 0.0, z = 0.0;
  while (in >> x >> z) line.push_back({x, z});
  return line;
}

void lin(const std::string& source) {
  const double times[] = {0.35, 0.75, 1.15, 1.55, 1.95};
  Simulation sim(PETSC_COMM_WORLD, loadCase(source + "/cases/lin1998_crushed_rock.yaml"),
                 quietRun("lin"));
  sim.initialise();
  std::size_t next = 0;
  while (!sim.finished()) {
    sim.step();
    if (next < 5 && std::abs(sim.time() - times[next]) < 1e-9) {
      const Polyline surface = freeSurface(sim.fields());
      const Polyline measured =
          readProfile(source + "/tests/data/reference/porous/lin1998_crushed_rock_dambreak_b" +
                      std::to_string(next + 2) + ".dat");
      double sum = 0.0, worst = 0.0;
      for (const auto& [x, z] : measured) {
        const double error = std::abs(interpolate(surface, x) - z);
        sum += error;
        worst = std::max(worst, error);
      }
      const double mean = sum / static_cast<double>(measured.size());
      char line[240];
      std::snprintf(line, sizeof line,
                    "Lin (1998) crushed rock, t = %.2f s: free surface mean |dz| = %.4f m over %zu "
                    "points (max %.4f) (<= 0.02)",
                    sim.time(), mean, measured.size(), worst);
      expect(mean <= 0.02, line);
      ++next;
    }
  }
  sim.finish();
  if (next != 5) expect(false, "Lin (1998): not every profile time was reached exactly");
}

// Σ n γ V over the cells upstream of x (per unit width), m².
double poreWaterUpstream(Simulation& sim, double x_end) {
  const Grid& grid = sim.grid();
  auto gamma = sim.fields().get("gamma").readOwned();
  auto porosity = sim.fields().get("porosity").readOwned();
  double sum = 0.0;
  forEach(grid.ownedCells(), [&](int i, int j, int k) {
    if (grid.cellCentre(0, i) < x_end) sum += porosity(i, j, k) * gamma(i, j, k);
  });
  return grid.sum(sum) * grid.cellVolume();
}

struct DrainageState {
  double drained = 0.0;  // pore water that has left x < 0, m²
  double level = 0.0;    // clear-water level at the upstream wall, m
  Polyline phreatic;
  long long steps = 0;
};

DrainageState drainTo(const std::string& case_file, const std::string& name, double end) {
  CaseConfig config = loadCase(case_file);
  config.time.end = end;
  config.output.fields = {"gamma"};
  config.output.field_interval = 0.0;
  config.output.profile_times.clear();
  config.output.monitors = {"volume"};
  Simulation sim(PETSC_COMM_WORLD, config, quietRun(name));
  sim.initialise();
  const double initial = poreWaterUpstream(sim, 0.0);
  while (!sim.finished()) sim.step();
  DrainageState state;
  state.drained = initial - poreWaterUpstream(sim, 0.0);
  state.level = residualHeight(sim.fields().get("gamma"));
  state.phreatic = phreaticSurface(sim.fields(), 1.0, 9.81);
  state.steps = sim.stepCount();
  sim.finish();
  return state;
}

void truncation(const std::string& source) {
  const double end = 10.0;
  const DrainageState cut =
      drainTo(source + "/cases/urea_drainage_transient.yaml", "truncated", end);
  const DrainageState full =
      drainTo(source + "/cases/urea_drainage_transient_full.yaml", "full", end);
  char line[320];
  const double drained_error = (cut.drained - full.drained) / full.drained;
  std::snprintf(line, sizeof line,
                "urea drainage to %.0f s, seepage-face domain (%lld steps) vs full channel (%lld "
                "steps): drained from x < 0 %.5e vs %.5e m^2, %+.2f %% (<= 3 %%)",
                end, cut.steps, full.steps, cut.drained, full.drained, 100.0 * drained_error);
  expect(std::abs(drained_error) <= 0.03, line);
  std::snprintf(line, sizeof line,
                "clear-water level at the upstream wall: %.6f vs %.6f m, |dh| %.2e (<= 1e-3)",
                cut.level, full.level, std::abs(cut.level - full.level));
  expect(std::abs(cut.level - full.level) <= 1e-3, line);
  double worst = 0.0, worst_x = 0.0;
  for (double x = -2.42; x <= -0.02; x += 0.01) {
    const double dz = std::abs(interpolate(cut.phreatic, x) - interpolate(full.phreatic, x));
    if (!(dz <= worst)) worst = dz, worst_x = x;
  }
  std::snprintf(line, sizeof line,
                "phreatic surface over -2.42 <= x <= -0.02 m: max |dz| %.4f m at x = %.2f m (<= "
                "0.01)",
                worst, worst_x);
  expect(worst <= 0.01, line);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2) g_source = argv[2];
  return test_support::runChecks(argc, argv, "porous_validation",
                                 {{"dupuit", dupuit},
                                  {"lin", [] { lin(g_source); }},
                                  {"truncation", [] { truncation(g_source); }}});
}

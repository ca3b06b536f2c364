// Verification of the two-phase solver through the library (run under mpirun on 1 and 2 ranks):
//   - hydrostatic water under air (1000:1), 2-D and 3-D, open top: after 1 s max |u| <= 1e-8 m/s
//     and the bed pressure within 1e-6 relative of ρ_w g h_w + ρ_a g h_a (issue 3);
//   - a closed box of water under air stays at rest too (pure-Neumann pressure, null space);
//   - a gate of blocked faces holds a water column: no flux through it after 0.2 s.
// Prints "N passed, M failed"; exits non-zero on any failure.

#include <petscsys.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "granflow/case/case_parser.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/solvers/two_phase_ns.hpp"
#include "granflow/util/petsc_error.hpp"

using namespace granflow;

namespace {

int g_passed = 0, g_failed = 0;

void expect(bool ok, const std::string& what) {
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (ok) {
    ++g_passed;
  } else {
    ++g_failed;
  }
  if (rank == 0) std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
}

std::string tankCase(int dimension, const std::string& top, double end) {
  const bool three = dimension == 3;
  std::string text = "name: tank\ngrid:\n  dimension: " + std::to_string(dimension) + "\n";
  text += three ? "  extent: [0.2, 0.1, 0.5]\n  cells: [10, 5, 25]\n"
                : "  extent: [0.2, 0.5]\n  cells: [20, 50]\n";
  text += "time: {end: " + std::to_string(end) + ", cfl: 0.5, max_dt: 0.01}\n";
  text +=
      "materials:\n  water: {density: 1000, viscosity: 1.0e-3}\n"
      "  air: {density: 1.0, viscosity: 1.8e-5}\n";
  text +=
      three ? "initial: {regions: [{type: box, material: water, min: [0, 0, 0], "
              "max: [0.2, 0.1, 0.3]}]}\n"
            : "initial: {regions: [{type: box, material: water, min: [0, 0], max: [0.2, 0.3]}]}\n";
  text += "boundaries: {z_max: " + top + "}\noutput: {fields: [gamma], monitors: [volume]}\n";
  text += "solver: {type: two_phase}\n";
  return text;
}

double maxSpeed(Simulation& sim) {
  double worst = 0.0;
  for (int a = 0; a < sim.grid().dimension(); ++a) {
    const Field& u = sim.fields().get(velocityFieldName(a, sim.grid().dimension()));
    auto v = u.readOwned();
    forEach(u.owned(), [&](int i, int j, int k) { worst = std::max(worst, std::abs(v(i, j, k))); });
  }
  return sim.grid().max(worst);
}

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

void hydrostatic(int dimension, const std::string& top) {
  RunOptions options;
  options.output_folder =
      std::filesystem::temp_directory_path() / ("gf_hydro_" + std::to_string(dimension) + top);
  options.force = true;
  options.echo_log = false;
  Simulation sim(PETSC_COMM_WORLD, parseCase(tankCase(dimension, top, 1.0), "tank.yaml"), options);
  sim.initialise();
  while (!sim.finished()) sim.step();
  sim.finish();
  const std::string label = std::to_string(dimension) + "-D hydrostatic, top " + top;
  const double speed = maxSpeed(sim);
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

// A water column held by a full-height gate (blocked x-faces at x = 0.1) in a tank open on top.
void gateHoldsWater() {
  RunOptions options;
  options.output_folder = std::filesystem::temp_directory_path() / "gf_gate";
  options.force = true;
  options.echo_log = false;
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
  sim.initialise();
  while (!sim.finished()) sim.step();
  sim.finish();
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

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  usePetscExceptions();
  int status = 0;
  try {
    hydrostatic(2, "open");
    hydrostatic(3, "open");
    hydrostatic(2, "no_slip");
    gateHoldsWater();
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (rank == 0) std::printf("two_phase_checks: %d passed, %d failed\n", g_passed, g_failed);
    status = g_failed == 0 ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "two_phase_checks: %s\n", error.what());
    status = 1;
  }
  PetscFinalize();
  return status;
}

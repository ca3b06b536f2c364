// Bagnold flow of a μ(I) layer down an incline (issue 4 verification): runs
// cases/bagnold_incline.yaml at several vertical resolutions to a steady state and compares the
// velocity profile with the exact solution (../shared/reference/README.md, there for grains in
// vacuum, here with the air of the case in their pores):
//   u(z) = (2/3) (I_α/d) sqrt((ρ − ρ_a) g cos α / ρ_p) [h^{3/2} − (h − z)^{3/2}],
//   μ(I_α) = tan α ρ/(ρ − ρ_a)                                                      (eq 4.19)
// with I_α = I0 (μ − μs)/(μs + Δμ − μ) from (4.19) solved for I. The friction acts on the
// pressure in excess of the pore air's (physics/rheology.hpp), (ρ − ρ_a) g cos α (h − z), while
// the whole weight drives the shear, ρ g sin α (h − z). ρ_a = 0 (and ρ = ρ_p) is the reference's
// form; the case's ρ_a = 1e-3 ρ changes μ by 0.1 % and u by 0.9 %, three times the error at 32
// cells.
//
// Error norms as Gerris's OutputErrorNorm in its test poiseuille/bagnold (absolute, not relative,
// volume-weighted over the cells): with e_j = u_j − u(z_j) at the cell centres z_j of the x-faces
// (averaged along the periodic x, where u is uniform),
//   L1 = Σ |e_j| / N,   L2 = sqrt(Σ e_j² / N),   L∞ = max |e_j|,
// in units of sqrt(g h) (g = h = 1 in the case). Gerris (its error.ref, 8/16/32/64 cells):
// L2 = 3.88e-2, 1.22e-2, 3.39e-3, 9.01e-4.
//
// Steadiness: the run continues past `end` (default: the case's) for another `window` (default 10)
// and reports the drift max_j |Δu_j| over it; from rest the profile relaxes with an e-folding time
// of about 32, so the distance to the steady state is about 3 drifts.
// Environment: GF_BAGNOLD_PROFILE=1 prints the final profiles (u, p, η, ‖D‖, γ by row),
// GF_BAGNOLD_HISTORY=1 the surface and bed velocities every 5 time units.
//
// usage: bagnold_incline CASE [--cells 8,16,32,64] [--end T] [--window W] [--max-dt DT]
//                             [--splitting standard|incremental]
//                             [--check L2_AT_32 MIN_ORDER MAX_DRIFT]
// --check: exit 1 unless L2(32 cells) <= L2_AT_32, the observed L2 order between successive
// resolutions from 16 cells up is >= MIN_ORDER, and every drift is <= MAX_DRIFT.

#include <petscsys.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "granflow/case/case_parser.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/solvers/phase_transport.hpp"
#include "granflow/solvers/solver.hpp"
#include "granflow/util/petsc_error.hpp"

using namespace granflow;

namespace {

struct Norms {
  int cells = 0;
  double l1 = 0, l2 = 0, linf = 0, drift = 0, seconds = 0;
  long long steps = 0;
};

// Row averages of a field (u_x: the faces of each cell row, averaged along x).
std::vector<double> rowAverage(Simulation& sim, const std::string& name) {
  const Grid& grid = sim.grid();
  const int rows = grid.cells(grid.verticalAxis());
  std::vector<double> sum(static_cast<std::size_t>(rows), 0.0);
  const Field& u = sim.fields().get(name);
  auto v = u.readOwned();
  forEach(u.owned(), [&](int i, int j, int k) {
    sum[static_cast<std::size_t>(grid.dimension() == 2 ? j : k)] += v(i, j, k);
  });
  MPI_Allreduce(MPI_IN_PLACE, sum.data(), rows, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  int faces = 1;
  for (int a = 0; a < grid.dimension(); ++a)
    if (a != grid.verticalAxis()) faces *= grid.points(u.location(), a);
  for (double& s : sum) s /= faces;
  return sum;
}

std::vector<double> rowVelocity(Simulation& sim) {
  return rowAverage(sim, velocityFieldName(0, sim.grid().dimension()));
}

Norms runOnce(const CaseConfig& base, int cells, double end, double window) {
  CaseConfig config = base;
  const int vertical = config.grid.dimension - 1;
  // Keep the cells square: the x extent is 4 cells wide at every resolution.
  config.grid.cells[static_cast<std::size_t>(vertical)] = cells;
  config.grid.extent[0] = 4.0 * config.grid.extent[static_cast<std::size_t>(vertical)] / cells;
  config.grid.cells[0] = 4;
  for (RegionConfig& region : config.regions) {  // the layer spans the (resized) period
    region.min[0] = config.grid.origin[0];
    region.max[0] = config.grid.origin[0] + config.grid.extent[0];
  }
  config.time.end = end + window;
  config.output.field_interval = 0.0;
  config.output.monitors = {"volume"};
  RunOptions options;
  long id = static_cast<long>(getpid());
  MPI_Bcast(&id, 1, MPI_LONG, 0, PETSC_COMM_WORLD);
  options.output_folder = std::filesystem::temp_directory_path() /
                          ("gf_bagnold_" + std::to_string(cells) + "_" + std::to_string(id));
  options.force = true;
  options.echo_log = false;
  options.progress = false;

  const double start = MPI_Wtime();
  Simulation sim(PETSC_COMM_WORLD, config, options);
  sim.initialise();
  const bool history = std::getenv("GF_BAGNOLD_HISTORY") != nullptr;
  double next_report = 0.0;
  while (sim.time() < end - 1e-9 && !sim.finished()) {
    sim.step();
    if (history && sim.time() >= next_report) {
      next_report += 5.0;
      const std::vector<double> u = rowVelocity(sim);
      const std::vector<double> g = rowAverage(sim, "gamma");
      double volume = 0.0;
      for (double x : g) volume += x / cells;
      const int dim = sim.grid().dimension();
      const Field& w = sim.fields().get(velocityFieldName(dim - 1, dim));
      double w_max = 0.0;
      {
        auto v = w.readOwned();
        forEach(w.owned(),
                [&](int i, int j, int k) { w_max = std::max(w_max, std::abs(v(i, j, k))); });
      }
      const Field& ux = sim.fields().get(velocityFieldName(0, dim));
      double spread = 0.0;
      {
        auto v = ux.readOwned();
        forEach(ux.owned(), [&](int i, int j, int k) {
          const int row = dim == 2 ? j : k;
          spread = std::max(spread, std::abs(v(i, j, k) - u[static_cast<std::size_t>(row)]));
        });
      }
      std::printf("  t %7.2f dt %.2e u_top %.5f u_bot %.5f volume %.8f max|w| %.2e x-spread %.2e\n",
                  sim.time(), sim.lastDt(), u.back(), u.front(), volume, w_max, spread);
    }
  }
  const std::vector<double> at_end = rowVelocity(sim);
  while (!sim.finished()) sim.step();
  const std::vector<double> later = rowVelocity(sim);
  const bool print = std::getenv("GF_BAGNOLD_PROFILE") != nullptr;
  std::vector<double> p, eta, shear, gamma;
  if (print) {
    p = rowAverage(sim, "pressure");
    eta = rowAverage(sim, "viscosity");
    shear = rowAverage(sim, "strain_rate");
    gamma = rowAverage(sim, "gamma");
  }
  sim.finish();

  // Exact profile (eq 4.19 inverted for I_α); the material and gravity come from the case.
  const MaterialConfig& grains = config.materials.at(config.regions.front().material);
  const MuOfI& law = std::get<MuOfI>(*grains.rheology);
  const double mu_s = law.mu_s, mu_2 = law.mu_2;
  const double i0 = law.i0, d = law.grain_diameter;
  const double g_along = config.physics.gravity[0];
  const double g_normal = -config.physics.gravity[static_cast<std::size_t>(vertical)];
  const double slope = g_along / g_normal;  // tan α
  const PhasePair phases = phasePairOf(config);
  const double buoyant = (phases.rho_heavy - phases.rho_light) / phases.rho_heavy;
  const double mu = slope / buoyant;  // shear over effective normal stress
  const double i_alpha = i0 * (mu - mu_s) / (mu_2 - mu);
  // sqrt(p_eff / ρ_p) per sqrt(h − z): ρ_p the grain density of I (eq 4.20).
  const double pressure_scale =
      std::sqrt(phases.rho_heavy * buoyant * g_normal / law.grain_density);
  const double h = config.grid.extent[static_cast<std::size_t>(vertical)];
  const double dz = h / cells;
  auto exactAtCell = [&](int j) {  // u at the centre of cell row j
    const double z = (j + 0.5) * dz;
    return 2.0 / 3.0 * i_alpha / d * pressure_scale * (std::pow(h, 1.5) - std::pow(h - z, 1.5));
  };
  Norms n;
  n.cells = cells;
  for (int j = 0; j < cells; ++j) {
    const double exact = exactAtCell(j);
    const double e = std::abs(later[static_cast<std::size_t>(j)] - exact);
    n.l1 += e / cells;
    n.l2 += e * e / cells;
    n.linf = std::max(n.linf, e);
    n.drift = std::max(n.drift, std::abs(later[static_cast<std::size_t>(j)] -
                                         at_end[static_cast<std::size_t>(j)]));
  }
  n.l2 = std::sqrt(n.l2);
  n.steps = sim.stepCount();
  n.seconds = MPI_Wtime() - start;
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0) std::filesystem::remove_all(options.output_folder);
  if (print && rank == 0)
    for (int j = 0; j < cells; ++j) {
      const double exact = exactAtCell(j);
      const auto s = static_cast<std::size_t>(j);
      std::printf("  z %.5f u %.6e exact %.6e err %+.3e p %.4e eta %.4e |D| %.4e gamma %.6f\n",
                  (j + 0.5) * dz, later[s], exact, later[s] - exact, p[s], eta[s], shear[s],
                  gamma[s]);
    }
  return n;
}

std::vector<int> parseList(const std::string& text) {
  std::vector<int> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(std::stoi(item));
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr) != 0) return 1;
  usePetscExceptions();
  int status = 0;
  try {
    if (argc < 2) throw std::invalid_argument("usage: bagnold_incline CASE [options]");
    CaseConfig base = loadCase(argv[1]);
    std::vector<int> cells{8, 16, 32, 64};
    double end = base.time.end, window = 10.0;
    bool check = false;
    double max_l2_32 = 0, min_order = 0, max_drift = 0;
    for (int a = 2; a < argc; ++a) {
      const std::string key = argv[a];
      auto next = [&]() -> std::string {
        if (a + 1 >= argc) throw std::invalid_argument(key + " needs a value");
        return argv[++a];
      };
      if (key == "--cells") {
        cells = parseList(next());
      } else if (key == "--end") {
        end = std::stod(next());
      } else if (key == "--window") {
        window = std::stod(next());
      } else if (key == "--max-dt") {
        base.time.max_dt = std::stod(next());
      } else if (key == "--splitting") {
        base.solver.pressure_splitting = valueNamed(kPressureSplittingNames, next());
      } else if (key == "--check") {
        check = true;
        max_l2_32 = std::stod(next());
        min_order = std::stod(next());
        max_drift = std::stod(next());
      } else {
        throw std::invalid_argument("unknown option " + key);
      }
    }
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    std::vector<Norms> table;
    if (rank == 0)
      std::printf("bagnold_incline: end %g (+ drift window %g), max_dt %g, splitting %s\n", end,
                  window, base.time.max_dt, toString(base.solver.pressure_splitting).c_str());
    if (rank == 0)
      std::printf("%6s %10s %10s %10s %7s %10s %8s %7s\n", "cells", "L1", "L2", "Linf", "order",
                  "drift", "steps", "s");
    for (int n : cells) {
      table.push_back(runOnce(base, n, end, window));
      const Norms& r = table.back();
      double order = NAN;
      if (table.size() > 1) {
        const Norms& p = table[table.size() - 2];
        order = std::log(p.l2 / r.l2) / std::log(static_cast<double>(r.cells) / p.cells);
      }
      if (rank == 0)
        std::printf("%6d %10.3e %10.3e %10.3e %7.2f %10.2e %8lld %7.1f\n", r.cells, r.l1, r.l2,
                    r.linf, order, r.drift, r.steps, r.seconds);
      std::fflush(stdout);
    }
    if (check) {
      bool ok = true;
      for (std::size_t i = 0; i < table.size(); ++i) {
        const Norms& r = table[i];
        if (r.drift > max_drift) {
          ok = false;
          if (rank == 0)
            std::printf("FAILED: %d cells not steady: drift %.2e > %.2e\n", r.cells, r.drift,
                        max_drift);
        }
        if (r.cells == 32 && r.l2 > max_l2_32) {
          ok = false;
          if (rank == 0) std::printf("FAILED: L2 at 32 cells %.3e > %.3e\n", r.l2, max_l2_32);
        }
        if (i > 0 && r.cells > 16 && table[i - 1].cells >= 16) {
          const Norms& p = table[i - 1];
          const double order =
              std::log(p.l2 / r.l2) / std::log(static_cast<double>(r.cells) / p.cells);
          if (order < min_order) {
            ok = false;
            if (rank == 0)
              std::printf("FAILED: L2 order %d -> %d cells %.2f < %.2f\n", p.cells, r.cells, order,
                          min_order);
          }
        }
      }
      bool has32 = false;
      for (const Norms& r : table) has32 = has32 || r.cells == 32;
      if (!has32) throw std::invalid_argument("--check needs 32 in --cells");
      if (rank == 0) std::printf("bagnold_incline: %s\n", ok ? "passed" : "FAILED");
      status = ok ? 0 : 1;
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bagnold_incline: %s\n", error.what());
    status = 1;
  }
  PetscFinalize();
  return status;
}

// Driving granflow from your own program: build a simulation from a case file, advance it step by
// step, read and change a field between steps, and write outputs.
//
//   drive_simulation CASE.yaml OUTPUT_DIR
//
// Here the program measures the heavy-phase volume itself after every step and, halfway through,
// removes the heavy phase from the left half of the domain (as a user might open a drain or
// move a gate), then checks that the volume dropped by what it removed.

#include <petscsys.h>

#include <cmath>
#include <cstdio>

#include "granflow/case/case_parser.hpp"
#include "granflow/sim/simulation.hpp"
#include "granflow/util/petsc_error.hpp"

namespace {

// Sum of gamma times the cell volume over the whole domain (a collective reduction).
double heavyVolume(granflow::Simulation& sim) {
  const granflow::Field& gamma = sim.fields().get("gamma");
  auto values = gamma.readOwned();
  double local = 0.0;
  granflow::forEach(gamma.owned(), [&](int i, int j, int k) { local += values(i, j, k); });
  return sim.grid().sum(local) * sim.grid().cellVolume();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CASE.yaml OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  PetscInitialize(&argc, &argv, nullptr, nullptr);
  granflow::usePetscExceptions();
  int status = 0;
  try {
    granflow::RunOptions options;
    options.output_folder = argv[2];
    options.force = true;
    options.echo_log = false;
    granflow::Simulation sim(PETSC_COMM_WORLD, granflow::loadCase(argv[1]), options);
    sim.initialise();
    const double initial = heavyVolume(sim);
    const double half_time = 0.5 * sim.config().time.end;
    bool drained = false;
    double removed = 0.0;
    while (!sim.finished()) {
      sim.step();
      if (!drained && sim.time() >= half_time) {
        // Change a field between steps: empty every cell left of the domain's middle.
        granflow::Field& gamma = sim.fields().get("gamma");
        const double x_middle = sim.grid().origin(0) + 0.5 * sim.config().grid.extent[0];
        auto values = gamma.writeOwned();
        double local_removed = 0.0;
        granflow::forEach(gamma.owned(), [&](int i, int j, int k) {
          if (sim.grid().cellCentre(0, i) < x_middle) {
            local_removed += values(i, j, k);
            values(i, j, k) = 0.0;
          }
        });
        removed = sim.grid().sum(local_removed) * sim.grid().cellVolume();
        drained = true;
        sim.writeFrameNow();
      }
    }
    sim.finish();
    const double final_volume = heavyVolume(sim);
    const double mismatch = std::abs(final_volume - (initial - removed)) / initial;
    PetscPrintf(PETSC_COMM_WORLD,
                "initial volume %.12g, removed %.12g, final %.12g, relative mismatch %.3g\n",
                initial, removed, final_volume, mismatch);
    status = (drained && removed > 0 && mismatch < 1e-12) ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "drive_simulation: %s\n", error.what());
    status = 1;
  }
  PetscFinalize();
  return status;
}

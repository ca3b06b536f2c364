// MPI test of the distributed grid: every ghost of every location (cells and each face
// direction), 2-D and 3-D, with and without periodic axes, holds the value of the point it
// mirrors after updateGhosts() + extrapolateBoundaryGhosts(); reductions agree with closed forms.
// Run under mpirun with 1, 2 and 4 ranks (4 gives a 2 x 2 decomposition with corner ghosts), one
// check (2d, 3d: each with and without periodic axes) per run (support/check_harness.hpp).

#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "granflow/grid/boundary_ghosts.hpp"
#include "granflow/grid/field.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/solver_checks.hpp"

using namespace granflow;

namespace {

using test_support::expect;

double code(int i, int j, int k) {
  return i + 1000.0 * j + 1.0e6 * k;
}

void checkLocation(const Grid& grid, Location where, const std::string& label) {
  Field field(grid, where, "f");
  {
    auto owned = field.writeOwned();
    forEach(field.owned(), [&](int i, int j, int k) { owned(i, j, k) = code(i, j, k); });
  }
  field.updateGhosts();
  extrapolateBoundaryGhosts(field);
  std::array<int, 3> points{1, 1, 1};
  for (int a = 0; a < grid.dimension(); ++a) points[a] = grid.points(where, a);
  long wrong = 0, checked = 0;
  auto ghosted = field.readGhosted();
  forEach(field.ghosted(), [&](int i, int j, int k) {
    std::array<int, 3> source{i, j, k};
    for (int a = 0; a < grid.dimension(); ++a) {
      const int n = points[a];
      source[a] = grid.periodic(a) ? ((source[a] % n) + n) % n : std::clamp(source[a], 0, n - 1);
    }
    ++checked;
    if (ghosted(i, j, k) != code(source[0], source[1], source[2])) ++wrong;
  });
  char message[160];
  std::snprintf(message, sizeof message, "%s: %ld of %ld ghosted values wrong", label.c_str(),
                wrong, checked);
  expect(wrong == 0 && checked > static_cast<long>(field.owned().count()), message, grid);

  // Reduction: the sum of the codes over all points, in closed form.
  double local = 0.0;
  auto owned = field.readOwned();
  forEach(field.owned(), [&](int i, int j, int k) { local += owned(i, j, k); });
  const double n0 = points[0], n1 = points[1], n2 = points[2];
  const double exact = n1 * n2 * n0 * (n0 - 1) / 2 + 1000.0 * n0 * n2 * n1 * (n1 - 1) / 2 +
                       1.0e6 * n0 * n1 * n2 * (n2 - 1) / 2;
  expect(grid.sum(local) == exact, label + ": global sum", grid);
}

void checkGrid(int dimension, bool periodic_x, bool periodic_z) {
  GridSpec spec;
  spec.dimension = dimension;
  spec.extent = {2.0, 1.0, 0.5};
  spec.cells = dimension == 2 ? std::array<int, 3>{13, 9, 1} : std::array<int, 3>{9, 7, 6};
  spec.periodic[0] = periodic_x;
  spec.periodic[dimension - 1] = periodic_z;
  Grid grid(PETSC_COMM_WORLD, spec);
  const std::string label = std::to_string(dimension) + "-D" + (periodic_x ? " periodic-x" : "") +
                            (periodic_z ? " periodic-z" : "");
  checkLocation(grid, Location::cell(), label + " cells");
  for (int a = 0; a < dimension; ++a)
    checkLocation(grid, Location::faceNormalTo(a), label + " faces " + std::to_string(a));
  expect(grid.sum(static_cast<long long>(grid.ownedCells().count())) == grid.totalCells(),
         label + ": owned cells tile the grid", grid);
}

void checkGrids(int dimension) {
  for (bool px : {false, true})
    for (bool pz : {false, true}) checkGrid(dimension, px, pz);
}

}  // namespace

int main(int argc, char** argv) {
  return test_support::runChecks(argc, argv, "grid_ghosts",
                                 {{"2d", [] { checkGrids(2); }}, {"3d", [] { checkGrids(3); }}});
}

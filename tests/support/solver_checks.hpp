#pragma once
// Helpers of the MPI grid and solver tests (grid_ghosts, pressure_ranks, viscous_ranks):
// collective pass/fail checks on a grid, box cases (grid and walls), owned values from a function
// of the index, and the symmetry and positivity of a preconditioner, which CG needs (a wrong
// ghost exchange or aggregation breaks them).

#include <petscksp.h>

#include <cmath>
#include <string>

#include "granflow/case/case_config.hpp"
#include "granflow/grid/field.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/check_harness.hpp"
#include "support/hashed.hpp"

namespace granflow::test_support {

// Collective over the grid's ranks.
inline void expect(bool ok, const std::string& what, const Grid& grid) {
  expect(ok, what, grid.comm());
}

// A test case on a box grid: its name (the check's) and grid.
struct BoxCase {
  std::string name;
  int dimension = 2;
  std::array<int, 3> cells{1, 1, 1};
  bool periodic_x = false;
};

// The case's box, `extent` long (m).
inline GridSpec boxGrid(const BoxCase& c, std::array<double, 3> extent) {
  GridSpec spec;
  spec.dimension = c.dimension;
  spec.cells = c.cells;
  spec.extent = extent;
  spec.periodic = {c.periodic_x, false, false};
  return spec;
}

// No-slip walls all round, periodic x sides if asked, an open top if asked.
inline std::array<BoundaryKind, 6> boxSides(int dimension, bool periodic_x, bool open_top) {
  std::array<BoundaryKind, 6> sides{};
  sides.fill(BoundaryKind::NoSlipWall);
  if (periodic_x)
    sides[sideOf(0, false, dimension)] = sides[sideOf(0, true, dimension)] = BoundaryKind::Periodic;
  if (open_top) sides[sideOf(dimension - 1, true, dimension)] = BoundaryKind::Open;
  return sides;
}

template <typename F>
void setOwned(Field& field, F&& value) {
  auto out = field.writeOwned();
  forEach(field.owned(), [&](int i, int j, int k) { out(i, j, k) = value(i, j, k); });
}

inline double maxAbs(Vec v) {
  PetscReal norm = 0.0;
  GF_PETSC(VecNorm(v, NORM_INFINITY, &norm));
  return norm;
}

struct PreconditionerProperties {
  double asymmetry = 0.0;  // |<Bx, y> - <x, By>| / (|Bx| |y|)
  double energy = 0.0;     // <Bx, x>
};

// B = pc applied to two reproducible random fields x, y at `where` (one application each).
inline PreconditionerProperties preconditionerProperties(PC pc, const Grid& grid, Location where) {
  Field fx(grid, where, "x"), fy(grid, where, "y");
  setOwned(fx, [](int i, int j, int k) { return hashed(i, j, k, 31); });
  setOwned(fy, [](int i, int j, int k) { return hashed(i, j, k, 32); });
  Vec bx = nullptr, by = nullptr;
  GF_PETSC(VecDuplicate(fx.global(), &bx));
  GF_PETSC(VecDuplicate(fx.global(), &by));
  GF_PETSC(PCApply(pc, fx.global(), bx));
  GF_PETSC(PCApply(pc, fy.global(), by));
  PetscScalar bxy = 0.0, xby = 0.0, bxx = 0.0;
  PetscReal nbx = 0.0, ny = 0.0;
  GF_PETSC(VecDot(bx, fy.global(), &bxy));
  GF_PETSC(VecDot(fx.global(), by, &xby));
  GF_PETSC(VecDot(bx, fx.global(), &bxx));
  GF_PETSC(VecNorm(bx, NORM_2, &nbx));
  GF_PETSC(VecNorm(fy.global(), NORM_2, &ny));
  GF_PETSC(VecDestroy(&bx));
  GF_PETSC(VecDestroy(&by));
  return {std::abs(bxy - xby) / (nbx * ny), bxx};
}

}  // namespace granflow::test_support

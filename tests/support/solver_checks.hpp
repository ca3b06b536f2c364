#pragma once
// Helpers of the MPI grid and solver tests (grid_ghosts, pressure_ranks, viscous_ranks):
// collective pass/fail checks on a grid, owned values from a function of the index, and the
// symmetry and positivity of a preconditioner, which CG needs (a wrong ghost exchange or
// aggregation breaks them).

#include <petscksp.h>

#include <cmath>
#include <string>

#include "granflow/grid/field.hpp"
#include "granflow/util/petsc_error.hpp"
#include "support/check_harness.hpp"
#include "support/hashed.hpp"

namespace granflow::test_support {

// Collective over the grid's ranks.
inline void expect(bool ok, const std::string& what, const Grid& grid) {
  expect(ok, what, grid.comm());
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

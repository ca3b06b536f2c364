// The implicit viscous solve's preconditioner (viscous_diffusion.hpp): point Jacobi, the
// structured V-cycles or BoomerAMG, chosen per component and step, and the V-cycle's fine level
// filled from the assembled entries.
#include <algorithm>
#include <memory>
#include <vector>

#include "granflow/linear/distributed_multigrid.hpp"
#include "granflow/linear/multigrid_pc.hpp"
#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/linear/viscous_diffusion.hpp"
#include "granflow/linear/viscous_stencil.hpp"
#include "granflow/util/petsc_error.hpp"

// Preconditioner threshold (kJacobiDiffusionNumber), measured on 320 x 100 cells (2-D, h = 0.01,
// no-slip box, dt = 1e-3, a 1 x 0.6 m heavy column in air 1.8e-5 Pa s / 1.2 kg/m^3; one core of
// a loaded 2-core machine; ms per solve of both components, CG iterations of both):
//   heavy phase (eta, rho)   D        Jacobi           BoomerAMG        GAMG
//   water 1e-3, 1000         9.4e-3   11 ms,    4 its  16 ms,   2 its   46 ms,  6 its
//   granular 1e1, 1500       8.3e1    13 ms,   19 its  25 ms,   4 its
//   granular 1e2, 1500       8.3e2    18 ms,   47 its  31 ms,   6 its
//   granular 1e3, 1500       8.3e3    34 ms,  136 its  38 ms,  10 its   69 ms, 20 its
//   granular 1e5, 1500       8.3e5   120 ms,  636 its  42 ms,  12 its   75 ms, 26 its
// Jacobi's iterations grow like sqrt(D); BoomerAMG's setup (~10 ms per component here) pays off
// near D ~ 1e4. About 10 ms of each solve is the ghost filling and assembly (GfViscAssemble).
// (Measured before the structured V-cycle replaced BoomerAMG above the threshold and the COO
// assembly replaced MatSetValuesStencil; see the header for the measurements since.)

namespace granflow {

using viscous_detail::hasNeighbour;
using viscous_detail::Index;

void ViscousDiffusion::createMultigrid(int a) {
  if (!use_multigrid_) return;  // -<prefix>pc_smg false: BoomerAMG (or GAMG) instead
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  Component& comp = components_[static_cast<std::size_t>(a)];
  const Location where = Location::faceNormalTo(a);
  std::array<int, 3> points{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  for (int s = 0; s < dim; ++s) {
    points[static_cast<std::size_t>(s)] = grid.points(where, s);
    periodic[static_cast<std::size_t>(s)] = grid.periodic(s);
  }
  const int smooths = multigrid_smooths_, coarse_cells = multigrid_coarse_cells_,
            gather_cells = multigrid_gather_cells_;
  // A coarsest grid too large for the banded Cholesky keeps the algebraic multigrid.
  constexpr std::size_t kMaxCoarseSolveCost = 50'000'000;
  if (grid.ranks() == 1) {
    auto mg = std::make_unique<StructuredMultigrid>(points, dim, periodic, 0,
                                                    static_cast<int>(coarse_cells), true, true);
    mg->smooths = std::max<int>(1, static_cast<int>(smooths));
    mg->red_black = true;
    if (mg->coarseSolveCost() <= kMaxCoarseSolveCost) comp.multigrid = std::move(mg);
    return;
  }
  PetscInt procs[3] = {1, 1, 1};
  GF_PETSC(DMDAGetInfo(comp.dm, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  GF_PETSC(DMDAGetOwnershipRanges(comp.dm, &ranges[0], &ranges[1], &ranges[2]));
  std::array<std::vector<PetscInt>, 3> slabs;
  for (int s = 0; s < dim; ++s)
    slabs[static_cast<std::size_t>(s)].assign(ranges[s], ranges[s] + procs[s]);
  auto mg = std::make_unique<DistributedMultigrid>(
      grid.comm(), dim, points, slabs, periodic, 0, static_cast<int>(gather_cells),
      static_cast<int>(coarse_cells), static_cast<int>(smooths));
  if (mg->properColouring() && mg->coarseSolveCost() <= kMaxCoarseSolveCost)
    comp.distributed = std::move(mg);
}

void ViscousDiffusion::attachMultigrid(int a, PC pc) {
  Component& comp = components_[static_cast<std::size_t>(a)];
  if (comp.multigrid)
    setMultigridPC(pc, *comp.multigrid);
  else
    setMultigridPC(pc, *comp.distributed);
}

void ViscousDiffusion::choosePreconditioner(int a, double diffusion_number) {
  if (user_chose_pc_) return;
  Component& comp = components_[static_cast<std::size_t>(a)];
  const bool multigrid = comp.multigrid || comp.distributed;
  const Preconditioner wanted =
      diffusion_number <= jacobi_diffusion_number_ ? Preconditioner::Jacobi
      : multigrid && comp.multigrid_holdoff == 0   ? Preconditioner::Multigrid
                                                   : Preconditioner::Amg;
  if (wanted == comp.kind) return;  // the constructor set Jacobi
  comp.kind = wanted;
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(comp.ksp, &pc));
  switch (wanted) {
    case Preconditioner::Jacobi:
      GF_PETSC(PCSetType(pc, PCJACOBI));
      break;
    case Preconditioner::Multigrid:
      attachMultigrid(a, pc);
      return;
    case Preconditioner::Amg:
      GF_PETSC(PCSetType(pc, have_hypre_ ? PCHYPRE : PCGAMG));
      if (have_hypre_) GF_PETSC(PCHYPRESetType(pc, "boomeramg"));
      break;
  }
  GF_PETSC(PCSetFromOptions(pc));
}

void ViscousDiffusion::setupMultigrid(int a) {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  Component& comp = components_[static_cast<std::size_t>(a)];
  // The fine level's arrays, in the owned order of the face grid (i fastest), as both V-cycles
  // number it: per axis the coupling to the low neighbour, and the rest of the diagonal (the
  // mass term, the wall and Dirichlet-neighbour terms, the identity of a Dirichlet row).
  std::array<double*, 3> coupling{nullptr, nullptr, nullptr};
  double* identity = nullptr;
  if (comp.multigrid) {
    StructuredMultigrid::Level& fine = comp.multigrid->levels[0];
    for (int b = 0; b < dim; ++b)
      coupling[static_cast<std::size_t>(b)] = fine.w[static_cast<std::size_t>(b)].data();
    identity = fine.iso.data();
  } else {
    comp.distributed->clearFineCoefficients();
    for (int b = 0; b < dim; ++b)
      coupling[static_cast<std::size_t>(b)] = comp.distributed->fineCoupling(b);
    identity = comp.distributed->fineIdentity();
  }
  const Location where = Location::faceNormalTo(a);
  std::array<int, 3> points{1, 1, 1};
  for (int s = 0; s < dim; ++s) points[static_cast<std::size_t>(s)] = grid.points(where, s);
  // The entries in the pattern's order (setPattern): the diagonal, then the neighbours.
  const PetscScalar* v = comp.values.data();
  std::size_t c = 0;
  forEach(grid.owned(where), [&](int i, int j, int k) {
    const Index f{i, j, k};
    double rest = *v++;
    for (int b = 0; b < dim; ++b) {
      const auto sb = static_cast<std::size_t>(b);
      coupling[sb][c] = 0.0;
      for (int side : {-1, 1}) {
        if (!hasNeighbour(grid.periodic(b), f[sb], side, points[sb])) continue;
        const double w = -*v++;
        rest -= w;
        if (side < 0) coupling[sb][c] = w;
      }
    }
    identity[c] = rest;
    ++c;
  });
  if (comp.multigrid) {
    comp.multigrid->computeDiagonal(comp.multigrid->levels[0]);
    comp.multigrid->setup(multigrid_overcorrection_);
  } else {
    comp.distributed->updateFineLevel();
    comp.distributed->setup(multigrid_overcorrection_);
  }
}

}  // namespace granflow

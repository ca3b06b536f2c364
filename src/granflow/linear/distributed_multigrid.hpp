#pragma once
// The structured multigrid V-cycle of the pressure Poisson equation on several ranks: the same
// preconditioner as StructuredMultigrid (structured_multigrid.hpp, one rank) written on each
// rank's block of the cell grid with one layer of ghost cells, so a level still costs a few
// array sweeps. It replaces PCMG as the default on several ranks, where PETSc's sparse SOR and
// residual kernels on half the cells cost about what the structured sweeps cost on all of them
// (the urea drainage on 2 ranks spent 66 % of its step in the pressure solve).
//
// Same operator convention as StructuredMultigrid: per axis a, w_a[c] >= 0 couples cell c to the
// cell below it (0 on a non-periodic boundary), e_a[c] holds the Dirichlet terms of open faces,
// iso[c] the identity row of an isolated cell:
//   (A x)_c = d_c x_c - sum_a (w_a[c] x_{c-e_a} + w_a[c+e_a] x_{c+e_a}),
//   d_c = iso[c] + sum_a (w_a[c] + w_a[c+e_a] + e_a[c]).
// What differs on several ranks:
//   - aggregation is rank-local: each rank pairs its own cells (the last aggregate of an odd
//     count takes 3), so no aggregate straddles two ranks; an axis is halved where every rank's
//     slab along it keeps >= 2 cells and the whole axis >= 4 (the serial rule), and the grid
//     coarsens while it has more than coarse_cells cells (the axes that can halve: semi-
//     coarsening);
//   - red-black Gauss-Seidel with the colour of the global index (i + j + k) % 2 and a ghost
//     exchange (a PetscSF over the ghost layer, faces only: the stencil is a star) after each
//     colour, so a sweep is exactly the global red-black sweep;
//   - once a level has at most gather_cells cells it is gathered to every rank (a PetscSF
//     all-gather) and StructuredMultigrid's serial V-cycle (down to its banded Cholesky) runs on
//     it redundantly: on a coarse level a ghost exchange (a few microseconds of latency each,
//     8 per level and V-cycle) costs more than the sweeps it serves, and on a large gathered
//     level the redundant work costs more than the exchanges it saves;
//   - the operator itself is matrix-free (multiply(): the fine level's coefficients and one
//     exchange), so no parallel matrix is assembled.
// Measured on the urea drainage (324 x 50, 120 s simulated, 3009 steps, 2 ranks of the 2-core
// VM, wall s, same session): PCMG 23.0-25.0; this V-cycle with the AIJ matrix (MatSetValues-
// Stencil) 16.0-17.6; matrix-free, gathering at <= 4096 cells (162 x 25) 12.2, at <= 1024
// (80 x 12, the default) 11.0-11.4, at <= 256 11.0-11.5; serial (structured) 13.8-18.0. The CG
// iterations are those of the serial V-cycle (7.3 per solve): with even slab counts the rank-
// local pairs are the global ones and the V-cycle is the serial one.
// The V-cycle stays symmetric (black-then-red after the correction, the adjoint of the red-then-
// black before it; restriction = P^T), so CG can use it. Needs a proper 2-colouring: a level
// whose periodic axis would have an odd count is not made (the level above is gathered and the
// serial V-cycle smooths it lexicographically); if the fine grid itself has one
// (properColouring() false), the caller falls back to PCMG.

#include <petscsf.h>

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace granflow {

struct StructuredMultigrid;

class DistributedMultigrid {
 public:
  // global_cells: the fine grid's cells per axis; slab_cells[a]: the cells of each rank's slab
  // along axis a (the cell DMDA's ownership ranges; ranks are numbered x fastest, as DMDA does).
  DistributedMultigrid(MPI_Comm comm, int dimension, std::array<int, 3> global_cells,
                       const std::array<std::vector<PetscInt>, 3>& slab_cells,
                       std::array<bool, 3> periodic, int max_levels, int gather_cells,
                       int coarse_cells, int smoothing_steps);
  ~DistributedMultigrid();
  DistributedMultigrid(const DistributedMultigrid&) = delete;
  DistributedMultigrid& operator=(const DistributedMultigrid&) = delete;

  // All levels (the distributed ones and the serial ones below the gathered level).
  int levelCount() const;
  int distributedLevelCount() const { return static_cast<int>(levels_.size()); }
  bool properColouring() const;
  std::size_t coarseSolveCost() const;  // of the serial part's banded Cholesky

  // The fine level's coefficients of this rank's cells, in the owned order (i + nx (j + ny k),
  // local indices): assemble() zeroes and writes them, then calls updateFineLevel().
  double* fineCoupling(int axis) { return fine_w_[static_cast<std::size_t>(axis)].data(); }
  double* fineDirichlet(int axis) { return fine_e_[static_cast<std::size_t>(axis)].data(); }
  double* fineIdentity() { return fine_iso_.data(); }
  void clearFineCoefficients();
  void updateFineLevel();  // collective: ghosts of the couplings and the diagonal

  // Collective: coarse operators P^T A P / s (s as in StructuredMultigrid) and the coarsest
  // factorisation, from the current fine level.
  void setup(double overcorrection);

  // Collective: out = B in, B the V-cycle from a zero guess (owned values, owned order).
  void apply(const double* in, double* out);
  // Collective: out = A in, the fine operator (matrix-free: one ghost exchange), so that the
  // solver needs no assembled parallel matrix (MatSetValuesStencil cost about as much as the
  // V-cycles on the urea drainage on 2 ranks).
  void multiply(const double* in, double* out);

 private:
  struct Level {
    std::array<int, 3> n{1, 1, 1};                  // this rank's cells per axis
    std::array<int, 3> start{0, 0, 0};              // global index of its first cell per axis
    std::array<int, 3> global{1, 1, 1};             // the level's cells per axis
    std::array<std::vector<PetscInt>, 3> slabs;     // per axis, every rank's cells
    std::array<std::ptrdiff_t, 3> stride{0, 0, 0};  // of the padded (ghosted) arrays
    std::size_t padded = 0;                         // padded array length
    std::array<std::vector<double>, 3> w, e;
    std::vector<double> iso, diag, inv_diag, x, b;
    std::array<std::vector<int>, 3> parent;  // per axis: local coarse index of local index i
    std::array<bool, 3> coarsened{false, false, false};
    std::array<double, 3> ratio{1.0, 1.0, 1.0};  // global fine / coarse cells per axis
    PetscSF halo = nullptr;                      // owned values -> neighbours' ghosts
    std::size_t owned() const {
      return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) *
             static_cast<std::size_t>(n[2]);
    }
    std::ptrdiff_t index(int i, int j, int k) const {
      return (i + 1) * stride[0] + (j + 1) * stride[1] + (stride[2] ? (k + 1) * stride[2] : 0);
    }
    // Padded index, on the next level, of the aggregate holding local cell (i, j, k).
    std::size_t parentIn(const Level& coarse, int i, int j, int k) const {
      return static_cast<std::size_t>(coarse.index(parent[0][static_cast<std::size_t>(i)],
                                                   parent[1][static_cast<std::size_t>(j)],
                                                   parent[2][static_cast<std::size_t>(k)]));
    }
  };

  void allocate(Level& level);
  void buildHalo(Level& level);
  void buildGather(int coarse_cells, int max_levels);
  void exchange(const Level& level, std::vector<double>& values) const;
  void gatherToAll(const std::vector<double>& values, std::vector<double>& natural);
  void computeDiagonal(Level& level) const;
  template <typename F>
  void forOwned(const Level& level, F&& f) const;
  template <typename F>
  void forColour(const Level& level, int colour, F&& f) const;
  void relaxColour(Level& level, int colour) const;
  void solveCoarsest();
  void cycle(std::size_t l);

  MPI_Comm comm_;
  int dim_;
  int rank_ = 0;
  std::array<int, 3> slab_{0, 0, 0};  // this rank's slab index per axis
  std::array<bool, 3> periodic_{false, false, false};
  int smooths_ = 2;
  std::vector<Level> levels_;  // [0]: the fine grid
  std::array<std::vector<double>, 3> fine_w_, fine_e_;
  std::vector<double> fine_iso_;
  std::vector<double> product_;  // padded fine-level copy of multiply()'s input
  // The gathered level: the all-gather (rank-block order), the natural index of each gathered
  // value, and the serial V-cycle on the whole of it.
  PetscSF gather_ = nullptr;
  std::vector<std::size_t> natural_of_gathered_;
  std::vector<double> send_, gathered_;
  std::unique_ptr<StructuredMultigrid> coarsest_;
};

}  // namespace granflow

#include "granflow/numerics/pressure_poisson.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "granflow/numerics/projection.hpp"
#include "granflow/util/divergence_error.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Sets a default in the options database under `prefix` unless the user already set it, so
// KSPSetFromOptions applies it and the command line still wins.
void setOptionDefault(const std::string& prefix, const std::string& name, const char* value) {
  PetscBool present = PETSC_FALSE;
  GF_PETSC(PetscOptionsHasName(nullptr, prefix.c_str(), name.c_str(), &present));
  if (present) return;
  const std::string full = "-" + prefix + name.substr(1);
  GF_PETSC(PetscOptionsSetValue(nullptr, full.c_str(), value));
}

// Gathers a face field's owned values with their neighbours into a pooled local vector.
class GatheredFace {
 public:
  GatheredFace(const Field& field) : dm_(field.grid().dm(field.location())) {
    GF_PETSC(DMGetLocalVector(dm_, &local_));
    GF_PETSC(DMGlobalToLocalBegin(dm_, field.global(), INSERT_VALUES, local_));
    GF_PETSC(DMGlobalToLocalEnd(dm_, field.global(), INSERT_VALUES, local_));
    GF_PETSC(VecGetArrayRead(local_, &data_));
    view_ = ConstFieldView(data_, field.ghosted());
  }
  ~GatheredFace() {
    VecRestoreArrayRead(local_, &data_);
    DMRestoreLocalVector(dm_, &local_);
  }
  GatheredFace(const GatheredFace&) = delete;
  GatheredFace& operator=(const GatheredFace&) = delete;
  const ConstFieldView& view() const { return view_; }

 private:
  DM dm_;
  Vec local_ = nullptr;
  const PetscScalar* data_ = nullptr;
  ConstFieldView view_;
};

// One level of the PCMG hierarchy: cell counts and, per axis, each rank's share of them.
struct MultigridLevelLayout {
  std::array<PetscInt, 3> n{1, 1, 1};
  std::array<std::vector<PetscInt>, 3> counts;  // per axis, cells owned by each rank's slab
};

// The PCMG levels from the fine DMDA down: like the structured V-cycle, every axis is coarsened
// together (floor(n / 2): the last aggregate of an odd count takes 3 cells, if odd_aggregation)
// while the grid has more than coarse_cells cells, each axis keeps >= 2 cells and each rank
// keeps >= 1 coarse cell per axis (coarse cell c belongs to the rank owning fine cell 2c, so
// the prolongation is rank-local but for the aggregates that straddle a rank boundary). An
// axis that cannot halve ends the coarsening: halving the others alone would stretch the cells
// (point smoothing fails there) and make the one scale of the coarse operators wrong.
std::vector<MultigridLevelLayout> multigridHierarchy(const Grid& grid, DM fine, int max_levels,
                                                     int coarse_cells, bool odd_aggregation) {
  const int dim = grid.dimension();
  PetscInt procs[3] = {1, 1, 1};
  GF_PETSC(DMDAGetInfo(fine, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  GF_PETSC(DMDAGetOwnershipRanges(fine, &ranges[0], &ranges[1], &ranges[2]));
  std::vector<MultigridLevelLayout> levels(1);
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    levels[0].n[slot] = grid.cells(a);
    levels[0].counts[slot].assign(ranges[a], ranges[a] + procs[a]);
  }
  for (;;) {
    const MultigridLevelLayout& current = levels.back();
    PetscInt total = 1;
    for (int a = 0; a < dim; ++a) total *= current.n[static_cast<std::size_t>(a)];
    if (total <= std::max(1, coarse_cells)) break;
    if (max_levels > 0 && static_cast<int>(levels.size()) >= max_levels) break;
    MultigridLevelLayout coarse;
    bool can = true;
    for (int a = 0; a < dim && can; ++a) {
      const auto slot = static_cast<std::size_t>(a);
      const PetscInt n = current.n[slot];
      can = n >= 4 && (odd_aggregation || n % 2 == 0);
      coarse.n[slot] = n / 2;
      PetscInt start = 0;
      for (const PetscInt count : current.counts[slot]) {
        // Coarse cells c < n / 2 with 2c in [start, start + count).
        const PetscInt first = (start + 1) / 2;
        const PetscInt end = std::min((start + count + 1) / 2, coarse.n[slot]);
        coarse.counts[slot].push_back(end - first);
        can = can && end - first >= 1;
        start += count;
      }
    }
    if (!can) break;
    levels.push_back(std::move(coarse));
  }
  return levels;
}

DM createCoarseDmda(const Grid& grid, const MultigridLevelLayout& layout) {
  auto boundary = [&](int a) { return grid.periodic(a) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
  auto procs = [&](int a) {
    return static_cast<PetscInt>(layout.counts[static_cast<std::size_t>(a)].size());
  };
  DM dm = nullptr;
  if (grid.dimension() == 2) {
    GF_PETSC(DMDACreate2d(grid.comm(), boundary(0), boundary(1), DMDA_STENCIL_STAR, layout.n[0],
                          layout.n[1], procs(0), procs(1), 1, 1, layout.counts[0].data(),
                          layout.counts[1].data(), &dm));
  } else {
    GF_PETSC(DMDACreate3d(grid.comm(), boundary(0), boundary(1), boundary(2), DMDA_STENCIL_STAR,
                          layout.n[0], layout.n[1], layout.n[2], procs(0), procs(1), procs(2), 1, 1,
                          layout.counts[0].data(), layout.counts[1].data(), layout.counts[2].data(),
                          &dm));
  }
  GF_PETSC(DMSetUp(dm));
  return dm;
}

// Prolongation from a cell-centred coarse DMDA (floor(M / 2) cells on a coarsened axis, M on one
// that is not) to the fine one, as a tensor product of 1-D weights: piecewise constant (fine cell
// i takes coarse cell min(i / 2, M_c − 1), so the last aggregate of an odd count has 3 cells) or
// linear between coarse centres (3/4 from i / 2, 1/4 from its neighbour on i's side; at a
// non-periodic boundary the missing neighbour is replaced by i / 2 itself, a zero-gradient
// extrapolation; only where the axis halves exactly, piecewise constant otherwise).
Mat createCellInterpolation(DM coarse, DM fine, int dim, MultigridInterpolation kind) {
  std::array<PetscInt, 3> mc{1, 1, 1}, mf{1, 1, 1};
  DMBoundaryType bc[3] = {DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE};
  GF_PETSC(DMDAGetInfo(coarse, nullptr, &mc[0], &mc[1], &mc[2], nullptr, nullptr, nullptr, nullptr,
                       nullptr, nullptr, nullptr, nullptr, nullptr));
  GF_PETSC(DMDAGetInfo(fine, nullptr, &mf[0], &mf[1], &mf[2], nullptr, nullptr, nullptr, nullptr,
                       nullptr, &bc[0], &bc[1], &bc[2], nullptr));
  std::array<bool, 3> coarsened{false, false, false}, exact{true, true, true};
  for (int a = 0; a < dim; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    coarsened[slot] = mc[a] != mf[a];
    exact[slot] = !coarsened[slot] || mf[a] == 2 * mc[a];
    if (coarsened[slot] && mc[a] != mf[a] / 2)
      throw std::logic_error("a multigrid level must halve an axis (floor) or keep it");
  }
  PetscInt xs[3] = {0, 0, 0}, xm[3] = {1, 1, 1};
  GF_PETSC(DMDAGetCorners(fine, &xs[0], &xs[1], &xs[2], &xm[0], &xm[1], &xm[2]));
  PetscInt fine_local = 0, coarse_local = 0;
  {
    Vec v = nullptr;
    GF_PETSC(DMGetGlobalVector(fine, &v));
    GF_PETSC(VecGetLocalSize(v, &fine_local));
    GF_PETSC(DMRestoreGlobalVector(fine, &v));
    GF_PETSC(DMGetGlobalVector(coarse, &v));
    GF_PETSC(VecGetLocalSize(v, &coarse_local));
    GF_PETSC(DMRestoreGlobalVector(coarse, &v));
  }
  const PetscInt per_row = kind == MultigridInterpolation::Linear ? (1 << dim) : 1;
  // Natural (i + M j + M N k) indices of rows and columns, mapped to PETSc's ordering at once.
  std::vector<PetscInt> rows, columns;
  std::vector<PetscScalar> weights;
  rows.reserve(static_cast<std::size_t>(fine_local));
  columns.reserve(static_cast<std::size_t>(fine_local * per_row));
  weights.reserve(columns.capacity());
  for (PetscInt k = xs[2]; k < xs[2] + xm[2]; ++k)
    for (PetscInt j = xs[1]; j < xs[1] + xm[1]; ++j)
      for (PetscInt i = xs[0]; i < xs[0] + xm[0]; ++i) {
        const PetscInt fine_index[3] = {i, j, k};
        rows.push_back(i + mf[0] * (j + mf[1] * k));
        std::array<std::array<PetscInt, 2>, 3> index{};
        std::array<std::array<double, 2>, 3> weight{};
        for (int a = 0; a < 3; ++a) {
          const auto slot = static_cast<std::size_t>(a);
          PetscInt parent = 0;
          if (a < dim)
            parent = coarsened[slot] ? std::min(fine_index[a] / 2, mc[a] - 1) : fine_index[a];
          index[a] = {parent, parent};
          weight[a] = {1.0, 0.0};
          if (a >= dim || kind != MultigridInterpolation::Linear || !coarsened[slot] ||
              !exact[slot])
            continue;
          PetscInt other = fine_index[a] % 2 == 0 ? parent - 1 : parent + 1;
          if (bc[a] == DM_BOUNDARY_PERIODIC)
            other = (other + mc[a]) % mc[a];
          else if (other < 0 || other >= mc[a])
            other = parent;
          index[a] = {parent, other};
          weight[a] = {0.75, 0.25};
        }
        for (int c = 0; c < per_row; ++c) {
          const int bi = c & 1, bj = (c >> 1) & 1, bk = (c >> 2) & 1;
          columns.push_back(index[0][static_cast<std::size_t>(bi)] +
                            mc[0] * (index[1][static_cast<std::size_t>(bj)] +
                                     mc[1] * index[2][static_cast<std::size_t>(bk)]));
          weights.push_back(weight[0][static_cast<std::size_t>(bi)] *
                            (dim > 1 ? weight[1][static_cast<std::size_t>(bj)] : 1.0) *
                            (dim > 2 ? weight[2][static_cast<std::size_t>(bk)] : 1.0));
        }
      }
  AO fine_ao = nullptr, coarse_ao = nullptr;
  GF_PETSC(DMDAGetAO(fine, &fine_ao));
  GF_PETSC(DMDAGetAO(coarse, &coarse_ao));
  GF_PETSC(AOApplicationToPetsc(fine_ao, static_cast<PetscInt>(rows.size()), rows.data()));
  GF_PETSC(AOApplicationToPetsc(coarse_ao, static_cast<PetscInt>(columns.size()), columns.data()));
  Mat p = nullptr;
  GF_PETSC(MatCreateAIJ(PetscObjectComm(reinterpret_cast<PetscObject>(fine)), fine_local,
                        coarse_local, PETSC_DETERMINE, PETSC_DETERMINE, per_row, nullptr, per_row,
                        nullptr, &p));
  for (std::size_t r = 0; r < rows.size(); ++r)
    GF_PETSC(MatSetValues(p, 1, &rows[r], per_row, &columns[r * static_cast<std::size_t>(per_row)],
                          &weights[r * static_cast<std::size_t>(per_row)], ADD_VALUES));
  GF_PETSC(MatAssemblyBegin(p, MAT_FINAL_ASSEMBLY));
  GF_PETSC(MatAssemblyEnd(p, MAT_FINAL_ASSEMBLY));
  return p;
}

}  // namespace

// The structured V-cycle of PressurePreconditioner::StructuredMultigrid (one rank): the same
// preconditioner as the PCMG default (piecewise-constant P, coarse operators P^T A P scaled down,
// forward Gauss-Seidel down, backward up), written on the cell arrays, so a level costs a few
// array sweeps, with semi-coarsening down to a tiny grid solved by a banded Cholesky.
// Each level stores, per axis a, the coupling w_a[c] >= 0 across the low face of cell c (to the
// cell c - e_a, wrapped on a periodic axis; 0 on a non-periodic boundary, so the high neighbour
// of the last cell, the wrapped first one, contributes nothing there), the Dirichlet diagonal
// terms e_a[c] of faces normal to a, and the identity term of an isolated cell:
//   (A x)_c = d_c x_c - sum_a (w_a[c] x_{c-e_a} + w_a[c+e_a] x_{c+e_a}),
//   d_c = sum_a (w_a[c] + w_a[c+e_a] + e_a[c]) + iso[c].
struct StructuredMultigrid {
  struct Level {
    std::array<int, 3> n{1, 1, 1};
    std::size_t size = 1;
    std::array<std::vector<double>, 3> w, e;
    std::vector<double> iso, diag, inv_diag, x, b, r;
    std::array<std::vector<int>, 3> parent;  // per axis: the coarse index of fine index i
    std::array<bool, 3> coarsened{false, false, false};
    std::array<double, 3> ratio{1.0, 1.0, 1.0};  // fine / coarse cell count per axis
    void allocate(int dim) {
      size = static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) *
             static_cast<std::size_t>(n[2]);
      for (int a = 0; a < dim; ++a) {
        w[static_cast<std::size_t>(a)].assign(size, 0.0);
        e[static_cast<std::size_t>(a)].assign(size, 0.0);
      }
      iso.assign(size, 0.0);
      diag.assign(size, 0.0);
      inv_diag.assign(size, 0.0);
      x.assign(size, 0.0);
      b.assign(size, 0.0);
      r.assign(size, 0.0);
    }
  };

  int dim = 2;
  std::array<bool, 3> periodic{false, false, false};
  std::vector<Level> levels;  // [0]: the fine grid
  int smooths = 1;
  bool red_black = false;
  bool scale_odd = true;  // an odd axis's scale: overcorrection x (n / n_coarse) / 2
  double odd_scale(double ratio) const { return scale_odd ? ratio / 2.0 : 1.0; }
  std::size_t bandwidth = 0;
  std::vector<double> band;       // coarsest: lower band of its Cholesky factor, row-major
  std::vector<double> inv_pivot;  // 1 / L_ii, 0 for a (numerically) zero pivot
  std::vector<double> work;

  static std::size_t at(std::size_t a) { return a; }

  // Levels: halve every axis that is even and keeps >= 2 cells (all of them or none without
  // semi-coarsening) while the grid has more than coarse_cells cells.
  StructuredMultigrid(std::array<int, 3> n, int dimension, std::array<bool, 3> periodic_axes,
                      int max_levels, int coarse_cells, bool semi, bool odd) {
    dim = dimension;
    periodic = periodic_axes;
    levels.emplace_back();
    levels.back().n = n;
    for (;;) {
      Level& fine = levels.back();
      const std::size_t cells = static_cast<std::size_t>(fine.n[0]) * fine.n[1] * fine.n[2];
      if (cells <= static_cast<std::size_t>(std::max(1, coarse_cells))) break;
      if (max_levels > 0 && static_cast<int>(levels.size()) >= max_levels) break;
      std::array<bool, 3> halve{false, false, false};
      bool any = false, all = true;
      for (int a = 0; a < dim; ++a) {
        const int na = fine.n[at(a)];
        halve[at(a)] = na / 2 >= 2 && (na % 2 == 0 || odd);
        any = any || halve[at(a)];
        all = all && halve[at(a)];
      }
      if (!any || (!semi && !all)) break;
      Level coarse;
      for (int a = 0; a < 3; ++a) {
        const int na = fine.n[at(a)];
        coarse.n[at(a)] = halve[at(a)] ? na / 2 : na;
        fine.coarsened[at(a)] = halve[at(a)];
        fine.ratio[at(a)] = static_cast<double>(na) / coarse.n[at(a)];
        fine.parent[at(a)].resize(static_cast<std::size_t>(na));
        // Pairs; on an odd count the last aggregate takes three cells.
        for (int i = 0; i < na; ++i)
          fine.parent[at(a)][static_cast<std::size_t>(i)] =
              halve[at(a)] ? std::min(i / 2, coarse.n[at(a)] - 1) : i;
      }
      levels.push_back(std::move(coarse));
    }
    for (Level& level : levels) level.allocate(dim);
  }

  std::size_t coarseSolveCost() const {
    const Level& c = levels.back();
    std::size_t bw = 0, stride = 1;
    for (int a = 0; a < dim; ++a) {
      const std::size_t na = static_cast<std::size_t>(c.n[at(a)]);
      if (na > 1) bw = std::max(bw, stride * (periodic[at(a)] && na > 2 ? na - 1 : 1));
      stride *= na;
    }
    return c.size * (bw + 1) * (bw + 1);
  }

  void computeDiagonal(Level& level) const {
    const int nx = level.n[0], ny = level.n[1], nz = level.n[2];
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = static_cast<std::size_t>(i + nx * (j + ny * k));
          const int ip = i < nx - 1 ? i + 1 : 0, jp = j < ny - 1 ? j + 1 : 0,
                    kp = k < nz - 1 ? k + 1 : 0;
          const std::size_t up[3] = {static_cast<std::size_t>(ip + nx * (j + ny * k)),
                                     static_cast<std::size_t>(i + nx * (jp + ny * k)),
                                     static_cast<std::size_t>(i + nx * (j + ny * kp))};
          double d = level.iso[c];
          for (int a = 0; a < dim; ++a)
            d += level.w[at(a)][c] + level.w[at(a)][up[a]] + level.e[at(a)][c];
          level.diag[c] = d;
          level.inv_diag[c] = d > 0.0 ? 1.0 / d : 0.0;
        }
  }

  // Coarse operators (P^T A_a P / s_a, s_a = overcorrection on a halved axis, 1 otherwise) and
  // the coarsest factorisation. The fine level's arrays are filled by assemble.
  void setup(double overcorrection) {
    for (std::size_t l = 0; l + 1 < levels.size(); ++l) {
      const Level& fine = levels[l];
      Level& coarse = levels[l + 1];
      for (int a = 0; a < dim; ++a) {
        std::fill(coarse.w[at(a)].begin(), coarse.w[at(a)].end(), 0.0);
        std::fill(coarse.e[at(a)].begin(), coarse.e[at(a)].end(), 0.0);
      }
      std::fill(coarse.iso.begin(), coarse.iso.end(), 0.0);
      const int nx = fine.n[0], ny = fine.n[1], nz = fine.n[2];
      const int cx = coarse.n[0], cy = coarse.n[1];
      const std::vector<int>&px = fine.parent[0], &py = fine.parent[1], &pz = fine.parent[2];
      for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = 0; i < nx; ++i) {
            const std::size_t c = static_cast<std::size_t>(i + nx * (j + ny * k));
            const int pi = px[static_cast<std::size_t>(i)], pj = py[static_cast<std::size_t>(j)],
                      pk = pz[static_cast<std::size_t>(k)];
            const std::size_t parent = static_cast<std::size_t>(pi + cx * (pj + cy * pk));
            const int low[3] = {i > 0 ? i - 1 : nx - 1, j > 0 ? j - 1 : ny - 1,
                                k > 0 ? k - 1 : nz - 1};
            const int own[3] = {pi, pj, pk};
            for (int a = 0; a < dim; ++a) {
              // A face between two aggregates couples them; one inside an aggregate cancels.
              if (fine.parent[at(a)][static_cast<std::size_t>(low[a])] != own[a])
                coarse.w[at(a)][parent] += fine.w[at(a)][c];
              coarse.e[at(a)][parent] += fine.e[at(a)][c];
            }
            coarse.iso[parent] += fine.iso[c];
          }
      double max_scale = 1.0;
      for (int a = 0; a < dim; ++a) {
        const double s =
            fine.coarsened[at(a)] ? overcorrection * odd_scale(fine.ratio[at(a)]) : 1.0;
        max_scale = std::max(max_scale, s);
        if (s == 1.0) continue;
        for (double& v : coarse.w[at(a)]) v /= s;
        for (double& v : coarse.e[at(a)]) v /= s;
      }
      if (max_scale != 1.0)
        for (double& v : coarse.iso) v /= max_scale;
      computeDiagonal(coarse);
    }
    factorCoarsest();
  }

  void factorCoarsest() {
    const Level& c = levels.back();
    const std::size_t size = c.size;
    std::size_t bw = 0, stride = 1;
    std::array<std::size_t, 3> strides{1, 1, 1};
    for (int a = 0; a < dim; ++a) {
      const std::size_t na = static_cast<std::size_t>(c.n[at(a)]);
      strides[at(a)] = stride;
      if (na > 1) bw = std::max(bw, stride * (periodic[at(a)] && na > 2 ? na - 1 : 1));
      stride *= na;
    }
    bandwidth = bw;
    const std::size_t width = bw + 1;
    band.assign(size * width, 0.0);  // entry (row, col), col in [row - bw, row]
    auto entry = [&](std::size_t row, std::size_t col) -> double& {
      return band[row * width + (col + bw - row)];
    };
    const int nx = c.n[0], ny = c.n[1], nz = c.n[2];
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t cell = static_cast<std::size_t>(i + nx * (j + ny * k));
          entry(cell, cell) += c.diag[cell];
          const int index[3] = {i, j, k};
          for (int a = 0; a < dim; ++a) {
            const double coupling = c.w[at(a)][cell];
            if (coupling == 0.0) continue;
            const int na = c.n[at(a)];
            const int low = index[a] > 0 ? index[a] - 1 : na - 1;
            const std::size_t other = cell - static_cast<std::size_t>(index[a]) * strides[at(a)] +
                                      static_cast<std::size_t>(low) * strides[at(a)];
            if (other == cell)
              entry(cell, cell) -= 2.0 * coupling;
            else
              entry(std::max(cell, other), std::min(cell, other)) -= coupling;
          }
        }
    inv_pivot.assign(size, 0.0);
    for (std::size_t i = 0; i < size; ++i) {
      const std::size_t first = i > bw ? i - bw : 0;
      for (std::size_t j = first; j <= i; ++j) {
        double s = entry(i, j);
        for (std::size_t k = first; k < j; ++k) s -= entry(i, k) * entry(j, k);
        if (j < i) {
          entry(i, j) = s * inv_pivot[j];
        } else {
          // A zero pivot (the constant mode of a closed coarse grid, to rounding) drops that
          // unknown: the coarse solve stays symmetric positive semi-definite.
          const bool zero = !(s > 1e-10 * c.diag[i]);
          entry(i, i) = zero ? 0.0 : std::sqrt(s);
          inv_pivot[i] = zero ? 0.0 : 1.0 / entry(i, i);
        }
      }
    }
    work.assign(size, 0.0);
  }

  void solveCoarsest(Level& c) {
    const std::size_t size = c.size, bw = bandwidth, width = bw + 1;
    for (std::size_t i = 0; i < size; ++i) {
      const std::size_t first = i > bw ? i - bw : 0;
      double s = c.b[i];
      const double* row = &band[i * width + bw - i];
      for (std::size_t k = first; k < i; ++k) s -= row[k] * work[k];
      work[i] = s * inv_pivot[i];
    }
    for (std::size_t i = size; i-- > 0;) {
      double s = work[i];
      const std::size_t last = std::min(size - 1, i + bw);
      for (std::size_t k = i + 1; k <= last; ++k) s -= band[k * width + (i + bw - k)] * c.x[k];
      c.x[i] = s * inv_pivot[i];
    }
  }

  // One Gauss-Seidel sweep, lexicographic forward or backward (its adjoint), or red-black
  // (forward: red then black; backward: black then red).
  template <int Dim>
  void sweep(Level& level, bool forward) const {
    const int nx = level.n[0], ny = level.n[1], nz = level.n[2];
    const double* w0 = level.w[0].data();
    const double* w1 = level.w[1].data();
    const double* w2 = Dim == 3 ? level.w[2].data() : nullptr;
    const double* inv = level.inv_diag.data();
    const double* b = level.b.data();
    double* x = level.x.data();
    const std::ptrdiff_t sy = nx, sz = static_cast<std::ptrdiff_t>(nx) * ny;
    auto relax = [&](std::ptrdiff_t c, std::ptrdiff_t im, std::ptrdiff_t ip, std::ptrdiff_t jm,
                     std::ptrdiff_t jp, std::ptrdiff_t km, std::ptrdiff_t kp) {
      double s = b[c] + w0[c] * x[im] + w0[ip] * x[ip] + w1[c] * x[jm] + w1[jp] * x[jp];
      if constexpr (Dim == 3) s += w2[c] * x[km] + w2[kp] * x[kp];
      x[c] = s * inv[c];
    };
    const int colours = red_black ? 2 : 1;
    for (int pass = 0; pass < colours; ++pass) {
      const int colour = forward ? pass : colours - 1 - pass;
      for (int kk = 0; kk < nz; ++kk) {
        const int k = forward ? kk : nz - 1 - kk;
        const std::ptrdiff_t dkm = k > 0 ? -sz : sz * (nz - 1),
                             dkp = k < nz - 1 ? sz : -sz * (nz - 1);
        for (int jj = 0; jj < ny; ++jj) {
          const int j = forward ? jj : ny - 1 - jj;
          const std::ptrdiff_t djm = j > 0 ? -sy : sy * (ny - 1),
                               djp = j < ny - 1 ? sy : -sy * (ny - 1);
          const std::ptrdiff_t base = sy * j + sz * k;
          auto at_i = [&](int i) {
            const std::ptrdiff_t c = base + i;
            relax(c, i > 0 ? c - 1 : c + nx - 1, i < nx - 1 ? c + 1 : c - nx + 1, c + djm, c + djp,
                  c + dkm, c + dkp);
          };
          if (red_black) {
            const int first = (colour + j + k) % 2;
            if (forward)
              for (int i = first; i < nx; i += 2) at_i(i);
            else
              for (int i = nx - 1 - ((nx - 1 - first) & 1); i >= 0; i -= 2) at_i(i);
            continue;
          }
          if (nx < 3) {
            for (int ii = 0; ii < nx; ++ii) at_i(forward ? ii : nx - 1 - ii);
            continue;
          }
          if (forward) {
            at_i(0);
            for (std::ptrdiff_t c = base + 1; c < base + nx - 1; ++c)
              relax(c, c - 1, c + 1, c + djm, c + djp, c + dkm, c + dkp);
            at_i(nx - 1);
          } else {
            at_i(nx - 1);
            for (std::ptrdiff_t c = base + nx - 2; c > base; --c)
              relax(c, c - 1, c + 1, c + djm, c + djp, c + dkm, c + dkp);
            at_i(0);
          }
        }
      }
    }
  }

  // Calls f(c, neighbours...) for the cells of one colour ((i + j + k) % 2 == colour).
  template <int Dim, typename F>
  static void forColour(const Level& level, int colour, F&& f) {
    const int nx = level.n[0], ny = level.n[1], nz = level.n[2];
    const std::ptrdiff_t sy = nx, sz = static_cast<std::ptrdiff_t>(nx) * ny;
    for (int k = 0; k < nz; ++k) {
      const std::ptrdiff_t dkm = k > 0 ? -sz : sz * (nz - 1),
                           dkp = k < nz - 1 ? sz : -sz * (nz - 1);
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t djm = j > 0 ? -sy : sy * (ny - 1),
                             djp = j < ny - 1 ? sy : -sy * (ny - 1);
        const std::ptrdiff_t base = sy * j + sz * k;
        for (int i = (colour + j + k) & 1; i < nx; i += 2) {
          const std::ptrdiff_t c = base + i;
          f(c, i > 0 ? c - 1 : c + nx - 1, i < nx - 1 ? c + 1 : c - nx + 1, c + djm, c + djp,
            c + dkm, c + dkp, i, j, k);
        }
      }
    }
  }

  // The down half of a red-black level from a zero guess, fused with the restriction: the first
  // red x = b / d (its black neighbours are 0), then black, red, black...; the residual then
  // vanishes on black cells, so only red ones are restricted. Needs a proper 2-colouring (no
  // odd periodic axis).
  template <int Dim>
  void downRedBlack(std::size_t l) {
    Level& level = levels[l];
    Level& coarse = levels[l + 1];
    const double* w0 = level.w[0].data();
    const double* w1 = level.w[1].data();
    const double* w2 = Dim == 3 ? level.w[2].data() : nullptr;
    const double* inv = level.inv_diag.data();
    const double* b = level.b.data();
    double* x = level.x.data();
    for (std::size_t c = 0; c < level.size; ++c) x[c] = 0.0;
    forColour<Dim>(level, 0, [&](std::ptrdiff_t c, auto...) { x[c] = b[c] * inv[c]; });
    auto neighbours = [&](std::ptrdiff_t c, std::ptrdiff_t im, std::ptrdiff_t ip, std::ptrdiff_t jm,
                          std::ptrdiff_t jp, std::ptrdiff_t km, std::ptrdiff_t kp) {
      double s = w0[c] * x[im] + w0[ip] * x[ip] + w1[c] * x[jm] + w1[jp] * x[jp];
      if constexpr (Dim == 3) s += w2[c] * x[km] + w2[kp] * x[kp];
      return s;
    };
    auto relax = [&](std::ptrdiff_t c, std::ptrdiff_t im, std::ptrdiff_t ip, std::ptrdiff_t jm,
                     std::ptrdiff_t jp, std::ptrdiff_t km, std::ptrdiff_t kp, int, int,
                     int) { x[c] = (b[c] + neighbours(c, im, ip, jm, jp, km, kp)) * inv[c]; };
    forColour<Dim>(level, 1, relax);
    for (int sweep = 1; sweep < smooths; ++sweep) {
      forColour<Dim>(level, 0, relax);
      forColour<Dim>(level, 1, relax);
    }
    const double* d = level.diag.data();
    std::fill(coarse.b.begin(), coarse.b.end(), 0.0);
    const int cx = coarse.n[0], cy = coarse.n[1];
    const int *px = level.parent[0].data(), *py = level.parent[1].data(),
              *pz = level.parent[2].data();
    double* cb = coarse.b.data();
    forColour<Dim>(
        level, 0,
        [&](std::ptrdiff_t c, std::ptrdiff_t im, std::ptrdiff_t ip, std::ptrdiff_t jm,
            std::ptrdiff_t jp, std::ptrdiff_t km, std::ptrdiff_t kp, int i, int j, int k) {
          cb[px[i] + cx * (py[j] + cy * pz[k])] +=
              b[c] - d[c] * x[c] + neighbours(c, im, ip, jm, jp, km, kp);
        });
  }

  bool properColouring(const Level& level) const {
    for (int a = 0; a < dim; ++a)
      if (periodic[at(a)] && level.n[at(a)] % 2 != 0) return false;
    return true;
  }

  void smooth(Level& level, bool forward) const {
    if (dim == 3)
      sweep<3>(level, forward);
    else
      sweep<2>(level, forward);
  }

  // r = b - A x on a level, restricted (summed) into the next level's b.
  void restrictResidual(std::size_t l) {
    Level& fine = levels[l];
    Level& coarse = levels[l + 1];
    std::fill(coarse.b.begin(), coarse.b.end(), 0.0);
    const int nx = fine.n[0], ny = fine.n[1], nz = fine.n[2];
    const int cx = coarse.n[0], cy = coarse.n[1];
    const double* x = fine.x.data();
    const std::ptrdiff_t sy = nx, sz = static_cast<std::ptrdiff_t>(nx) * ny;
    for (int k = 0; k < nz; ++k) {
      const std::ptrdiff_t dkm = k > 0 ? -sz : sz * (nz - 1),
                           dkp = k < nz - 1 ? sz : -sz * (nz - 1);
      const int pk = fine.parent[2][static_cast<std::size_t>(k)];
      for (int j = 0; j < ny; ++j) {
        const std::ptrdiff_t djm = j > 0 ? -sy : sy * (ny - 1),
                             djp = j < ny - 1 ? sy : -sy * (ny - 1);
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(cx) *
                                   (fine.parent[1][static_cast<std::size_t>(j)] + cy * pk);
        double* cb = coarse.b.data() + row;
        const int* px = fine.parent[0].data();
        for (int i = 0; i < nx; ++i) {
          const std::ptrdiff_t c = sy * j + sz * k + i;
          const std::ptrdiff_t im = i > 0 ? c - 1 : c + nx - 1,
                               ip = i < nx - 1 ? c + 1 : c - nx + 1;
          double s = fine.b[static_cast<std::size_t>(c)] -
                     fine.diag[static_cast<std::size_t>(c)] * x[c] +
                     fine.w[0][static_cast<std::size_t>(c)] * x[im] +
                     fine.w[0][static_cast<std::size_t>(ip)] * x[ip] +
                     fine.w[1][static_cast<std::size_t>(c)] * x[c + djm] +
                     fine.w[1][static_cast<std::size_t>(c + djp)] * x[c + djp];
          if (dim == 3)
            s += fine.w[2][static_cast<std::size_t>(c)] * x[c + dkm] +
                 fine.w[2][static_cast<std::size_t>(c + dkp)] * x[c + dkp];
          cb[px[i]] += s;
        }
      }
    }
  }

  void prolongAdd(std::size_t l) {
    Level& fine = levels[l];
    const Level& coarse = levels[l + 1];
    const int nx = fine.n[0], ny = fine.n[1], nz = fine.n[2];
    const int cx = coarse.n[0], cy = coarse.n[1];
    const int* px = fine.parent[0].data();
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const double* cxv =
            coarse.x.data() +
            static_cast<std::ptrdiff_t>(cx) * (fine.parent[1][static_cast<std::size_t>(j)] +
                                               cy * fine.parent[2][static_cast<std::size_t>(k)]);
        double* x = fine.x.data() + static_cast<std::ptrdiff_t>(nx) * (j + ny * k);
        for (int i = 0; i < nx; ++i) x[i] += cxv[px[i]];
      }
  }

  void cycle(std::size_t l) {
    Level& level = levels[l];
    if (l + 1 == levels.size()) {
      solveCoarsest(level);
      return;
    }
    if (red_black && properColouring(level)) {
      if (dim == 3)
        downRedBlack<3>(l);
      else
        downRedBlack<2>(l);
    } else {
      std::fill(level.x.begin(), level.x.end(), 0.0);
      for (int s = 0; s < smooths; ++s) smooth(level, true);
      restrictResidual(l);
    }
    cycle(l + 1);
    prolongAdd(l);
    for (int s = 0; s < smooths; ++s) smooth(level, false);
  }

  // y = B x, B the (symmetric) V-cycle from a zero guess.
  void apply(const double* in, double* out) {
    Level& fine = levels[0];
    std::copy(in, in + fine.size, fine.b.begin());
    cycle(0);
    std::copy(fine.x.begin(), fine.x.end(), out);
  }
};

namespace {
PetscErrorCode applyStructuredMultigrid(PC pc, Vec x, Vec y) {
  void* context = nullptr;
  PetscCall(PCShellGetContext(pc, &context));
  auto* mg = static_cast<StructuredMultigrid*>(context);
  const PetscScalar* in = nullptr;
  PetscScalar* out = nullptr;
  PetscCall(VecGetArrayRead(x, &in));
  PetscCall(VecGetArray(y, &out));
  mg->apply(in, out);
  PetscCall(VecRestoreArray(y, &out));
  PetscCall(VecRestoreArrayRead(x, &in));
  return 0;
}
}  // namespace

PressurePoisson::PressurePoisson(const Grid& grid, std::array<BoundaryKind, 6> sides,
                                 std::string options_prefix, PressureSolverSettings settings)
    : grid_(&grid), sides_(sides), prefix_(std::move(options_prefix)), settings_(settings) {
  checkSidesMatchGrid(grid, sides_);
  const int dim = grid.dimension();

  // A star-stencil copy of the cell DMDA with the same ownership, so the matrix holds only the
  // 2 dim + 1 couplings (the grid's own DMDA is a width-2 box) and Vec layouts are identical.
  DM cells = grid.dm(Location::cell());
  PetscInt procs[3] = {1, 1, 1};
  GF_PETSC(DMDAGetInfo(cells, nullptr, nullptr, nullptr, nullptr, &procs[0], &procs[1], &procs[2],
                       nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt* ranges[3] = {nullptr, nullptr, nullptr};
  GF_PETSC(DMDAGetOwnershipRanges(cells, &ranges[0], &ranges[1], &ranges[2]));
  auto boundary = [&](int a) { return grid.periodic(a) ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_NONE; };
  if (dim == 2) {
    GF_PETSC(DMDACreate2d(grid.comm(), boundary(0), boundary(1), DMDA_STENCIL_STAR, grid.cells(0),
                          grid.cells(1), procs[0], procs[1], 1, 1, ranges[0], ranges[1], &da_));
  } else {
    GF_PETSC(DMDACreate3d(grid.comm(), boundary(0), boundary(1), boundary(2), DMDA_STENCIL_STAR,
                          grid.cells(0), grid.cells(1), grid.cells(2), procs[0], procs[1], procs[2],
                          1, 1, ranges[0], ranges[1], ranges[2], &da_));
  }
  GF_PETSC(DMDASetInterpolationType(da_, DMDA_Q0));  // cell-centred coarsening: M -> M / 2
  GF_PETSC(DMSetUp(da_));
  GF_PETSC(DMCreateMatrix(da_, &matrix_));
  GF_PETSC(MatSetOption(matrix_, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
  GF_PETSC(MatSetOption(matrix_, MAT_SYMMETRIC, PETSC_TRUE));
  GF_PETSC(MatSetOption(matrix_, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
  GF_PETSC(DMCreateGlobalVector(da_, &rhs_));
  GF_PETSC(VecDuplicate(rhs_, &boundary_rhs_));
  GF_PETSC(VecSet(boundary_rhs_, 0.0));

  bool any_open = false;
  for (int a = 0; a < dim; ++a)
    for (bool high : {false, true}) any_open |= sides_[sideOf(a, high, dim)] == BoundaryKind::Open;
  if (!any_open) {
    GF_PETSC(MatNullSpaceCreate(grid.comm(), PETSC_TRUE, 0, nullptr, &null_space_));
    GF_PETSC(MatSetNullSpace(matrix_, null_space_));
  }

  GF_PETSC(KSPCreate(grid.comm(), &ksp_));
  GF_PETSC(KSPSetOptionsPrefix(ksp_, prefix_.c_str()));
  GF_PETSC(KSPSetOperators(ksp_, matrix_, matrix_));
  GF_PETSC(KSPSetType(ksp_, KSPCG));
  GF_PETSC(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
  GF_PETSC(KSPSetTolerances(ksp_, settings_.rtol, settings_.atol, PETSC_DEFAULT,
                            settings_.max_iterations));
  GF_PETSC(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE));
  configurePreconditioner();
  PetscInt interval = settings_.rebuild_interval;
  PetscBool set = PETSC_FALSE;
  GF_PETSC(PetscOptionsGetInt(nullptr, prefix_.c_str(), "-pc_rebuild_interval", &interval, &set));
  settings_.rebuild_interval = std::max<int>(1, static_cast<int>(interval));
  PetscReal overcorrection = settings_.multigrid_overcorrection;
  GF_PETSC(PetscOptionsGetReal(nullptr, prefix_.c_str(), "-pc_mg_overcorrection", &overcorrection,
                               nullptr));
  overcorrection_ = overcorrection > 0.0 ? static_cast<double>(overcorrection) : 1.0;
  GF_PETSC(KSPSetFromOptions(ksp_));
  // The options may have replaced the multigrid default by another preconditioner.
  PC pc = nullptr;
  PetscBool is_mg = PETSC_FALSE;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCMG, &is_mg));
  PetscBool is_shell = PETSC_FALSE;
  GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCSHELL, &is_shell));
  if (structured_ && !is_shell) structured_.reset();
  manages_multigrid_ =
      (settings_.preconditioner == PressurePreconditioner::GeometricMultigrid && is_mg) ||
      structured_ != nullptr;
  if (!manages_multigrid_) levels_ = 0;
}

PressurePoisson::~PressurePoisson() {
  for (Mat& m : coarse_operators_)
    if (m) MatDestroy(&m);
  for (Mat& m : interpolations_)
    if (m) MatDestroy(&m);
  if (ksp_) KSPDestroy(&ksp_);
  if (null_space_) MatNullSpaceDestroy(&null_space_);
  if (boundary_rhs_) VecDestroy(&boundary_rhs_);
  if (rhs_) VecDestroy(&rhs_);
  if (matrix_) MatDestroy(&matrix_);
  if (da_) DMDestroy(&da_);
}

void PressurePoisson::setGamgDefaults() {
  setOptionDefault(prefix_, "-pc_gamg_reuse_interpolation", "true");
  // The Chebyshev smoothers' upper eigenvalue bound is a few Krylov steps' estimate times a
  // safety factor (1.1 by default). Where the coefficients jump by 1e3 (water or mixture next to
  // air) the estimate can fall short, and a smoother that amplifies the top of the spectrum makes
  // the preconditioner indefinite for CG (DIVERGED_INDEFINITE_PC, seen on the saturated dam break
  // on 2 ranks). 1.3 costs a little smoothing and holds there.
  setOptionDefault(prefix_, "-mg_levels_ksp_chebyshev_esteig", "0,0.1,0,1.3");
}

void PressurePoisson::configurePreconditioner() {
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  const int dim = grid_->dimension();
  PetscBool use_structured = PETSC_TRUE;  // -<prefix>pc_smg false: the PCMG version instead
  GF_PETSC(PetscOptionsGetBool(nullptr, prefix_.c_str(), "-pc_smg", &use_structured, nullptr));
  if (!use_structured && settings_.preconditioner == PressurePreconditioner::StructuredMultigrid)
    settings_.preconditioner = PressurePreconditioner::GeometricMultigrid;
  if (settings_.preconditioner == PressurePreconditioner::StructuredMultigrid) {
    PetscInt smooths = settings_.multigrid_smoothing_steps;
    PetscInt coarse_cells = settings_.multigrid_coarse_cells;
    PetscBool semi = settings_.multigrid_semi_coarsening ? PETSC_TRUE : PETSC_FALSE;
    PetscBool red_black = settings_.multigrid_red_black ? PETSC_TRUE : PETSC_FALSE;
    PetscBool odd = settings_.multigrid_odd_aggregation ? PETSC_TRUE : PETSC_FALSE;
    PetscBool scale_odd = PETSC_TRUE;
    GF_PETSC(
        PetscOptionsGetBool(nullptr, prefix_.c_str(), "-pc_smg_odd_aggregation", &odd, nullptr));
    GF_PETSC(
        PetscOptionsGetBool(nullptr, prefix_.c_str(), "-pc_smg_scale_odd", &scale_odd, nullptr));
    const char* p = prefix_.c_str();
    GF_PETSC(PetscOptionsGetInt(nullptr, p, "-pc_smg_smooths", &smooths, nullptr));
    GF_PETSC(PetscOptionsGetInt(nullptr, p, "-pc_smg_coarse_cells", &coarse_cells, nullptr));
    GF_PETSC(PetscOptionsGetBool(nullptr, p, "-pc_smg_semi_coarsening", &semi, nullptr));
    GF_PETSC(PetscOptionsGetBool(nullptr, p, "-pc_smg_red_black", &red_black, nullptr));
    PetscBool is_seqaij = PETSC_FALSE;
    GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(matrix_), MATSEQAIJ, &is_seqaij));
    if (grid_->ranks() == 1 && is_seqaij) {
      std::array<bool, 3> periodic{false, false, false};
      for (int a = 0; a < dim; ++a) periodic[static_cast<std::size_t>(a)] = grid_->periodic(a);
      auto mg = std::make_unique<StructuredMultigrid>(
          std::array<int, 3>{grid_->cells(0), grid_->cells(1), dim == 3 ? grid_->cells(2) : 1}, dim,
          periodic, settings_.multigrid_levels, static_cast<int>(coarse_cells), semi, odd);
      // A coarsest grid too large for a banded factorisation goes to PCMG (LU, nested dissection).
      if (mg->coarseSolveCost() <= 50'000'000) {
        mg->smooths = std::max<int>(1, static_cast<int>(smooths));
        mg->red_black = red_black;
        mg->scale_odd = scale_odd;
        levels_ = static_cast<int>(mg->levels.size());
        structured_ = std::move(mg);
        GF_PETSC(PCSetType(pc, PCSHELL));
        GF_PETSC(PCShellSetContext(pc, structured_.get()));
        GF_PETSC(PCShellSetApply(pc, applyStructuredMultigrid));
        GF_PETSC(PCShellSetName(pc, "granflow structured multigrid V-cycle"));
        return;
      }
    }
    settings_.preconditioner = PressurePreconditioner::GeometricMultigrid;  // more ranks
  }
  switch (settings_.preconditioner) {
    case PressurePreconditioner::StructuredMultigrid:
    case PressurePreconditioner::GeometricMultigrid: {
      const std::vector<MultigridLevelLayout> hierarchy =
          multigridHierarchy(*grid_, da_, settings_.multigrid_levels,
                             settings_.multigrid_coarse_cells, settings_.multigrid_odd_aggregation);
      levels_ = static_cast<int>(hierarchy.size());
      if (levels_ == 1 && grid_->ranks() > 1) {
        // No level can be coarsened (an axis under 4 cells, or a rank's slab under 2): PCMG
        // would be a single level, i.e. a redundant LU of the whole matrix rebuilt at every
        // step. Smoothed aggregation needs no coarsenable grid.
        settings_.preconditioner = PressurePreconditioner::GAMG;
        levels_ = 0;
        GF_PETSC(PCSetType(pc, PCGAMG));
        setGamgDefaults();
        return;
      }
      GF_PETSC(PCSetType(pc, PCMG));
      GF_PETSC(PCMGSetLevels(pc, levels_, nullptr));
      GF_PETSC(PCMGSetType(pc, PC_MG_MULTIPLICATIVE));
      GF_PETSC(PCMGSetCycleType(pc, PC_MG_CYCLE_V));
      // Coarse operators are ours (updateCoarseOperators): P^T A P / overcorrection.
      GF_PETSC(PCMGSetGalerkin(pc, PC_MG_GALERKIN_NONE));
      {
        DM fine = da_;
        GF_PETSC(PetscObjectReference(reinterpret_cast<PetscObject>(fine)));
        interpolations_.assign(static_cast<std::size_t>(levels_), nullptr);
        for (int level = levels_ - 1; level > 0; --level) {
          // hierarchy[0] is the fine grid, PCMG's level levels_ − 1.
          DM coarse_dm =
              createCoarseDmda(*grid_, hierarchy[static_cast<std::size_t>(levels_ - level)]);
          Mat& interpolation = interpolations_[static_cast<std::size_t>(level)];
          interpolation =
              createCellInterpolation(coarse_dm, fine, dim, settings_.multigrid_interpolation);
          GF_PETSC(PCMGSetInterpolation(pc, level, interpolation));  // restriction: P^T
          GF_PETSC(DMDestroy(&fine));
          fine = coarse_dm;
        }
        GF_PETSC(DMDestroy(&fine));
      }
      for (int level = 1; level < levels_; ++level) {
        // One Gauss-Seidel sweep forward before the coarse correction and one backward after it
        // (each the adjoint of the other, so the V-cycle is symmetric), or symmetric SOR both.
        KSP down = nullptr, up = nullptr;
        PC down_pc = nullptr, up_pc = nullptr;
        // (PCMGGetSmootherDown would split the level's single smoother into two.)
        if (settings_.multigrid_split_sweeps)
          GF_PETSC(PCMGGetSmootherDown(pc, level, &down));
        else
          GF_PETSC(PCMGGetSmoother(pc, level, &down));
        GF_PETSC(KSPSetType(down, KSPRICHARDSON));
        GF_PETSC(KSPGetPC(down, &down_pc));
        GF_PETSC(PCSetType(down_pc, PCSOR));
        if (settings_.multigrid_split_sweeps) {
          GF_PETSC(PCSORSetSymmetric(down_pc, SOR_LOCAL_FORWARD_SWEEP));
          GF_PETSC(PCMGGetSmootherUp(pc, level, &up));
          GF_PETSC(KSPSetType(up, KSPRICHARDSON));
          GF_PETSC(KSPGetPC(up, &up_pc));
          GF_PETSC(PCSetType(up_pc, PCSOR));
          GF_PETSC(PCSORSetSymmetric(up_pc, SOR_LOCAL_BACKWARD_SWEEP));
        }
      }
      GF_PETSC(PCMGSetNumberSmooth(pc, 1));
      KSP coarse = nullptr;
      PC coarse_pc = nullptr;
      GF_PETSC(PCMGGetCoarseSolve(pc, &coarse));
      GF_PETSC(KSPSetType(coarse, KSPPREONLY));
      GF_PETSC(KSPGetPC(coarse, &coarse_pc));
      if (grid_->ranks() > 1) {
        GF_PETSC(PCSetType(coarse_pc, PCREDUNDANT));
        KSP inner = nullptr;
        GF_PETSC(PCRedundantGetKSP(coarse_pc, &inner));
        GF_PETSC(KSPGetPC(inner, &coarse_pc));
      }
      GF_PETSC(PCSetType(coarse_pc, PCLU));
      // The Galerkin coarse operator of a pure-Neumann problem is singular too.
      if (null_space_) GF_PETSC(PCFactorSetShiftType(coarse_pc, MAT_SHIFT_NONZERO));
      break;
    }
    case PressurePreconditioner::BoomerAMG:
      GF_PETSC(PCSetType(pc, PCHYPRE));
      GF_PETSC(PCHYPRESetType(pc, "boomeramg"));
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_coarsen_type", "HMIS");
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_interp_type", "ext+i");
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_P_max", "4");
      setOptionDefault(prefix_, "-pc_hypre_boomeramg_strong_threshold", dim == 2 ? "0.25" : "0.5");
      break;
    case PressurePreconditioner::GAMG:
      GF_PETSC(PCSetType(pc, PCGAMG));
      setGamgDefaults();
      break;
    case PressurePreconditioner::FromOptions:
      // Lets -<prefix>pc_type mg build its levels from the DMDA (Q0 interpolation).
      GF_PETSC(KSPSetDM(ksp_, da_));
      GF_PETSC(KSPSetDMActive(ksp_, PETSC_FALSE));
      break;
  }
}

void PressurePoisson::updateCoarseOperators() {
  if (structured_) {
    structured_->setup(overcorrection_);
    return;
  }
  if (levels_ < 2) return;
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  const bool first = coarse_operators_.empty();
  if (first) coarse_operators_.assign(static_cast<std::size_t>(levels_ - 1), nullptr);
  const double scale = 1.0 / overcorrection_;
  for (int level = levels_ - 1; level > 0; --level) {
    Mat fine = level == levels_ - 1 ? matrix_ : coarse_operators_[static_cast<std::size_t>(level)];
    Mat& coarse = coarse_operators_[static_cast<std::size_t>(level - 1)];
    GF_PETSC(MatPtAP(fine, interpolations_[static_cast<std::size_t>(level)],
                     first ? MAT_INITIAL_MATRIX : MAT_REUSE_MATRIX, PETSC_DEFAULT, &coarse));
    if (scale != 1.0) GF_PETSC(MatScale(coarse, scale));
  }
  if (first) {
    for (int level = 0; level < levels_; ++level) {
      KSP smoother = nullptr;
      GF_PETSC(PCMGGetSmoother(pc, level, &smoother));
      Mat op = level == levels_ - 1 ? matrix_ : coarse_operators_[static_cast<std::size_t>(level)];
      GF_PETSC(KSPSetOperators(smoother, op, op));
      if (level > 0 && settings_.multigrid_split_sweeps) {
        GF_PETSC(PCMGGetSmootherUp(pc, level, &smoother));
        GF_PETSC(KSPSetOperators(smoother, op, op));
      }
    }
  }
}

void PressurePoisson::assemble(const std::array<const Field*, 3>& beta,
                               const AtmosphericPressure& p_atmosphere) {
  const auto start = std::chrono::steady_clock::now();
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  std::vector<std::unique_ptr<GatheredFace>> faces;
  for (int a = 0; a < dim; ++a) {
    if (!beta[a] || beta[a]->location() != Location::faceNormalTo(a))
      throw std::invalid_argument("PressurePoisson::assemble: beta[" + std::to_string(a) +
                                  "] must be a field on the faces normal to axis " +
                                  std::to_string(a));
    faces.push_back(std::make_unique<GatheredFace>(*beta[a]));
  }
  std::array<double, 3> inv_h2{0, 0, 0};
  std::array<int, 3> n{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  std::array<BoundaryKind, 3> low{}, high{};
  for (int a = 0; a < dim; ++a) {
    inv_h2[a] = 1.0 / (grid.spacing(a) * grid.spacing(a));
    n[a] = grid.cells(a);
    periodic[a] = grid.periodic(a);
    low[a] = sides_[sideOf(a, false, dim)];
    high[a] = sides_[sideOf(a, true, dim)];
  }

  // One rank: the values go straight into the AIJ arrays (the DMDA pattern holds every stencil
  // entry, so the slots are found once); the structured multigrid's fine level is filled alike.
  PetscBool is_seqaij = PETSC_FALSE;
  GF_PETSC(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(matrix_), MATSEQAIJ, &is_seqaij));
  const bool direct = is_seqaij && grid.ranks() == 1;
  const IndexBox& owned = grid.ownedCells();
  const std::size_t slots = static_cast<std::size_t>(1 + 2 * dim);
  if (direct && row_offsets_.empty()) {
    PetscInt rows = 0;
    const PetscInt *ia = nullptr, *ja = nullptr;
    PetscBool done = PETSC_FALSE;
    GF_PETSC(MatGetRowIJ(matrix_, 0, PETSC_FALSE, PETSC_FALSE, &rows, &ia, &ja, &done));
    if (!done || static_cast<std::size_t>(rows) != owned.count())
      throw std::logic_error("PressurePoisson::assemble: unexpected matrix layout");
    row_offsets_.assign(owned.count() * slots, -1);
    auto find = [&](PetscInt row, PetscInt column) {
      for (PetscInt q = ia[row]; q < ia[row + 1]; ++q)
        if (ja[q] == column) return q;
      throw std::logic_error("PressurePoisson::assemble: stencil entry missing from the matrix");
    };
    forEach(owned, [&](int i, int j, int k) {
      const std::array<int, 3> cell{i, j, k};
      const PetscInt row = i + n[0] * (j + n[1] * k);
      PetscInt* slot = &row_offsets_[static_cast<std::size_t>(row) * slots];
      slot[0] = find(row, row);
      for (int a = 0; a < dim; ++a)
        for (int up = 0; up < 2; ++up) {
          std::array<int, 3> nb = cell;
          nb[static_cast<std::size_t>(a)] += up ? 1 : -1;
          int& m = nb[static_cast<std::size_t>(a)];
          if (m < 0 || m >= n[static_cast<std::size_t>(a)]) {
            if (!periodic[static_cast<std::size_t>(a)]) continue;
            m = (m + n[static_cast<std::size_t>(a)]) % n[static_cast<std::size_t>(a)];
          }
          slot[1 + 2 * a + up] = find(row, nb[0] + n[0] * (nb[1] + n[1] * nb[2]));
        }
    });
    value_count_ = ia[rows];
    GF_PETSC(MatRestoreRowIJ(matrix_, 0, PETSC_FALSE, PETSC_FALSE, &rows, &ia, &ja, &done));
  }
  PetscScalar* values = nullptr;
  if (direct) {
    GF_PETSC(MatSeqAIJGetArray(matrix_, &values));
    std::fill(values, values + value_count_, 0.0);
  } else {
    GF_PETSC(MatZeroEntries(matrix_));
  }
  StructuredMultigrid::Level* fine = structured_ ? &structured_->levels[0] : nullptr;
  if (fine) {
    for (int a = 0; a < dim; ++a) {
      std::fill(fine->w[static_cast<std::size_t>(a)].begin(),
                fine->w[static_cast<std::size_t>(a)].end(), 0.0);
      std::fill(fine->e[static_cast<std::size_t>(a)].begin(),
                fine->e[static_cast<std::size_t>(a)].end(), 0.0);
    }
    std::fill(fine->iso.begin(), fine->iso.end(), 0.0);
  }
  PetscScalar* boundary_data = nullptr;
  GF_PETSC(VecGetArray(boundary_rhs_, &boundary_data));
  if (direct && fine) {
    // One rank with the structured multigrid: flat sweeps. Per axis, the coupling across each
    // cell's low face (wrapped when periodic, 0 on a wall or a blocked face) and the Dirichlet
    // terms of open faces; then every row from them.
    const std::size_t nx = static_cast<std::size_t>(n[0]), ny = static_cast<std::size_t>(n[1]),
                      nz = static_cast<std::size_t>(n[2]);
    const std::size_t cells = nx * ny * nz;
    std::fill(boundary_data, boundary_data + cells, 0.0);
    for (int a = 0; a < dim; ++a) {
      const std::size_t axis = static_cast<std::size_t>(a);
      const ConstFieldView& b = faces[axis]->view();
      double* w = fine->w[axis].data();
      double* e = fine->e[axis].data();
      const std::size_t na = static_cast<std::size_t>(n[axis]);
      const bool open_low = low[axis] == BoundaryKind::Open,
                 open_high = high[axis] == BoundaryKind::Open;
      for (std::size_t k = 0; k < nz; ++k)
        for (std::size_t j = 0; j < ny; ++j) {
          const double* row = &b(0, static_cast<int>(j), static_cast<int>(k));
          const std::size_t base = nx * (j + ny * k);
          const std::size_t index[3] = {0, j, k};
          for (std::size_t i = 0; i < nx; ++i) {
            const double coefficient = row[i] * inv_h2[axis];
            w[base + i] = coefficient > 0.0 ? coefficient : 0.0;
          }
          if (periodic[axis]) continue;
          // Boundary faces: the low one of the first cell, the high one of the last.
          // The boundary face of cell (i, j, k) on side `up` of this axis (one rank: global
          // indices are local ones).
          auto wall = [&](std::size_t c, double coefficient, bool open, std::size_t i, bool up) {
            if (!(coefficient > 0.0) || !open) return;
            e[c] += 2.0 * coefficient;
            const std::array<int, 3> cell{static_cast<int>(i), static_cast<int>(j),
                                          static_cast<int>(k)};
            boundary_data[c] +=
                2.0 * coefficient * boundaryFaceAtmosphere(grid, p_atmosphere, a, up, cell);
          };
          if (a == 0) {
            w[base] = 0.0;
            wall(base, row[0] * inv_h2[0], open_low, 0, false);
            wall(base + nx - 1, row[nx] * inv_h2[0], open_high, nx - 1, true);
          } else if (index[axis] == 0 || index[axis] == na - 1) {
            const int jj = static_cast<int>(j), kk = static_cast<int>(k);
            const double* high_row = a == 1 ? &b(0, jj + 1, kk) : &b(0, jj, kk + 1);
            for (std::size_t i = 0; i < nx; ++i) {
              if (index[axis] == 0) {
                wall(base + i, w[base + i], open_low, i, false);
                w[base + i] = 0.0;
              }
              if (index[axis] == na - 1)
                wall(base + i, high_row[i] * inv_h2[axis], open_high, i, true);
            }
          }
        }
    }
    for (std::size_t c = 0; c < cells; ++c) fine->iso[c] = 0.0;
    structured_->computeDiagonal(*fine);
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t c = i + nx * (j + ny * k);
          const std::size_t up[3] = {i + 1 < nx ? c + 1 : c + 1 - nx,
                                     j + 1 < ny ? c + nx : c + nx - nx * ny,
                                     k + 1 < nz ? c + nx * ny : c + nx * ny - cells};
          const PetscInt* slot = &row_offsets_[c * slots];
          if (!(fine->diag[c] > 0.0)) {  // an isolated cell: identity row
            fine->iso[c] = 1.0;
            fine->diag[c] = 1.0;
            fine->inv_diag[c] = 1.0;
          }
          values[slot[0]] += fine->diag[c];
          for (int a = 0; a < dim; ++a) {
            const std::size_t axis = static_cast<std::size_t>(a);
            if (slot[1 + 2 * a] >= 0) values[slot[1 + 2 * a]] -= fine->w[axis][c];
            if (slot[2 + 2 * a] >= 0) values[slot[2 + 2 * a]] -= fine->w[axis][up[axis]];
          }
        }
    fine = nullptr;  // done: the generic loop below is skipped
  } else {
    const FieldView boundary_rhs(boundary_data, grid.ownedCells());
    MatStencil row{};
    std::array<MatStencil, 7> columns{};
    std::array<PetscScalar, 7> entries{};
    forEach(grid.ownedCells(), [&](int i, int j, int k) {
      row.i = i;
      row.j = j;
      row.k = k;
      int count = 1;
      double diagonal = 0.0, rhs = 0.0;
      const std::array<int, 3> cell{i, j, k};
      const std::size_t local = static_cast<std::size_t>(
          (i - owned.lo[0]) +
          owned.size[0] * ((j - owned.lo[1]) + owned.size[1] * (k - owned.lo[2])));
      const PetscInt* slot = direct ? &row_offsets_[local * slots] : nullptr;
      for (int a = 0; a < dim; ++a) {
        const ConstFieldView& b = faces[static_cast<std::size_t>(a)]->view();
        for (bool up : {false, true}) {
          std::array<int, 3> face = cell;
          if (up) face[a] += 1;
          const double coefficient = b(face[0], face[1], face[2]) * inv_h2[a];
          if (coefficient <= 0.0) continue;  // blocked face: homogeneous Neumann
          const bool on_boundary = !periodic[a] && (up ? cell[a] == n[a] - 1 : cell[a] == 0);
          if (on_boundary) {
            if ((up ? high[a] : low[a]) != BoundaryKind::Open) continue;  // wall: Neumann
            diagonal += 2.0 * coefficient;  // Dirichlet p_atm at the face
            rhs += 2.0 * coefficient * boundaryFaceAtmosphere(grid, p_atmosphere, a, up, cell);
            if (fine) fine->e[static_cast<std::size_t>(a)][local] += 2.0 * coefficient;
            continue;
          }
          diagonal += coefficient;
          if (fine && !up) fine->w[static_cast<std::size_t>(a)][local] = coefficient;
          if (direct) {
            values[slot[1 + 2 * a + (up ? 1 : 0)]] -= coefficient;
            continue;
          }
          std::array<int, 3> neighbour = cell;
          neighbour[a] += up ? 1 : -1;
          MatStencil& column = columns[static_cast<std::size_t>(count)];
          column.i = neighbour[0];
          column.j = neighbour[1];
          column.k = neighbour[2];
          entries[static_cast<std::size_t>(count)] = -coefficient;
          ++count;
        }
      }
      const double diagonal_entry = diagonal > 0.0 ? diagonal : 1.0;  // isolated cell: identity row
      if (fine && !(diagonal > 0.0)) fine->iso[local] = 1.0;
      boundary_rhs(i, j, k) = rhs;
      if (direct) {
        values[slot[0]] += diagonal_entry;
        return;
      }
      columns[0] = row;
      entries[0] = diagonal_entry;
      const PetscErrorCode code =
          MatSetValuesStencil(matrix_, 1, &row, count, columns.data(), entries.data(), ADD_VALUES);
      if (code != 0) throwPetscFailure(code, "MatSetValuesStencil", __FILE__, __LINE__);
    });
    if (fine) structured_->computeDiagonal(*fine);
  }
  if (direct) GF_PETSC(MatSeqAIJRestoreArray(matrix_, &values));
  GF_PETSC(VecRestoreArray(boundary_rhs_, &boundary_data));
  GF_PETSC(MatAssemblyBegin(matrix_, MAT_FINAL_ASSEMBLY));
  GF_PETSC(MatAssemblyEnd(matrix_, MAT_FINAL_ASSEMBLY));
  assembled_ = true;
  last_assembly_s_ = secondsSince(start);
}

int PressurePoisson::solve(const Field& divergence_star, Field& p) {
  if (!assembled_) throw std::logic_error("PressurePoisson::solve called before assemble");
  if (divergence_star.location() != Location::cell() || p.location() != Location::cell())
    throw std::invalid_argument("PressurePoisson::solve: divergence and p must be cell fields");
  {
    // b = (open-side terms) - div*: the arrays share the cell DMDA's layout.
    auto divergence = divergence_star.readOwned();
    const PetscScalar* boundary = nullptr;
    PetscScalar* b = nullptr;
    GF_PETSC(VecGetArrayRead(boundary_rhs_, &boundary));
    GF_PETSC(VecGetArray(rhs_, &b));
    const double* d = divergence.view().data();
    const std::size_t count = grid_->ownedCells().count();
    for (std::size_t c = 0; c < count; ++c) b[c] = boundary[c] - d[c];
    GF_PETSC(VecRestoreArray(rhs_, &b));
    GF_PETSC(VecRestoreArrayRead(boundary_rhs_, &boundary));
  }
  if (null_space_) GF_PETSC(MatNullSpaceRemove(null_space_, rhs_));

  const bool rebuild =
      !preconditioner_built_ || solves_since_rebuild_ >= settings_.rebuild_interval ||
      last_iterations_ > settings_.rebuild_iteration_growth * iterations_after_rebuild_ + 4.0;
  GF_PETSC(KSPSetReusePreconditioner(ksp_, rebuild ? PETSC_FALSE : PETSC_TRUE));
  const auto start = std::chrono::steady_clock::now();
  if (rebuild && manages_multigrid_) updateCoarseOperators();
  GF_PETSC(KSPSetUp(ksp_));
  PC pc = nullptr;
  GF_PETSC(KSPGetPC(ksp_, &pc));
  GF_PETSC(PCSetUp(pc));  // rebuilds only if the matrix changed and reuse is off
  last_setup_s_ = secondsSince(start);
  const auto solve_start = std::chrono::steady_clock::now();
  GF_PETSC(KSPSolve(ksp_, rhs_, p.global()));
  last_solve_s_ = secondsSince(solve_start);

  KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
  PetscInt iterations = 0;
  PetscReal residual = 0.0;
  GF_PETSC(KSPGetConvergedReason(ksp_, &reason));
  GF_PETSC(KSPGetIterationNumber(ksp_, &iterations));
  GF_PETSC(KSPGetResidualNorm(ksp_, &residual));
  last_iterations_ = static_cast<int>(iterations);
  last_residual_ = static_cast<double>(residual);
  last_rebuilt_ = rebuild;
  preconditioner_built_ = true;
  if (rebuild) {
    solves_since_rebuild_ = 0;
    iterations_after_rebuild_ = last_iterations_;
  }
  ++solves_since_rebuild_;
  if (reason < 0) {
    std::ostringstream message;
    message << "pressure solve (" << prefix_
            << ") did not converge: " << KSPConvergedReasons[reason] << ", " << iterations
            << " iterations, residual " << residual;
    throw DivergenceError(message.str());
  }
  p.updateGhosts();
  return last_iterations_;
}

}  // namespace granflow

#pragma once
// The structured multigrid V-cycle on one rank's cell arrays (PressurePreconditioner::
// StructuredMultigrid; pressure_poisson.hpp has the measurements that chose it). Used as the
// whole preconditioner on one rank, and for the redundant coarsest solve of the distributed
// version (distributed_multigrid.hpp) on several.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace granflow {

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

}  // namespace granflow

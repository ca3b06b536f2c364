#include "granflow/linear/distributed_multigrid.hpp"

#include <algorithm>
#include <numeric>

#include "granflow/linear/structured_multigrid.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

// Padded-array index of local cell (i, j, k) of a block with n cells per axis (one ghost layer
// on the axes below dim).
std::ptrdiff_t paddedIndex(int dim, const std::array<int, 3>& n, int i, int j, int k) {
  const std::ptrdiff_t px = n[0] + 2, py = dim > 1 ? n[1] + 2 : 1;
  return (i + 1) + px * ((dim > 1 ? j + 1 : j) + py * (dim > 2 ? k + 1 : k));
}

PetscInt sumBefore(const std::vector<PetscInt>& counts, int slab) {
  return std::accumulate(counts.begin(), counts.begin() + slab, PetscInt{0});
}

// A level's off-diagonal part: sum_a (w_a[c] x_{c-e_a} + w_a[c+e_a] x_{c+e_a}) on the padded
// arrays, the one sum the sweeps, the restriction and the product share.
struct Couplings {
  const double *w0, *w1, *w2;  // w2 null in 2-D
  std::ptrdiff_t sy, sz;
  Couplings(const std::array<std::vector<double>, 3>& w,
            const std::array<std::ptrdiff_t, 3>& stride, int dim)
      : w0(w[0].data()),
        w1(w[1].data()),
        w2(dim > 2 ? w[2].data() : nullptr),
        sy(stride[1]),
        sz(stride[2]) {}
  double operator()(const double* x, std::ptrdiff_t c) const {
    double s = w0[c] * x[c - 1] + w0[c + 1] * x[c + 1] + w1[c] * x[c - sy] + w1[c + sy] * x[c + sy];
    if (w2) s += w2[c] * x[c - sz] + w2[c + sz] * x[c + sz];
    return s;
  }
};

}  // namespace

DistributedMultigrid::DistributedMultigrid(MPI_Comm comm, int dimension,
                                           std::array<int, 3> global_cells,
                                           const std::array<std::vector<PetscInt>, 3>& slab_cells,
                                           std::array<bool, 3> periodic, int max_levels,
                                           int gather_cells, int coarse_cells, int smoothing_steps)
    : comm_(comm), dim_(dimension), periodic_(periodic), smooths_(std::max(1, smoothing_steps)) {
  GF_PETSC(MPI_Comm_rank(comm_, &rank_));
  Level fine;
  for (std::size_t a = 0; a < 3; ++a) {
    fine.slabs[a] = slab_cells[a].empty() || static_cast<int>(a) >= dim_ ? std::vector<PetscInt>{1}
                                                                         : slab_cells[a];
    fine.global[a] = static_cast<int>(a) < dim_ ? global_cells[a] : 1;
  }
  // Ranks are numbered x fastest over the slabs, as a DMDA numbers them.
  const int px = static_cast<int>(fine.slabs[0].size()),
            py = static_cast<int>(fine.slabs[1].size());
  slab_ = {rank_ % px, (rank_ / px) % py, rank_ / (px * py)};
  auto place = [&](Level& level) {
    for (std::size_t a = 0; a < 3; ++a) {
      level.n[a] = static_cast<int>(level.slabs[a][static_cast<std::size_t>(slab_[a])]);
      level.start[a] = static_cast<int>(sumBefore(level.slabs[a], slab_[a]));
    }
  };
  place(fine);
  levels_.push_back(std::move(fine));
  for (;;) {
    Level& current = levels_.back();
    const std::size_t cells = static_cast<std::size_t>(current.global[0]) *
                              static_cast<std::size_t>(current.global[1]) *
                              static_cast<std::size_t>(current.global[2]);
    if (cells <= static_cast<std::size_t>(std::max(1, gather_cells))) break;
    if (max_levels > 0 && static_cast<int>(levels_.size()) >= max_levels) break;
    std::array<bool, 3> halve{false, false, false};
    bool any = false;
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
      const auto& slabs = current.slabs[a];
      halve[a] = current.global[a] >= 4 &&
                 std::all_of(slabs.begin(), slabs.end(), [](PetscInt s) { return s >= 2; });
      any = any || halve[a];
    }
    if (!any) break;
    Level coarse;
    for (std::size_t a = 0; a < 3; ++a) {
      coarse.slabs[a] = current.slabs[a];
      if (halve[a])
        for (PetscInt& s : coarse.slabs[a]) s /= 2;
      coarse.global[a] =
          static_cast<int>(std::accumulate(coarse.slabs[a].begin(), coarse.slabs[a].end(), 0));
    }
    // A periodic axis with an odd count has no red-black colouring: gather before it (the
    // serial V-cycle smooths such a level lexicographically).
    bool colourable = true;
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a)
      colourable = colourable && !(periodic_[a] && coarse.global[a] % 2 != 0);
    if (!colourable) break;
    place(coarse);
    for (std::size_t a = 0; a < 3; ++a) {
      current.coarsened[a] = halve[a];
      current.ratio[a] = static_cast<double>(current.global[a]) / coarse.global[a];
      // Pairs of this rank's cells; on an odd count the last aggregate takes three.
      current.parent[a].resize(static_cast<std::size_t>(current.n[a]));
      for (int i = 0; i < current.n[a]; ++i)
        current.parent[a][static_cast<std::size_t>(i)] =
            halve[a] ? std::min(i / 2, coarse.n[a] - 1) : i;
    }
    levels_.push_back(std::move(coarse));
  }
  for (Level& level : levels_) allocate(level);
  // Every smoothed level exchanges ghosts, and the fine one also for the matrix-free product.
  for (std::size_t l = 0; l + 1 < levels_.size() || l == 0; ++l) buildHalo(levels_[l]);
  const Level& f = levels_.front();
  for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
    fine_w_[a].assign(f.owned(), 0.0);
    fine_e_[a].assign(f.owned(), 0.0);
  }
  fine_iso_.assign(f.owned(), 0.0);
  product_.assign(f.padded, 0.0);
  const int serial_levels =
      max_levels > 0 ? std::max(1, max_levels - distributedLevelCount() + 1) : 0;
  buildGather(coarse_cells, serial_levels);
}

DistributedMultigrid::~DistributedMultigrid() {
  for (Level& level : levels_)
    if (level.halo) PetscSFDestroy(&level.halo);
  if (gather_) PetscSFDestroy(&gather_);
}

bool DistributedMultigrid::properColouring() const {
  for (const Level& level : levels_)
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a)
      if (periodic_[a] && level.global[a] % 2 != 0) return false;
  return true;
}

int DistributedMultigrid::levelCount() const {
  return distributedLevelCount() - 1 + static_cast<int>(coarsest_->levels.size());
}

std::size_t DistributedMultigrid::coarseSolveCost() const {
  return coarsest_->coarseSolveCost();
}

void DistributedMultigrid::allocate(Level& level) {
  level.stride[0] = 1;
  level.stride[1] = dim_ > 1 ? level.n[0] + 2 : 0;
  level.stride[2] = dim_ > 2 ? static_cast<std::ptrdiff_t>(level.n[0] + 2) * (level.n[1] + 2) : 0;
  level.padded = static_cast<std::size_t>(level.n[0] + 2) *
                 static_cast<std::size_t>(dim_ > 1 ? level.n[1] + 2 : 1) *
                 static_cast<std::size_t>(dim_ > 2 ? level.n[2] + 2 : 1);
  for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
    level.w[a].assign(level.padded, 0.0);
    level.e[a].assign(level.padded, 0.0);
  }
  for (std::vector<double>* v : {&level.iso, &level.diag, &level.inv_diag, &level.x, &level.b})
    v->assign(level.padded, 0.0);
}

// Leaves: this rank's ghost cells across each face of its block (a star stencil needs no edges
// or corners); roots: the owned cells they mirror, on the neighbouring rank (or this one, across
// a periodic axis with one slab). Ghosts outside a non-periodic boundary stay 0.
void DistributedMultigrid::buildHalo(Level& level) {
  std::vector<PetscInt> leaves;
  std::vector<PetscSFNode> roots;
  const int px = static_cast<int>(level.slabs[0].size()),
            py = static_cast<int>(level.slabs[1].size());
  for (int a = 0; a < dim_; ++a) {
    const auto slot = static_cast<std::size_t>(a);
    for (bool high : {false, true}) {
      int g = high ? level.start[slot] + level.n[slot] : level.start[slot] - 1;
      if (g < 0 || g >= level.global[slot]) {
        if (!periodic_[slot]) continue;
        g = (g + level.global[slot]) % level.global[slot];
      }
      std::array<int, 3> owner = slab_;
      int owner_start = 0;
      for (int s = 0; s < static_cast<int>(level.slabs[slot].size()); ++s) {
        const int count = static_cast<int>(level.slabs[slot][static_cast<std::size_t>(s)]);
        if (g < owner_start + count) {
          owner[slot] = s;
          break;
        }
        owner_start += count;
      }
      std::array<int, 3> owner_n = level.n;
      owner_n[slot] = static_cast<int>(level.slabs[slot][static_cast<std::size_t>(owner[slot])]);
      const PetscMPIInt owner_rank = owner[0] + px * (owner[1] + py * owner[2]);
      std::array<int, 3> range = level.n;  // the face: one layer along a
      range[slot] = 1;
      for (int k = 0; k < range[2]; ++k)
        for (int j = 0; j < range[1]; ++j)
          for (int i = 0; i < range[0]; ++i) {
            std::array<int, 3> mine{i, j, k}, theirs{i, j, k};
            mine[slot] = high ? level.n[slot] : -1;
            theirs[slot] = g - owner_start;
            leaves.push_back(static_cast<PetscInt>(level.index(mine[0], mine[1], mine[2])));
            roots.push_back({owner_rank, static_cast<PetscInt>(paddedIndex(dim_, owner_n, theirs[0],
                                                                           theirs[1], theirs[2]))});
          }
    }
  }
  GF_PETSC(PetscSFCreate(comm_, &level.halo));
  GF_PETSC(PetscSFSetGraph(level.halo, static_cast<PetscInt>(level.padded),
                           static_cast<PetscInt>(leaves.size()), leaves.data(), PETSC_COPY_VALUES,
                           roots.data(), PETSC_COPY_VALUES));
  GF_PETSC(PetscSFSetUp(level.halo));
}

// The coarsest level gathered on every rank in rank-block order, and where each value sits in
// the natural (i + N (j + M k)) order of the serial solver.
void DistributedMultigrid::buildGather(int coarse_cells, int max_levels) {
  const Level& c = levels_.back();
  PetscLayout layout = nullptr;
  GF_PETSC(PetscLayoutCreate(comm_, &layout));
  GF_PETSC(PetscLayoutSetLocalSize(layout, static_cast<PetscInt>(c.owned())));
  GF_PETSC(PetscLayoutSetUp(layout));
  GF_PETSC(PetscSFCreate(comm_, &gather_));
  GF_PETSC(PetscSFSetGraphWithPattern(gather_, layout, PETSCSF_PATTERN_ALLGATHER));
  GF_PETSC(PetscLayoutDestroy(&layout));
  const int px = static_cast<int>(c.slabs[0].size()), py = static_cast<int>(c.slabs[1].size()),
            pz = static_cast<int>(c.slabs[2].size());
  natural_of_gathered_.clear();
  for (int r = 0; r < px * py * pz; ++r) {
    const std::array<int, 3> slab{r % px, (r / px) % py, r / (px * py)};
    std::array<int, 3> n{}, start{};
    for (std::size_t a = 0; a < 3; ++a) {
      n[a] = static_cast<int>(c.slabs[a][static_cast<std::size_t>(slab[a])]);
      start[a] = static_cast<int>(sumBefore(c.slabs[a], slab[a]));
    }
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          natural_of_gathered_.push_back(
              static_cast<std::size_t>(start[0] + i) +
              static_cast<std::size_t>(c.global[0]) *
                  (static_cast<std::size_t>(start[1] + j) +
                   static_cast<std::size_t>(c.global[1]) * static_cast<std::size_t>(start[2] + k)));
  }
  send_.assign(c.owned(), 0.0);
  gathered_.assign(natural_of_gathered_.size(), 0.0);
  coarsest_ = std::make_unique<StructuredMultigrid>(c.global, dim_, periodic_, max_levels,
                                                    coarse_cells, true, true);
  coarsest_->red_black = true;
  coarsest_->smooths = smooths_;
}

void DistributedMultigrid::exchange(const Level& level, std::vector<double>& values) const {
  GF_PETSC(PetscSFBcastBegin(level.halo, MPIU_SCALAR, values.data(), values.data(), MPI_REPLACE));
  GF_PETSC(PetscSFBcastEnd(level.halo, MPIU_SCALAR, values.data(), values.data(), MPI_REPLACE));
}

template <typename F>
void DistributedMultigrid::forOwned(const Level& level, F&& f) const {
  for (int k = 0; k < level.n[2]; ++k)
    for (int j = 0; j < level.n[1]; ++j) {
      const std::ptrdiff_t row = level.index(0, j, k);
      for (int i = 0; i < level.n[0]; ++i) f(row + i, i, j, k);
    }
}

// The cells of one colour: (global i + j + k) % 2 == colour.
template <typename F>
void DistributedMultigrid::forColour(const Level& level, int colour, F&& f) const {
  const int offset = colour + level.start[0] + level.start[1] + level.start[2];
  for (int k = 0; k < level.n[2]; ++k)
    for (int j = 0; j < level.n[1]; ++j) {
      const std::ptrdiff_t row = level.index(0, j, k);
      for (int i = (offset + j + k) & 1; i < level.n[0]; i += 2) f(row + i, i, j, k);
    }
}

void DistributedMultigrid::computeDiagonal(Level& level) const {
  forOwned(level, [&](std::ptrdiff_t c, int, int, int) {
    const auto cell = static_cast<std::size_t>(c);
    double d = level.iso[cell];
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a)
      d += level.w[a][cell] + level.w[a][static_cast<std::size_t>(c + level.stride[a])] +
           level.e[a][cell];
    level.diag[cell] = d;
    level.inv_diag[cell] = d > 0.0 ? 1.0 / d : 0.0;
  });
}

void DistributedMultigrid::clearFineCoefficients() {
  for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
    std::fill(fine_w_[a].begin(), fine_w_[a].end(), 0.0);
    std::fill(fine_e_[a].begin(), fine_e_[a].end(), 0.0);
  }
  std::fill(fine_iso_.begin(), fine_iso_.end(), 0.0);
}

void DistributedMultigrid::updateFineLevel() {
  Level& fine = levels_.front();
  std::size_t q = 0;
  forOwned(fine, [&](std::ptrdiff_t c, int, int, int) {
    const auto cell = static_cast<std::size_t>(c);
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
      fine.w[a][cell] = fine_w_[a][q];
      fine.e[a][cell] = fine_e_[a][q];
    }
    fine.iso[cell] = fine_iso_[q];
    ++q;
  });
  for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) exchange(fine, fine.w[a]);
  computeDiagonal(fine);
}

void DistributedMultigrid::multiply(const double* in, double* out) {
  const Level& fine = levels_.front();
  std::vector<double>& x = product_;
  std::size_t q = 0;
  forOwned(fine,
           [&](std::ptrdiff_t c, int, int, int) { x[static_cast<std::size_t>(c)] = in[q++]; });
  exchange(fine, x);
  const Couplings off_diagonal(fine.w, fine.stride, dim_);
  const double* d = fine.diag.data();
  const double* v = x.data();
  q = 0;
  forOwned(fine,
           [&](std::ptrdiff_t c, int, int, int) { out[q++] = d[c] * v[c] - off_diagonal(v, c); });
}

void DistributedMultigrid::setup(double overcorrection) {
  for (std::size_t l = 0; l + 1 < levels_.size(); ++l) {
    const Level& fine = levels_[l];
    Level& coarse = levels_[l + 1];
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
      std::fill(coarse.w[a].begin(), coarse.w[a].end(), 0.0);
      std::fill(coarse.e[a].begin(), coarse.e[a].end(), 0.0);
    }
    std::fill(coarse.iso.begin(), coarse.iso.end(), 0.0);
    forOwned(fine, [&](std::ptrdiff_t c, int i, int j, int k) {
      const auto cell = static_cast<std::size_t>(c);
      const int index[3] = {i, j, k};
      const int own[3] = {fine.parent[0][static_cast<std::size_t>(i)],
                          fine.parent[1][static_cast<std::size_t>(j)],
                          fine.parent[2][static_cast<std::size_t>(k)]};
      const std::size_t target = fine.parentIn(coarse, i, j, k);
      for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
        // A face between two aggregates couples them (the first cell's low neighbour is
        // another rank's or the boundary); one inside an aggregate cancels.
        const int low = index[a] - 1;
        if (low < 0 || fine.parent[a][static_cast<std::size_t>(low)] != own[a])
          coarse.w[a][target] += fine.w[a][cell];
        coarse.e[a][target] += fine.e[a][cell];
      }
      coarse.iso[target] += fine.iso[cell];
    });
    double max_scale = 1.0;
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
      const double s = fine.coarsened[a] ? overcorrection * fine.ratio[a] / 2.0 : 1.0;
      max_scale = std::max(max_scale, s);
      if (s == 1.0) continue;
      for (double& v : coarse.w[a]) v /= s;
      for (double& v : coarse.e[a]) v /= s;
    }
    if (max_scale != 1.0)
      for (double& v : coarse.iso) v /= max_scale;
    if (coarse.halo) {
      for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a)
        exchange(coarse, coarse.w[a]);
      computeDiagonal(coarse);
    }
  }
  // The gathered level's operator on every rank, in natural order, and its serial levels.
  const Level& c = levels_.back();
  StructuredMultigrid::Level& whole = coarsest_->levels.front();
  for (std::size_t a = 0; a < static_cast<std::size_t>(dim_); ++a) {
    gatherToAll(c.w[a], whole.w[a]);
    gatherToAll(c.e[a], whole.e[a]);
  }
  gatherToAll(c.iso, whole.iso);
  coarsest_->computeDiagonal(whole);
  coarsest_->setup(overcorrection);
}

// The gathered level's owned values (padded array) on every rank, in natural order.
void DistributedMultigrid::gatherToAll(const std::vector<double>& values,
                                       std::vector<double>& natural) {
  std::size_t q = 0;
  forOwned(levels_.back(), [&](std::ptrdiff_t cell, int, int, int) {
    send_[q++] = values[static_cast<std::size_t>(cell)];
  });
  GF_PETSC(PetscSFBcastBegin(gather_, MPIU_SCALAR, send_.data(), gathered_.data(), MPI_REPLACE));
  GF_PETSC(PetscSFBcastEnd(gather_, MPIU_SCALAR, send_.data(), gathered_.data(), MPI_REPLACE));
  for (std::size_t g = 0; g < gathered_.size(); ++g)
    natural[natural_of_gathered_[g]] = gathered_[g];
}

void DistributedMultigrid::relaxColour(Level& level, int colour) const {
  const Couplings off_diagonal(level.w, level.stride, dim_);
  const double* inv = level.inv_diag.data();
  const double* b = level.b.data();
  double* x = level.x.data();
  forColour(level, colour,
            [&](std::ptrdiff_t c, int, int, int) { x[c] = (b[c] + off_diagonal(x, c)) * inv[c]; });
}

void DistributedMultigrid::solveCoarsest() {
  Level& c = levels_.back();
  StructuredMultigrid::Level& whole = coarsest_->levels.front();
  gatherToAll(c.b, whole.b);
  coarsest_->cycle(0);
  const auto nx = static_cast<std::size_t>(c.global[0]), ny = static_cast<std::size_t>(c.global[1]);
  forOwned(c, [&](std::ptrdiff_t cell, int i, int j, int k) {
    const std::size_t natural = static_cast<std::size_t>(c.start[0] + i) +
                                nx * (static_cast<std::size_t>(c.start[1] + j) +
                                      ny * static_cast<std::size_t>(c.start[2] + k));
    c.x[static_cast<std::size_t>(cell)] = whole.x[natural];
  });
}

// One V-cycle from level l down, from a zero guess on it (the red-black structure of
// StructuredMultigrid::downRedBlack: the first red sweep is x = b / d, and after the last black
// one the residual vanishes on black cells, so only red ones are restricted).
void DistributedMultigrid::cycle(std::size_t l) {
  Level& level = levels_[l];
  if (l + 1 == levels_.size()) {
    solveCoarsest();
    return;
  }
  Level& coarse = levels_[l + 1];
  double* x = level.x.data();
  const double* b = level.b.data();
  const double* inv = level.inv_diag.data();
  std::fill(level.x.begin(), level.x.end(), 0.0);
  forColour(level, 0, [&](std::ptrdiff_t c, int, int, int) { x[c] = b[c] * inv[c]; });
  exchange(level, level.x);
  relaxColour(level, 1);
  exchange(level, level.x);
  for (int s = 1; s < smooths_; ++s) {
    relaxColour(level, 0);
    exchange(level, level.x);
    relaxColour(level, 1);
    exchange(level, level.x);
  }
  std::fill(coarse.b.begin(), coarse.b.end(), 0.0);
  const Couplings off_diagonal(level.w, level.stride, dim_);
  const double* d = level.diag.data();
  forColour(level, 0, [&](std::ptrdiff_t c, int i, int j, int k) {
    coarse.b[level.parentIn(coarse, i, j, k)] += b[c] - d[c] * x[c] + off_diagonal(x, c);
  });
  cycle(l + 1);
  forOwned(level, [&](std::ptrdiff_t c, int i, int j, int k) {
    x[c] += coarse.x[level.parentIn(coarse, i, j, k)];
  });
  exchange(level, level.x);
  for (int s = 0; s < smooths_; ++s) {
    relaxColour(level, 1);
    exchange(level, level.x);
    relaxColour(level, 0);
    // The last sweep's ghosts are not read: the finer level prolongs from owned cells only.
    if (s + 1 < smooths_) exchange(level, level.x);
  }
}

void DistributedMultigrid::apply(const double* in, double* out) {
  Level& fine = levels_.front();
  std::size_t q = 0;
  forOwned(fine,
           [&](std::ptrdiff_t c, int, int, int) { fine.b[static_cast<std::size_t>(c)] = in[q++]; });
  cycle(0);
  q = 0;
  forOwned(fine, [&](std::ptrdiff_t c, int, int, int) {
    out[q++] = fine.x[static_cast<std::size_t>(c)];
  });
}

}  // namespace granflow

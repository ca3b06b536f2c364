// VOF advection (numerics/vof_advection.hpp) on a serial stand-in for the driver: Zalesak's
// slotted disk, the time-reversed single vortex of Rider & Kothe (1998, J. Comput. Phys. 141,
// "Reconstructing volume tracking"), translations in 2-D/3-D, and the upwind comparison scheme.
//
// Shape errors are L1 distances to the initial field: E = sum |gamma(T) - gamma(0)| h_x h_y
// (absolute), and E_rel = E / sum gamma(0) h_x h_y (relative to the initial heavy-phase volume).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "granflow/numerics/vof_advection.hpp"

namespace granflow {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kGhost = 2;

ConstFieldView readOnly(FieldView view) {
  return {view.data(), view.storage()};
}

// One block holding the whole domain [0, extent] with `kGhost` ghost layers, ghosts filled by
// copying (periodic wrap or zero gradient), face velocities stored per axis. It plays the part
// of the driver in the contract of vof_advection.hpp.
class SerialVofGrid {
 public:
  SerialVofGrid(int dimension, std::array<int, 3> cells, std::array<double, 3> extent,
                bool periodic)
      : dimension_(dimension), periodic_(periodic) {
    for (int a = 0; a < 3; ++a) {
      const auto s = static_cast<std::size_t>(a);
      const bool used = a < dimension;
      owned_.size[s] = used ? cells[s] : 1;
      ghosted_.lo[s] = used ? -kGhost : 0;
      ghosted_.size[s] = owned_.size[s] + (used ? 2 * kGhost : 0);
      spacing_[s] = used ? extent[s] / cells[s] : 1.0;
    }
    gamma_.assign(ghosted_.count(), 0.0);
    gamma_new_.assign(owned_.count(), 0.0);
    dilation_.assign(owned_.count(), 0.0);
    for (int a = 0; a < dimension; ++a) {
      const auto s = static_cast<std::size_t>(a);
      face_box_[s] = owned_;
      face_box_[s].size[s] += 1;
      velocity_[s].assign(face_box_[s].count(), 0.0);
    }
  }

  const IndexBox& owned() const { return owned_; }
  const std::array<double, 3>& spacing() const { return spacing_; }
  double cellVolume() const { return spacing_[0] * spacing_[1] * spacing_[2]; }
  FieldView gamma() { return {gamma_.data(), ghosted_}; }
  ConstFieldView gamma() const { return {gamma_.data(), ghosted_}; }
  ConstFieldView constGamma() const { return gamma(); }
  FieldView velocity(int axis) {
    return {velocity_[static_cast<std::size_t>(axis)].data(),
            face_box_[static_cast<std::size_t>(axis)]};
  }
  std::array<ConstFieldView, 3> velocities() const {
    std::array<ConstFieldView, 3> views;
    for (int a = 0; a < dimension_; ++a) {
      const auto s = static_cast<std::size_t>(a);
      views[s] = ConstFieldView(velocity_[s].data(), face_box_[s]);
    }
    return views;
  }

  // gamma = fraction of `samples`^d midpoints of each cell for which inside(x, y, z) holds.
  template <typename Inside>
  void fillBySampling(Inside inside, int samples) {
    FieldView g = gamma();
    const int sk = dimension_ == 3 ? samples : 1;
    forEach(owned_, [&](int i, int j, int k) {
      int hits = 0;
      for (int c = 0; c < sk; ++c)
        for (int b = 0; b < samples; ++b)
          for (int a = 0; a < samples; ++a) {
            const double x = (i + (a + 0.5) / samples) * spacing_[0];
            const double y = (j + (b + 0.5) / samples) * spacing_[1];
            const double z = (k + (c + 0.5) / sk) * spacing_[2];
            hits += inside(x, y, z) ? 1 : 0;
          }
      g(i, j, k) = static_cast<double>(hits) / (samples * samples * sk);
    });
  }

  void fillGhosts() {
    FieldView g = gamma();
    forEach(ghosted_, [&](int i, int j, int k) {
      if (owned_.contains(i, j, k)) return;
      std::array<int, 3> source{i, j, k};
      for (int a = 0; a < dimension_; ++a) {
        const auto s = static_cast<std::size_t>(a);
        const int n = owned_.size[s];
        source[s] = periodic_ ? ((source[s] % n) + n) % n : std::clamp(source[s], 0, n - 1);
      }
      g(i, j, k) = g(source[0], source[1], source[2]);
    });
  }

  // One split step of the contract, with the velocities currently stored.
  VofSweepStats step(long long n, double dt, VofFluxScheme scheme = VofFluxScheme::Plic,
                     InterfaceNormalMethod normal = InterfaceNormalMethod::MixedYoungsCentred) {
    return splitStep(n, [&](int axis, ConstFieldView dilation, FieldView out) {
      return vofSweep({dimension_, axis, dt, spacing_, scheme, normal}, owned_, constGamma(),
                      velocities()[static_cast<std::size_t>(axis)], dilation, out);
    });
  }

  VofSweepStats upwindUnsplitStep(double dt) {
    fillGhosts();
    const FieldView out(gamma_new_.data(), owned_);
    const VofSweepStats stats =
        vofUpwindUnsplitUpdate(dimension_, dt, spacing_, owned_, constGamma(), velocities(), out);
    copyBack();
    return stats;
  }

  // Largest time step with a split Courant number (W&Y) of `courant`, for the stored velocities.
  double stableDt(double courant) const {
    return courant / vofCourantNumber(dimension_, owned_, velocities(), 1.0, spacing_);
  }

  std::vector<double> ownedValues() const {
    std::vector<double> values;
    values.reserve(owned_.count());
    const ConstFieldView g = gamma();
    forEach(owned_, [&](int i, int j, int k) { values.push_back(g(i, j, k)); });
    return values;
  }

  // One split step of the porosity-weighted form: `cell_porosity` over the ghosted box, face
  // porosity per axis laid out like the velocities; on a non-periodic grid the fluxes through
  // the domain's faces are summed into boundary_inflow.
  VofSweepStats porousStep(long long n, double dt, const std::vector<double>& cell_porosity,
                           const std::array<std::vector<double>, 3>& face_porosity) {
    return splitStep(n, [&](int axis, ConstFieldView dilation, FieldView out) {
      const auto slot = static_cast<std::size_t>(axis);
      VofSweepParams params{dimension_, axis, dt, spacing_};
      params.low_boundary = params.high_boundary = !periodic_;
      const VofPorosity porosity{ConstFieldView(cell_porosity.data(), ghosted_),
                                 ConstFieldView(face_porosity[slot].data(), face_box_[slot])};
      return vofSweep(params, owned_, constGamma(), velocities()[slot], dilation, out, &porosity);
    });
  }
  const IndexBox& ghosted() const { return ghosted_; }
  const IndexBox& faces(int axis) const { return face_box_[static_cast<std::size_t>(axis)]; }

 private:
  // The driver's loop: dilation indicator from gamma^n, then per sweep axis ghosts, sweep(axis,
  // dilation, out) and the copy back.
  template <typename Sweep>
  VofSweepStats splitStep(long long n, Sweep sweep) {
    const FieldView dilation(dilation_.data(), owned_);
    computeDilationIndicator(owned_, constGamma(), dilation);
    VofSweepStats stats;
    const std::array<int, 3> order = vofSweepOrder(n, dimension_);
    for (int s = 0; s < dimension_; ++s) {
      fillGhosts();
      stats.merge(sweep(order[static_cast<std::size_t>(s)], readOnly(dilation),
                        FieldView(gamma_new_.data(), owned_)));
      copyBack();
    }
    return stats;
  }

  void copyBack() {
    const FieldView g = gamma();
    const ConstFieldView out(gamma_new_.data(), owned_);
    forEach(owned_, [&](int i, int j, int k) { g(i, j, k) = out(i, j, k); });
  }

  int dimension_;
  bool periodic_;
  IndexBox owned_, ghosted_;
  std::array<double, 3> spacing_{1.0, 1.0, 1.0};
  std::vector<double> gamma_, gamma_new_, dilation_;
  std::array<IndexBox, 3> face_box_{};
  std::array<std::vector<double>, 3> velocity_{};
};

double sum(const std::vector<double>& values) {
  double total = 0.0;
  for (const double v : values) total += v;
  return total;
}

double l1Distance(const std::vector<double>& a, const std::vector<double>& b) {
  double total = 0.0;
  for (std::size_t n = 0; n < a.size(); ++n) total += std::abs(a[n] - b[n]);
  return total;
}

struct RunResult {
  double l1_absolute = 0.0;   // sum |gamma(T) - gamma(0)| * cell volume
  double l1_relative = 0.0;   // ... / initial heavy-phase volume
  double volume_error = 0.0;  // |V(T) - V(0)| / V(0)
  double min_gamma = 0.0, max_gamma = 0.0;
  VofSweepStats stats;
  long long steps = 0;
};

RunResult finish(const SerialVofGrid& grid, const std::vector<double>& initial,
                 const VofSweepStats& stats, long long steps) {
  const std::vector<double> final_values = grid.ownedValues();
  RunResult r;
  const double v0 = sum(initial);
  r.l1_absolute = l1Distance(final_values, initial) * grid.cellVolume();
  r.l1_relative = l1Distance(final_values, initial) / v0;
  r.volume_error = std::abs(sum(final_values) - v0) / v0;
  r.min_gamma = *std::min_element(final_values.begin(), final_values.end());
  r.max_gamma = *std::max_element(final_values.begin(), final_values.end());
  r.stats = stats;
  r.steps = steps;
  return r;
}

// Advects grid's γ with its (steady) velocities from t = 0 to 1 at Courant number 0.5.
RunResult runSteadyToOne(SerialVofGrid& grid) {
  const auto steps = static_cast<long long>(std::ceil(1.0 / grid.stableDt(0.5)));
  const double dt = 1.0 / static_cast<double>(steps);
  const std::vector<double> initial = grid.ownedValues();
  VofSweepStats stats;
  for (long long s = 0; s < steps; ++s) stats.merge(grid.step(s, dt));
  return finish(grid, initial, stats, steps);
}

void print(const char* name, int n, const RunResult& r) {
  std::printf(
      "[%s N=%d] steps %lld  L1 abs %.4e  rel %.4e  volume err %.2e  gamma in [%.3g, 1%+.3g]  "
      "max excursion %.2e  clipped %zu\n",
      name, n, r.steps, r.l1_absolute, r.l1_relative, r.volume_error, r.min_gamma,
      r.max_gamma - 1.0, r.stats.max_excursion, r.stats.clipped_cells);
}

// Both runs, the fine one on twice the cells, and the observed order of the L1 error.
void printConvergence(const char* name, int n, const RunResult& coarse, const RunResult& fine) {
  print(name, n, coarse);
  print(name, 2 * n, fine);
  std::printf("[%s] observed order %d->%d: %.2f\n", name, n, 2 * n,
              std::log2(coarse.l1_absolute / fine.l1_absolute));
}

void expectConservativeAndBounded(const RunResult& r) {
  EXPECT_LE(r.volume_error, 1e-12);
  EXPECT_EQ(r.stats.clipped_cells, 0u);  // nothing left [0, 1] by more than 1e-12 ...
  EXPECT_LE(r.stats.max_excursion, kVofClipTolerance);  // ... before the round-off clip
  EXPECT_GE(r.min_gamma, 0.0);
  EXPECT_LE(r.max_gamma, 1.0);
}

bool inDisk(double x, double y, double cx, double cy, double r) {
  return (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r;
}

// Rider & Kothe's reversed single vortex, psi = sin^2(pi x) sin^2(pi y) cos(pi t / T) / pi,
// u = -dpsi/dy, v = dpsi/dx, with face velocities from differences of psi at the cell corners
// so that the discrete divergence vanishes identically. Velocities use mid-step time.
RunResult runReversedVortex(int n, double period, VofFluxScheme scheme,
                            InterfaceNormalMethod normal, bool unsplit_upwind = false,
                            double courant = 0.5) {
  SerialVofGrid grid(2, {n, n, 1}, {1.0, 1.0, 1.0}, false);
  grid.fillBySampling([](double x, double y, double) { return inDisk(x, y, 0.5, 0.75, 0.15); }, 16);
  const double h = 1.0 / n;
  std::vector<double> psi(static_cast<std::size_t>((n + 1) * (n + 1)));
  auto node = [&](int i, int j) -> double& {
    return psi[static_cast<std::size_t>(j * (n + 1) + i)];
  };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double sx = std::sin(kPi * i * h), sy = std::sin(kPi * j * h);
      node(i, j) = sx * sx * sy * sy / kPi;
    }
  auto setVelocity = [&](double factor) {
    FieldView u = grid.velocity(0), v = grid.velocity(1);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= n; ++i) u(i, j) = -factor * (node(i, j + 1) - node(i, j)) / h;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i < n; ++i) v(i, j) = factor * (node(i + 1, j) - node(i, j)) / h;
  };
  setVelocity(1.0);  // the fastest instant fixes the step
  const auto steps = static_cast<long long>(std::ceil(period / grid.stableDt(courant)));
  const double dt = period / static_cast<double>(steps);
  const std::vector<double> initial = grid.ownedValues();
  VofSweepStats stats;
  for (long long s = 0; s < steps; ++s) {
    setVelocity(std::cos(kPi * (static_cast<double>(s) + 0.5) * dt / period));
    stats.merge(unsplit_upwind ? grid.upwindUnsplitStep(dt) : grid.step(s, dt, scheme, normal));
  }
  return finish(grid, initial, stats, steps);
}

TEST(VofAdvection, SweepOrderAlternates) {
  EXPECT_EQ(vofSweepOrder(0, 2), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(vofSweepOrder(1, 2), (std::array<int, 3>{1, 0, 2}));
  EXPECT_EQ(vofSweepOrder(2, 2), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(vofSweepOrder(0, 3), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(vofSweepOrder(1, 3), (std::array<int, 3>{2, 1, 0}));
  EXPECT_EQ(vofSweepOrder(2, 3), (std::array<int, 3>{0, 1, 2}));
  EXPECT_EQ(vofSweepOrder(3, 3), (std::array<int, 3>{2, 1, 0}));
}

TEST(VofAdvection, DilationIndicatorAndCourantNumber) {
  SerialVofGrid grid(2, {4, 2, 1}, {4.0, 1.0, 1.0}, true);
  FieldView g = grid.gamma();
  const double values[] = {0.0, 0.5, 0.5000001, 1.0};
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) g(i, j) = values[i];
  std::vector<double> storage(grid.owned().count());
  const FieldView dilation(storage.data(), grid.owned());
  computeDilationIndicator(grid.owned(), grid.constGamma(), dilation);
  EXPECT_EQ(dilation(0, 1), 0.0);
  EXPECT_EQ(dilation(1, 1), 0.0);  // gamma > 1/2 strictly
  EXPECT_EQ(dilation(2, 1), 1.0);
  EXPECT_EQ(dilation(3, 1), 1.0);
  // u = 2 on every x face, v = -1 on every z face, h = (1, 0.5): sum_d |u_d| / h_d = 4.
  forEach({{0, 0, 0}, {5, 2, 1}}, [&](int i, int j, int k) { grid.velocity(0)(i, j, k) = 2.0; });
  forEach({{0, 0, 0}, {4, 3, 1}}, [&](int i, int j, int k) { grid.velocity(1)(i, j, k) = -1.0; });
  EXPECT_DOUBLE_EQ(grid.stableDt(0.5), 0.125);
}

TEST(VofAdvection, ZeroVelocityLeavesGammaUnchanged) {
  for (int dimension = 2; dimension <= 3; ++dimension) {
    SerialVofGrid grid(dimension, {12, 12, 12}, {1.0, 1.0, 1.0}, false);
    grid.fillBySampling(
        [](double x, double y, double z) {
          return (x - 0.4) * (x - 0.4) + (y - 0.55) * (y - 0.55) + (z - 0.5) * (z - 0.5) < 0.09;
        },
        8);
    const std::vector<double> before = grid.ownedValues();
    const VofSweepStats stats = grid.step(0, 0.1);
    EXPECT_EQ(grid.ownedValues(), before);
    EXPECT_EQ(stats.max_excursion, 0.0);
  }
}

TEST(VofAdvection, DilationTermKeepsCompressedFullCellsFull) {
  // A full region under a converging x velocity: one x sweep alone is not divergence-free, and
  // only the c_c term keeps the flux-form update from overfilling the cells (W&Y, section 3).
  SerialVofGrid grid(2, {16, 4, 1}, {1.0, 0.25, 1.0}, false);
  grid.fillBySampling([](double, double, double) { return true; }, 1);
  FieldView u = grid.velocity(0);
  forEach({{0, 0, 0}, {17, 4, 1}}, [&](int i, int j, int k) { u(i, j, k) = 0.5 - i / 16.0; });
  const double dt = 0.5 * grid.spacing()[0] / 0.5;
  grid.fillGhosts();
  std::vector<double> out_storage(grid.owned().count()), dilation_storage(grid.owned().count());
  const FieldView out(out_storage.data(), grid.owned());
  const FieldView dilation(dilation_storage.data(), grid.owned());
  computeDilationIndicator(grid.owned(), grid.constGamma(), dilation);
  const VofSweepParams params{2, 0, dt, grid.spacing()};
  VofSweepStats stats =
      vofSweep(params, grid.owned(), grid.constGamma(), readOnly(u), readOnly(dilation), out);
  EXPECT_EQ(stats.clipped_cells, 0u);
  for (const double value : out_storage) EXPECT_NEAR(value, 1.0, 1e-15);
  // Without the dilation term the same sweep overfills, and the sweep reports it.
  std::fill(dilation_storage.begin(), dilation_storage.end(), 0.0);
  stats = vofSweep(params, grid.owned(), grid.constGamma(), readOnly(u), readOnly(dilation), out);
  EXPECT_GT(stats.clipped_cells, 0u);
  EXPECT_GT(stats.max_excursion, 0.01);
}

TEST(VofAdvection, TranslatesPlanarSlabsExactly) {
  // Axis-aligned interfaces are reconstructed exactly, so a periodic translation by whole cells
  // (Courant 1/4, 4 steps per cell) returns the profile to round-off -- along each axis in 3-D.
  for (int axis = 0; axis < 3; ++axis) {
    std::array<int, 3> cells{4, 4, 4};
    cells[static_cast<std::size_t>(axis)] = 24;
    SerialVofGrid grid(3, cells, {1.0, 1.0, 1.0}, true);
    grid.fillBySampling(
        [&](double x, double y, double z) {
          const double s = axis == 0 ? x : (axis == 1 ? y : z);
          return s > 0.3 && s < 0.61;
        },
        20);
    IndexBox faces = grid.owned();
    faces.size[static_cast<std::size_t>(axis)] += 1;
    const double speed = axis == 1 ? -1.0 : 1.0;
    forEach(faces, [&](int i, int j, int k) { grid.velocity(axis)(i, j, k) = speed; });
    const std::vector<double> initial = grid.ownedValues();
    const double dt = 0.25 / 24.0;
    VofSweepStats stats;
    for (int s = 0; s < 4 * 24; ++s) stats.merge(grid.step(s, dt));
    const std::vector<double> final_values = grid.ownedValues();
    double worst = 0.0;
    for (std::size_t n = 0; n < initial.size(); ++n)
      worst = std::max(worst, std::abs(final_values[n] - initial[n]));
    EXPECT_LT(worst, 1e-13) << "axis " << axis;
    EXPECT_EQ(stats.clipped_cells, 0u);
  }
}

TEST(VofAdvection, ZalesakSlottedDiskOneRevolution) {
  // Disk centre (0.5, 0.75), radius 0.15, slot width 0.05 reaching 0.25 up from the disk's
  // bottom; solid rotation about (0.5, 0.5), one revolution in T = 1.
  const int n = 100;
  SerialVofGrid grid(2, {n, n, 1}, {1.0, 1.0, 1.0}, false);
  grid.fillBySampling(
      [](double x, double y, double) {
        const bool in_slot = std::abs(x - 0.5) < 0.025 && y < 0.6 + 0.25;
        return inDisk(x, y, 0.5, 0.75, 0.15) && !in_slot;
      },
      16);
  const double h = 1.0 / n, omega = 2.0 * kPi;
  forEach({{0, 0, 0}, {n + 1, n, 1}},
          [&](int i, int j, int k) { grid.velocity(0)(i, j, k) = -omega * ((j + 0.5) * h - 0.5); });
  forEach({{0, 0, 0}, {n, n + 1, 1}},
          [&](int i, int j, int k) { grid.velocity(1)(i, j, k) = omega * ((i + 0.5) * h - 0.5); });
  const RunResult r = runSteadyToOne(grid);
  print("Zalesak PLIC-MYC", n, r);
  expectConservativeAndBounded(r);
  // Measured: L1 abs 1.70e-3, rel 2.93e-2 (N = 100, 1245 steps).
  EXPECT_LT(r.l1_absolute, 2.0e-3);
}

TEST(VofAdvection, ReversedVortexConverges) {
  const double period = 8.0;
  const RunResult coarse =
      runReversedVortex(32, period, VofFluxScheme::Plic, InterfaceNormalMethod::MixedYoungsCentred);
  const RunResult fine =
      runReversedVortex(64, period, VofFluxScheme::Plic, InterfaceNormalMethod::MixedYoungsCentred);
  printConvergence("vortex T=8 PLIC-MYC", 32, coarse, fine);
  expectConservativeAndBounded(coarse);
  expectConservativeAndBounded(fine);
  // Measured (absolute L1): 6.75e-2 at 32, 1.57e-2 at 64 -- order 2.1.
  EXPECT_LT(fine.l1_absolute, 0.3 * coarse.l1_absolute);
  EXPECT_LT(coarse.l1_absolute, 0.075);
  EXPECT_LT(fine.l1_absolute, 0.018);
}

TEST(VofAdvection, LongReversedVortex128) {
  const char* flag = std::getenv("GRANFLOW_LONG_TESTS");
  if (flag == nullptr || std::strcmp(flag, "1") != 0)
    GTEST_SKIP() << "set GRANFLOW_LONG_TESTS=1 to run";
  const double period = 8.0;
  const RunResult coarse =
      runReversedVortex(64, period, VofFluxScheme::Plic, InterfaceNormalMethod::MixedYoungsCentred);
  const RunResult fine = runReversedVortex(128, period, VofFluxScheme::Plic,
                                           InterfaceNormalMethod::MixedYoungsCentred);
  const RunResult youngs =
      runReversedVortex(128, period, VofFluxScheme::Plic, InterfaceNormalMethod::Youngs);
  printConvergence("vortex T=8 PLIC-MYC", 64, coarse, fine);
  print("vortex T=8 PLIC-Youngs", 128, youngs);
  expectConservativeAndBounded(fine);
  expectConservativeAndBounded(youngs);
  // Measured (absolute L1): 1.95e-3 with MYC (order 3.0 from 64), 2.27e-3 with Youngs.
  EXPECT_LT(fine.l1_absolute, 0.2 * coarse.l1_absolute);
  EXPECT_LT(fine.l1_absolute, 2.3e-3);
  EXPECT_LT(youngs.l1_absolute, 2.7e-3);
}

TEST(VofAdvection, TranslatesSphereIn3D) {
  // A sphere carried once around a periodic box along the diagonal returns to its start.
  const int n = 24;
  SerialVofGrid grid(3, {n, n, n}, {1.0, 1.0, 1.0}, true);
  grid.fillBySampling(
      [](double x, double y, double z) {
        return (x - 0.4) * (x - 0.4) + (y - 0.5) * (y - 0.5) + (z - 0.6) * (z - 0.6) < 0.25 * 0.25;
      },
      8);
  for (int a = 0; a < 3; ++a) {
    IndexBox faces = grid.owned();
    faces.size[static_cast<std::size_t>(a)] += 1;
    forEach(faces, [&](int i, int j, int k) { grid.velocity(a)(i, j, k) = 1.0; });
  }
  const RunResult r = runSteadyToOne(grid);
  print("sphere 3-D PLIC-MYC", n, r);
  expectConservativeAndBounded(r);
  EXPECT_LT(r.l1_relative, 0.045);  // measured 3.79e-2 (24^3, 144 steps)
}

TEST(VofAdvection, TranslatesDiskOnAnisotropicGrid) {
  // h_x = 1/48, h_z = 1/32: the Courant numbers and strips differ per axis.
  SerialVofGrid grid(2, {48, 32, 1}, {1.0, 1.0, 1.0}, true);
  grid.fillBySampling([](double x, double y, double) { return inDisk(x, y, 0.45, 0.55, 0.2); }, 16);
  forEach({{0, 0, 0}, {49, 32, 1}}, [&](int i, int j, int k) { grid.velocity(0)(i, j, k) = 1.0; });
  forEach({{0, 0, 0}, {48, 33, 1}}, [&](int i, int j, int k) { grid.velocity(1)(i, j, k) = -1.0; });
  const RunResult r = runSteadyToOne(grid);
  print("disk anisotropic PLIC-MYC", 48, r);
  expectConservativeAndBounded(r);
  EXPECT_LT(r.l1_relative, 0.013);  // measured 1.06e-2 (160 steps)
}

TEST(VofUpwind, UnsplitConservesAndStaysBounded) {
  const RunResult r = runReversedVortex(64, 2.0, VofFluxScheme::Upwind,
                                        InterfaceNormalMethod::MixedYoungsCentred, true, 0.5);
  print("vortex T=2 upwind unsplit", 64, r);
  expectConservativeAndBounded(r);
}

TEST(VofUpwind, SplitSweepsConserveAndStayBounded) {
  const RunResult r = runReversedVortex(64, 2.0, VofFluxScheme::Upwind,
                                        InterfaceNormalMethod::MixedYoungsCentred, false, 0.5);
  const RunResult plic = runReversedVortex(64, 2.0, VofFluxScheme::Plic,
                                           InterfaceNormalMethod::MixedYoungsCentred, false, 0.5);
  print("vortex T=2 upwind split", 64, r);
  print("vortex T=2 PLIC-MYC", 64, plic);
  expectConservativeAndBounded(r);
  expectConservativeAndBounded(plic);
  // Measured (absolute L1): upwind 6.94e-2 (the disk smears out), PLIC 6.68e-4.
  EXPECT_LT(plic.l1_absolute, 0.02 * r.l1_absolute);
  EXPECT_LT(plic.l1_absolute, 8e-4);
}

}  // namespace
}  // namespace granflow

namespace granflow {
namespace {

// The porosity-weighted sweep with n = 1 everywhere is the plain sweep bit for bit (a rotating
// disk, 20 steps).
TEST(VofPorous, UnitPorosityIsThePlainSweepBitForBit) {
  SerialVofGrid plain(2, {32, 32, 1}, {1.0, 1.0, 1.0}, true), porous = plain;
  auto disk = [](double x, double y, double) {
    return (x - 0.5) * (x - 0.5) + (y - 0.7) * (y - 0.7) < 0.15 * 0.15;
  };
  plain.fillBySampling(disk, 8);
  porous.fillBySampling(disk, 8);
  for (SerialVofGrid* grid : {&plain, &porous}) {
    forEach(grid->faces(0), [&](int i, int j, int k) {
      grid->velocity(0)(i, j, k) = -std::sin(kPi * (j + 0.5) / 32.0);
    });
    forEach(grid->faces(1), [&](int i, int j, int k) {
      grid->velocity(1)(i, j, k) = std::sin(kPi * (i + 0.5) / 32.0);
    });
  }
  const std::vector<double> ones(porous.ghosted().count(), 1.0);
  const std::array<std::vector<double>, 3> face_ones{
      std::vector<double>(porous.faces(0).count(), 1.0),
      std::vector<double>(porous.faces(1).count(), 1.0), std::vector<double>()};
  for (long long n = 0; n < 20; ++n) {
    plain.step(n, 0.01);
    porous.porousStep(n, 0.01, ones, face_ones);
  }
  int differ = 0;
  forEach(plain.owned(), [&](int i, int j, int k) {
    differ += plain.constGamma()(i, j, k) != porous.constGamma()(i, j, k) ? 1 : 0;
  });
  EXPECT_EQ(differ, 0);
}

// A planar front carried by a uniform Darcy flux q = n_f u = 0.5 m/s from clear fluid (n = 1,
// x < 0.5) into a medium of n = 0.4, 40 x 4 cells of 0.025 m, open both ends (inflow gamma = 1):
// sum n gamma V changes by exactly the boundary flux, gamma stays in [0, 1], and the water that
// has entered the medium after 0.8 s (the front reaches x = 0.5 at 0.6 s, then moves at
// q/n = 1.25 m/s) is 0.25 m deep in it: sum over the medium of gamma h = 0.25 m.
TEST(VofPorous, PlanarFrontEntersAMediumConservingPoreVolume) {
  const int nx = 40, ny = 4;
  const double h = 0.025, q = 0.5, dt = 0.008;
  SerialVofGrid grid(2, {nx, ny, 1}, {nx * h, ny * h, 1.0}, false);
  grid.fillBySampling([](double x, double, double) { return x < 0.2; }, 8);
  auto cellPorosity = [&](int i) { return (std::clamp(i, 0, nx - 1) + 0.5) * h < 0.5 ? 1.0 : 0.4; };
  std::vector<double> cell(grid.ghosted().count(), 1.0);
  const FieldView cell_view(cell.data(), grid.ghosted());
  forEach(grid.ghosted(), [&](int i, int j, int k) { cell_view(i, j, k) = cellPorosity(i); });
  std::array<std::vector<double>, 3> face{std::vector<double>(grid.faces(0).count()),
                                          std::vector<double>(grid.faces(1).count()),
                                          std::vector<double>()};
  const FieldView face_x(face[0].data(), grid.faces(0)), face_y(face[1].data(), grid.faces(1));
  forEach(grid.faces(0), [&](int i, int j, int k) {
    const double n =
        i == 0 ? cellPorosity(0)
               : (i == nx ? cellPorosity(nx - 1) : 0.5 * (cellPorosity(i - 1) + cellPorosity(i)));
    face_x(i, j, k) = n;
    grid.velocity(0)(i, j, k) = q / n;
  });
  forEach(grid.faces(1), [&](int i, int j, int k) { face_y(i, j, k) = cellPorosity(i); });
  auto poreVolume = [&]() {
    double sum = 0.0;
    forEach(grid.owned(),
            [&](int i, int j, int k) { sum += cellPorosity(i) * grid.constGamma()(i, j, k); });
    return sum * grid.cellVolume();
  };
  const double v0 = poreVolume();
  double inflow = 0.0, low = 0.0, high = 1.0;
  for (long long n = 0; n < 100; ++n) {
    inflow += grid.porousStep(n, dt, cell, face).boundary_inflow * grid.cellVolume();
    forEach(grid.owned(), [&](int i, int j, int k) {
      low = std::min(low, grid.constGamma()(i, j, k));
      high = std::max(high, grid.constGamma()(i, j, k));
    });
  }
  const double v1 = poreVolume();
  EXPECT_NEAR(inflow, q * 100 * dt * ny * h, 1e-14);
  EXPECT_LE(std::abs(v1 - v0 - inflow) / v0, 1e-13);
  EXPECT_GE(low, 0.0);
  EXPECT_LE(high, 1.0);
  double depth = 0.0;
  for (int i = nx / 2; i < nx; ++i) depth += grid.constGamma()(i, 0, 0) * h;
  EXPECT_NEAR(depth, 0.25, 1e-9);
}

}  // namespace
}  // namespace granflow

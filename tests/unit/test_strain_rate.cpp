// Strain-rate norm at cell centres (numerics/strain_rate.hpp): exact values for simple shear,
// pure extension, solid-body rotation and any linear field (2-D and 3-D, anisotropic spacing,
// a sub-box of cells away from the origin), shear bands that a plain edge average would cancel,
// the discrete dissipation identity against viscous_stress.hpp on a periodic box, second-order
// convergence for smooth fields, and the input checks. Serial, plain std::vector storage.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

#include "granflow/numerics/strain_rate.hpp"
#include "granflow/numerics/viscous_stress.hpp"

namespace granflow {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Point = std::array<double, 3>;
using Index = std::array<int, 3>;
// u_a at a point: (component a, position) -> m/s.
using VelocityFunction = std::function<double(int, const Point&)>;
using NormFunction = std::function<double(const Point&)>;

// MAC face velocities and a cell output over `cells` grown by `ghost` layers (origin at 0).
struct MacData {
  MacData(int dim, const Point& spacing, const IndexBox& cell_box, int ghost = 1)
      : dimension(dim), h(spacing), cells(cell_box) {
    for (int a = 0; a < 3; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      IndexBox box;
      for (std::size_t s = 0; s < static_cast<std::size_t>(dim); ++s) {
        box.lo[s] = cells.lo[s] - ghost;
        box.size[s] = cells.size[s] + 2 * ghost + (s == sa ? 1 : 0);
      }
      faces[sa] = box;
      u[sa].assign(a < dim ? box.count() : 0, 0.0);
    }
    out.assign(cells.count(), -1.0);
  }

  Point facePosition(int a, int i, int j, int k) const {
    const Index n{i, j, k};
    Point x{0, 0, 0};
    for (int s = 0; s < dimension; ++s) {
      const auto ss = static_cast<std::size_t>(s);
      x[ss] = (n[ss] + (s == a ? 0.0 : 0.5)) * h[ss];
    }
    return x;
  }
  Point cellCentre(int i, int j, int k) const {
    const Index n{i, j, k};
    Point x{0, 0, 0};
    for (std::size_t s = 0; s < static_cast<std::size_t>(dimension); ++s)
      x[s] = (n[s] + 0.5) * h[s];
    return x;
  }

  void setVelocity(const VelocityFunction& f) {
    for (int a = 0; a < dimension; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      FieldView view(u[sa].data(), faces[sa]);
      forEach(faces[sa],
              [&](int i, int j, int k) { view(i, j, k) = f(a, facePosition(a, i, j, k)); });
    }
  }
  std::array<ConstFieldView, 3> velocity() const {
    std::array<ConstFieldView, 3> v;
    for (std::size_t a = 0; a < static_cast<std::size_t>(dimension); ++a)
      v[a] = ConstFieldView(u[a].data(), faces[a]);
    return v;
  }
  FieldView norm() { return FieldView(out.data(), cells); }
  void compute() { strainRateNorm(dimension, h, cells, velocity(), norm()); }

  // max over the cells of |‖D‖ − exact(centre)|.
  double maxError(const NormFunction& exact) {
    compute();
    const FieldView n = norm();
    double worst = 0.0;
    forEach(cells, [&](int i, int j, int k) {
      worst = std::max(worst, std::abs(n(i, j, k) - exact(cellCentre(i, j, k))));
    });
    return worst;
  }

  // max over the cells of |‖D‖² − exact(centre)²|.
  double maxSquaredError(const NormFunction& exact) {
    compute();
    const FieldView n = norm();
    double worst = 0.0;
    forEach(cells, [&](int i, int j, int k) {
      const double e = exact(cellCentre(i, j, k));
      worst = std::max(worst, std::abs(n(i, j, k) * n(i, j, k) - e * e));
    });
    return worst;
  }

  int dimension;
  Point h;
  IndexBox cells;
  std::array<IndexBox, 3> faces{};
  std::array<std::vector<double>, 3> u;
  std::vector<double> out;
};

IndexBox box2(int lo0, int lo1, int n0, int n1) {
  IndexBox b;
  b.lo = {lo0, lo1, 0};
  b.size = {n0, n1, 1};
  return b;
}
IndexBox box3(int lo0, int lo1, int lo2, int n0, int n1, int n2) {
  IndexBox b;
  b.lo = {lo0, lo1, lo2};
  b.size = {n0, n1, n2};
  return b;
}

NormFunction constantNorm(double value) {
  return [value](const Point&) { return value; };
}

// ‖D‖ = sqrt(2 D:D) of the linear field u_a = Σ_b A_ab x_b.
double linearFieldNorm(const std::array<std::array<double, 3>, 3>& A, int dimension) {
  double sum = 0.0;
  for (std::size_t a = 0; a < static_cast<std::size_t>(dimension); ++a)
    for (std::size_t b = 0; b < static_cast<std::size_t>(dimension); ++b) {
      const double d = 0.5 * (A[a][b] + A[b][a]);
      sum += d * d;
    }
  return std::sqrt(2.0 * sum);
}

// Air streaming over grains: u_x = 0 in the grains (rows j < 5, γ = 1), u_x = S (z − z_i) above
// (γ = 0). Unweighted, the top grain row sees the air's shear on its top edges; weighted by the
// heavy fraction it is at rest, and rows away from the interface are unchanged.
TEST(StrainRate, HeavyFractionIgnoresLightPhaseShear) {
  const double h = 0.1, S = 10.0, z_interface = 0.5;
  MacData d(2, {h, h, 1.0}, box2(0, 0, 6, 10));
  d.setVelocity([&](int a, const Point& x) {
    return a == 0 && x[1] > z_interface ? S * (x[1] - z_interface) : 0.0;
  });
  IndexBox gamma_box = box2(-1, -1, 8, 12);
  std::vector<double> gamma(gamma_box.count(), 0.0);
  FieldView g(gamma.data(), gamma_box);
  forEach(gamma_box, [&](int i, int j, int k) { g(i, j, k) = j < 5 ? 1.0 : 0.0; });
  const ConstFieldView heavy(gamma.data(), gamma_box);
  d.compute();
  const double unweighted_top = d.norm()(2, 4, 0);
  strainRateNorm(2, d.h, d.cells, d.velocity(), d.norm(), &heavy);
  const FieldView n = d.norm();
  EXPECT_GT(unweighted_top, 1.0);     // the air's shear leaks into the grain row ...
  EXPECT_LT(n(2, 4, 0), 1e-12);       // ... and is gone with the weights
  EXPECT_LT(n(2, 2, 0), 1e-12);       // grains below: at rest either way
  EXPECT_NEAR(n(2, 7, 0), S, 1e-12);  // air cells keep their own shear (plain average)
}

TEST(StrainRate, SimpleShear2D) {
  for (const double S : {1.0, -3.5}) {
    MacData d(2, {0.1, 0.05, 1.0}, box2(3, 2, 12, 9));
    d.setVelocity([S](int a, const Point& x) { return a == 0 ? S * x[1] : 0.0; });
    EXPECT_LT(d.maxError(constantNorm(std::abs(S))), 1e-12) << "S = " << S;
  }
}

TEST(StrainRate, PureExtension2D) {
  // D = diag(E, -E): 2 D:D = 4 E², ‖D‖ = 2 |E|.
  for (const double E : {0.7, -2.0}) {
    MacData d(2, {0.1, 0.2, 1.0}, box2(0, 4, 10, 7));
    d.setVelocity([E](int a, const Point& x) { return a == 0 ? E * x[0] : -E * x[1]; });
    EXPECT_LT(d.maxError(constantNorm(2.0 * std::abs(E))), 1e-12) << "E = " << E;
  }
}

TEST(StrainRate, SolidBodyRotation2D) {
  const double omega = 2.5;
  MacData d(2, {0.1, 0.05, 1.0}, box2(-4, 5, 11, 13));
  d.setVelocity([omega](int a, const Point& x) { return a == 0 ? -omega * x[1] : omega * x[0]; });
  EXPECT_LT(d.maxError(constantNorm(0.0)), 1e-12);
}

TEST(StrainRate, LinearFieldIsExact2DAnd3D) {
  const std::array<std::array<double, 3>, 3> A{
      {{0.3, -1.2, 0.7}, {2.1, -0.4, 1.5}, {-0.8, 0.9, 0.1}}};
  for (const int dim : {2, 3}) {
    MacData d(dim, {0.1, 0.07, 0.05}, dim == 2 ? box2(2, 3, 8, 6) : box3(2, 3, 1, 6, 5, 4));
    d.setVelocity([&](int a, const Point& x) {
      double v = 0.25 * (a + 1);  // plus a uniform translation
      for (std::size_t b = 0; b < static_cast<std::size_t>(dim); ++b)
        v += A[static_cast<std::size_t>(a)][b] * x[b];
      return v;
    });
    EXPECT_LT(d.maxError(constantNorm(linearFieldNorm(A, dim))), 1e-12) << dim << "-D";
  }
}

TEST(StrainRate, SimpleShearInEachPlane3D) {
  const double S = -1.75;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      if (a == b) continue;
      MacData d(3, {0.1, 0.07, 0.05}, box3(1, 2, 3, 5, 6, 7));
      d.setVelocity(
          [&](int c, const Point& x) { return c == a ? S * x[static_cast<std::size_t>(b)] : 0.0; });
      EXPECT_LT(d.maxError(constantNorm(std::abs(S))), 1e-12) << "u_" << a << " = S x_" << b;
    }
}

TEST(StrainRate, UniformFieldHasZeroNorm3D) {
  MacData d(3, {0.1, 0.07, 0.05}, box3(0, 0, 0, 5, 4, 6));
  d.setVelocity([](int a, const Point&) { return a == 0 ? 1.5 : (a == 1 ? -2.0 : 0.75); });
  EXPECT_LT(d.maxError(constantNorm(0.0)), 1e-12);
}

TEST(StrainRate, SolidBodyRotation3D) {
  // u = Ω × x with Ω = (0.4, -1.1, 0.6).
  const Point w{0.4, -1.1, 0.6};
  MacData d(3, {0.1, 0.07, 0.05}, box3(-2, 1, 3, 5, 6, 4));
  d.setVelocity([&](int a, const Point& x) {
    const Point r{w[1] * x[2] - w[2] * x[1], w[2] * x[0] - w[0] * x[2], w[0] * x[1] - w[1] * x[0]};
    return r[static_cast<std::size_t>(a)];
  });
  EXPECT_LT(d.maxError(constantNorm(0.0)), 1e-12);
}

// Shear whose sign flips across a cell row: averaging D_xz over the four corners would give
// ‖D‖ = 0 on that row; averaging the squares keeps the shear rate.
TEST(StrainRate, ShearBandCentredOnACellRowIsNotCancelled) {
  const double S = 2.0, h = 0.1;
  MacData d(2, {h, h, 1.0}, box2(0, 0, 6, 9));
  const double z_c = (4 + 0.5) * h;  // centre of cell row 4
  d.setVelocity([&](int a, const Point& x) { return a == 0 ? S * std::abs(x[1] - z_c) : 0.0; });
  EXPECT_LT(d.maxError(constantNorm(S)), 1e-12);
}

TEST(StrainRate, ShearCheckerboardIsNotCancelled) {
  // u_x = A (-1)^j: corner shear D_xz = ±A/h alternating in z, ‖D‖ = 2 |A| / h everywhere.
  const double A = 0.3, h = 0.05;
  MacData d(2, {h, h, 1.0}, box2(0, 0, 5, 8));
  d.setVelocity([&](int a, const Point& x) {
    const int j = static_cast<int>(std::floor(x[1] / h));
    return a == 0 ? (j % 2 == 0 ? A : -A) : 0.0;
  });
  EXPECT_LT(d.maxError(constantNorm(2.0 * A / h)), 1e-12 * (2.0 * A / h));
}

// Σ_c ‖D‖² V = −Σ_faces u·f V for f = ∇·(∇u + ∇uᵀ) of viscous_stress.hpp (η = 1), exactly, on a
// periodic box with random velocities: ‖D‖ is the dissipation of the discrete viscous operator.
TEST(StrainRate, MatchesViscousDissipationOnPeriodicBox) {
  std::mt19937 generator(12345);
  std::uniform_real_distribution<double> random(-1.0, 1.0);
  for (const int dim : {2, 3}) {
    const Index n = dim == 2 ? Index{8, 6, 1} : Index{5, 6, 4};
    const Point h{0.1, 0.07, dim == 2 ? 1.0 : 0.05};
    const int ghost = 2;  // the viscous force reads two layers
    const IndexBox cells = dim == 2 ? box2(0, 0, n[0], n[1]) : box3(0, 0, 0, n[0], n[1], n[2]);
    // Periodic: every location has n points per axis; storage with `ghost` layers.
    IndexBox storage;
    for (std::size_t s = 0; s < static_cast<std::size_t>(dim); ++s) {
      storage.lo[s] = -ghost;
      storage.size[s] = n[s] + 2 * ghost;
    }
    const auto wrap = [](int i, int m) { return ((i % m) + m) % m; };
    std::array<std::vector<double>, 3> values, u, force;
    std::array<ConstFieldView, 3> velocity;
    for (std::size_t a = 0; a < static_cast<std::size_t>(dim); ++a) {
      values[a].resize(cells.count());
      for (double& v : values[a]) v = random(generator);
      u[a].resize(storage.count());
      const FieldView view(u[a].data(), storage);
      forEach(storage, [&](int i, int j, int k) {
        const int wi = wrap(i, n[0]), wj = wrap(j, n[1]), wk = wrap(k, n[2]);
        view(i, j, k) = values[a][static_cast<std::size_t>((wk * n[1] + wj) * n[0] + wi)];
      });
      velocity[a] = ConstFieldView(u[a].data(), storage);
    }
    std::vector<double> eta(storage.count(), 1.0), norm(cells.count());
    strainRateNorm(dim, h, cells, velocity, FieldView(norm.data(), cells));
    double dissipation = 0.0;
    for (const double v : norm) dissipation += v * v;
    double work = 0.0;  // Σ u·f
    for (int a = 0; a < dim; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      force[sa].assign(cells.count(), 0.0);
      const FieldView f(force[sa].data(), cells);
      viscousForce(dim, a, h, cells, velocity, ConstFieldView(eta.data(), storage), f);
      forEach(cells, [&](int i, int j, int k) { work += velocity[sa](i, j, k) * f(i, j, k); });
    }
    EXPECT_GT(dissipation, 1.0);
    EXPECT_NEAR(dissipation, -work, 1e-12 * dissipation) << dim << "-D";
  }
}

// Max-norm errors over the cells for a smooth field on [0, 2π]^d with 16, 32, 64 (2-D) or 12, 24,
// 48 (3-D) cells per axis, ghosts filled from the exact field; of ‖D‖, or of ‖D‖² if `squared`.
std::array<double, 3> smoothErrors(int dim, const VelocityFunction& u, const NormFunction& exact,
                                   bool squared = false) {
  std::array<double, 3> errors{};
  for (std::size_t r = 0; r < 3; ++r) {
    const int N = (dim == 2 ? 16 : 12) << r;
    const double h = 2.0 * kPi / N;
    MacData d(dim, {h, h, dim == 2 ? 1.0 : h},
              dim == 2 ? box2(0, 0, N, N) : box3(0, 0, 0, N, N, N));
    d.setVelocity(u);
    errors[r] = squared ? d.maxSquaredError(exact) : d.maxError(exact);
  }
  return errors;
}

// Errors within 2 % of the measured ones; observed orders between levels in (min, max).
void expectErrors(const std::array<double, 3>& errors, const std::array<double, 3>& measured,
                  double min_order, const char* what, double max_order = 10.0) {
  for (std::size_t r = 0; r < 3; ++r) {
    EXPECT_NEAR(errors[r], measured[r], 0.02 * measured[r]) << what << " level " << r;
    if (r > 0) {
      const double order = std::log2(errors[r - 1] / errors[r]);
      EXPECT_GT(order, min_order) << what << " level " << r;
      EXPECT_LT(order, max_order) << what << " level " << r;
    }
  }
}

// 2-D fields. Taylor-Green u = (sin x cos z, −cos x sin z): D = diag(c, −c), c = cos x cos z,
// D_xz = 0, ‖D‖ = 2 |c|.
double taylorGreen(int a, const Point& x) {
  return a == 0 ? std::sin(x[0]) * std::cos(x[1]) : -std::cos(x[0]) * std::sin(x[1]);
}
double taylorGreenNorm(const Point& x) {
  return 2.0 * std::abs(std::cos(x[0]) * std::cos(x[1]));
}
// Shear and normal strain everywhere: u = (sin x sin z + S z, cos(x + z)); for S = 3 the shear
// D_xz ≥ 1/2, so ‖D‖ ≥ 1 has no zero.
VelocityFunction shearedField2D(double S) {
  return [S](int a, const Point& x) {
    return a == 0 ? std::sin(x[0]) * std::sin(x[1]) + S * x[1] : std::cos(x[0] + x[1]);
  };
}
NormFunction shearedNorm2D(double S) {
  return [S](const Point& x) {
    const double dxx = std::cos(x[0]) * std::sin(x[1]);
    const double dzz = -std::sin(x[0] + x[1]);
    const double dxz = 0.5 * (std::sin(x[0]) * std::cos(x[1]) + S - std::sin(x[0] + x[1]));
    return std::sqrt(2.0 * (dxx * dxx + dzz * dzz) + 4.0 * dxz * dxz);
  };
}
// 3-D: u = (sin x cos y cos z + sin z + S y, cos x sin y cos z, −2 cos x cos y sin z); for S = 3
// D_xy ≥ 1/2.
VelocityFunction shearedField3D(double S) {
  return [S](int a, const Point& x) {
    const double cx = std::cos(x[0]), sx = std::sin(x[0]), cy = std::cos(x[1]), sy = std::sin(x[1]),
                 cz = std::cos(x[2]), sz = std::sin(x[2]);
    if (a == 0) return sx * cy * cz + sz + S * x[1];
    if (a == 1) return cx * sy * cz;
    return -2.0 * cx * cy * sz;
  };
}
NormFunction shearedNorm3D(double S) {
  return [S](const Point& x) {
    const double cx = std::cos(x[0]), sx = std::sin(x[0]), cy = std::cos(x[1]), sy = std::sin(x[1]),
                 cz = std::cos(x[2]), sz = std::sin(x[2]);
    // Gradient G_ab = ∂_b u_a.
    const std::array<std::array<double, 3>, 3> G{
        {{cx * cy * cz, -sx * sy * cz + S, -sx * cy * sz + cz},
         {-sx * sy * cz, cx * cy * cz, -cx * sy * sz},
         {2.0 * sx * cy * sz, 2.0 * cx * sy * sz, -2.0 * cx * cy * cz}}};
    return linearFieldNorm(G, 3);
  };
}

TEST(StrainRate, SecondOrderForSmoothField2D) {
  // Orders 1.96, 1.99.
  expectErrors(smoothErrors(2, taylorGreen, taylorGreenNorm),
               {1.233813e-02, 3.180363e-03, 8.011601e-04}, 1.8, "Taylor-Green");
  // Orders 1.94, 1.98.
  expectErrors(smoothErrors(2, shearedField2D(3.0), shearedNorm2D(3.0)),
               {4.340213e-02, 1.132961e-02, 2.863226e-03}, 1.8, "sheared 2-D");
}

TEST(StrainRate, SecondOrderForSmoothField3D) {
  // Orders 1.84, 1.96.
  expectErrors(smoothErrors(3, shearedField3D(3.0), shearedNorm3D(3.0)),
               {1.435605e-01, 3.996802e-02, 1.026746e-02}, 1.8, "sheared 3-D");
}

// Where the shear rate vanishes, the average of the squared corner shears exceeds the squared
// centre shear by Σ_{a<b} h_a² (∂_a D_ab)² + h_b² (∂_b D_ab)² (the variance of the four corners):
// ‖D‖² stays second order everywhere, ‖D‖ is first order at its zeros (the price of not
// cancelling sign-alternating shear, see the header).
TEST(StrainRate, AtZerosOfTheShearOnlyTheSquareIsSecondOrder) {
  // ‖D‖²: orders 1.88, 1.97 (2-D); 1.70, 1.92 (3-D, pre-asymptotic on 12 cells).
  expectErrors(smoothErrors(2, shearedField2D(0.0), shearedNorm2D(0.0), true),
               {1.266257e-01, 3.437518e-02, 8.774051e-03}, 1.8, "|D|^2 2-D");
  expectErrors(smoothErrors(3, shearedField3D(0.0), shearedNorm3D(0.0), true),
               {5.519456e-01, 1.701285e-01, 4.487747e-02}, 1.65, "|D|^2 3-D");
  // ‖D‖: orders 0.75, 0.94 (2-D); 0.90, 0.94 (3-D).
  expectErrors(smoothErrors(2, shearedField2D(0.0), shearedNorm2D(0.0)),
               {4.179034e-02, 2.489504e-02, 1.297471e-02}, 0.7, "|D| 2-D", 1.2);
  expectErrors(smoothErrors(3, shearedField3D(0.0), shearedNorm3D(0.0)),
               {1.365468e-01, 7.310747e-02, 3.809937e-02}, 0.7, "|D| 3-D", 1.2);
}

TEST(StrainRate, RejectsBadInput) {
  MacData d(2, {0.1, 0.1, 1.0}, box2(0, 0, 4, 4));
  d.setVelocity([](int, const Point&) { return 0.0; });
  EXPECT_THROW(strainRateNorm(4, d.h, d.cells, d.velocity(), d.norm()), std::invalid_argument);
  EXPECT_THROW(strainRateNorm(2, {0.1, 0.0, 1.0}, d.cells, d.velocity(), d.norm()),
               std::invalid_argument);
  // Velocity storage without the ghost layer.
  const IndexBox wider = box2(-1, 0, 5, 4);
  EXPECT_THROW(strainRateNorm(2, d.h, wider, d.velocity(), FieldView(d.out.data(), wider)),
               std::invalid_argument);
  // Output that does not cover the cells.
  EXPECT_THROW(
      strainRateNorm(2, d.h, d.cells, d.velocity(), FieldView(d.out.data(), box2(0, 0, 4, 3))),
      std::invalid_argument);
  std::array<ConstFieldView, 3> missing = d.velocity();
  missing[1] = ConstFieldView();
  EXPECT_THROW(strainRateNorm(2, d.h, d.cells, missing, d.norm()), std::invalid_argument);
  EXPECT_NO_THROW(d.compute());
}

}  // namespace
}  // namespace granflow

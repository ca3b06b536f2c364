// PLIC geometry (numerics/plic.hpp): forward/inverse plane-volume relations against each other,
// against closed forms for special planes, and against brute-force sub-cell sampling; normals.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "granflow/numerics/plic.hpp"

namespace granflow::plic {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A random normal; `dimension` 2 leaves m[2] = 0. Some draws shrink one or two components by up
// to 16 decades to exercise the nearly-2-D / nearly-1-D limits of the 3-D formulas.
Vector3 randomNormal(std::mt19937_64& rng, int dimension) {
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  std::uniform_int_distribution<int> shrink_pick(0, 7);
  std::uniform_real_distribution<double> decades(1.0, 16.0);
  Vector3 m{component(rng), component(rng), dimension == 3 ? component(rng) : 0.0};
  const int pick = shrink_pick(rng);
  if (pick < dimension) m[static_cast<std::size_t>(pick)] *= std::pow(10.0, -decades(rng));
  if (pick == 5) m[0] = 0.0;
  if (pick == 6 && dimension == 3) m[1] *= 1e-9, m[2] *= 1e-12;
  return m;
}

// A fraction in [0, 1], often very close to 0 or 1.
double randomFraction(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 3);
  std::uniform_real_distribution<double> decades(1.0, 14.0);
  switch (kind(rng)) {
    case 0:
      return std::pow(10.0, -decades(rng));
    case 1:
      return 1.0 - std::pow(10.0, -decades(rng));
    default:
      return unit(rng);
  }
}

double alphaRange(const Vector3& m) {
  return std::abs(m[0]) + std::abs(m[1]) + std::abs(m[2]);
}

void checkRoundTrips(int dimension, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  double worst_fraction = 0.0, worst_alpha = 0.0;
  for (int trial = 0; trial < 200000; ++trial) {
    const Vector3 m = randomNormal(rng, dimension);
    const double c = randomFraction(rng);
    const double alpha = planeConstant(m, c);
    const double back = cutVolumeFraction(m, alpha);
    worst_fraction = std::max(worst_fraction, std::abs(back - c));
    ASSERT_NEAR(back, c, 1e-12) << "m = (" << m[0] << ", " << m[1] << ", " << m[2] << ")";
    // alpha -> c -> alpha is well conditioned only where the cut area dV/dalpha is not tiny.
    if (c > 1e-3 && c < 1.0 - 1e-3) {
      const double again = planeConstant(m, cutVolumeFraction(m, alpha));
      worst_alpha = std::max(worst_alpha, std::abs(again - alpha) / alphaRange(m));
      ASSERT_NEAR(again, alpha, 1e-11 * alphaRange(m));
    }
  }
  std::printf("[plic %dD] worst |c - V(alpha(c))| = %.2e, worst relative alpha drift = %.2e\n",
              dimension, worst_fraction, worst_alpha);
}

TEST(PlicGeometry, RoundTripRandom2D) {
  checkRoundTrips(2, 20240601);
}
TEST(PlicGeometry, RoundTripRandom3D) {
  checkRoundTrips(3, 20240602);
}

TEST(PlicGeometry, RoundTripWithCellSizes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> size(0.01, 3.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const Vector3 m = randomNormal(rng, 3);
    const Vector3 d{size(rng), size(rng), size(rng)};
    const double c = randomFraction(rng);
    const double alpha = planeConstant(m, c, d);
    ASSERT_NEAR(cutVolumeFraction(m, alpha, d), c, 1e-12);
    // The cell-size form is the unit-cube form with n_i = m_i d_i.
    const Vector3 n{m[0] * d[0], m[1] * d[1], m[2] * d[2]};
    ASSERT_NEAR(cutVolumeFraction(n, alpha), cutVolumeFraction(m, alpha, d), 1e-15);
  }
}

TEST(PlicGeometry, AxisAlignedPlanes) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      Vector3 m{0.0, 0.0, 0.0};
      m[static_cast<std::size_t>(axis)] = 2.5 * sign;
      for (const double c : {0.0, 1e-14, 0.125, 0.3, 0.5, 0.77, 1.0 - 1e-14, 1.0}) {
        // m.x <= alpha: x <= alpha / 2.5 for m > 0, x >= -alpha / 2.5 for m < 0.
        const double alpha = planeConstant(m, c);
        EXPECT_NEAR(alpha, sign > 0 ? 2.5 * c : -2.5 * (1.0 - c), 1e-15);
        EXPECT_NEAR(cutVolumeFraction(m, alpha), c, 1e-15);
      }
      // A slab of a cell of size (1, 2, 4) along the axis.
      const Vector3 d{1.0, 2.0, 4.0};
      const double length = d[static_cast<std::size_t>(axis)];
      EXPECT_NEAR(cutVolumeFraction(m, sign * 2.5 * 0.25 * length, d), sign > 0 ? 0.25 : 0.75,
                  1e-15);
    }
  }
}

TEST(PlicGeometry, EmptyFullAndHalfCells) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 1000; ++trial) {
    const int dimension = trial % 2 == 0 ? 2 : 3;
    const Vector3 m = randomNormal(rng, dimension);
    const double lowest = std::min(m[0], 0.0) + std::min(m[1], 0.0) + std::min(m[2], 0.0);
    const double highest = std::max(m[0], 0.0) + std::max(m[1], 0.0) + std::max(m[2], 0.0);
    EXPECT_NEAR(planeConstant(m, 0.0), lowest, 1e-15 * alphaRange(m));
    EXPECT_NEAR(planeConstant(m, 1.0), highest, 1e-15 * alphaRange(m));
    EXPECT_EQ(cutVolumeFraction(m, lowest - 1.0), 0.0);
    EXPECT_EQ(cutVolumeFraction(m, highest + 1.0), 1.0);
    // By point symmetry about the centre, the plane through the centre halves the cell.
    EXPECT_NEAR(planeConstant(m, 0.5), 0.5 * (m[0] + m[1] + m[2]), 1e-14 * alphaRange(m));
    EXPECT_NEAR(cutVolumeFraction(m, 0.5 * (m[0] + m[1] + m[2])), 0.5, 1e-14);
  }
  EXPECT_EQ(planeConstant({0.0, 0.0, 0.0}, 0.3), 0.0);  // no plane for a zero normal
}

TEST(PlicGeometry, ClosedFormCorners) {
  // 2-D: the line x + y = 1/2 cuts the triangle of area 1/8.
  EXPECT_NEAR(cutVolumeFraction({1.0, 1.0, 0.0}, 0.5), 0.125, 1e-15);
  EXPECT_NEAR(planeConstant({1.0, 1.0, 0.0}, 0.125), 0.5, 1e-15);
  // 3-D: x + y + z = 1/2 cuts the tetrahedron of volume (1/2)^3 / 6; x + y + z = 3/2 halves.
  EXPECT_NEAR(cutVolumeFraction({1.0, 1.0, 1.0}, 0.5), 1.0 / 48.0, 1e-15);
  EXPECT_NEAR(planeConstant({1.0, 1.0, 1.0}, 1.0 / 48.0), 0.5, 1e-14);
  EXPECT_NEAR(cutVolumeFraction({1.0, 1.0, 1.0}, 1.5), 0.5, 1e-15);
  // x + 2y <= 2 in the unit square: trapezoid of area 3/4.
  EXPECT_NEAR(cutVolumeFraction({1.0, 2.0, 0.0}, 2.0), 0.75, 1e-15);
  // x + y + z <= 2: the cube less the corner tetrahedron of volume 1/6.
  EXPECT_NEAR(cutVolumeFraction({1.0, 1.0, 1.0}, 2.0), 5.0 / 6.0, 1e-15);
}

// Midpoint sampling of the region m.x <= alpha on an n^3 (n^2) sub-grid of the unit cell. The
// sampled and exact fractions differ only in sub-cells the plane cuts, by at most one sub-cell
// each: `bound` counts those, so |exact - sampled| <= bound is a rigorous test.
struct Sampled {
  double fraction = 0.0;
  double bound = 0.0;
};

Sampled sampleCut(const Vector3& m, double alpha, int dimension, int n, int axis = 0,
                  double start = 0.0, double width = 1.0) {
  const double h = 1.0 / n;
  Vector3 sub{h, h, dimension == 3 ? h : 1.0};
  sub[static_cast<std::size_t>(axis)] *= width;
  const double reach = 0.5 * (std::abs(m[0]) * sub[0] + std::abs(m[1]) * sub[1] +
                              (dimension == 3 ? std::abs(m[2]) * sub[2] : 0.0));
  long long inside = 0, cut = 0;
  const int nk = dimension == 3 ? n : 1;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Vector3 x{(i + 0.5) * h, (j + 0.5) * h, dimension == 3 ? (k + 0.5) * h : 0.5};
        x[static_cast<std::size_t>(axis)] = start + width * x[static_cast<std::size_t>(axis)];
        const double distance = m[0] * x[0] + m[1] * x[1] + m[2] * x[2] - alpha;
        if (distance <= 0.0) ++inside;
        if (std::abs(distance) < reach) ++cut;
      }
  const double total = static_cast<double>(n) * n * nk;
  return {static_cast<double>(inside) / total, static_cast<double>(cut) / total};
}

TEST(PlicGeometry, AgreesWithSubCellSampling) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    const int dimension = trial % 2 == 0 ? 2 : 3;
    const Vector3 m{component(rng), component(rng), dimension == 3 ? component(rng) : 0.0};
    const double c = unit(rng);
    const double alpha = planeConstant(m, c);
    const Sampled sampled = sampleCut(m, alpha, dimension, dimension == 3 ? 64 : 400);
    EXPECT_LE(std::abs(sampled.fraction - c), sampled.bound) << "trial " << trial;
    EXPECT_LT(sampled.bound, dimension == 3 ? 0.06 : 0.01);  // the test is not vacuous
  }
}

TEST(PlicGeometry, SubBoxFractionAgreesWithSamplingAndAddsUp) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    const int dimension = trial % 2 == 0 ? 2 : 3;
    const int axis = trial % dimension;
    const Vector3 m{component(rng), component(rng), dimension == 3 ? component(rng) : 0.0};
    const double c = unit(rng);
    const double alpha = planeConstant(m, c);
    const double split = unit(rng);
    const double low = subBoxFraction(m, alpha, axis, 0.0, split);
    const double high = subBoxFraction(m, alpha, axis, split, 1.0 - split);
    EXPECT_NEAR(split * low + (1.0 - split) * high, c, 1e-14);  // the two slabs make the cell
    EXPECT_NEAR(subBoxFraction(m, alpha, axis, 0.0, 1.0), c, 1e-14);
    const double start = 0.5 * split, width = 0.4 * unit(rng) + 0.01;
    const Sampled sampled =
        sampleCut(m, alpha, dimension, dimension == 3 ? 64 : 400, axis, start, width);
    EXPECT_LE(std::abs(sampled.fraction - subBoxFraction(m, alpha, axis, start, width)),
              sampled.bound);
  }
}

// The exact 3x3(x3) fractions of the cells around a cell cut by the plane m.x = alpha (x in
// cell units, the centre cell being [0,1]^d).
Stencil planeStencil(const Vector3& m, double alpha, int dimension) {
  Stencil s;
  const int reach = dimension == 3 ? 1 : 0;
  for (int dk = -reach; dk <= reach; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        s.at(di, dj, dk) = cutVolumeFraction(m, alpha - (m[0] * di + m[1] * dj + m[2] * dk));
  return s;
}

double angleDegrees(const Vector3& a, const Vector3& b) {
  const double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  return std::acos(std::clamp(dot / (na * nb), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(PlicNormals, ExactForAxisAlignedPlanes) {
  for (int dimension = 2; dimension <= 3; ++dimension)
    for (int axis = 0; axis < dimension; ++axis)
      for (const double sign : {1.0, -1.0}) {
        Vector3 m{0.0, 0.0, 0.0};
        m[static_cast<std::size_t>(axis)] = sign;
        const Stencil s = planeStencil(m, planeConstant(m, 0.3), dimension);
        for (const Vector3& n :
             {youngsNormal(s, dimension), mixedYoungsCentredNormal(s, dimension)})
          for (int a = 0; a < 3; ++a)
            EXPECT_DOUBLE_EQ(n[static_cast<std::size_t>(a)], m[static_cast<std::size_t>(a)]);
      }
}

TEST(PlicNormals, ApproximateRandomPlanes) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.05, 0.95);
  for (int dimension = 2; dimension <= 3; ++dimension) {
    double worst_youngs = 0.0, worst_myc = 0.0, mean_youngs = 0.0, mean_myc = 0.0;
    const int trials = 2000;
    for (int trial = 0; trial < trials; ++trial) {
      const Vector3 m{component(rng), component(rng), dimension == 3 ? component(rng) : 0.0};
      const Stencil s = planeStencil(m, planeConstant(m, unit(rng)), dimension);
      const double youngs = angleDegrees(youngsNormal(s, dimension), m);
      const double myc = angleDegrees(mixedYoungsCentredNormal(s, dimension), m);
      worst_youngs = std::max(worst_youngs, youngs);
      worst_myc = std::max(worst_myc, myc);
      mean_youngs += youngs / trials;
      mean_myc += myc / trials;
    }
    std::printf(
        "[normals %dD] angle error, deg: Youngs mean %.3f max %.3f; MYC mean %.3f max %.3f\n",
        dimension, mean_youngs, worst_youngs, mean_myc, worst_myc);
    EXPECT_LT(worst_youngs, 3.5);      // measured 2.8 (2-D and 3-D)
    EXPECT_LT(worst_myc, 1.5);         // measured 0.57 (2-D), 1.03 (3-D)
    EXPECT_LT(mean_myc, mean_youngs);  // the column normals are exact for most planes
  }
}

TEST(PlicNormals, CentredColumnsExactForShallowLines2D) {
  // A line through the centre cell whose heights stay inside the 3-cell columns: y = 1/2 + s x
  // with |s| <= 1/2. Their column normal is exact, and MYC
  // keeps it unless Youngs is less axis-aligned: MYC is never worse than Youngs here.
  for (const double slope : {-0.5, -0.3, -0.1, 0.05, 0.2, 0.45}) {
    const Vector3 m{-slope, 1.0, 0.0};
    const Stencil s = planeStencil(m, planeConstant(m, 0.5), 2);
    const Vector3 n = mixedYoungsCentredNormal(s, 2);
    const Vector3 youngs = youngsNormal(s, 2);
    if (n != youngs) {
      EXPECT_LT(angleDegrees(n, m), 1e-6) << "slope " << slope;
    }
    EXPECT_LE(angleDegrees(n, m), angleDegrees(youngs, m) + 1e-9) << "slope " << slope;
  }
}

TEST(PlicNormals, UniformStencilHasNoNormal) {
  Stencil s;
  s.values.fill(1.0);
  for (int dimension = 2; dimension <= 3; ++dimension) {
    const Vector3 n = mixedYoungsCentredNormal(s, dimension);
    EXPECT_EQ(n[0], 0.0);
    EXPECT_EQ(n[1], 0.0);
    EXPECT_EQ(n[2], 0.0);
  }
}

}  // namespace
}  // namespace granflow::plic

// Initial-region geometry (core/regions.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "granflow/core/regions.hpp"

using namespace granflow;

namespace {
RegionConfig region(RegionConfig::Kind kind, const std::string& material) {
  RegionConfig r;
  r.kind = kind;
  r.material = material;
  return r;
}

RegionConfig box(const std::string& material, Vec3 lo, Vec3 hi) {
  RegionConfig r = region(RegionConfig::Kind::Box, material);
  r.min = lo;
  r.max = hi;
  return r;
}

RegionConfig disk(const std::string& material, Vec3 centre, double radius) {
  RegionConfig r = region(RegionConfig::Kind::Disk, material);
  r.centre = centre;
  r.radius = radius;
  return r;
}
}  // namespace

TEST(Regions, BoxCoverageIsExactForAlignedCellsAndHalvesACutCell) {
  const std::vector<RegionConfig> regions{box("water", {0, 0, 0}, {0.5, 1, 0})};
  EXPECT_EQ(initialFraction(regions, "water", 2, {0, 0, 0}, {0.25, 0.25, 0}, 16), 1.0);
  EXPECT_EQ(initialFraction(regions, "water", 2, {0.5, 0, 0}, {0.75, 0.25, 0}, 16), 0.0);
  EXPECT_DOUBLE_EQ(initialFraction(regions, "water", 2, {0.375, 0, 0}, {0.625, 0.25, 0}, 16), 0.5);
}

TEST(Regions, LaterRegionOfTheLightMaterialCarvesTheHeavyOne) {
  const std::vector<RegionConfig> regions{box("water", {0, 0, 0}, {1, 1, 0}),
                                          box("air", {0, 0, 0}, {0.5, 1, 0})};
  EXPECT_EQ(initialFraction(regions, "water", 2, {0.1, 0.1, 0}, {0.2, 0.2, 0}, 8), 0.0);
  EXPECT_EQ(initialFraction(regions, "water", 2, {0.6, 0.1, 0}, {0.7, 0.2, 0}, 8), 1.0);
}

TEST(Regions, DiskAreaConvergesWithSampling) {
  const RegionConfig circle = disk("water", {0.5, 0.5, 0}, 0.3);
  const int n = 20;
  double area = 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      area += initialFraction({circle}, "water", 2, {i * 0.05, j * 0.05, 0},
                              {(i + 1) * 0.05, (j + 1) * 0.05, 0}, 16) *
              0.05 * 0.05;
  EXPECT_NEAR(area, std::numbers::pi * 0.09, 2e-4);
}

TEST(Regions, PolygonAndHeightProfile) {
  RegionConfig triangle = region(RegionConfig::Kind::Polygon, "sand");
  triangle.points = {{0, 0}, {1, 0}, {0, 1}};
  EXPECT_TRUE(regionContains(triangle, 2, {0.2, 0.2, 0}));
  EXPECT_FALSE(regionContains(triangle, 2, {0.6, 0.6, 0}));
  RegionConfig slope = region(RegionConfig::Kind::Height, "sand");
  slope.points = {{0, 0.2}, {1, 0.4}};
  EXPECT_TRUE(regionContains(slope, 2, {0.5, 0.29, 0}));
  EXPECT_FALSE(regionContains(slope, 2, {0.5, 0.31, 0}));
  EXPECT_TRUE(regionContains(slope, 2, {2.0, 0.39, 0}));  // constant beyond the last point
  // A cell cut through its middle by h(x) = 0.3 at x = 0.5 is half full, to the sampling
  // resolution (1 / samples).
  EXPECT_NEAR(initialFraction({slope}, "sand", 2, {0.45, 0.25, 0}, {0.55, 0.35, 0}, 64), 0.5,
              1.0 / 64);
}

TEST(Regions, SphereIn3D) {
  const RegionConfig sphere = disk("water", {0, 0, 0}, 1.0);
  EXPECT_TRUE(regionContains(sphere, 3, {0.5, 0.5, 0.5}));
  EXPECT_FALSE(regionContains(sphere, 3, {0.6, 0.6, 0.6}));
}

// The cells regionCover lets initialFraction decide without sampling get exactly the sampled
// value, for every kind of region, stacked, over cells that straddle, touch and miss them.
TEST(Regions, DecidedCellsEqualTheirSampledFraction) {
  RegionConfig height = region(RegionConfig::Kind::Height, "sand");
  height.points = {{0.0, 0.3}, {0.4, 0.55}, {0.7, 0.2}, {1.0, 0.25}};
  RegionConfig polygon = region(RegionConfig::Kind::Polygon, "air");
  polygon.points = {{0.2, 0.1}, {0.6, 0.15}, {0.45, 0.4}};
  const std::vector<RegionConfig> regions2d{box("sand", {0.1, 0.0, 0}, {0.5, 0.4, 0}), height,
                                            disk("air", {0.6, 0.3, 0}, 0.12), polygon,
                                            box("sand", {0.25, 0.25, 0}, {0.375, 0.3125, 0})};
  const std::vector<RegionConfig> regions3d{box("sand", {0.1, 0.0, 0.0}, {0.5, 0.4, 0.3}),
                                            disk("air", {0.3, 0.2, 0.2}, 0.15)};
  long decided = 0, cells = 0;
  for (int dimension : {2, 3}) {
    const auto& regions = dimension == 2 ? regions2d : regions3d;
    const int n = dimension == 2 ? 64 : 16;
    const int nk = dimension == 2 ? 1 : n;
    const double h = 1.0 / n;
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3 lo{i * h, j * h, dimension == 3 ? k * h : 0.0};
          const Vec3 hi{(i + 1) * h, (j + 1) * h, dimension == 3 ? (k + 1) * h : 0.0};
          const int samples = dimension == 2 ? 16 : 8;
          const double fast = initialFraction(regions, "sand", dimension, lo, hi, samples);
          const double slow = sampledFraction(regions, "sand", dimension, lo, hi, samples);
          ASSERT_EQ(fast, slow) << dimension << "-D cell " << i << " " << j << " " << k;
          Vec3 first{}, last{};
          for (int a = 0; a < dimension; ++a) {
            first[a] = lo[a] + 0.5 * (hi[a] - lo[a]) / samples;
            last[a] = lo[a] + (samples - 1 + 0.5) * (hi[a] - lo[a]) / samples;
          }
          decided += regionCover(regions.back(), dimension, first, last) != RegionCover::Unknown;
          ++cells;
        }
  }
  // Most cells are decided by the last region alone; the rest are sampled.
  EXPECT_GT(decided, cells / 2);
}

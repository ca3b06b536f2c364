#include "granflow/core/regions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granflow {
namespace {

bool insidePolygon(const std::vector<std::array<double, 2>>& points, double x, double z) {
  // Even-odd rule: count edge crossings of a ray towards +x.
  bool inside = false;
  const std::size_t n = points.size();
  for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
    const auto& pa = points[a];
    const auto& pb = points[b];
    if ((pa[1] > z) != (pb[1] > z)) {
      const double x_cross = pa[0] + (z - pa[1]) * (pb[0] - pa[0]) / (pb[1] - pa[1]);
      if (x < x_cross) inside = !inside;
    }
  }
  return inside;
}

// Piecewise-linear h(x), constant beyond the first and last points.
double heightAt(const std::vector<std::array<double, 2>>& profile, double x) {
  if (x <= profile.front()[0]) return profile.front()[1];
  if (x >= profile.back()[0]) return profile.back()[1];
  const auto upper =
      std::upper_bound(profile.begin(), profile.end(), x,
                       [](double v, const std::array<double, 2>& p) { return v < p[0]; });
  const auto& p1 = *upper;
  const auto& p0 = *(upper - 1);
  return p0[1] + (x - p0[0]) * (p1[1] - p0[1]) / (p1[0] - p0[0]);
}

// The least and greatest h of the profile over [x0, x1] (it is linear between its points).
std::array<double, 2> heightRange(const std::vector<std::array<double, 2>>& profile, double x0,
                                  double x1) {
  double low = std::min(heightAt(profile, x0), heightAt(profile, x1));
  double high = std::max(heightAt(profile, x0), heightAt(profile, x1));
  for (const auto& point : profile)
    if (point[0] > x0 && point[0] < x1) {
      low = std::min(low, point[1]);
      high = std::max(high, point[1]);
    }
  return {low, high};
}

// A margin for the profile and polygon tests, far above the round-off of their arithmetic.
double margin(double a, double b) {
  return 1e-9 * (std::abs(a) + std::abs(b) + 1e-300);
}

}  // namespace

RegionCover regionCover(const RegionConfig& region, int dimension, const Vec3& lo, const Vec3& hi) {
  const int vertical = dimension - 1;
  switch (region.kind) {
    case RegionConfig::Kind::Box: {
      bool inside = true;
      for (int a = 0; a < dimension; ++a) {
        if (hi[a] < region.min[a] || lo[a] > region.max[a]) return RegionCover::Outside;
        inside = inside && lo[a] >= region.min[a] && hi[a] <= region.max[a];
      }
      return inside ? RegionCover::Inside : RegionCover::Unknown;
    }
    case RegionConfig::Kind::Disk: {
      // regionContains' r² at the box's nearest and farthest points from the centre.
      Vec3 nearest{0, 0, 0}, farthest{0, 0, 0};
      for (int a = 0; a < dimension; ++a) {
        const double c = region.centre[a];
        nearest[a] = std::clamp(c, lo[a], hi[a]);
        farthest[a] = c - lo[a] > hi[a] - c ? lo[a] : hi[a];
      }
      if (!regionContains(region, dimension, nearest)) return RegionCover::Outside;
      return regionContains(region, dimension, farthest) ? RegionCover::Inside
                                                         : RegionCover::Unknown;
    }
    case RegionConfig::Kind::Height: {
      const auto [low, high] = heightRange(region.points, lo[0], hi[0]);
      const double slack = margin(low, high) + margin(lo[vertical], hi[vertical]);
      if (hi[vertical] < low - slack) return RegionCover::Inside;
      if (lo[vertical] > high + slack) return RegionCover::Outside;
      return RegionCover::Unknown;
    }
    case RegionConfig::Kind::Polygon: {
      double x0 = region.points.front()[0], x1 = x0;
      double z0 = region.points.front()[1], z1 = z0;
      for (const auto& point : region.points) {
        x0 = std::min(x0, point[0]);
        x1 = std::max(x1, point[0]);
        z0 = std::min(z0, point[1]);
        z1 = std::max(z1, point[1]);
      }
      if (hi[0] < x0 - margin(x0, x1) || lo[0] > x1 + margin(x0, x1) ||
          hi[vertical] < z0 - margin(z0, z1) || lo[vertical] > z1 + margin(z0, z1))
        return RegionCover::Outside;
      return RegionCover::Unknown;
    }
  }
  throw std::logic_error("unknown region kind");
}

bool regionContains(const RegionConfig& region, int dimension, const Vec3& p) {
  const int vertical = dimension - 1;
  switch (region.kind) {
    case RegionConfig::Kind::Box:
      for (int a = 0; a < dimension; ++a)
        if (p[a] < region.min[a] || p[a] > region.max[a]) return false;
      return true;
    case RegionConfig::Kind::Disk: {
      double r2 = 0.0;
      for (int a = 0; a < dimension; ++a)
        r2 += (p[a] - region.centre[a]) * (p[a] - region.centre[a]);
      return r2 <= region.radius * region.radius;
    }
    case RegionConfig::Kind::Polygon:
      return insidePolygon(region.points, p[0], p[vertical]);
    case RegionConfig::Kind::Height:
      return p[vertical] <= heightAt(region.points, p[0]);
  }
  throw std::logic_error("unknown region kind");
}

double sampledFraction(const std::vector<RegionConfig>& regions, const std::string& heavy_material,
                       int dimension, const Vec3& lo, const Vec3& hi, int samples) {
  const int n2 = dimension == 3 ? samples : 1;
  long heavy = 0;
  Vec3 p{0, 0, 0};
  for (int c = 0; c < n2; ++c) {
    if (dimension == 3) p[2] = lo[2] + (c + 0.5) * (hi[2] - lo[2]) / samples;
    for (int b = 0; b < samples; ++b) {
      p[1] = lo[1] + (b + 0.5) * (hi[1] - lo[1]) / samples;
      for (int a = 0; a < samples; ++a) {
        p[0] = lo[0] + (a + 0.5) * (hi[0] - lo[0]) / samples;
        for (auto region = regions.rbegin(); region != regions.rend(); ++region)
          if (regionContains(*region, dimension, p)) {
            if (region->material == heavy_material) ++heavy;
            break;
          }
      }
    }
  }
  return static_cast<double>(heavy) / (static_cast<double>(samples) * samples * n2);
}

double initialFraction(const std::vector<RegionConfig>& regions, const std::string& heavy_material,
                       int dimension, const Vec3& lo, const Vec3& hi, int samples) {
  // The box of the sample points, by the sampling loop's own arithmetic. The last region that
  // holds a sample decides it: where, going back from the last region, every region holds
  // none or all of the samples, the first that holds all decides them all.
  Vec3 first{0, 0, 0}, last{0, 0, 0};
  for (int a = 0; a < dimension; ++a) {
    first[a] = lo[a] + 0.5 * (hi[a] - lo[a]) / samples;
    last[a] = lo[a] + (samples - 1 + 0.5) * (hi[a] - lo[a]) / samples;
  }
  bool sample = false;
  for (auto region = regions.rbegin(); region != regions.rend() && !sample; ++region) {
    const RegionCover cover = regionCover(*region, dimension, first, last);
    if (cover == RegionCover::Inside) return region->material == heavy_material ? 1.0 : 0.0;
    sample = cover == RegionCover::Unknown;
  }
  if (!sample) return 0.0;
  return sampledFraction(regions, heavy_material, dimension, lo, hi, samples);
}

void fillInitialFraction(Field& gamma, const std::vector<RegionConfig>& regions,
                         const std::string& material, int samples) {
  const Grid& grid = gamma.grid();
  const int dim = grid.dimension();
  auto g = gamma.writeOwned();
  forEach(gamma.owned(), [&](int i, int j, int k) {
    const std::array<int, 3> index{i, j, k};
    Vec3 lo{0, 0, 0}, hi{0, 0, 0};
    for (int a = 0; a < dim; ++a) {
      lo[a] = grid.faceCoordinate(a, index[a]);
      hi[a] = grid.faceCoordinate(a, index[a] + 1);
    }
    g(i, j, k) = initialFraction(regions, material, dim, lo, hi, samples);
  });
}

}  // namespace granflow

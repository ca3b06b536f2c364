#include "granflow/numerics/plic.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace granflow::plic {
namespace {

// A unit-cube plane n.xi <= alpha in the canonical form of Scardovelli & Zaleski: with the
// substitution xi_i -> 1 - xi_i on the axes where n_i < 0 and division by sum |n_i| the plane
// becomes n1 x + n2 y + n3 z <= a with 0 <= n1 <= n2 <= n3, n1 + n2 + n3 = 1, and
// alpha = offset + scale * a.
struct CanonicalPlane {
  double n1 = 0.0, n2 = 0.0, n3 = 0.0;
  double scale = 0.0;   // sum |n_i|; zero for a degenerate normal
  double offset = 0.0;  // sum of the negative n_i: the alpha that cuts nothing
};

CanonicalPlane canonicalise(const Vector3& n) {
  CanonicalPlane plane;
  double b1 = std::abs(n[0]), b2 = std::abs(n[1]), b3 = std::abs(n[2]);
  plane.scale = b1 + b2 + b3;
  plane.offset = std::min(n[0], 0.0) + std::min(n[1], 0.0) + std::min(n[2], 0.0);
  if (!(plane.scale > 0.0)) return plane;
  b1 /= plane.scale;
  b2 /= plane.scale;
  b3 /= plane.scale;
  if (b1 > b2) std::swap(b1, b2);
  if (b2 > b3) std::swap(b2, b3);
  if (b1 > b2) std::swap(b1, b2);
  plane.n1 = b1;
  plane.n2 = b2;
  plane.n3 = 1.0 - b1 - b2;  // keeps the sum exactly 1, on which the symmetry a <-> 1 - a rests
  return plane;
}

// V(a) for 0 <= a <= 1/2. Every division by n1 is folded into a ratio t = (a - n_k) / n1 that
// lies in [0, 1] on its branch, so tiny n1 (nearly 2-D planes) loses no precision.
double lowerHalfVolume(const CanonicalPlane& p, double a) {
  const double n1 = p.n1, n2 = p.n2, n3 = p.n3;
  if (!(n2 > 0.0)) return a;  // plane normal to one axis: n3 = 1
  const double inv = 1.0 / (6.0 * n2 * n3);
  if (a < n1) return (a / n1) * a * a * inv;                               // tetrahedron
  const double two_corner = (3.0 * a * a - 3.0 * a * n1 + n1 * n1) * inv;  // [a^3-(a-n1)^3]/n1
  if (a < n2) return two_corner;
  const double n12 = n1 + n2;
  const double d2 = a - n2;
  if (a < std::min(n12, n3)) return two_corner - (d2 / n1) * d2 * d2 * inv;
  if (n12 <= n3) return (a - 0.5 * n12) / n3;  // the plane crosses four parallel edges
  const double d3 = a - n3;
  return two_corner - (d2 / n1) * d2 * d2 * inv - (d3 / n1) * d3 * d3 * inv;
}

// dV/da on the same branches (the area of the cut, in canonical units).
double lowerHalfSlope(const CanonicalPlane& p, double a) {
  const double n1 = p.n1, n2 = p.n2, n3 = p.n3;
  if (!(n2 > 0.0)) return 1.0;
  const double inv = 1.0 / (6.0 * n2 * n3);
  if (a < n1) return 3.0 * (a / n1) * a * inv;
  const double two_corner = (6.0 * a - 3.0 * n1) * inv;
  if (a < n2) return two_corner;
  const double n12 = n1 + n2;
  const double d2 = a - n2;
  if (a < std::min(n12, n3)) return two_corner - 3.0 * (d2 / n1) * d2 * inv;
  if (n12 <= n3) return 1.0 / n3;
  const double d3 = a - n3;
  return two_corner - 3.0 * (d2 / n1) * d2 * inv - 3.0 * (d3 / n1) * d3 * inv;
}

double canonicalVolume(const CanonicalPlane& p, double a) {
  if (a <= 0.0) return 0.0;
  if (a >= 1.0) return 1.0;
  return a <= 0.5 ? lowerHalfVolume(p, a) : 1.0 - lowerHalfVolume(p, 1.0 - a);
}

// Newton on V(a) = c inside the bracket [lo, hi] of a cubic branch, from a closed-form guess:
// the trigonometric roots are ill-conditioned near the branch ends, Newton restores round-off.
double polishRoot(const CanonicalPlane& p, double c, double guess, double lo, double hi) {
  double a = std::clamp(guess, lo, hi);
  for (int iteration = 0; iteration < 12; ++iteration) {
    const double residual = lowerHalfVolume(p, a) - c;
    if (residual > 0.0) hi = a;
    if (residual < 0.0) lo = a;
    const double slope = lowerHalfSlope(p, a);
    double next = slope > 0.0 ? a - residual / slope : 0.5 * (lo + hi);
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);  // Newton left the bracket
    const bool converged = std::abs(next - a) <= 1e-15 * std::max(a, 1e-300);
    a = next;
    if (converged || residual == 0.0) break;
  }
  return a;
}

// The inverse of lowerHalfVolume for 0 <= c <= 1/2 (S&Z 2000, section 3).
double lowerHalfAlpha(const CanonicalPlane& p, double c) {
  const double n1 = p.n1, n2 = p.n2, n3 = p.n3;
  if (!(n2 > 0.0)) return c;
  const double inv = 1.0 / (6.0 * n2 * n3);
  if (c < n1 * n1 * inv) return std::cbrt(6.0 * n1 * n2 * n3 * c);
  if (c < (3.0 * n2 * n2 - 3.0 * n1 * n2 + n1 * n1) * inv)
    return 0.5 * n1 + std::sqrt(std::max(0.0, 2.0 * n2 * n3 * c - n1 * n1 / 12.0));
  const double n12 = n1 + n2;
  const double end_of_cubic = std::min(n12, n3);
  if (c < lowerHalfVolume(p, end_of_cubic)) {
    const double p12 = std::sqrt(2.0 * n1 * n2);
    const double q = std::clamp(3.0 * (n12 - 2.0 * n3 * c) / (4.0 * p12), -1.0, 1.0);
    const double cs = std::cos(std::acos(q) / 3.0);
    const double guess = p12 * (std::sqrt(3.0 * (1.0 - cs * cs)) - cs) + n12;
    return polishRoot(p, c, guess, n2, end_of_cubic);
  }
  if (n12 <= n3) return n3 * c + 0.5 * n12;
  const double s = n1 * (n2 + n3) + n2 * n3 - 0.25;
  const double root_s = std::sqrt(std::max(s, 0.0));
  const double q = root_s > 0.0
                       ? std::clamp(3.0 * n1 * n2 * n3 * (0.5 - c) / (2.0 * s * root_s), -1.0, 1.0)
                       : 0.0;
  const double cs = std::cos(std::acos(q) / 3.0);
  const double guess = root_s * (std::sqrt(3.0 * (1.0 - cs * cs)) - cs) + 0.5;
  return polishRoot(p, c, guess, n3, 0.5);
}

Vector3 scaled(const Vector3& m, const Vector3& cell_size) {
  return {m[0] * cell_size[0], m[1] * cell_size[1], m[2] * cell_size[2]};
}

Vector3 normalisedL1(const Vector3& m) {
  const double sum = std::abs(m[0]) + std::abs(m[1]) + std::abs(m[2]);
  if (!(sum > 0.0)) return {0.0, 0.0, 0.0};
  return {m[0] / sum, m[1] / sum, m[2] / sum};
}

double maxAbsComponent(const Vector3& m) {
  return std::max({std::abs(m[0]), std::abs(m[1]), std::abs(m[2])});
}

// Value of the stencil at offset `along` on axis `axis` and offsets `t1`, `t2` on the two others
// (in increasing axis order); in 2-D the second other axis is z and t2 must be 0.
double stencilAt(const Stencil& s, int axis, int along, int t1, int t2) {
  std::array<int, 3> offset{0, 0, 0};
  offset[static_cast<std::size_t>(axis)] = along;
  offset[axis == 0 ? 1u : 0u] = t1;
  offset[axis == 2 ? 1u : 2u] = t2;
  return s(offset[0], offset[1], offset[2]);
}

// Centred-column normal with `axis` as the column (height) direction: heights are 3-cell column
// sums, their central differences give the slopes, and the column's own component is +-1 with
// the sign pointing away from the fuller end of the column.
Vector3 centredColumnNormal(const Stencil& s, int axis, int dimension) {
  const int first_other = axis == 0 ? 1 : 0;
  const int second_other = axis == 2 ? 1 : 2;
  auto height = [&](int t1, int t2) {
    return stencilAt(s, axis, -1, t1, t2) + stencilAt(s, axis, 0, t1, t2) +
           stencilAt(s, axis, 1, t1, t2);
  };
  auto layer = [&](int along) {
    double sum = 0.0;
    const int reach = dimension == 3 ? 1 : 0;
    for (int t2 = -reach; t2 <= reach; ++t2)
      for (int t1 = -1; t1 <= 1; ++t1) sum += stencilAt(s, axis, along, t1, t2);
    return sum;
  };
  Vector3 m{0.0, 0.0, 0.0};
  m[static_cast<std::size_t>(axis)] = layer(-1) > layer(1) ? 1.0 : -1.0;
  m[static_cast<std::size_t>(first_other)] = -0.5 * (height(1, 0) - height(-1, 0));
  if (dimension == 3)
    m[static_cast<std::size_t>(second_other)] = -0.5 * (height(0, 1) - height(0, -1));
  return normalisedL1(m);
}

}  // namespace

double cutVolumeFraction(const Vector3& normal, double alpha) {
  const CanonicalPlane plane = canonicalise(normal);
  if (!(plane.scale > 0.0)) return alpha >= 0.0 ? 1.0 : 0.0;
  return canonicalVolume(plane, (alpha - plane.offset) / plane.scale);
}

double cutVolumeFraction(const Vector3& normal, double alpha, const Vector3& cell_size) {
  return cutVolumeFraction(scaled(normal, cell_size), alpha);
}

double planeConstant(const Vector3& normal, double fraction) {
  const CanonicalPlane plane = canonicalise(normal);
  if (!(plane.scale > 0.0)) return 0.0;
  const double c = std::clamp(fraction, 0.0, 1.0);
  const double a = c <= 0.5 ? lowerHalfAlpha(plane, c) : 1.0 - lowerHalfAlpha(plane, 1.0 - c);
  return plane.offset + plane.scale * a;
}

double planeConstant(const Vector3& normal, double fraction, const Vector3& cell_size) {
  return planeConstant(scaled(normal, cell_size), fraction);
}

double subBoxFraction(const Vector3& normal, double alpha, int axis, double start, double width) {
  // Map the slab to the unit cube: xi_axis = start + width * eta.
  Vector3 slab_normal = normal;
  slab_normal[static_cast<std::size_t>(axis)] *= width;
  return cutVolumeFraction(slab_normal, alpha - normal[static_cast<std::size_t>(axis)] * start);
}

Stencil gatherStencil(ConstFieldView gamma, int i, int j, int k, int dimension) {
  Stencil s;
  const int reach = dimension == 3 ? 1 : 0;
  for (int dk = -reach; dk <= reach; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) s.at(di, dj, dk) = gamma(i + di, j + dj, k + dk);
  return s;
}

Vector3 youngsNormal(const Stencil& s, int dimension) {
  Vector3 m{0.0, 0.0, 0.0};
  if (dimension == 3) {
    for (int u = -1; u <= 1; ++u)
      for (int t = -1; t <= 1; ++t) {
        const double w = (t == 0 ? 2.0 : 1.0) * (u == 0 ? 2.0 : 1.0);
        m[0] -= w * (s(1, t, u) - s(-1, t, u));
        m[1] -= w * (s(t, 1, u) - s(t, -1, u));
        m[2] -= w * (s(t, u, 1) - s(t, u, -1));
      }
  } else {
    for (int t = -1; t <= 1; ++t) {
      const double w = t == 0 ? 2.0 : 1.0;
      m[0] -= w * (s(1, t) - s(-1, t));
      m[1] -= w * (s(t, 1) - s(t, -1));
    }
  }
  return normalisedL1(m);
}

Vector3 mixedYoungsCentredNormal(const Stencil& s, int dimension) {
  const Vector3 youngs = youngsNormal(s, dimension);
  if (!(maxAbsComponent(youngs) > 0.0)) return youngs;  // uniform neighbourhood: no interface
  Vector3 best{0.0, 0.0, 0.0};
  double best_alignment = -1.0;
  for (int axis = 0; axis < dimension; ++axis) {
    const Vector3 candidate = centredColumnNormal(s, axis, dimension);
    const double alignment = std::abs(candidate[static_cast<std::size_t>(axis)]);
    if (alignment > best_alignment) {
      best_alignment = alignment;
      best = candidate;
    }
  }
  // Aulisa et al.: the column normal is trusted unless it is more axis-aligned than Youngs'
  // estimate, which happens when the columns do not span the interface (steep or curved parts).
  return best_alignment > maxAbsComponent(youngs) ? youngs : best;
}

}  // namespace granflow::plic

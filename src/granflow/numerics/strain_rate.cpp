#include "granflow/numerics/strain_rate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace granflow {
namespace {

using Index = GridIndex;

// Whether `storage` holds every index of [lo, hi] (inclusive) per axis.
bool covers(const IndexBox& storage, const Index& lo, const Index& hi) {
  for (std::size_t s = 0; s < 3; ++s)
    if (lo[s] < storage.lo[s] || hi[s] >= storage.hi(static_cast<int>(s))) return false;
  return true;
}

void checkInputs(int dimension, const std::array<double, 3>& spacing, const IndexBox& cells,
                 const std::array<ConstFieldView, 3>& velocity, const FieldView& norm) {
  if (dimension != 2 && dimension != 3)
    throw std::invalid_argument("strainRateNorm: dimension must be 2 or 3");
  for (int a = 0; a < dimension; ++a)
    if (!(spacing[static_cast<std::size_t>(a)] > 0.0))
      throw std::invalid_argument("strainRateNorm: spacing of axis " + std::to_string(a) +
                                  " must be positive");
  if (cells.count() == 0) return;
  const Index first{cells.lo[0], cells.lo[1], cells.lo[2]};
  const Index last{cells.hi(0) - 1, cells.hi(1) - 1, cells.hi(2) - 1};
  if (norm.data() == nullptr || !covers(norm.storage(), first, last))
    throw std::invalid_argument("strainRateNorm: the output view does not cover the cells");
  for (int a = 0; a < dimension; ++a) {
    // Component a: faces up to hi_a along a, one layer on either side along the other axes.
    Index lo = first, hi = last;
    hi[static_cast<std::size_t>(a)] += 1;
    for (int b = 0; b < dimension; ++b) {
      if (b == a) continue;
      lo[static_cast<std::size_t>(b)] -= 1;
      hi[static_cast<std::size_t>(b)] += 1;
    }
    const ConstFieldView& ua = velocity[static_cast<std::size_t>(a)];
    if (ua.data() == nullptr || !covers(ua.storage(), lo, hi))
      throw std::invalid_argument("strainRateNorm: velocity component " + std::to_string(a) +
                                  " needs one ghost layer around the cells");
  }
}

}  // namespace

void strainRateNorm(int dimension, const std::array<double, 3>& spacing, const IndexBox& cells,
                    const std::array<ConstFieldView, 3>& velocity, FieldView norm,
                    const ConstFieldView* heavy_fraction) {
  checkInputs(dimension, spacing, cells, velocity, norm);
  if (heavy_fraction && cells.count() > 0) {
    const Index lo{cells.lo[0] - 1, cells.lo[1] - 1, dimension == 3 ? cells.lo[2] - 1 : 0};
    const Index hi{cells.hi(0), cells.hi(1), dimension == 3 ? cells.hi(2) : 0};
    if (heavy_fraction->data() == nullptr || !covers(heavy_fraction->storage(), lo, hi))
      throw std::invalid_argument("strainRateNorm: the volume fraction needs one ghost layer");
  }
  // Weight of the edge n in the (a, b) plane from the smallest volume fraction of its four cells.
  auto edgeWeight = [&](int a, int b, const Index& n) {
    const ConstFieldView& g = *heavy_fraction;
    const Index na = shifted(n, a, -1), nb = shifted(n, b, -1);
    const double smallest =
        std::min(std::min(at(g, n), at(g, na)), std::min(at(g, nb), at(g, shifted(na, b, -1))));
    return std::max(0.0, 2.0 * smallest - 1.0);
  };
  if (cells.count() == 0) return;
  // Each edge bounds four cells: its D_ab (and weight) is computed once per pair (a, b) into a
  // scratch array over the edges of `cells` (one more than the cells along a and b), which the
  // cell loop reads. Same arithmetic, in the same order, as evaluating them per cell.
  struct EdgeArrays {
    IndexBox box;
    std::vector<double> shear, weight;
  };
  thread_local std::array<EdgeArrays, 3> edges;  // slot 3 - a - b; reused between calls
  for (int a = 0; a < dimension; ++a)
    for (int b = a + 1; b < dimension; ++b) {
      EdgeArrays& e = edges[static_cast<std::size_t>(3 - a - b)];
      e.box = cells;
      e.box.size[static_cast<std::size_t>(a)] += 1;
      e.box.size[static_cast<std::size_t>(b)] += 1;
      e.shear.resize(e.box.count());
      e.weight.resize(heavy_fraction ? e.box.count() : 0);
      const FieldView shear(e.shear.data(), e.box), weight(e.weight.data(), e.box);
      const ConstFieldView &ua = velocity[static_cast<std::size_t>(a)],
                           &ub = velocity[static_cast<std::size_t>(b)];
      const double ha = spacing[static_cast<std::size_t>(a)],
                   hb = spacing[static_cast<std::size_t>(b)];
      const std::ptrdiff_t ua_b = ua.stride(b), ub_a = ub.stride(a);
      const int i0 = e.box.lo[0], count = e.box.size[0];
      forEachRow(e.box, [&](int j, int k) {
        const double* pa = ua.pointer(i0, j, k);
        const double* pb = ub.pointer(i0, j, k);
        double* out = shear.pointer(i0, j, k);
        for (int n = 0; n < count; ++n)
          out[n] = 0.5 * ((pa[n] - pa[n - ua_b]) / hb + (pb[n] - pb[n - ub_a]) / ha);
        if (!heavy_fraction) return;
        double* w = weight.pointer(i0, j, k);
        for (int n = 0; n < count; ++n) w[n] = edgeWeight(a, b, {i0 + n, j, k});
      });
    }
  forEach(cells, [&](int i, int j, int k) {
    const Index c{i, j, k};
    double normal = 0.0;  // Σ_a D_aa²
    double shear = 0.0;   // Σ_{a<b} ¼ Σ_edges D_ab²
    for (int a = 0; a < dimension; ++a) {
      const auto sa = static_cast<std::size_t>(a);
      const ConstFieldView& ua = velocity[sa];
      const double ha = spacing[sa];
      const double d_aa = (at(ua, shifted(c, a, 1)) - at(ua, c)) / ha;
      normal += d_aa * d_aa;
      for (int b = a + 1; b < dimension; ++b) {
        const EdgeArrays& e = edges[static_cast<std::size_t>(3 - a - b)];
        const ConstFieldView edge(e.shear.data(), e.box);
        const std::ptrdiff_t ea = edge.stride(a), eb = edge.stride(b);
        const double* d = edge.pointer(i, j, k);
        const double d00 = d[0], d10 = d[ea], d01 = d[eb], d11 = d[ea + eb];
        if (!heavy_fraction) {
          shear += 0.25 * (d00 * d00 + d10 * d10 + d01 * d01 + d11 * d11);
          continue;
        }
        const double* w = e.weight.data() + (d - e.shear.data());
        const double w00 = w[0], w10 = w[ea], w01 = w[eb], w11 = w[ea + eb];
        const double weights = w00 + w10 + w01 + w11;
        shear +=
            weights > 0.0
                ? (w00 * d00 * d00 + w10 * d10 * d10 + w01 * d01 * d01 + w11 * d11 * d11) / weights
                : 0.25 * (d00 * d00 + d10 * d10 + d01 * d01 + d11 * d11);
      }
    }
    norm(i, j, k) = std::sqrt(2.0 * normal + 4.0 * shear);
  });
}

}  // namespace granflow

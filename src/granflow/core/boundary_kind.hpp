#pragma once
// The kinds of domain boundary and the indexing of the box's sides, shared by the configuration
// (case/case_config.hpp: BoundaryConfig) and the numerics.

namespace granflow {

// One side of the box. Sides: x_min, x_max, (y_min, y_max,) z_min, z_max.
enum class BoundaryKind { NoSlipWall, FreeSlipWall, Open, Periodic };

// Side index helpers.
inline constexpr int kSideXMin = 0, kSideXMax = 1, kSideYMin = 2, kSideYMax = 3, kSideZMin = 4,
                     kSideZMax = 5;
// Side of grid axis `axis` (0..dim-1) at its low or high end; the last axis is always vertical.
inline int sideOf(int axis, bool high, int dimension) {
  const int physical_axis = (dimension == 2 && axis == 1) ? 2 : axis;
  return 2 * physical_axis + (high ? 1 : 0);
}

}  // namespace granflow

#pragma once
// Small helpers shared by the implicit viscous solve's parts (viscous_diffusion.cpp,
// viscous_assembly.cpp, viscous_preconditioner.cpp): not part of its interface.

#include <array>

#include "granflow/core/boundary_kind.hpp"

namespace granflow::viscous_detail {

using Index = std::array<int, 3>;

// Whether the point index + side along an axis of `points` points exists (wrapped on a periodic
// axis): the neighbours the COO pattern holds, in setPattern, assemble and setupMultigrid alike.
inline bool hasNeighbour(bool periodic, int index, int side, int points) {
  const int n = index + side;
  return periodic || (n >= 0 && n < points);
}

inline bool isWall(BoundaryKind kind) {
  return kind == BoundaryKind::NoSlipWall || kind == BoundaryKind::FreeSlipWall;
}

}  // namespace granflow::viscous_detail

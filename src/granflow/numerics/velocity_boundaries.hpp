#pragma once
// Ghost values of the MAC face velocities outside the domain, for the explicit stencils
// (momentum advection, strain rate, transposed viscous stress). Per side (sideOf()):
//
//   component normal to the side (faces ON the boundary plane and beyond it)
//     wall (no-slip or free-slip):  boundary face u_n = 0; ghosts beyond mirror antisymmetrically,
//                                   u_n(b - m) = -u_n(b + m), so u_n is odd about the wall
//     open:                         boundary face is an unknown (set by the projection); ghosts
//                                   beyond copy it (zero normal gradient)
//   components tangential to the side (face centres half a cell inside; ghosts at -1/2, -3/2)
//     no-slip wall:   u_t(ghost m) = 2 U_wall - u_t(mirror m)   (u_t = U_wall on the wall)
//     free-slip wall: u_t(ghost m) = u_t(mirror m)                (zero shear)
//     open:           u_t(ghost m) = u_t(mirror m)                (zero gradient)
//   periodic sides are left to the ghost exchange.
// Call after each component's updateGhosts(). Corners take the rule of the last axis filled.

#include <array>

#include "granflow/core/boundary_kind.hpp"
#include "granflow/core/geometry.hpp"
#include "granflow/grid/field.hpp"

namespace granflow {

struct VelocityBoundaries {
  std::array<BoundaryKind, 6> sides{};
  std::array<Vec3, 6> wall_velocity{};  // tangential velocity of each wall (moving lid), m/s
};

// Fills the ghosts of velocity component `axis` (a face field normal to `axis`).
void fillVelocityGhosts(Field& component, int axis, const VelocityBoundaries& boundaries);

// Sets the boundary faces of the normal component on wall sides to zero (owned values).
void enforceWallNormalVelocity(Field& component, int axis, const VelocityBoundaries& boundaries);

}  // namespace granflow

#include "granflow/numerics/velocity_boundaries.hpp"

#include "granflow/grid/boundary_ghosts.hpp"

namespace granflow {
namespace {

bool isWall(BoundaryKind kind) {
  return kind == BoundaryKind::NoSlipWall || kind == BoundaryKind::FreeSlipWall;
}

}  // namespace

void fillVelocityGhosts(Field& component, int axis, const VelocityBoundaries& boundaries) {
  const Grid& grid = component.grid();
  const int dim = grid.dimension();
  auto access = component.writeGhosted();
  const auto& u = access.view();
  const IndexBox& box = component.ghosted();
  for (int b = 0; b < dim; ++b) {
    if (grid.periodic(b)) continue;
    const int cells = grid.cells(b);
    for (int high = 0; high < 2; ++high) {
      if (high ? !grid.touchesHigh(b) : !grid.touchesLow(b)) continue;
      const int side = sideOf(b, high != 0, dim);
      const BoundaryKind kind = boundaries.sides[static_cast<std::size_t>(side)];
      const bool normal = b == axis;
      // Only the slab beyond the boundary (plus, for the normal component, the boundary face).
      IndexBox slab = outsideSlab(box, b, high != 0, normal ? cells + 1 : cells);
      if (normal && !high) slab.size[b] += 1;  // includes face 0
      if (normal && high) {
        slab.lo[b] -= 1;  // includes face `cells`
        slab.size[b] += 1;
      }
      forEach(slab, [&](int i, int j, int k) {
        std::array<int, 3> index{i, j, k};
        const int n = index[b];
        std::array<int, 3> mirror = index;
        if (normal) {
          // Boundary face at n = 0 (low) or n = cells (high); ghosts beyond it.
          const int boundary = high ? cells : 0;
          const int depth = high ? n - boundary : boundary - n;
          if (depth < 0) return;
          if (depth == 0) {
            if (isWall(kind)) u(i, j, k) = 0.0;
            return;
          }
          if (isWall(kind)) {
            mirror[b] = high ? boundary - depth : boundary + depth;
            u(i, j, k) = -u(mirror[0], mirror[1], mirror[2]);
          } else {
            mirror[b] = boundary;
            u(i, j, k) = u(mirror[0], mirror[1], mirror[2]);
          }
          return;
        }
        // Tangential: ghost cells n < 0 or n >= cells mirror n -> -1 - n or 2 cells - 1 - n.
        if (high ? n < cells : n >= 0) return;
        mirror[b] = high ? 2 * cells - 1 - n : -1 - n;
        const double inside = u(mirror[0], mirror[1], mirror[2]);
        if (kind == BoundaryKind::NoSlipWall) {
          const double wall = boundaries.wall_velocity[static_cast<std::size_t>(side)][axis];
          u(i, j, k) = 2.0 * wall - inside;
        } else {
          u(i, j, k) = inside;
        }
      });
    }
  }
}

void enforceWallNormalVelocity(Field& component, int axis, const VelocityBoundaries& boundaries) {
  const Grid& grid = component.grid();
  if (grid.periodic(axis)) return;
  const int cells = grid.cells(axis);
  auto access = component.writeOwned();
  // Only the owned boundary layers, face 0 and face `cells`, of the owned faces.
  const IndexBox& owned = component.owned();
  for (const bool high : {false, true}) {
    const int n = high ? cells : 0;
    if (n < owned.lo[axis] || n >= owned.hi(axis)) continue;
    if (!isWall(boundaries.sides[static_cast<std::size_t>(sideOf(axis, high, grid.dimension()))]))
      continue;
    IndexBox layer = owned;
    layer.lo[axis] = n;
    layer.size[axis] = 1;
    forEach(layer, [&](int i, int j, int k) { access(i, j, k) = 0.0; });
  }
}

}  // namespace granflow

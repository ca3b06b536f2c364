#include "granflow/grid/boundary_ghosts.hpp"

#include <algorithm>

namespace granflow {

IndexBox outsideSlab(const IndexBox& ghosted, int axis, bool high, int points) {
  IndexBox slab = ghosted;
  const int lo = high ? std::max(points, ghosted.lo[axis]) : ghosted.lo[axis];
  const int hi = high ? ghosted.hi(axis) : std::min(0, ghosted.hi(axis));
  slab.lo[axis] = lo;
  slab.size[axis] = std::max(0, hi - lo);
  return slab;
}

namespace {

// Visits every ghost outside the domain, slab by slab (corners more than once: harmless, since
// the clamped source is the same each time).
template <typename F>
void forEachOutsideGhost(Field& field, F&& f) {
  const Grid& grid = field.grid();
  const Location where = field.location();
  std::array<int, 3> points{1, 1, 1};
  for (int a = 0; a < grid.dimension(); ++a) points[a] = grid.points(where, a);
  auto ghosts = field.writeGhosted();
  const auto& view = ghosts.view();
  for (int axis = 0; axis < grid.dimension(); ++axis) {
    if (grid.periodic(axis)) continue;
    for (bool high : {false, true}) {
      forEach(outsideSlab(field.ghosted(), axis, high, points[axis]), [&](int i, int j, int k) {
        const std::array<int, 3> index{i, j, k};
        std::array<int, 3> inside = index;
        for (int a = 0; a < grid.dimension(); ++a)
          if (!grid.periodic(a)) inside[a] = std::clamp(index[a], 0, points[a] - 1);
        f(view, index, inside);
      });
    }
  }
}

}  // namespace

void extrapolateBoundaryGhosts(Field& field) {
  forEachOutsideGhost(field, [](const FieldView& v, const std::array<int, 3>& ghost,
                                const std::array<int, 3>& inside) {
    v(ghost[0], ghost[1], ghost[2]) = v(inside[0], inside[1], inside[2]);
  });
}

void setBoundaryGhosts(Field& field, double value) {
  forEachOutsideGhost(
      field, [value](const FieldView& v, const std::array<int, 3>& ghost,
                     const std::array<int, 3>&) { v(ghost[0], ghost[1], ghost[2]) = value; });
}

}  // namespace granflow

#include "granflow/grid/boundary_ghosts.hpp"

#include <algorithm>

namespace granflow {
namespace {

template <typename F>
void forEachOutsideGhost(Field& field, F&& f) {
  const Grid& grid = field.grid();
  const Location where = field.location();
  std::array<int, 3> points{1, 1, 1};
  for (int a = 0; a < grid.dimension(); ++a) points[a] = grid.points(where, a);
  auto ghosts = field.writeGhosted();
  const auto& view = ghosts.view();
  forEach(field.ghosted(), [&](int i, int j, int k) {
    std::array<int, 3> index{i, j, k};
    std::array<int, 3> inside = index;
    bool outside = false;
    for (int a = 0; a < grid.dimension(); ++a) {
      if (grid.periodic(a)) continue;
      inside[a] = std::clamp(index[a], 0, points[a] - 1);
      outside = outside || inside[a] != index[a];
    }
    if (outside) f(view, index, inside);
  });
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

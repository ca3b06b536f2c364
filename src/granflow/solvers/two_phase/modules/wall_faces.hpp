#pragma once
// The faces beside a wall, shared by the wall models (Coulomb slip, granular wall stress).

#include <array>

#include "granflow/grid/field.hpp"
#include "granflow/grid/grid.hpp"

namespace granflow {

// Grid axis normal to side `side` (0 x_min ... 5 z_min; the vertical is the last grid axis).
inline int wallAxis(int side, int dimension) {
  const int physical = side / 2;
  return physical == 2 ? dimension - 1 : physical;
}

// Calls visit(i, j, k, left, right) for each owned face of `faces` (a face field normal to the
// axis `a`, tangential to the wall) in the cell row `row` along `normal`, the faces next to that
// wall, with the two cells the face lies between (the inside one twice at a non-periodic end).
template <class Visit>
void forEachWallFace(const Grid& grid, const Field& faces, int normal, int row, int a,
                     Visit&& visit) {
  const auto sn = static_cast<std::size_t>(normal), sa = static_cast<std::size_t>(a);
  const int count = grid.cells(a) + (grid.periodic(a) ? 0 : 1);
  forEach(faces.owned(), [&](int i, int j, int k) {
    const std::array<int, 3> f{i, j, k};
    if (f[sn] != row) return;
    std::array<int, 3> left = f, right = f;
    left[sa] -= 1;
    if (!grid.periodic(a)) {
      if (f[sa] == 0) left = right;
      if (f[sa] == count - 1) right = left;
    }
    visit(i, j, k, left, right);
  });
}

}  // namespace granflow

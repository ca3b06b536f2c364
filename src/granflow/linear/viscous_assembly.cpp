// Assembly of the implicit viscous operators (viscous_diffusion.hpp): the COO pattern, the edge
// viscosities and the entries and right-hand side of each velocity component.
#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "granflow/linear/viscous_diffusion.hpp"
#include "granflow/linear/viscous_stencil.hpp"
#include "granflow/util/petsc_error.hpp"

namespace granflow {
namespace {

using viscous_detail::hasNeighbour;
using viscous_detail::Index;
using viscous_detail::isWall;

// Harmonic mean of the four cell viscosities around an edge from their reciprocals (+inf for a
// zero viscosity, which makes the mean 0).
double harmonicMean4(double inverse1, double inverse2, double inverse3, double inverse4) {
  return 4.0 / (inverse1 + inverse2 + inverse3 + inverse4);
}

}  // namespace

void ViscousDiffusion::setPattern(int a) {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  Component& comp = components_[static_cast<std::size_t>(a)];
  const Location where = Location::faceNormalTo(a);
  PetscInt gx = 0, gy = 0, gz = 0, gm = 1, gn = 1, gp = 1;
  GF_PETSC(DMDAGetGhostCorners(comp.dm, &gx, &gy, &gz, &gm, &gn, &gp));
  auto local = [&](const Index& f) {
    return static_cast<PetscInt>(((f[2] - gz) * gn + (f[1] - gy)) * gm + (f[0] - gx));
  };
  std::vector<PetscInt> rows, columns;
  const std::size_t per_row = static_cast<std::size_t>(2 * dim + 1);
  rows.reserve(grid.owned(where).count() * per_row);
  columns.reserve(rows.capacity());
  // The order of the values in assemble(): per row the diagonal, then the neighbours by axis,
  // low side first, leaving out those beyond a non-periodic side.
  forEach(grid.owned(where), [&](int i, int j, int k) {
    const Index f{i, j, k};
    rows.push_back(local(f));
    columns.push_back(local(f));
    for (int b = 0; b < dim; ++b)
      for (int side : {-1, 1}) {
        if (!hasNeighbour(grid.periodic(b), f[static_cast<std::size_t>(b)], side,
                          grid.points(where, b)))
          continue;
        rows.push_back(local(f));
        columns.push_back(local(shifted(f, b, side)));
      }
  });
  comp.values.assign(rows.size(), 0.0);
  GF_PETSC(MatSetPreallocationCOOLocal(comp.matrix, static_cast<PetscCount>(rows.size()),
                                       rows.data(), columns.data()));
}

void ViscousDiffusion::computeEdgeViscosities() {
  const Grid& grid = *grid_;
  const int dim = grid.dimension();
  auto inverse_access = inverse_eta_.readGhosted();
  const ConstFieldView inverse = inverse_access.view();
  std::optional<Field::Access<const double>> weight_access, stress_access;
  if (strain_rate_) {
    weight_access.emplace(weight_->readGhosted());
    stress_access.emplace(stress_->readGhosted());
  }
  for (int a = 0; a < dim; ++a)
    for (int b = a + 1; b < dim; ++b) {
      EdgeViscosity& edge = edges_[static_cast<std::size_t>(3 - a - b)];
      edge.box = grid.ownedCells();
      edge.box.size[static_cast<std::size_t>(a)] += 1;
      edge.box.size[static_cast<std::size_t>(b)] += 1;
      edge.values.resize(edge.box.count());
      const FieldView out(edge.values.data(), edge.box);
      // The cells c00 = n - e_a - e_b, c10 = c00 + e_a, c01 = c00 + e_b, c11 = n, in this order.
      const std::ptrdiff_t ia = inverse.stride(a), ib = inverse.stride(b);
      const int i0 = edge.box.lo[0], count = edge.box.size[0];
      auto ua_access = u_star_[static_cast<std::size_t>(a)]->readGhosted();
      auto ub_access = u_star_[static_cast<std::size_t>(b)]->readGhosted();
      const ConstFieldView ua_view = ua_access.view(), ub_view = ub_access.view();
      const std::ptrdiff_t uab = ua_view.stride(b), uba = ub_view.stride(a);
      const double hb = grid.spacing(b), ha = grid.spacing(a);
      const bool periodic_a = grid.periodic(a), periodic_b = grid.periodic(b);
      const int cells_a = grid.cells(a), cells_b = grid.cells(b);
      forEachRow(edge.box, [&](int j, int k) {
        const double* r = inverse.pointer(i0, j, k);
        double* e = out.pointer(i0, j, k);
        for (int n = 0; n < count; ++n)
          e[n] = harmonicMean4(r[n - ia - ib], r[n - ib], r[n - ia], r[n]);
        if (!weight_access) return;
        // Mean stress over mean strain rate (see the header) where the harmonic mean is not 0.
        const double* s = weight_access->view().pointer(i0, j, k);
        const double* t = stress_access->view().pointer(i0, j, k);
        const std::ptrdiff_t sa = weight_access->view().stride(a);
        const std::ptrdiff_t sb = weight_access->view().stride(b);
        // The edge's own shear rate |d_b u_a + d_a u_b| from u* (interior edges only: on a side
        // the wall's own rules apply).
        const double* ua = ua_view.pointer(i0, j, k);
        const double* ub = ub_view.pointer(i0, j, k);
        // The interior edges of the row: n in [first, last). Along x (a = 0) the row runs along
        // a; otherwise its a- and b-indices are the row's own.
        auto inside = [](bool periodic, int index, int cells) {
          return periodic || (index > 0 && index < cells);
        };
        const int row_b = b == 1 ? j : k;
        int first = 0, last = count;
        if (!inside(periodic_b, row_b, cells_b)) {
          last = 0;
        } else if (a == 0 && !periodic_a) {
          first = std::max(0, 1 - i0);
          last = std::min(count, cells_a - i0);
        } else if (a != 0 && !inside(periodic_a, a == 1 ? j : k, cells_a)) {
          last = 0;
        }
        for (int n = 0; n < count; ++n) {
          if (e[n] == 0.0) continue;
          double rate = s[n - sa - sb] + s[n - sb] + s[n - sa] + s[n];
          if (n >= first && n < last)
            rate = std::max(
                rate, 4.0 * std::abs((ua[n] - ua[n - uab]) / hb + (ub[n] - ub[n - uba]) / ha));
          if (!(rate > 0.0)) continue;
          e[n] = (t[n - sa - sb] + t[n - sb] + t[n - sa] + t[n]) / rate;
          // Never below the least viscous cell: a capped (unyielded) cell's stress η_max ‖D‖
          // grows with the rate, so a larger edge rate must not lower its viscosity.
          e[n] = std::max(e[n], 1.0 / std::max({r[n - ia - ib], r[n - ib], r[n - ia], r[n]}));
        }
      });
    }
}

template <int Dim, int Axis>
double ViscousDiffusion::assemble(double dt, bool explicit_transpose, const Field& rho) {
  const Grid& grid = *grid_;
  Component& comp = components_[Axis];
  const Location where = Location::faceNormalTo(Axis);
  const IndexBox faces = grid.owned(where);
  // Grid constants in locals: the row loop writes through pointers, which would make the compiler
  // reload them from the Grid on every use.
  std::array<int, 3> points{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
  std::array<double, 3> spacing{1, 1, 1}, inverse_h2{1, 1, 1};
  for (int s = 0; s < Dim; ++s) {
    points[s] = grid.points(where, s);
    periodic[s] = grid.periodic(s);
    spacing[s] = grid.spacing(s);
    inverse_h2[s] = 1.0 / (spacing[s] * spacing[s]);
  }
  // Sides by (axis, high): no-slip or not, the wall velocity's component Axis, the friction cap.
  std::array<std::array<bool, 2>, 3> no_slip{};
  std::array<std::array<double, 2>, 3> wall_speed{};
  std::array<std::array<std::optional<Field::Access<const double>>, 2>, 3> caps, walls;
  for (int b = 0; b < Dim; ++b)
    for (int high = 0; high < 2; ++high) {
      const auto side = static_cast<std::size_t>(sideOf(b, high == 1, Dim));
      no_slip[b][high] = sides_[side] == BoundaryKind::NoSlipWall;
      wall_speed[b][high] = wall_velocity_[side][Axis];
      if (const Field* cap = wall_viscosity_cap_[side][Axis])
        caps[b][high].emplace(cap->readOwned());
      if (const Field* wall = wall_viscosity_[side][Axis])
        walls[b][high].emplace(wall->readOwned());
    }
  // Boundary faces of this component that are Dirichlet (walls normal to Axis).
  const bool wall_low = !periodic[Axis] && isWall(sides_[sideOf(Axis, false, Dim)]);
  const bool wall_high = !periodic[Axis] && isWall(sides_[sideOf(Axis, true, Dim)]);
  auto wallFace = [&](int index) {
    return (wall_low && index == 0) || (wall_high && index == points[Axis] - 1);
  };

  auto eta_access = eta_.readGhosted();
  const ConstFieldView eta = eta_access.view();
  std::array<std::optional<Field::Access<const double>>, 3> u_access;
  for (int b = 0; b < Dim; ++b) u_access[b].emplace(u_star_[b]->readGhosted());
  const ConstFieldView u = u_access[Axis]->view();
  std::optional<Field::Access<const double>> mask_access;
  if (has_mask_[Axis]) mask_access.emplace(blocked_mask_[Axis]->readGhosted());
  auto rho_access = rho.readOwned();
  const ConstFieldView rho_f = rho_access.view();
  std::array<ConstFieldView, 3> edge{};
  for (int b = 0; b < Dim; ++b)
    if (b != Axis) edge[b] = edges_[static_cast<std::size_t>(3 - Axis - b)].view();

  std::array<std::ptrdiff_t, 3> su{}, se{}, sedge{}, smask{}, sub_b{}, sub_a{};
  for (int b = 0; b < Dim; ++b) {
    su[b] = u.stride(b);
    se[b] = eta.stride(b);
    if (mask_access) smask[b] = mask_access->view().stride(b);
    if (b == Axis) continue;
    sedge[b] = edge[b].stride(b);
    sub_b[b] = u_access[b]->view().stride(b);
    sub_a[b] = u_access[b]->view().stride(Axis);
  }
  const double ha = spacing[Axis];

  PetscScalar* rhs_data = nullptr;
  GF_PETSC(VecGetArray(comp.rhs, &rhs_data));
  const FieldView rhs(rhs_data, faces);
  PetscScalar* v = comp.values.data();
  double max_diffusion_number = 0.0;
  const int i0 = faces.lo[0], count = faces.size[0];
  forEachRow(faces, [&](int j, int k) {
    const double* u_row = u.pointer(i0, j, k);
    const double* eta_row = eta.pointer(i0, j, k);
    const double* rho_row = rho_f.pointer(i0, j, k);
    const double* mask_row = mask_access ? mask_access->view().pointer(i0, j, k) : nullptr;
    std::array<const double*, 3> edge_row{}, ub_row{};
    for (int b = 0; b < Dim; ++b) {
      if (b == Axis) continue;
      edge_row[b] = edge[b].pointer(i0, j, k);
      ub_row[b] = u_access[b]->view().pointer(i0, j, k);
    }
    double* rhs_row = rhs.pointer(i0, j, k);
    for (int n = 0; n < count; ++n) {
      const Index f{i0 + n, j, k};
      const double* up = u_row + n;
      if (wallFace(f[Axis]) || (mask_row && mask_row[n] > 0.5)) {
        // Dirichlet: identity row, zero couplings, the value kept.
        *v++ = 1.0;
        for (int b = 0; b < Dim; ++b)
          for (int side : {-1, 1})
            if (hasNeighbour(periodic[b], f[b], side, points[b])) *v++ = 0.0;
        rhs_row[n] = up[0];
        continue;
      }
      const double mass = rho_row[n] / dt;
      double diagonal = mass;
      double right = mass * up[0];
      PetscScalar* diagonal_slot = v++;
      std::array<std::array<double, 2>, 3> edge_eta{};
      for (int b = 0; b < Dim; ++b)
        for (int side : {-1, 1}) {
          const int high = side > 0 ? 1 : 0;
          double coupling = 0.0;
          if (b == Axis) {
            coupling = eta_row[n - (high ? 0 : se[Axis])] * inverse_h2[b];
          } else {
            edge_eta[b][high] = edge_row[b][n + (high ? sedge[b] : 0)];
            coupling = edge_eta[b][high] * inverse_h2[b];
          }
          const int nb = f[b] + side;
          if (!hasNeighbour(periodic[b], f[b], side, points[b])) {
            // b == Axis: an open side's boundary face, ghost = itself, no flux. b != Axis:
            // tangential ghost = -inside + 2 U_wall (no-slip) or +inside (no flux).
            if (b == Axis || !no_slip[b][high]) continue;
            if (walls[b][high]) coupling = walls[b][high]->view()(f[0], f[1], f[2]) * inverse_h2[b];
            if (caps[b][high])
              coupling =
                  std::min(coupling, caps[b][high]->view()(f[0], f[1], f[2]) * inverse_h2[b]);
            diagonal += 2.0 * coupling;
            right += 2.0 * coupling * wall_speed[b][high];
            continue;
          }
          diagonal += coupling;
          const std::ptrdiff_t to = side * su[b];
          const bool neighbour_fixed =
              (b == Axis && wallFace(nb)) || (mask_row && mask_row[n + side * smask[b]] > 0.5);
          if (neighbour_fixed) {
            right += coupling * up[to];
            *v++ = 0.0;
          } else {
            *v++ = -coupling;
          }
        }
      *diagonal_slot = diagonal;
      if (explicit_transpose) {
        // Explicit transposed part sum_b d_b(eta d_a u*_b) at the face (eq 4.14).
        const double* cell = eta_row + n;  // the cell on the + side; cell[-se] the - side
        double t = (cell[0] * (up[su[Axis]] - up[0]) - cell[-se[Axis]] * (up[0] - up[-su[Axis]])) /
                   (ha * ha);
        for (int b = 0; b < Dim; ++b) {
          if (b == Axis) continue;
          const double* ub = ub_row[b] + n;  // u_b at (Axis: cell f, b: face f)
          for (int side : {-1, 1}) {
            const double* high_cell = ub + (side > 0 ? sub_b[b] : 0);
            const double gradient = (high_cell[0] - high_cell[-sub_a[b]]) / ha;
            t += side * edge_eta[b][side > 0 ? 1 : 0] * gradient / spacing[b];
          }
        }
        right += t;
      }
      rhs_row[n] = right;
      max_diffusion_number = std::max(max_diffusion_number, (diagonal - mass) / mass);
    }
  });
  GF_PETSC(VecRestoreArray(comp.rhs, &rhs_data));
  if (v != comp.values.data() + comp.values.size())
    throw std::logic_error("ViscousDiffusion: the assembled entries do not match the pattern");
  GF_PETSC(MatSetValuesCOO(comp.matrix, comp.values.data(), INSERT_VALUES));
  return max_diffusion_number;
}

// The components solve() assembles (grid/field_view.hpp: withDimensionAndAxis).
template double ViscousDiffusion::assemble<2, 0>(double, bool, const Field&);
template double ViscousDiffusion::assemble<2, 1>(double, bool, const Field&);
template double ViscousDiffusion::assemble<3, 0>(double, bool, const Field&);
template double ViscousDiffusion::assemble<3, 1>(double, bool, const Field&);
template double ViscousDiffusion::assemble<3, 2>(double, bool, const Field&);

}  // namespace granflow
